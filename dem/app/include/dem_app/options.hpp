// Option groups shared by several dem-layer subcommands.  Each group declares
// its options on a CommandLine, then get() validates them (UsageError naming
// the option) and returns the library's options.  To add an option: a field
// or an entry of the returned struct, one cl.option() line in declare(), its
// check in get().
#pragma once

#include "dem_core/packing.hpp"
#include "dem_core/preparation.hpp"
#include "dem_response/ensemble.hpp"
#include "granular_io/command_line.hpp"

#include <string>

namespace granular::dem {

// Preparation of a layer: prepare, ensemble, critical.
struct PrepareArgs {
  std::string protocol = "GG";
  unsigned long seed = 1, budget = PrepareOptions().relax.max_steps;
  PrepareOptions o;
  // with_alpha: whether --alpha is a single angle of this group (critical scans a range of its own).
  void declare(CommandLine& cl, bool with_alpha);
  PrepareOptions get();
};

// Overload responses: respond, ensemble.
struct ResponseArgs {
  std::string method = "md";
  ResponseSetup s;
  void declare(CommandLine& cl);
  ResponseSetup get();
};

// A snapshot that the analyses and responses accept: read (errors name the
// file and line) and in static equilibrium (status key; absent means static).
Packing read_static_snapshot(const std::string& path);

// One-line progress messages of the library, on stderr.
void log_line(const std::string& line);

}  // namespace granular::dem
