// bench_dem: figures of the DEM on one core (prints them; no assertions).
//  - us per mobile grain-step of plain MD on a dense resting layer (kn 1e3, 1e4),
//    the quantity LAMMPS's bench.in measures (dem/bench/lammps/run.sh);
//  - wall and CPU time, steps and simulated time to prepare one layer (GG, RL) to rest;
//  - time of one response, MD and linear.
#include "dem_core/engine.hpp"
#include "dem_response/overload.hpp"
#include "dem_core/preparation.hpp"
#include "granular_io/command_line.hpp"
#include "granular_io/stopwatch.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <vector>

using namespace granular;
using namespace granular::dem;

namespace {

Preparation prepare(Protocol protocol, double kn, int grains, std::uint64_t seed) {
  PrepareOptions o;
  o.protocol = protocol;
  o.law.kn = kn;
  o.grains = grains;
  o.alpha_deg = 10;
  o.seed = seed;
  const Stopwatch c;
  Preparation p = prepare_layer(o);
  std::printf("prepare %s kn=%g N=%d: %s, wall %.2f s, cpu %.2f s, steps %ld deposition + %ld relaxation, "
              "simulated time %.1f sqrt(d/g), h = %.2f d, contacts/grain %.3f, max overlap %.4f d\n",
              protocol_name(protocol).c_str(), kn, grains, p.status == RelaxStatus::at_rest ? "static" : "FLOWING",
              c.wall_s(), c.cpu_s(), p.deposition_steps, p.relaxation_steps, p.simulated_time, p.h,
              2.0 * double(p.packing.contacts.size()) / grains, p.max_overlap);
  std::fflush(stdout);
  return p;
}

void step_cost(const Packing& layer, double kn, long steps, int reps) {
  double lightest = 1e300;
  for (const Grain& g : layer.grains) lightest = std::min(lightest, g.mass);
  std::vector<double> us;
  std::size_t mobile = 0;
  for (int r = 0; r < reps; ++r) {
    Engine e(layer, {default_time_step(layer.law, lightest)});
    mobile = e.mobile_count();
    e.run(200);  // warm-up
    const Stopwatch c;
    e.run(steps);
    us.push_back(1e6 * c.cpu_s() / (double(mobile) * double(steps)));
  }
  std::sort(us.begin(), us.end());
  std::printf("step cost kn=%g, dense resting layer, %zu mobile grains, %ld steps: median %.4f us, min %.4f us "
              "per grain-step (CPU time, %d runs)\n",
              kn, mobile, steps, us[us.size() / 2], us.front(), reps);
  std::fflush(stdout);
}

void response_cost(const Packing& layer) {
  LoadPoint lp;
  if (!choose_load_grain(layer, 0.5 * layer.width, LoadRule{}, lp)) {
    std::printf("response: no qualifying load grain\n");
    return;
  }
  for (ResponseMethod m : {ResponseMethod::md, ResponseMethod::linear}) {
    ResponseOptions o;
    o.method = m;
    const Stopwatch c;
    Packing ref = layer;
    if (m == ResponseMethod::md) {
      RelaxStatus st;
      ref = relax_reference(layer, o, st);
    }
    const double ref_s = c.cpu_s();
    const BaseForceChange r = respond(ref, lp, 30.0, o);
    double sn = 0, st = 0;
    for (std::size_t k = 0; k < r.dfx.size(); ++k) sn -= r.dfy[k], st += r.dfx[k];
    std::printf("response %s theta=30: %s, wall %.2f s, cpu %.2f s (reference relaxation %.2f s), %ld steps, "
                "sum rules %.6f (cos 30 = 0.866025), %.6f (sin 30 = 0.5)\n",
                method_name(m).c_str(), r.ok ? "ok" : r.reason.c_str(), c.wall_s(), c.cpu_s(), ref_s, r.steps, sn, st);
    std::fflush(stdout);
  }
}

}  // namespace

int main(int argc, char** argv) {
  return run_main("bench_dem", [&] {
    CommandLine cl("bench_dem", "DEM benchmark figures on one core (see dem/README.md).");
    int grains = 3600, reps = 3;
    unsigned long steps = 20000;
    bool skip_prepare_gg = false;
    cl.option("grains", "mobile grains", grains);
    cl.option("steps", "timed MD steps per run", steps);
    cl.option("reps", "repeats of each timed MD run", reps);
    cl.flag("skip-gg", "skip the GG preparation", skip_prepare_gg);
    if (!cl.parse(argc, argv)) return 0;
    const Preparation rl4 = prepare(Protocol::RL, 1e4, grains, 1);
    if (!skip_prepare_gg) prepare(Protocol::GG, 1e4, grains, 1);
    const Preparation rl3 = prepare(Protocol::RL, 1e3, grains, 1);
    step_cost(rl3.packing, 1e3, long(steps), reps);
    step_cost(rl4.packing, 1e4, long(steps), reps);
    response_cost(rl4.packing);
    return 0;
  });
}
