// dem-layer: the DEM of an inclined frictional granular layer.
//   prepare | respond | ensemble | critical | vtu | micro | modes | fields | decompose | jackknife   (each with --help)
#include "dem_app/commands.hpp"
#include "granular_io/command_line.hpp"

#include <iostream>
#include <map>
#include <string>

using namespace granular;
using namespace granular::dem;

namespace {

const char* const usage_text =
    "usage: dem-layer COMMAND [options]   (dem-layer COMMAND --help for each)\n\n"
    "DEM of a frictional granular layer on an inclined rough base.\n\n"
    "commands:\n"
    "  prepare    prepare a static layer (GG or RL) -> snapshot\n"
    "  respond    overload response of a snapshot -> profile CSVs\n"
    "  ensemble   many layers, averaged responses (threads, MPI, resumable)\n"
    "  critical   alpha_c scan: fraction of static layers per alpha\n"
    "  vtu        snapshot -> VTU for ParaView\n"
    "  micro      microstructure statistics of snapshots\n"
    "  modes      vibration modes of a snapshot\n"
    "  fields     coarse-grained displacement and stress fields under the overload, lowest modes\n"
    "  decompose  normal and tangential parts of an ensemble's responses -> two profile CSVs\n"
    "  jackknife  the ensemble's profiles without each packing in turn -> one profile set each\n";

}  // namespace

int main(int argc, char** argv) {
  const std::map<std::string, int (*)(int, const char* const*)> commands{
      {"prepare", run_prepare_command},   {"respond", run_respond_command}, {"ensemble", run_ensemble_command},
      {"critical", run_critical_command}, {"vtu", run_vtu_command},         {"micro", run_micro_command},
      {"modes", run_modes_command},       {"fields", run_fields_command},   {"decompose", run_decompose_command},
      {"jackknife", run_jackknife_command}};
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::cout << usage_text;
    return argc < 2 ? 2 : 0;
  }
  const auto it = commands.find(argv[1]);
  if (it == commands.end()) {
    std::cerr << "dem-layer: error: unknown command '" << argv[1] << "' (see --help)\n";
    return 2;
  }
  return it->second(argc - 1, argv + 1);
}
