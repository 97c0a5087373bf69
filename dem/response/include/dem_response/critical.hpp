// The alpha_c scan: for each alpha, the fraction of realizations whose
// preparation reaches static equilibrium within the budget.  One status file
// per (alpha, realization) in a work folder, so the scan resumes; each carries
// the scan's settings, and a rerun whose settings differ is refused
// (SettingsConflict).  The seed of a preparation depends only on (seed, alpha,
// realization index), so a rerun that adds angles or realizations reuses the
// finished ones.  With a refine step the scan is adaptive: after the coarse
// angles it adds angles by that step inside the bracket where the static
// fraction crosses 1/2 (ordinary angles of the scan, resumed like them).
#pragma once

#include "dem_core/preparation.hpp"
#include "granular_io/profile.hpp"

#include <functional>
#include <string>
#include <vector>

namespace granular::dem {

enum class CriticalSearch { grid, bisection };

struct CriticalOptions {
  PrepareOptions prepare;  // alpha_deg ignored; prepare.seed: the scan seed
  std::vector<double> alpha_deg;  // used rounded to 1e-6 deg
  int realizations = 10;
  int threads = 1;
  std::string out_csv;  // also out_csv + ".work/" and the PNG beside it
  std::string command;
  // > 0: after the coarse angles, angles by this step inside the bracket
  // (refined_angles); below the smallest spacing of alpha_deg.  0: none.
  double refine_step_deg = 0;
  // bisection: alpha_deg is a sorted grid of at least two angles, of which
  // only those the search visits are run.
  CriticalSearch search = CriticalSearch::grid;
  // After each preparation this rank finishes: (done, of them resumed, this
  // rank's total so far; it grows when refined angles are added).
  std::function<void(int, int, int)> progress;
  // The preparation (its status says whether the layer came to rest).
  // Empty: prepare_layer.  A test puts a synthetic layer here.
  std::function<Preparation(const PrepareOptions&)> make_layer;
};

struct CriticalPoint {
  double alpha_deg = 0;
  int realizations = 0, at_rest = 0;
  double fraction() const { return realizations ? double(at_rest) / realizations : 0.0; }
};

struct CriticalScan {
  std::vector<CriticalPoint> points;  // in the order of options.alpha_deg; refined and bisection scans: sorted by alpha
  int resumed = 0;  // preparations found finished in the work folder (this rank's)
  // Refined scans: the coarse bracket (empty when the crossing is at an end of
  // the range and nothing was refined) and what was done, as in the CSV header.
  std::vector<double> bracket_deg;
  std::string refinement;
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
// a refined scan's header adds coarse_alpha_deg, refine_step_deg, refinement
// and bracket_deg; a bisection's adds search and coarse_alpha_deg (the grid;
// its rows are the angles visited).  Throws std::invalid_argument for bad
// options.
CriticalScan run_critical_scan(const CriticalOptions& options);

// "grid" or "bisection"; parse_search throws std::invalid_argument otherwise.
std::string search_name(CriticalSearch search);
CriticalSearch parse_search(const std::string& name);

// Why a refine step does not fit the coarse angles ("" when it does): it must
// be > 0 and below their smallest spacing.
std::string refinement_problem(const std::vector<double>& alpha_deg, double refine_step_deg);

// The index of the first point whose static fraction is 1/2 or below: the
// crossing is between it and the point before (0: at or before the first
// angle; points.size(): never).
std::size_t first_fall(const std::vector<CriticalPoint>& points);

// low + step, low + 2 step, ... strictly below high (compared in micro-degrees).
std::vector<double> refined_angles(double low_deg, double high_deg, double step_deg);

// Where the static fraction first falls to 1/2 or below (linear interpolation
// between the bracketing angles); NaN if it never does.
double critical_angle(const std::vector<CriticalPoint>& points);

}  // namespace granular::dem
