#include "fit_core/profile_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granular {

namespace {

// Relative tolerance on positions: a grid written with %.17g or %.6g reads
// back within it.
constexpr double position_tolerance = 1e-6;

// Gaps between consecutive points, the wrap-around gap (last to first + L) last.
std::vector<double> periodic_gaps(const std::vector<double>& t, double period) {
  std::vector<double> gaps;
  for (std::size_t k = 1; k < t.size(); ++k) gaps.push_back(t[k] - t[k - 1]);
  gaps.push_back(t.front() + period - t.back());
  return gaps;
}

struct LagrangeStencil {
  long first;  // node of the first weight (may be negative: taken modulo N)
  double weight[4];
};

// Cubic Lagrange weights of nodes floor(u)-1 .. floor(u)+2 at position u (in
// node spacings); a point on a node gets that node's value exactly.
LagrangeStencil lagrange_stencil(double u) {
  double i = std::floor(u), s = u - i;
  if (s > 1 - 1e-9) {
    i += 1;
    s = 0;
  } else if (s < 1e-9) {
    s = 0;
  }
  LagrangeStencil st{};
  st.first = long(i) - 1;
  st.weight[0] = -s * (s - 1) * (s - 2) / 6;
  st.weight[1] = (s + 1) * (s - 1) * (s - 2) / 2;
  st.weight[2] = -(s + 1) * s * (s - 2) / 2;
  st.weight[3] = (s + 1) * s * (s - 1) / 6;
  return st;
}

std::size_t wrap(long i, std::size_t n) {
  const long m = long(n);
  return std::size_t(((i % m) + m) % m);
}

double interpolate(const std::vector<double>& f, const LagrangeStencil& st) {
  double v = 0;
  for (int a = 0; a < 4; ++a) v += st.weight[a] * f[wrap(st.first + a, f.size())];
  return v;
}

}  // namespace

bool closes_period(const std::vector<double>& t, double period) {
  return t.size() > 2 && std::abs(t.back() - t.front() - period) <= position_tolerance * period;
}

ProfileSampling::ProfileSampling(std::vector<double> t_over_h, double period, const CoarseGrainingKernel& kernel)
    : t_(std::move(t_over_h)), period_(period) {
  if (t_.size() < 2 || !(period_ > 0)) throw std::invalid_argument("ProfileSampling needs two points and a period");
  const std::size_t n = t_.size();
  const std::vector<double> gaps = periodic_gaps(t_, period_);
  std::vector<double> sorted = gaps;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  covers_period_ = sorted.back() <= 4 * median;

  const double even = period_ / double(n);
  on_grid_ = std::all_of(gaps.begin(), gaps.end(),
                         [&](double g) { return std::abs(g - even) <= position_tolerance * even; });
  if (on_grid_) {
    grid_ = t_;
    spacing_ = (t_.back() - t_.front()) / double(n - 1);  // the step of Profile::spacing()
    return;
  }
  double spacing = std::min(sorted.front(), max_model_spacing);
  if (kernel.type() != CoarseGrainingKernel::Type::none)
    spacing = std::min(spacing, max_spacing_over_kernel * kernel.width());
  const double wanted = std::ceil(period_ / spacing - position_tolerance);
  const std::size_t points = std::size_t(std::clamp(wanted, 8.0, double(max_model_points)));
  const double dt = spacing_ = period_ / double(points);
  // Shift the grid so that the first data point is a node.
  double phase = std::fmod(t_.front() + 0.5 * period_, dt);
  if (phase < 0) phase += dt;
  if (phase > dt * (1 - 1e-9)) phase = 0;
  grid_.resize(points);
  for (std::size_t j = 0; j < points; ++j) grid_[j] = -0.5 * period_ + phase + dt * double(j);
  for (double t : t_) {
    const LagrangeStencil st = lagrange_stencil((t - grid_.front()) / dt);
    Stencil s{wrap(st.first, points), {st.weight[0], st.weight[1], st.weight[2], st.weight[3]}};
    stencils_.push_back(s);
  }
}

double ProfileSampling::sampled_length() const { return covers_period_ ? period_ : t_.back() - t_.front(); }

std::vector<double> ProfileSampling::at_points(const std::vector<double>& on_grid) const {
  if (on_grid.size() != grid_.size()) throw std::logic_error("ProfileSampling: curve is not on the model grid");
  if (on_grid_) return on_grid;
  const std::size_t N = grid_.size();
  std::vector<double> out(t_.size());
  for (std::size_t k = 0; k < t_.size(); ++k) {
    const Stencil& s = stencils_[k];
    double v = 0;
    for (std::size_t a = 0; a < 4; ++a) v += s.weight[a] * on_grid[(s.first + a) % N];
    out[k] = v;
  }
  return out;
}

std::vector<double> ProfileSampling::quadrature_weights() const {
  const std::vector<double> gaps = periodic_gaps(t_, period_);
  const std::size_t n = t_.size();
  std::vector<double> w(n);
  for (std::size_t k = 0; k < n; ++k) w[k] = 0.5 * (gaps[k] + gaps[(k + n - 1) % n]);
  if (!covers_period_) {  // a window: the integral over it, no wrap-around
    w.front() -= 0.5 * gaps.back();
    w.back() -= 0.5 * gaps.back();
  }
  return w;
}

std::vector<double> ProfileSampling::noise_correlation(const CoarseGrainingKernel& kernel) const {
  const std::size_t n = t_.size(), N = grid_.size();
  std::vector<double> R(n * n, 0.0);
  if (kernel.type() == CoarseGrainingKernel::Type::none) {
    for (std::size_t k = 0; k < n; ++k) R[k * n + k] = 1.0;
    return R;
  }
  const double dt = model_spacing();
  std::vector<double> impulse(N, 0.0);
  impulse[0] = 1.0;
  const std::vector<double> w = kernel.smooth_periodic(impulse, dt);
  std::vector<double> rho(N, 0.0);
  for (std::size_t m = 0; m < N; ++m)
    for (std::size_t j = 0; j < N; ++j) rho[m] += w[j] * w[(j + m) % N];
  const double norm = rho[0];
  for (double& x : rho) x /= norm;
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t l = 0; l < n; ++l)
      R[k * n + l] = on_grid_ ? rho[(l + n - k) % n] : interpolate(rho, lagrange_stencil((t_[l] - t_[k]) / dt));
  return R;
}

}  // namespace granular
