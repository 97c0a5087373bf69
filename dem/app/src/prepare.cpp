// dem-layer prepare: one layer on the tilted rough base, to static equilibrium.
#include "dem_app/commands.hpp"
#include "dem_app/options.hpp"

#include "dem_core/preparation.hpp"
#include "dem_core/settings.hpp"
#include "dem_core/snapshot.hpp"
#include "dem_core/vtu.hpp"
#include "granular_io/command_line.hpp"
#include "granular_io/header_lines.hpp"
#include "granular_io/progress.hpp"

#include <iostream>
#include <map>
#include <tuple>
#include <string>

namespace granular::dem {

namespace {

int prepare_main(int argc, const char* const* argv) {
  CommandLine cl("dem-layer prepare", "Prepare a layer on the rough base tilted at alpha, to static equilibrium.");
  PrepareArgs pa;
  ProgressArgs progress;
  std::string out = "layer.snap", vtu;
  pa.declare(cl, true);
  progress.declare(cl);
  cl.option("out", "snapshot file", out);
  cl.option("vtu", "also write a VTU file for ParaView", vtu);
  if (!cl.parse(argc, argv)) return 0;
  PrepareOptions o = pa.get();
  require_writable_output(out, "--out", false);
  if (!vtu.empty()) require_writable_output(vtu, "--vtu", false);
  ProgressReporter reporter("prepare", "", progress.get());
  o.progress = [&](const std::string& status) { reporter.note(status); };
  // One counted line per stage (done/total, rate, ETA), its clock started at the stage's first report.
  std::map<std::string, ProgressReporter> stages;
  o.counted_progress = [&](const std::string& stage, long done, long total) {
    static const std::map<std::string, std::string> units{
        {"deposition", "grains"}, {"free dynamics", "steps of the free time"}, {"relaxation", "FIRE steps of the budget"}};
    auto it = stages.find(stage);
    if (it == stages.end())
      it = stages.emplace(std::piecewise_construct, std::forward_as_tuple(stage),
                          std::forward_as_tuple("prepare: " + stage, units.count(stage) ? units.at(stage) : "",
                                                progress.get()))
               .first;
    it->second.update(done, total);
  };
  const Preparation p = prepare_layer(o);
  Packing snap = p.packing;
  snap.meta.set("command", cl.invocation());
  snap.meta.set("version", source_version());  // as the snapshot file will say, so --vtu and `vtu` agree
  add_missing_settings(snap, preparation_settings(o));
  write_snapshot(out, snap);
  if (!vtu.empty()) write_vtu(vtu, snap);
  std::cout << "status: " << (p.status == RelaxStatus::at_rest ? "static" : "flowing") << "\n"
            << "grains: " << o.grains << ", contacts: " << snap.contacts.size() << "\n"
            << "h_over_d: " << p.h << ", width: " << snap.width << "\n"
            << "steps: " << p.deposition_steps << " deposition + " << p.relaxation_steps << " relaxation\n"
            << "simulated_time: " << p.simulated_time << ", wall_seconds: " << p.wall_seconds << "\n"
            << "max residual force: " << p.max_force << ", torque: " << p.max_torque
            << ", kinetic energy per grain: " << p.kinetic_energy_per_grain << "\n"
            << "wrote " << out << "\n";
  return 0;
}

}  // namespace

int run_prepare_command(int argc, const char* const* argv) {
  return run_main("dem-layer prepare", [&] { return prepare_main(argc, argv); });
}

}  // namespace granular::dem
