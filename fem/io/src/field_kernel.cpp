#include "granular_io/field_kernel.hpp"

#include <cmath>
#include <stdexcept>

namespace granular {

namespace {
constexpr double pi = 3.14159265358979323846;
}

FieldKernel::FieldKernel(double w_t, double w_n, double period) : w_t_(w_t), w_n_(w_n), period_(period) {
  if (!(w_t > 0 && std::isfinite(w_t)) || !(w_n > 0 && std::isfinite(w_n)))
    throw std::invalid_argument("field kernel widths must be positive numbers");
  if (!(period >= 4 * w_t) || !std::isfinite(period))
    throw std::invalid_argument("field kernel: the period must be at least 4 times the width along t");
}

double FieldKernel::wrap(double dt) const { return dt - period_ * std::floor(dt / period_ + 0.5); }

double FieldKernel::along_t(double dt) const {
  const double t0 = wrap(dt);
  double et = 0;
  for (int k = -1; k <= 1; ++k) {
    const double x = t0 + k * period_;
    et += std::exp(-0.5 * x * x / (w_t_ * w_t_));
  }
  return et / (std::sqrt(2 * pi) * w_t_);
}

double FieldKernel::along_n(double dn) const {
  return std::exp(-0.5 * dn * dn / (w_n_ * w_n_)) / (std::sqrt(2 * pi) * w_n_);
}

double FieldKernel::segment(double dt, double dn, double bt, double bn) const {
  // In coordinates scaled by the widths the kernel is isotropic:
  // integral_0^1 exp(-|a - s c|^2 / 2) ds with a = r - start, c = b (scaled).
  const double ct = bt / w_t_, cn = bn / w_n_, c2 = ct * ct + cn * cn;
  if (c2 < 1e-16) return point(dt, dn);
  const double c = std::sqrt(c2), norm = 1.0 / (2 * pi * w_t_ * w_n_);
  const double t0 = wrap(dt), an = dn / w_n_;
  double sum = 0;
  for (int k = -1; k <= 1; ++k) {
    const double at = (t0 + k * period_) / w_t_;
    const double along = (at * ct + an * cn) / c;  // projection of a on the segment, scaled units
    const double perp2 = std::max(0.0, at * at + an * an - along * along);
    sum += std::exp(-0.5 * perp2) * std::sqrt(pi / 2) / c *
           (std::erf((c - along) / std::sqrt(2.0)) + std::erf(along / std::sqrt(2.0)));
  }
  return norm * sum;
}

}  // namespace granular
