// The stages of a study and their result keys.  A stage's key is the
// canonical text of the arguments that change its results (the executable,
// every result-changing option with numbers in one spelling, the extra
// options word by word, the folders of the stages it reads); its folder is a
// readable prefix plus a short hash of the key, so changing such a parameter
// makes a new folder and never mixes results, and changing threads, the MPI
// launcher or the output paths changes nothing.  An ensemble's realization
// count is left out of its folder: it only says how many of the folder's
// realizations are computed (dem-layer reuses the finished ones, byte for
// byte, when the count grows), and it is part of the keys of what reads them.
#pragma once

#include "granular_study/study_parameters.hpp"

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace granular::study {

enum class StageKind { critical, ensemble, fit, micro, modes, jackknife };
const char* kind_name(StageKind kind);

struct Stage {
  Stage(StageKind k, std::string prep, double alpha = 0) : kind(k), preparation(std::move(prep)), alpha_deg(alpha) {}
  StageKind kind;
  std::string preparation;
  double alpha_deg = 0;              // ensemble, micro, modes
  std::string model;                 // fit, jackknife
  std::string grading;               // a graded fit: its family (orthofit --grading)
  std::vector<std::string> key_args; // program, subcommand and result-changing options
  std::vector<std::size_t> inputs;   // the stages it reads: ensembles (fit, micro, modes), a fit (jackknife)
  std::string key_note;              // a result-changing choice that is not an argument
  std::string key;                   // canonical text: kind, key_args, input folders (and their extents)
  std::vector<std::string> extent_args;  // ensemble: "--realizations N", in the command, not in the folder name
  std::string extent;                // ensemble: "realizations: N"
  // What stage.key holds once the stage is done: the key and the extent computed.
  std::string done_mark() const { return extent.empty() ? key : key + extent + "\n"; }
  // A fit's model, and a graded fit's family after it: "graded linear".
  std::string fit_name() const { return grading.empty() ? model : model + " " + grading; }
  std::string folder;                // relative to the output folder: "ensembles/GG_alpha10-3fa2c1d9e0"
};

struct StudyPlan {
  std::vector<Stage> stages;
  // The ensemble stage of (preparation, alpha), or npos.
  std::size_t ensemble_of(const std::string& preparation, double alpha_deg) const;
};

// Every stage of p in run order: critical scans, ensembles, fits, micro, modes,
// then the jackknife of each fit (the costliest analysis, and optional).
// Micro and modes read what the ensembles derive from their packings (micro
// samples, snapshots), fits their profiles, so
// those ensembles are planned even when the 'ensembles' stage is disabled
// (their folders are then only read, never run).
StudyPlan plan_study(const StudyParameters& p);

// 10 hex digits of the FNV-1a 64-bit hash of text.
std::string short_hash(const std::string& text);

// Splits an options string into words like a shell (blanks separate words;
// single or double quotes group them); throws ParameterError on an open quote.
std::vector<std::string> split_words(const std::string& text, const std::string& what);

}  // namespace granular::study
