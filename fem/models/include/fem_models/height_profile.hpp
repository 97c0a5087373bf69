// A quantity measured versus the height n/h above the clamped base (a DEM
// layer's contact mobilisation, Z or phi by height bin, dem-layer micro's
// micro_profiles.csv): what a graded layer may follow instead of a law in n.
// Plain C++.
#pragma once

#include <string>
#include <vector>

namespace granular {

class HeightProfile {
public:
  // Values at the heights n/h (the bins' centres): linear between them,
  // constant beyond the first and the last.  `name` says what was measured
  // (e.g. "mobilisation, GG alpha 16.5 deg").  Throws std::invalid_argument
  // unless there are at least two heights, strictly increasing and finite,
  // and every value is finite (signed: a fabric moment may be negative).
  HeightProfile(std::string name, std::vector<double> n_over_h, std::vector<double> values);

  double at(double n_over_h) const;
  // The mean over the layer, n/h from 0 to 1 (exact for the interpolation).
  double layer_mean() const;
  const std::string& name() const { return name_; }
  const std::vector<double>& heights() const { return n_over_h_; }
  const std::vector<double>& values() const { return values_; }
  // The name and every point: a grading's identity (the FE caches key on it).
  std::string describe() const;

private:
  std::string name_;
  std::vector<double> n_over_h_, values_;
};

}  // namespace granular
