// bench_strict: CPU time of the GG-strict deposition with full integration
// and with the engine's active set, against the number of grains (prints
// figures; no assertions).  The deposition ends at the last "deposition"
// report of the counted progress; the flow rule after it is not timed.
#include "dem_core/preparation.hpp"
#include "granular_io/command_line.hpp"

#include <cstdio>
#include <ctime>
#include <sstream>
#include <string>
#include <vector>

using namespace granular;
using namespace granular::dem;

namespace {

struct Deposition {
  double cpu = 0, mean_active = 0, mean_halo = 0;
  long steps = 0;
  int timeouts = 0;
};

Deposition deposit(int grains, double alpha, std::uint64_t seed, bool active_set) {
  PrepareOptions o;
  o.protocol = Protocol::GG_strict;
  o.grains = grains;
  o.alpha_deg = alpha;
  o.seed = seed;
  if (!active_set) o.gg_strict.active_speed = 0;
  const std::clock_t start = std::clock();
  Deposition d;
  o.counted_progress = [&](const std::string& stage, long done, long total) {
    if (stage == "deposition" && done == total) d.cpu = double(std::clock() - start) / CLOCKS_PER_SEC;
  };
  const Preparation p = prepare_layer(o);
  d.mean_active = active_set ? p.mean_active : double(grains);
  d.mean_halo = p.mean_halo;
  d.steps = p.deposition_steps;
  d.timeouts = p.release_timeouts;
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  CommandLine cl("bench_strict", "CPU time of the GG-strict deposition, full integration and active set, vs N.");
  std::string grains = "200,900,3600";
  int full_up_to = 900;
  double alpha = 10;
  unsigned long seed = 1;
  cl.option("grains", "comma-separated numbers of grains", grains);
  cl.option("full-up-to", "largest number of grains also deposited with full integration", full_up_to);
  cl.option("alpha", "tilt, deg", alpha);
  cl.option("seed", "seed", seed);
  try {
    if (!cl.parse(argc, argv)) return 0;
    std::vector<int> ns;
    std::stringstream list(grains);
    for (std::string item; std::getline(list, item, ',');) ns.push_back(std::stoi(item));
    std::printf("GG-strict deposition, alpha %g deg, seed %lu, default active-set thresholds; CPU time\n", alpha, seed);
    for (int n : ns) {
      double full_cpu = 0;
      for (bool active : {false, true}) {
        if (!active && n > full_up_to) continue;
        const Deposition d = deposit(n, alpha, std::uint64_t(seed), active);
        if (!active) full_cpu = d.cpu;
        std::printf("N %5d %-10s: %8.1f s, %7.4f s per grain, %9ld steps, %3d timeouts, mean active %.1f, halo %.1f",
                    n, active ? "active set" : "full", d.cpu, d.cpu / n, d.steps, d.timeouts, d.mean_active,
                    d.mean_halo);
        if (active && full_cpu > 0) std::printf(", speed-up %.1f", full_cpu / d.cpu);
        std::printf("\n");
        std::fflush(stdout);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_strict: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
