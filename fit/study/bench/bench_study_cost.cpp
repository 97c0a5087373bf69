// bench_study_cost: where the time of one ensemble angle goes (prints it; no
// assertions).  For each packing, on this thread: the preparation by phase
// (deposition, the free-dynamics rest test, the FIRE polish), the unloaded
// reference relaxation of the MD response, the MD responses and, with
// --linear, the linear responses at the same load points.  Packings and load
// points are those of `dem-layer ensemble` with the same options (seed_r =
// derive_seed(seed, r), the same load offset), and with --out their records
// are written as an ensemble writes them (OUT/md/realizations/,
// OUT/linear/realizations/), for fit/study/scripts/position_correlation.py.
//
//   bench_study_cost --protocol GG --alpha 10 --packings 3 --positions 6 --linear --out DIR
#include "dem_app/options.hpp"
#include "dem_core/random.hpp"
#include "dem_response/ensemble.hpp"
#include "granular_io/atomic_file.hpp"
#include "granular_io/stopwatch.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

using namespace granular;
using namespace granular::dem;

namespace {

struct Phase {
  const char* name;
  double cpu = 0, wall = 0;
  long steps = 0;
};

// Mean and standard deviation of column `k` over the packings.
void print_summary(const std::vector<std::vector<Phase>>& rows) {
  std::printf("\nmean over %zu packings (CPU s of one core; wall in brackets; steps)\n", rows.size());
  for (std::size_t k = 0; k < rows.front().size(); ++k) {
    double c = 0, c2 = 0, w = 0, s = 0;
    for (const auto& r : rows) c += r[k].cpu, c2 += r[k].cpu * r[k].cpu, w += r[k].wall, s += double(r[k].steps);
    const double n = double(rows.size()), mean = c / n;
    const double sd = rows.size() > 1 ? std::sqrt(std::max(0.0, (c2 - n * mean * mean) / (n - 1))) : 0;
    std::printf("  %-22s %8.3f s  (sd %.3f) [%8.3f s]  %10.0f steps\n", rows.front()[k].name, mean, sd, w / n, s / n);
  }
}

}  // namespace

int main(int argc, char** argv) {
  return run_main("bench_study_cost", [&] {
    CommandLine cl("bench_study_cost", "Time of one ensemble angle by phase, on one thread (prints; no assertions).");
    PrepareArgs pa;
    ResponseArgs ra;
    int packings = 3;
    bool linear = false;
    std::string out;
    pa.declare(cl, true);
    ra.declare(cl);
    cl.option("packings", "packings to prepare and load", packings);
    cl.flag("linear", "also the linear responses at the same load points", linear);
    cl.option("out", "write the records here (OUT/md, OUT/linear)", out);
    if (!cl.parse(argc, argv)) return 0;
    if (packings < 1) throw UsageError("--packings must be >= 1");
    const PrepareOptions prepare = pa.get();
    ResponseSetup md = ra.get();
    md.response.method = ResponseMethod::md;
    ResponseSetup lin = md;
    lin.response.method = ResponseMethod::linear;
    if (!out.empty()) {
      require_writable_output(out, "--out", true);
      make_directories(out + "/md/realizations");
      if (linear) make_directories(out + "/linear/realizations");
    }
    std::printf("%s, %d grains, alpha %g deg, %zu theta x %d positions, dt fraction %g\n",
                protocol_name(prepare.protocol).c_str(), prepare.grains, prepare.alpha_deg, md.theta_deg.size(),
                md.positions, prepare.dt_fraction);
    std::vector<std::vector<Phase>> rows;
    for (int r = 0; r < packings; ++r) {
      std::vector<Phase> row{{"deposition"}, {"free-dynamics test"}, {"FIRE polish"}, {"preparation total"},
                             {"MD reference relax"}, {"MD responses"},  {"MD one response"}, {"linear responses"},
                             {"linear one response"}};
      PrepareOptions po = prepare;
      po.seed = derive_seed(prepare.seed, std::uint64_t(r));
      Stopwatch clock;
      double mark_cpu = 0, mark_wall = 0;
      std::size_t phase = 0;
      const auto close_phase = [&] {
        row[phase].cpu = clock.cpu_s() - mark_cpu;
        row[phase].wall = clock.wall_s() - mark_wall;
        mark_cpu += row[phase].cpu, mark_wall += row[phase].wall;
        ++phase;
      };
      // The preparation announces each phase as it starts (dem_core/preparation.cpp).
      po.progress = [&](const std::string& status) {
        if ((phase == 0 && status.rfind("deposited", 0) == 0) || (phase == 1 && status.rfind("relaxing", 0) == 0))
          close_phase();
      };
      const Preparation prep = prepare_layer(po);
      while (phase < 3) close_phase();
      row[0].steps = prep.deposition_steps, row[1].steps = prep.free_steps, row[2].steps = prep.relaxation_steps;
      row[3] = {"preparation total", mark_cpu, mark_wall, prep.deposition_steps + prep.free_steps + prep.relaxation_steps};
      std::printf("packing %d: %s, h %.2f, deposition %.2f s, free %.2f s, FIRE %.2f s\n", r,
                  prep.status == RelaxStatus::at_rest ? "static" : "flowing", prep.h, row[0].cpu, row[1].cpu,
                  row[2].cpu);
      std::fflush(stdout);
      if (prep.status != RelaxStatus::at_rest) continue;
      const double offset = Random(derive_seed(po.seed, 2)).uniform(0, prep.packing.width);
      // All responses of the packing into `all` (less `before`, timed apart), their mean into `one`.
      const auto timed = [&](const ResponseSetup& s, const Phase& before, Phase& all, Phase& one,
                             const std::string& dir) {
        const Stopwatch c;
        RealizationRecord rec = respond_packing(prep.packing, s, offset);
        all.cpu = c.cpu_s() - before.cpu, all.wall = c.wall_s() - before.wall;
        for (const auto& b : rec.responses) all.steps += b.steps;
        const double n = double(std::max<std::size_t>(1, rec.responses.size()));
        one = {one.name, all.cpu / n, all.wall / n, long(double(all.steps) / n)};
        if (dir.empty()) return;
        rec.index = r;
        rec.seed = po.seed;
        rec.settings = ensemble_fingerprint(prepare, s);
        rec.command = cl.invocation();
        rec.wall_seconds = clock.wall_s();
        rec.cpu_seconds = clock.cpu_s();
        char name[32];
        std::snprintf(name, sizeof name, "/realizations/r%06d.txt", r);
        write_record(dir + name, rec);
      };
      {
        RelaxStatus status;
        const Stopwatch c;
        relax_reference(prep.packing, md.response, status);
        row[4].cpu = c.cpu_s(), row[4].wall = c.wall_s();
      }
      // respond_packing relaxes the reference again: the responses are the rest.
      timed(md, row[4], row[5], row[6], out.empty() ? "" : out + "/md");
      if (linear) timed(lin, Phase{}, row[7], row[8], out.empty() ? "" : out + "/linear");
      std::printf("  MD reference %.2f s, MD responses %.2f s (%.3f s each), linear %.2f s (%.3f s each)\n",
                  row[4].cpu, row[5].cpu, row[6].cpu, row[7].cpu, row[8].cpu);
      std::fflush(stdout);
      rows.push_back(row);
    }
    if (!rows.empty()) print_summary(rows);
    return 0;
  });
}
