// What the DEM layer measured by height, read from dem-layer micro's
// micro_profiles.csv, for the graded families that follow it (measured,
// fabric).
#pragma once

#include "fem_models/height_profile.hpp"
#include "fit_core/grading_catalog.hpp"

#include <memory>
#include <string>

namespace granular {

struct CsvTable;

// What a graded family follows: `measured` reads `quantity`, `fabric` the two
// moments of the contact normals.
struct MeasuredLayer {
  std::shared_ptr<const HeightProfile> quantity;
  std::shared_ptr<const HeightProfile> fabric_c2, fabric_s2;  // <cos 2a>, <sin 2a>
  bool empty() const { return !quantity && !fabric_c2 && !fabric_s2; }
  bool holds(MeasuredInput input) const;  // all that `input` needs is there
};

// Where a response ensemble's rows are in the micro table: its preparation,
// alpha, and its layer thickness h_over_d in d (each bin sits at its centre's
// height over h_over_d).
struct MeasuredRows {
  std::string preparation;
  double alpha_deg = 0;
  double h_over_d = 0;
};

// The rows of `rows` and `quantity` (mobilisation, Z, phi, fabric_c2, ...) of
// `table`, read from `path` (named in the messages).  Throws
// std::runtime_error naming the file and what is missing: a column, no such
// rows, or a value that is not a number (micro samples made before the
// contacts were kept by height hold no fabric).
std::shared_ptr<const HeightProfile> read_micro_height_profile(const CsvTable& table, const std::string& path,
                                                               const MeasuredRows& rows, const std::string& quantity);
std::shared_ptr<const HeightProfile> read_micro_height_profile(const std::string& path, const MeasuredRows& rows,
                                                               const std::string& quantity);

// What `input` needs, from one reading of the file: for
// MeasuredInput::quantity the column `quantity`, for fabric both moments.
MeasuredLayer read_measured_layer(const std::string& path, const MeasuredRows& rows, MeasuredInput input,
                                  const std::string& quantity);

}  // namespace granular
