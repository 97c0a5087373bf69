#include "fem_models/height_profile.hpp"

#include "granular_io/profile.hpp"  // format_double

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granular {

HeightProfile::HeightProfile(std::string name, std::vector<double> n_over_h, std::vector<double> values)
    : name_(std::move(name)), n_over_h_(std::move(n_over_h)), values_(std::move(values)) {
  if (n_over_h_.size() != values_.size() || n_over_h_.size() < 2)
    throw std::invalid_argument("height profile '" + name_ + "': needs at least two heights, each with one value");
  for (std::size_t i = 0; i < n_over_h_.size(); ++i) {
    if (!std::isfinite(n_over_h_[i]) || (i > 0 && !(n_over_h_[i] > n_over_h_[i - 1])))
      throw std::invalid_argument("height profile '" + name_ + "': heights must be finite and strictly increasing");
    if (!std::isfinite(values_[i]))
      throw std::invalid_argument("height profile '" + name_ + "': the value at n/h = " + format_double(n_over_h_[i]) +
                                  " is not finite");
  }
}

double HeightProfile::at(double n) const {
  if (n <= n_over_h_.front()) return values_.front();
  if (n >= n_over_h_.back()) return values_.back();
  const std::size_t k = std::size_t(std::upper_bound(n_over_h_.begin(), n_over_h_.end(), n) - n_over_h_.begin());
  const double w = (n - n_over_h_[k - 1]) / (n_over_h_[k] - n_over_h_[k - 1]);
  return (1 - w) * values_[k - 1] + w * values_[k];
}

double HeightProfile::layer_mean() const {
  // The interpolation is linear between 0, the heights inside (0, 1) and 1:
  // the trapezoid rule on those points is its integral.
  std::vector<double> points{0.0};
  for (double n : n_over_h_)
    if (n > 0 && n < 1) points.push_back(n);
  points.push_back(1.0);
  double integral = 0;
  for (std::size_t i = 1; i < points.size(); ++i)
    integral += 0.5 * (at(points[i - 1]) + at(points[i])) * (points[i] - points[i - 1]);
  return integral;
}

std::string HeightProfile::describe() const {
  std::string text = name_ + " [";
  for (std::size_t i = 0; i < values_.size(); ++i)
    text += (i ? " " : "") + format_double(n_over_h_[i]) + ":" + format_double(values_[i]);
  return text + "]";
}

}  // namespace granular
