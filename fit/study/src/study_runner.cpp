#include "granular_study/study_runner.hpp"

#include "granular_study/cost_model.hpp"
#include "granular_study/study_report.hpp"
#include "granular_study/subprocess.hpp"

#include "granular_io/atomic_file.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace fs = std::filesystem;

namespace granular::study {

namespace {

std::string duration_text(double s) {
  char buf[64];
  if (s < 120) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else if (s < 7200) std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}

std::string progress_of(const Stage& s, const StudyParameters& p, const StudyFolder& f) {
  if (f.done(s)) return "done";
  if (s.kind == StageKind::ensemble) {
    const int n = f.finished_records(s);
    if (n > 0) return std::to_string(n) + "/" + std::to_string(p.realizations) + " realizations";
  }
  if (s.kind == StageKind::critical && f.finished_preparations(s) > 0)
    return std::to_string(f.finished_preparations(s)) + " preparations";
  if (s.kind == StageKind::modes && f.finished_mode_snapshots(s) > 0)
    return std::to_string(f.finished_mode_snapshots(s)) + "/" + std::to_string(p.modes_snapshots) + " snapshots";
  return "to do";
}

std::string stage_label(const Stage& s) {
  std::ostringstream l;
  l << kind_name(s.kind) << " " << s.preparation;
  if (s.kind == StageKind::fit) l << " " << s.model;
  if (s.kind == StageKind::ensemble || s.kind == StageKind::micro || s.kind == StageKind::modes)
    l << " alpha " << s.alpha_deg;
  return l.str();
}

// orthofit --scan reads one folder of alpha subfolders: links to the
// ensembles that have profiles.
void link_fit_inputs(const Stage& s, const StudyPlan& plan, const StudyFolder& f) {
  const fs::path input = fs::path(f.path(s)) / "input";
  fs::remove_all(input);
  fs::create_directories(input);
  for (std::size_t e : s.inputs) {
    const Stage& ens = plan.stages[e];
    if (!f.has_profiles(ens)) continue;
    fs::create_directory_symlink(fs::path("..") / ".." / ".." / ens.folder, input / fs::path(ens.folder).filename());
  }
}

}  // namespace

void print_plan(const RunRequest& r, std::ostream& out) {
  const StudyParameters& p = r.parameters;
  const StudyPlan plan = plan_study(p);
  const StudyFolder folder(p.output_folder);
  const CostModel cost(plan, p, folder);
  out << "plan of the study in " << p.output_folder << " (" << plan.stages.size() << " stages; threads "
      << p.threads << ", ranks " << launcher_ranks(p.launcher) << ")\n";
  double total = 0;
  int done = 0;
  for (std::size_t i = 0; i < plan.stages.size(); ++i) {
    const Stage& s = plan.stages[i];
    const Invocation inv = invocation_of(i, plan, p, r.tools, folder);
    const Estimate e = cost.remaining(i);
    const bool is_done = folder.done(s);
    done += is_done;
    if (!is_done && !(s.kind == StageKind::ensemble && !p.ensembles)) total += e.seconds;
    out << "\n[" << i + 1 << "/" << plan.stages.size() << "] " << stage_label(s) << ": " << progress_of(s, p, folder);
    if (!is_done) out << ", estimate " << duration_text(e.seconds) << " (" << e.basis << ")";
    out << "\n  folder: " << folder.path(s) << "\n";
    if (!is_done) {
      if (!inv.note.empty()) out << "  note: " << inv.note << "\n";
      out << "  command: " << command_text(inv.argv) << "\n";
    }
  }
  out << "\n" << done << " of " << plan.stages.size() << " stages done; estimated time of the rest: "
      << duration_text(total) << " (wall, " << p.threads * launcher_ranks(p.launcher) << " packings at once";
  if (cost.calibration_records() > 0)
    out << "; DEM model scaled by " << cost.calibration() << " from " << cost.calibration_records() << " records";
  else
    out << "; DEM from the cost model, no finished record to calibrate it";
  out << "), then the report\n";
}

int run_study(const RunRequest& r, std::ostream& out) {
  if (r.dry_run) {
    print_plan(r, out);
    return 0;
  }
  const StudyParameters& p = r.parameters;
  const StudyPlan plan = plan_study(p);
  const StudyFolder folder(p.output_folder);
  make_directories(p.output_folder + "/logs");
  {  // the parameters of the last run, for `granular-study report`; rewritten only when they change
    std::ostringstream prm;
    write_parameters(prm, p);
    std::ifstream old(p.output_folder + "/study.prm");
    const std::string previous((std::istreambuf_iterator<char>(old)), std::istreambuf_iterator<char>());
    if (previous != prm.str())
      write_file_atomically(p.output_folder + "/study.prm", [&](std::ostream& o) { o << prm.str(); });
  }
  const auto t0 = std::chrono::steady_clock::now();
  int ran = 0, skipped = 0, waiting = 0;
  for (std::size_t i = 0; i < plan.stages.size(); ++i) {
    const Stage& s = plan.stages[i];
    out << "[" << i + 1 << "/" << plan.stages.size() << "] " << stage_label(s) << ": ";
    if (folder.done(s)) {
      out << "done (" << folder.path(s) << ")\n";
      ++skipped;
      continue;
    }
    const Invocation inv = invocation_of(i, plan, p, r.tools, folder);
    if (inv.state == Invocation::State::waiting) {
      out << "not run: " << inv.note << "\n";
      ++waiting;
      continue;
    }
    make_directories(folder.path(s));
    if (inv.state == Invocation::State::nothing_to_do) {
      write_file_atomically(folder.path(s) + "/" + StudyFolder::no_input_file, [&](std::ostream& o) { o << inv.note << "\n"; });
      folder.mark_done(s);
      out << "nothing to analyse: " << inv.note << "\n";
      continue;
    }
    if (s.kind == StageKind::fit) link_fit_inputs(s, plan, folder);
    out << "running (log " << folder.log_path(s) << ")" << std::endl;
    const auto ts = std::chrono::steady_clock::now();
    {
      std::ofstream log(folder.log_path(s), std::ios::app);
      log << "$ " << command_text(inv.argv) << "\n";
    }
    const int status = run_program(inv.argv, inv.env, folder.log_path(s));
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
    if (status != 0) {
      out << "  failed (exit status " << status << ") after " << duration_text(secs) << "; the end of its log:\n"
          << last_lines(folder.log_path(s), 6);
      return 1;
    }
    folder.mark_done(s);
    if (!folder.done(s)) {
      out << "  finished but its outputs are missing in " << folder.path(s) << "\n";
      return 1;
    }
    ++ran;
    out << "  done in " << duration_text(secs) << "\n";
  }
  const std::string report = write_report(p, plan, folder, r.command);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out << ran << " stages run, " << skipped << " already done, " << waiting << " not run; " << duration_text(secs)
      << "\nwrote " << report << "\n";
  return waiting > 0 ? 1 : 0;
}

}  // namespace granular::study
