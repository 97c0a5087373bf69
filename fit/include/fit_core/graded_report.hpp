// orthofit --model graded: the homogeneous fit (spectral search, FE
// refinement), the graded fit from its optimum on the same FE mesh, and what
// is reported of both: the table, the JSON, the residuals per theta and the
// fitted profiles.
#pragma once

#include "fit_core/fit_report.hpp"
#include "fit_core/graded_fit.hpp"

#include <ostream>
#include <string>
#include <vector>

namespace granular {

struct GradedRun {
  FitRun homogeneous;  // the caller fills its inputs, sum rules, seed and command
  GradedFitResult graded;
  // FE residuals (model - data) / err in the misfit's order (per file:
  // sigma_nn at every t, then sigma_tn), at both optima.
  std::vector<double> homogeneous_residuals, graded_residuals;
  std::vector<Profile> fitted;  // the graded model profiles, one per input
  std::vector<ExtraProfile> profiles;  // of each extra parameter, when asked for
  std::vector<DepthModuli> moduli_by_height;  // the graded optimum at n/h = k / 200, k = 0 .. 200
};

struct GradedSearch {
  int axis_starts = 1;   // GradedFit's: searches from the homogeneous axis turned by k 180/axis_starts
  bool profile = false;  // also the chi2 profile of every extra parameter about the graded optimum
};

// Needs the FE model (std::invalid_argument otherwise).
GradedRun fit_graded_layer(const ProfileSet& data, const GradingFamily& family, const FitOptions& options,
                           const GradedSearch& search = {});

// chi2 per point of sigma_nn and sigma_tn of every input, both fits.
struct ResidualSummary {
  std::string file;
  double theta_deg = 0;
  std::size_t n_points = 0;  // per component
  double homogeneous_nn = 0, homogeneous_tn = 0, graded_nn = 0, graded_tn = 0;
};
std::vector<ResidualSummary> residual_summary(const ProfileSet& data, const GradedRun& run);

void print_graded_table(std::ostream& out, const ProfileSet& data, const GradedRun& run);
void write_graded_json(std::ostream& out, const ProfileSet& data, const GradedRun& run);
// --scan: one row per run (sorted by the caller), the graded bulk under the
// homogeneous scan table's columns (model fem-graded, chi2_per_dof the
// graded fit's), then each extra parameter with its error, the correlation
// of each extra with each bulk parameter (corr_<extra>_<bulk>: where the two
// are nearly degenerate, |corr| near 1, neither is determined alone), with
// profiles each extra's profile interval and threshold
// (<extra>_profile_low, _profile_high, _profile_open: "low", "high", "both"
// or "", _profile_threshold), and the homogeneous fit's chi2/dof.  All runs
// of one grading, all profiled or none.
void write_graded_scan_table(std::ostream& out, const std::vector<GradedRun>& runs, const std::string& command);
// --scan --json: the array of write_graded_json of every run (data[i] is run i's input).
void write_graded_scan_json(std::ostream& out, const std::vector<ProfileSet>& data, const std::vector<GradedRun>& runs);
// CSV, one row per (theta, t): the normalised residuals of both fits.
void write_residual_table(std::ostream& out, const ProfileSet& data, const GradedRun& run);

}  // namespace granular
