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
  std::string command;  // the invocation, for the report header
};

// Returns 0 when every stage is done, 1 when a stage failed or waits for
// inputs that this run cannot make.  Throws Interrupted on SIGINT / SIGTERM.
int run_study(const RunRequest& request, std::ostream& out);

// Prints the plan with the state of each stage and the estimated time.
void print_plan(const RunRequest& request, std::ostream& out);

}  // namespace granular::study
