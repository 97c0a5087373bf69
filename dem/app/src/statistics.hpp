// Mean and standard error of the mean over an ensemble (NaN samples skipped;
// the error of a single sample is undefined: NaN).
#pragma once

#include <cmath>
#include <limits>

namespace granular::dem {

class MeanError {
public:
  void add(double x) {
    if (std::isnan(x)) return;
    ++n_;
    sum_ += x;
    sum_sq_ += x * x;
  }
  long count() const { return n_; }
  double mean() const { return n_ ? sum_ / double(n_) : std::numeric_limits<double>::quiet_NaN(); }
  double error() const {
    if (n_ < 2) return std::numeric_limits<double>::quiet_NaN();
    const double m = mean(), var = (sum_sq_ - double(n_) * m * m) / double(n_ - 1);
    return std::sqrt(std::max(var, 0.0) / double(n_));
  }

private:
  long n_ = 0;
  double sum_ = 0, sum_sq_ = 0;
};

}  // namespace granular::dem
