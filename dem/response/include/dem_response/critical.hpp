// The alpha_c scan: for each alpha, the fraction of realizations whose
// preparation reaches static equilibrium within the budget.  One status file
// per (alpha, realization) in a work folder, so the scan resumes; each carries
// the scan's settings, and a rerun whose settings differ is refused
// (SettingsConflict).  The seed of a preparation depends only on (seed, alpha,
// realization index), so a rerun that adds angles or realizations reuses the
// finished ones.
#pragma once

#include "dem_core/preparation.hpp"
#include "granular_io/profile.hpp"

#include <functional>
#include <string>
#include <vector>

namespace granular::dem {

struct CriticalOptions {
  PrepareOptions prepare;  // alpha_deg ignored; prepare.seed: the scan seed
  std::vector<double> alpha_deg;  // used rounded to 1e-6 deg
  int realizations = 10;
  int threads = 1;
  std::string out_csv;  // also out_csv + ".work/" and the PNG beside it
  std::string command;
  // After each preparation this rank finishes: (done, of them resumed, this rank's total).
  std::function<void(int, int, int)> progress;
};

struct CriticalPoint {
  double alpha_deg = 0;
  int realizations = 0, at_rest = 0;
  double fraction() const { return realizations ? double(at_rest) / realizations : 0.0; }
};

struct CriticalScan {
  std::vector<CriticalPoint> points;
  int resumed = 0;  // preparations found finished in the work folder (this rank's)
};

// The CSV header without alpha_c_deg: kind, every preparation setting but
// alpha_deg, command.
Header critical_header(const CriticalOptions& options);
// critical_header() without kind and command: what each status file carries
// and a resumed scan must match.
Header critical_fingerprint(const CriticalOptions& options);

// The seed of realization r at angle alpha (rounded to 1e-6 deg):
// derive_seed(derive_seed(seed, alpha in micro-degrees), r).
std::uint64_t critical_seed(std::uint64_t seed, double alpha_deg, int realization);

// Writes the CSV (alpha_deg, realizations, static, fraction_static) and a PNG;
// returns the points, in the order of options.alpha_deg.
CriticalScan run_critical_scan(const CriticalOptions& options);

// Where the static fraction first falls to 1/2 or below (linear interpolation
// between the bracketing angles); NaN if it never does.
double critical_angle(const std::vector<CriticalPoint>& points);

}  // namespace granular::dem
