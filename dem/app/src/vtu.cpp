// dem-layer vtu: a snapshot as a VTU file for ParaView.
#include "dem_app/commands.hpp"
#include "dem_app/options.hpp"

#include "dem_core/snapshot.hpp"
#include "dem_core/vtu.hpp"
#include "granular_io/command_line.hpp"

#include <iostream>
#include <string>
#include <vector>

namespace granular::dem {

namespace {

int vtu_main(int argc, const char* const* argv) {
  CommandLine cl("dem-layer vtu", "Write a packing snapshot as a VTU file for ParaView (grains and contact forces).");
  std::vector<std::string> inputs;
  std::string out;
  cl.positional("SNAPSHOT", "packing snapshot", inputs);
  cl.option("out", "VTU file", out);
  if (!cl.parse(argc, argv)) return 0;
  if (inputs.size() != 1) throw UsageError("vtu takes one snapshot");
  require_writable_output(out, "--out", false);
  write_vtu(out, read_snapshot(inputs[0]));
  std::cout << "wrote " << out << "\n";
  return 0;
}

}  // namespace

int run_vtu_command(int argc, const char* const* argv) {
  return run_main("dem-layer vtu", [&] { return vtu_main(argc, argv); });
}

}  // namespace granular::dem
