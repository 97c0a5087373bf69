#include "dem/analysis_commands.hpp"

#include "granular/command_line.hpp"

#include <stdexcept>

namespace granular::dem {

// Temporary: the subcommands are being written (issue 5); the signatures are final.
int run_micro_command(int, const char* const*) {
  return run_main("dem-layer micro", [] () -> int { throw std::runtime_error("not available yet"); });
}
int run_modes_command(int, const char* const*) {
  return run_main("dem-layer modes", [] () -> int { throw std::runtime_error("not available yet"); });
}

}  // namespace granular::dem
