// Runs a study: every stage that is not done, in plan order, as a
// subprocess; then the report.  With dry_run it prints the plan (stages,
// commands, folders, what is done) and the estimated time, and runs nothing.
#pragma once

#include "granular_study/stage_commands.hpp"

#include <iosfwd>
#include <string>

namespace granular::study {

struct RunRequest {
  StudyParameters parameters;
  Tools tools;
  bool dry_run = false;
  bool quiet = false;   // no progress lines on stderr
  std::string command;  // the invocation, for the report header
  std::ostream* progress = nullptr;  // where progress lines go; nullptr: std::cerr
};

// After every stage a progress line "granular-study: 3/40 stages done,
// elapsed h:mm:ss, ETA h:mm:ss" (the ETA from the cost model, recalibrated on
// the records finished so far); during a stage, every 30 s, the last line
// its program wrote to its log (its own done / total and ETA).
// Returns 0 when every stage is done, 1 when a stage failed or waits for
// inputs that this run cannot make.  Throws Interrupted on SIGINT / SIGTERM.
int run_study(const RunRequest& request, std::ostream& out);

// Prints the plan with the state of each stage and the estimated time.
void print_plan(const RunRequest& request, std::ostream& out);

}  // namespace granular::study
