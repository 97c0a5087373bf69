// What orthofit writes: the JSON result (fem/io/FORMATS.md "Fit result" plus the
// search and uncertainty details), the short table on stdout, the fitted
// profiles, and the scan table.
#pragma once

#include "fit_core/orthotropic_fit.hpp"
#include "fit_core/profile_set.hpp"

#include <ostream>
#include <string>
#include <vector>

namespace granular {

struct FitRun {
  FitResult result;
  std::vector<std::string> inputs;
  std::vector<SumRuleCheck> sum_rules;
  double alpha_deg = 0;
  std::string preparation;
  bool weighted = true;
  bool correlated_noise = true;
  double load_depth_over_h = 0;  // ProfileSet::load_depth_over_h and its source
  std::string load_depth_source;
  unsigned long seed = 1;
  std::string command;
  std::vector<std::string> notices;  // ProfileSet::notices of the inputs
};

// Keys: fit/README.md "Output" (FORMATS.md "Fit result" and the search and
// uncertainty details); non-finite numbers are null.
void write_json(std::ostream& out, const FitRun& run);
// Several runs (scan mode): {"fits": [...], "command": ...}.
void write_scan_json(std::ostream& out, const std::vector<FitRun>& runs, const std::string& command);
void print_table(std::ostream& out, const FitRun& run);
void print_sum_rules(std::ostream& out, const std::vector<SumRuleCheck>& checks);
// Scan table: one row per alpha (CSV with a # header like the profiles).
void write_scan_table(std::ostream& out, const std::vector<FitRun>& runs, const std::string& command);
// The scan table's column names, comma-separated, without a line end (the
// graded scan table starts with them).
extern const char* const scan_table_columns;

// The header of a model profile read beside a data profile: kind
// stress-response-profile, `source`, and the data's geometry, coarse graining
// and load part (so that a fitted R_t reads back at theta 90), not its
// ensemble or synthetic keys.
Header model_profile_header(const Header& data, const std::string& source);

// The fitted model profiles with the data's header, source = the model of
// record, and the fitted parameters and command added.
std::vector<Profile> fitted_profiles(ProfileMisfit& record, const FitRun& run);

}  // namespace granular
