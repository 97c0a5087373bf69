// Option groups shared by several dem-layer subcommands.  Each group declares
// its options on a CommandLine, then get() validates them (UsageError naming
// the option) and returns the library's options.  To add an option: a field
// or an entry of the returned struct, one cl.option() line in declare(), its
// check in get().
#pragma once

#include "dem_analysis/micro.hpp"
#include "dem_core/packing.hpp"
#include "dem_core/preparation.hpp"
#include "dem_response/ensemble.hpp"
#include "dem_response/resume.hpp"
#include "granular_io/command_line.hpp"
#include "granular_io/progress.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace granular::dem {

// Preparation of a layer: prepare, ensemble, critical.
struct PrepareArgs {
  std::string protocol = protocol_name(PrepareOptions().protocol);
  std::string flow_rule = flow_rule_name(PrepareOptions().flow_rule);
  std::string contact_law = "linear";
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

// Microstructure statistics: micro, and ensemble --micro-options (the same
// options in one string, for the micro samples of --save-micro).
struct MicroArgs {
  MicroOptions o;
  void declare(CommandLine& cl);
  MicroOptions get() const;
};
// The MicroArgs options written in one string ("--exclude-base 2 --angle-bins
// 72", blanks between words); throws UsageError naming the bad option.
MicroOptions parse_micro_options(const std::string& words);

// The option that sets a setting of the headers (dem_core/settings.hpp keys),
// for messages: "--budget" for relax_budget_steps; the key itself for a
// setting without an option.
std::string option_for_setting(const std::string& key);

// Progress lines of long work on stderr (granular_io/progress.hpp); --quiet silences them.
struct ProgressArgs {
  bool quiet = false;
  void declare(CommandLine& cl);
  ProgressOptions get() const;
  // This rank's label under MPI: "ensemble [rank 1]".
  static std::string label(const std::string& name);
};

// Runs a resumable job, job(options) (ensemble, critical scan), with its
// counts (done, resumed, total) as progress lines of `unit` under this rank's
// label, and a refused resume (SettingsConflict) as an error that names the
// options that differ.
template <class Options, class Job>
auto run_resumable(const std::string& name, const std::string& unit, const ProgressArgs& progress, Options options,
                   const Job& job) {
  ProgressReporter reporter(ProgressArgs::label(name), unit, progress.get());
  options.progress = [&](int done, int resumed, int total) { reporter.update(done, total, resumed); };
  try {
    return job(options);
  } catch (const SettingsConflict& e) {
    throw std::runtime_error(e.message(option_for_setting));
  }
}

// A snapshot that the analyses and responses accept: read (errors name the
// file and line) and in static equilibrium (status key; absent means static).
Packing read_static_snapshot(const std::string& path);

// The profile_theta*.csv of a dem-layer ensemble folder, sorted by name
// (throws naming the folder if it holds none): what an analysis of its
// records takes its settings from.
std::vector<Profile> read_ensemble_profiles(const std::string& dir);
// Their theta and coarse graining (cg_kernel, w_over_d, grid_spacing_over_d).
ResponseSetup ensemble_setup(const std::vector<Profile>& profiles);

// ENSEMBLE and --out of the commands that analyse an ensemble's records.
struct EnsembleArgs {
  std::vector<std::string> inputs;
  std::string out;
  void declare(CommandLine& cl);
  // The ensemble folder, once one is given and --out can be written (UsageError otherwise).
  const std::string& folder(const std::string& command) const;
};

// Checked before any work, so that a long run does not end on an output it
// cannot write: UsageError naming the option unless `path` (a file, or with
// is_folder a folder that will be created) can be written.  A file's folder
// must exist; a folder's nearest existing ancestor must be a writable folder.
void require_writable_output(const std::string& path, const std::string& option, bool is_folder);

}  // namespace granular::dem
