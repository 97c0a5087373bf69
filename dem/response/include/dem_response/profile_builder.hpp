// From base-force responses to the fem/io/FORMATS.md profile: coarse-grained along t
// by the normalised kernel (granular::CoarseGrainingKernel::density, so that
// the sum rules integral sigma_nn = cos(theta), integral sigma_tn = sin(theta)
// hold exactly for every response), centred on the load, t in units of h,
// sigma in units of F0 / h.
#pragma once

#include "dem_response/overload.hpp"
#include "granular_io/kernel.hpp"
#include "granular_io/profile.hpp"

#include <vector>

namespace granular::dem {

struct ProfileGrid {
  double width = 0;  // period, <d>
  double h = 1;      // thickness that scales t and sigma, <d>
  double spacing = 0.5;  // wanted grid step, <d> (adjusted to divide the width)
  std::vector<double> t_over_h() const;  // evenly spaced, covering [-W/2h, W/2h)
};

// sigma_nn and sigma_tn of one response on the grid.
struct ResponseProfile {
  std::vector<double> sigma_nn, sigma_tn;
};
ResponseProfile coarse_grain(const BaseForceChange& r, const ProfileGrid& grid, const CoarseGrainingKernel& kernel);

// Mean and standard error over samples (each a profile on the same grid).
// One sample: error 0.
Profile average_profiles(const std::vector<ResponseProfile>& samples, const ProfileGrid& grid);

}  // namespace granular::dem
