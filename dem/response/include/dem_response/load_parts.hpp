// The normal and tangential parts of the overload response.  A load
// F0 (sin(theta) t - cos(theta) n) on a linear layer gives
//     sigma(theta) = cos(theta) R_n + sin(theta) R_t,
// R_n the response to a unit push into the layer (theta = 0) and R_t to a unit
// push along +t (theta = 90 deg, not a load a cohesionless layer can take
// alone, but a part of every tilted one).  At each load point the responses to
// the same grain at several theta are split by least squares; the parts are
// then averaged like ensemble_profiles() averages one theta (over load points,
// then over realizations), so their standard errors carry the correlation of
// the theta profiles of one packing.  Sum rules: integral of R_n = (1, 0), of
// R_t = (0, 1) for (sigma_nn, sigma_tn).
#pragma once

#include "dem_response/ensemble.hpp"

#include <string>
#include <vector>

namespace granular::dem {

struct LoadPartOptions {
  std::vector<double> theta_deg;  // the theta used; empty: every theta of the records
  std::string kernel = "gaussian";
  double w_over_d = 6;
  double grid_spacing = 0.5;  // <d>
};

struct LoadParts {
  Profile normal, tangential;  // headers: header_base plus the keys below
  std::vector<double> theta_deg;  // the theta used
  // Per theta: largest |mean response - (cos R_n + sin R_t)| over t and both
  // components, F0 / h: how far the ensemble mean is from a linear response.
  std::vector<double> superposition_residual;
  int load_points = 0;   // split
  int undetermined = 0;  // load points whose accepted responses do not fix both parts
};

// Throws std::runtime_error when no static realization has a load point that
// fixes both parts, or when a chosen theta appears in no record.
LoadParts load_part_profiles(const std::vector<RealizationRecord>& records, const LoadPartOptions& options,
                             const Header& header_base);

}  // namespace granular::dem
