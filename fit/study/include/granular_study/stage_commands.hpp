// The command line of each stage: the project's own executables, run as
// subprocesses, with the stage's key arguments plus what never changes a
// result (threads, the MPI launcher, output paths).
#pragma once

#include "granular_study/study_folder.hpp"

#include <string>
#include <utility>
#include <vector>

namespace granular::study {

// Where dem-layer and orthofit are.
struct Tools {
  std::string dem_layer, orthofit;
  // bin_dir if given, else beside self (granular-study), else the build tree.
  static Tools find(const std::string& bin_dir, const std::string& self_path);
};

struct Invocation {
  enum class State { ready, waiting, nothing_to_do } state = State::ready;
  std::vector<std::string> argv;
  // Run first when not empty: the input ensemble again, to make the micro
  // samples or snapshots it lacks (a checkout keeps the records, not these).
  std::vector<std::string> before;
  int missing_inputs = 0;  // how many of them
  std::vector<std::pair<std::string, std::string>> env;
  std::string note;  // what it waits for, or why there is nothing to do
};

// The command of stage i as it would run now (inputs read from the folder).
Invocation invocation_of(std::size_t i, const StudyPlan& plan, const StudyParameters& p, const Tools& tools,
                         const StudyFolder& folder);

}  // namespace granular::study
