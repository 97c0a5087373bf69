// A quantity of the DEM layer by height, read from dem-layer micro's
// micro_profiles.csv, for the graded family that follows it (measured).
#pragma once

#include "fem_models/height_profile.hpp"

#include <memory>
#include <string>

namespace granular {

// What the micro analysis of a DEM layer measured by height, for the graded
// families that follow it: `measured` reads `quantity`, `fabric` the two
// moments of the contact normals.
struct MeasuredLayer {
  std::shared_ptr<const HeightProfile> quantity;
  std::shared_ptr<const HeightProfile> fabric_c2, fabric_s2;  // <cos 2a>, <sin 2a>
  bool empty() const { return !quantity && !fabric_c2 && !fabric_s2; }
};

// The rows of `preparation`, `alpha_deg` and `quantity` (mobilisation, Z, phi,
// ...), each bin at its centre's height over h_over_d (the response data's
// layer thickness, in d).  Throws std::runtime_error naming the file and what
// is missing: no such rows, or a value that is not a number (micro samples
// made before the fabric by height was kept hold none of it).
std::shared_ptr<const HeightProfile> read_micro_height_profile(const std::string& path, const std::string& preparation,
                                                               double alpha_deg, const std::string& quantity,
                                                               double h_over_d);

}  // namespace granular
