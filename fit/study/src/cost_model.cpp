#include "granular_study/cost_model.hpp"

#include "fit_core/grading_catalog.hpp"

#include "granular_io/atomic_file.hpp"
#include "granular_io/csv_table.hpp"
#include "granular_io/command_line.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

namespace fs = std::filesystem;

namespace granular::study {

namespace {

constexpr double program_overhead = 3;

// CPU seconds of one core, bench_study_cost at 3600 grains (cost_model.hpp).
double preparation_seconds(const std::string& prep, int grains) {
  const double n = grains / 1000.0;
  return 0.1 + (prep == "RL" ? 5.0 : 5.3) * std::pow(n, 1.5);
}

double response_seconds(int grains) { return 0.057 * grains / 1000.0; }
double reference_seconds(int grains) { return 0.035 * grains / 1000.0; }
double coarse_graining_seconds(int grains) { return 0.0016 * grains / 1000.0; }

// Responses of a packing: dem-layer keeps the positions at least h apart,
// floor(L / h) = 6 of them at L / h = 6.85 (width_over_h 7 nominal).
int responses_per_packing(const StudyParameters& p) { return int(p.theta.size()) * std::min(p.positions, 6); }

// The angles of a critical scan: the coarse ones (a bisection of n visits
// about log2(n + 1) and one step outward on each side), and with a refine
// step those that dem-layer adds inside one coarse step (the bracket of the
// crossing, assumed inside the range: none are added when it is at an end).
struct ScanAngles {
  int coarse = 0, refined = 0;
};
ScanAngles critical_scan_angles(const StudyParameters& p) {
  const std::vector<double> coarse = parse_range(p.critical_alpha, "alpha");
  const int n_grid = int(coarse.size());
  const int n_bisected = std::min(n_grid, int(std::ceil(std::log2(n_grid + 1.0))) + 2);
  ScanAngles n{p.critical_search == "bisection" ? n_bisected : n_grid, 0};
  if (p.critical_refine > 0 && coarse.size() > 1)
    n.refined = int(std::ceil((coarse[1] - coarse[0]) / p.critical_refine - 1e-6)) - 1;
  return n;
}

// One snapshot's eigen-solve and response (the wall time dem-layer modes states, on 2 threads).
double modes_seconds(int grains) {
  const double n = grains / 1000.0;
  return 0.5 + 2.9 * n * n * n;
}

// One fit of an ensemble's theta profiles (the model's cost per angle at 3
// theta; graded: the homogeneous fit, then its search and the profile of its
// extras, about 28 s of one core per extra parameter).  Linear in the extras'
// count, as the paper preset's stages at 100 packings, 5 theta, 10 angles,
// 3 axis starts measured (wall, 2 cores; model 28 n x 1.9 x 10 x 5/3):
//   1 extra  (GG linear, anisotropy; RL linear, anisotropy): 1518, 787, 384, 1062 s, mean 938 (model 887);
//   2 extras (GG linear-rotation, linear-anisotropy; RL the same): 2713, 1910, 1477, 789 s, mean 1722 (model 1773).
// The square of the count, the model before, gave 3547 s for two.  Three
// extras are extrapolated.  Each axis start beyond the first adds about 0.45
// of a one-start fit (its search; the profile is made once): linear at GG
// 9 deg, 100 packings, took about 170, 340 and 524 FE solves with 1, 3 and 4
// starts, and its profile ~80 more.
double fit_seconds(const std::string& model, const std::string& grading, const StudyParameters& p) {
  const GradingCatalogEntry* family = grading_catalog_entry(grading);
  const double n_extra = family ? double(family->n_extra) : 1.0;
  const double graded = 28 * n_extra * (1 + 0.45 * (p.fit_axis_starts - 1));
  const double per = model == "fem" ? 40 : model == "spectral" ? 0.5 : model == "graded" ? graded : 0.7;
  return per * double(p.theta.size()) / 3.0;
}

// The kinds whose work has no records of its own to calibrate on.
bool calibrated_by_stages(StageKind k) {
  return k == StageKind::critical || k == StageKind::fit || k == StageKind::jackknife || k == StageKind::micro;
}

// The median: one packing that waited on a loaded machine (a record of 1473 s
// among 80 s ones was seen) must not scale every estimate.
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// What a record's packing costs on a quiet machine.  Wall time carries the
// load of the machine when the record was made (up to 2.5 times the CPU time
// for records made beside other runs); the thread's CPU time does not.  So
// when any of the records states its CPU time, only those count (a record
// without it is skipped, nullopt), else the wall time of all.
bool any_cpu(const std::vector<StudyFolder::RecordCost>& records) {
  return std::any_of(records.begin(), records.end(), [](const auto& r) { return r.cpu_seconds.has_value(); });
}
std::optional<double> quiet_seconds(const StudyFolder::RecordCost& r, bool cpu) {
  return cpu ? r.cpu_seconds : std::optional<double>(r.wall_seconds);
}

}  // namespace

int launcher_ranks(const std::string& launcher) {
  const auto words = split_words(launcher, "execution/launcher");
  for (std::size_t i = 0; i + 1 < words.size(); ++i)
    if (words[i] == "-np" || words[i] == "-n" || words[i] == "--np" || words[i] == "-c") {
      try {
        return std::max(1, std::stoi(words[i + 1]));
      } catch (const std::exception&) {
      }
    }
  return 1;
}

double CostModel::packing_seconds(const std::string& preparation, int grains, int responses) {
  return preparation_seconds(preparation, grains) + reference_seconds(grains) + responses * response_seconds(grains);
}

CostModel::CostModel(const StudyPlan& plan, const StudyParameters& p, const StudyFolder& folder)
    : plan_(plan), p_(p), folder_(folder) {
  parallel_ = p.threads * launcher_ranks(p.launcher);
  std::vector<std::pair<const Stage*, std::vector<StudyFolder::RecordCost>>> records;
  for (const Stage& s : plan.stages)
    if (s.kind == StageKind::ensemble) {
      records.emplace_back(&s, folder.record_costs(s));
      calibration_cpu_ = calibration_cpu_ || any_cpu(records.back().second);
    }
  std::vector<double> measured_over_modelled;
  for (const auto& [s, costs] : records)
    for (const auto& r : costs)
      if (const auto t = quiet_seconds(r, calibration_cpu_))
        measured_over_modelled.push_back(*t / packing_seconds(s->preparation, p.grains, r.responses));
  calibration_records_ = int(measured_over_modelled.size());
  if (calibration_records_ > 0) calibration_ = median(measured_over_modelled);
  // The modes model on the seconds (eigen-solve and response) that each analysed snapshot states.
  std::vector<double> modes_ratio;
  for (const Stage& s : plan.stages) {
    if (s.kind != StageKind::modes) continue;
    for (const std::string& part : folder.part_tables(s)) {
      const CsvTable t = read_csv_table(part);
      for (std::size_t i = 0; i < t.rows.size(); ++i) {
        const double wall = t.number(i, "seconds") + t.number(i, "response_seconds");
        if (std::isfinite(wall)) modes_ratio.push_back(wall / modes_seconds(p.grains));
      }
    }
  }
  modes_calibration_snapshots_ = int(modes_ratio.size());
  if (modes_calibration_snapshots_ > 0) modes_calibration_ = median(modes_ratio);
  std::map<StageKind, std::vector<double>> stage_ratios;
  for (const Stage& s : plan.stages) {
    if (!calibrated_by_stages(s.kind) || !folder.done(s)) continue;
    if (const auto d = folder.duration(s)) stage_ratios[s.kind].push_back(d->wall_seconds / d->modelled_seconds);
  }
  for (const auto& [kind, ratios] : stage_ratios) stage_calibration_[kind] = {median(ratios), int(ratios.size())};
}

CostModel::StageCalibration CostModel::stage_calibration(StageKind kind) const {
  const auto it = stage_calibration_.find(kind);
  return it == stage_calibration_.end() ? StageCalibration{} : it->second;
}

Estimate CostModel::remaining(std::size_t i) const {
  Estimate e = model(i);
  const StageCalibration c = stage_calibration(plan_.stages[i].kind);
  if (c.stages == 0 || e.seconds == 0) return e;
  e.seconds *= c.factor;
  char scale[80];
  std::snprintf(scale, sizeof scale, " x %.2f (calibrated on %d finished stage%s)", c.factor, c.stages,
                c.stages == 1 ? "" : "s");
  e.basis += scale;
  return e;
}

Estimate CostModel::model(std::size_t i) const {
  const Stage& s = plan_.stages[i];
  Estimate e;
  if (folder_.done(s)) return e;
  char basis[96];
  std::snprintf(basis, sizeof basis, "model x %.2f (calibrated on %d records, %s time)", calibration_,
                calibration_records_, calibration_cpu_ ? "CPU" : "wall");
  e.basis = calibration_records_ > 0 ? basis : "model";
  const double n = p_.grains / 1000.0;
  // Packings prepared again for the micro samples or snapshots a micro or modes stage lacks.
  const auto again = [&](const Stage& m) {
    const Stage& ens = plan_.stages[m.inputs.at(0)];
    const int missing = StudyFolder::missing_inputs(folder_.analysis_inputs(m, ens, p_.modes_snapshots));
    return missing * calibration_ * preparation_seconds(ens.preparation, p_.grains) / parallel_;
  };
  switch (s.kind) {
    case StageKind::critical: {
      const ScanAngles angles = critical_scan_angles(p_);
      const int total = (angles.coarse + angles.refined) * p_.critical_realizations;
      const int left = std::max(0, total - folder_.finished_preparations(s));
      e.seconds = program_overhead + left * 1.5 * calibration_ * preparation_seconds(s.preparation, p_.grains) / parallel_;
      const bool bisection = p_.critical_search == "bisection";
      if (bisection) e.basis += ", " + std::to_string(angles.coarse) + " coarse angles by bisection";
      if (p_.critical_refine > 0)
        e.basis += bisection ? " + " + std::to_string(angles.refined) + " refined (one bracket)"
                             : ", " + std::to_string(angles.coarse) + " coarse + " + std::to_string(angles.refined) +
                                   " refined angles (one bracket)";
      break;
    }
    case StageKind::ensemble: {
      const int left = std::max(0, p_.realizations - folder_.finished_records(s));
      // One packing: the median of the ensemble's own records, else the calibrated model.
      double packing = calibration_ * packing_seconds(s.preparation, p_.grains, responses_per_packing(p_));
      const auto own = folder_.record_costs(s);
      if (!own.empty()) {
        const bool cpu = any_cpu(own);
        std::vector<double> quiet;
        for (const auto& r : own)
          if (const auto t = quiet_seconds(r, cpu)) quiet.push_back(*t);
        packing = median(quiet);
        e.basis = "own records (" + std::to_string(quiet.size()) + (cpu ? ", CPU time)" : ", wall time)");
      }
      e.seconds = program_overhead + std::ceil(double(left) / parallel_) * packing;
      break;
    }
    case StageKind::fit:
      e.seconds = program_overhead + fit_seconds(s.model, s.grading, p_) * double(s.inputs.size());
      e.basis = "model";
      break;
    case StageKind::jackknife: {
      // Per ensemble not yet fitted (n static packings, two at least): two
      // program starts, G sets (G = n, or the groups when fewer) of
      // n - n / G packings coarse-grained again, G fits.
      e.seconds = program_overhead;
      int sets = 0;
      for (std::size_t i : plan_.stages[s.inputs.at(0)].inputs) {
        const Stage& ens = plan_.stages[i];
        // An ensemble still growing: all its realizations, as if static.
        const int n = folder_.finished_records(ens) < p_.realizations ? p_.realizations
                                                                      : int(folder_.static_realizations(ens).size());
        if (n < 2 || file_exists(folder_.path(s) + "/" + fs::path(ens.folder).filename().string() + "/fits.csv")) continue;
        const int g = p_.fit_jackknife_groups > 0 ? std::min(n, p_.fit_jackknife_groups) : n;
        sets += g;
        e.seconds += 2 * program_overhead +
                     (g * n - n) * responses_per_packing(p_) * coarse_graining_seconds(p_.grains) +
                     g * fit_seconds(s.model, s.grading, p_);
      }
      e.basis = "model, " + std::to_string(sets) + " sets to fit";
      break;
    }
    case StageKind::micro:
      e.seconds = program_overhead + 0.02 * n * p_.realizations + again(s);
      e.basis = "model";
      break;
    case StageKind::modes: {
      const int left = std::max(0, p_.modes_snapshots - folder_.finished_parts(s));
      e.seconds = program_overhead + left * modes_calibration_ * modes_seconds(p_.grains) + again(s);
      std::snprintf(basis, sizeof basis, "model x %.2f (calibrated on %d snapshots)", modes_calibration_,
                    modes_calibration_snapshots_);
      e.basis = modes_calibration_snapshots_ > 0 ? basis : "model";
      break;
    }
  }
  e.model_seconds = e.seconds;
  return e;
}

}  // namespace granular::study
