// The model grid of a profile's points, the interpolation to them, the
// periodic quadrature and the noise correlation at arbitrary separations,
// against closed forms.
#include "fit_core/profile_sampling.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace granular;

namespace {
constexpr double L = 7.0;
const CoarseGrainingKernel gaussian(CoarseGrainingKernel::Type::gaussian, 6.0 / 23.0);
const CoarseGrainingKernel none(CoarseGrainingKernel::Type::none, 0.0);

std::vector<double> even_grid(std::size_t n, double first = -0.5 * L) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = first + L * double(i) / double(n);
  return t;
}

// Uneven points on [-L/2, L/2): spacings alternating 0.6 and 1.4 times 0.05.
std::vector<double> uneven_points() {
  std::vector<double> t;
  for (double x = -0.5 * L + 0.013; x < 0.5 * L - 0.07; x += t.size() % 2 ? 0.07 : 0.03) t.push_back(x);
  return t;
}
}  // namespace

TEST(ProfileSampling, AnEvenPeriodicGridIsItsOwnModelGrid) {
  const auto t = even_grid(162);
  const ProfileSampling s(t, L, gaussian);
  EXPECT_TRUE(s.on_model_grid());
  EXPECT_TRUE(s.covers_period());
  EXPECT_EQ(s.model_grid(), t);
  for (double w : s.quadrature_weights()) EXPECT_NEAR(w, L / 162, 1e-14);
}

TEST(ProfileSampling, AClosedGridIsRecognised) {
  std::vector<double> t = even_grid(160);
  EXPECT_FALSE(closes_period(t, L));
  t.push_back(0.5 * L);  // linspace(-L/2, L/2, 161)
  EXPECT_TRUE(closes_period(t, L));
}

TEST(ProfileSampling, InterpolationIsFourthOrder) {
  // A smooth periodic curve, f = cos(2 pi t / L) + 0.3 sin(6 pi t / L), read at
  // uneven points from the model grid: 4-point Lagrange error <= (9/16)/24 dt^4 max|f''''|.
  const auto t = uneven_points();
  const ProfileSampling s(t, L, gaussian);
  ASSERT_FALSE(s.on_model_grid());
  ASSERT_TRUE(s.covers_period());
  const double k1 = 2 * M_PI / L, k3 = 3 * k1;
  auto f = [&](double x) { return std::cos(k1 * x) + 0.3 * std::sin(k3 * x); };
  std::vector<double> on_grid;
  for (double x : s.model_grid()) on_grid.push_back(f(x));
  const auto at = s.at_points(on_grid);
  const double dt = s.model_spacing();
  const double bound = 9.0 / 16 / 24 * std::pow(dt, 4) * (std::pow(k1, 4) + 0.3 * std::pow(k3, 4));
  EXPECT_LE(dt, 0.03 + 1e-12);  // the closest data points set the spacing
  for (std::size_t k = 0; k < t.size(); ++k) EXPECT_NEAR(at[k], f(t[k]), bound) << t[k];
  // The first data point is a node: read exactly.
  EXPECT_DOUBLE_EQ(at[0], f(t[0]));
}

TEST(ProfileSampling, PeriodicTrapezoidIntegratesUnevenPoints) {
  // integral over the period of 1 + cos(2 pi t / L) = L; trapezoid error
  // <= max gap^2 / 12 * integral |f''|.
  const auto t = uneven_points();
  const ProfileSampling s(t, L, gaussian);
  const auto w = s.quadrature_weights();
  double integral = 0, total = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    integral += w[k] * (1 + std::cos(2 * M_PI * t[k] / L));
    total += w[k];
  }
  EXPECT_NEAR(total, L, 1e-12);
  const double k1 = 2 * M_PI / L;
  EXPECT_NEAR(integral, L, 0.07 * 0.07 / 12 * k1 * k1 * (4 / k1));
}

TEST(ProfileSampling, AWindowIsNotThePeriod) {
  std::vector<double> t;
  for (double x : even_grid(162))
    if (std::abs(x) < 2.5) t.push_back(x);
  const ProfileSampling s(t, L, gaussian);
  EXPECT_FALSE(s.covers_period());
  EXPECT_FALSE(s.on_model_grid());
  EXPECT_NEAR(s.sampled_length(), t.back() - t.front(), 1e-15);
  // The trapezoid integrates over the window only: integral of 1 is its extent.
  double extent = 0;
  for (double w : s.quadrature_weights()) extent += w;
  EXPECT_NEAR(extent, t.back() - t.front(), 1e-12);
  // Same spacing as the grid the window was cut from, and its nodes.
  EXPECT_EQ(s.model_grid().size(), 162u);
  std::vector<double> on_grid;
  for (double x : s.model_grid()) on_grid.push_back(std::sin(x));
  const auto at = s.at_points(on_grid);
  for (std::size_t k = 0; k < t.size(); ++k) EXPECT_NEAR(at[k], std::sin(t[k]), 1e-12);
}

TEST(ProfileSampling, NoiseCorrelationOfTheGaussianKernelAtAnySeparation) {
  // White noise smoothed by a Gaussian of standard deviation w: correlation
  // exp(-dx^2 / (4 w^2)), whatever the points (the discrete kernel on the
  // model grid approaches it to ~1e-4 at dt = w / 6).
  const auto t = uneven_points();
  const ProfileSampling s(t, L, gaussian);
  const auto R = s.noise_correlation(gaussian);
  const std::size_t n = t.size();
  const double w = gaussian.width();
  for (std::size_t k : {0ul, 7ul, 40ul})
    for (std::size_t l = 0; l < n; l += 3) {
      const double dx = std::remainder(t[l] - t[k], L);
      EXPECT_NEAR(R[k * n + l], std::exp(-dx * dx / (4 * w * w)), 2e-4) << t[k] << " " << t[l];
      EXPECT_NEAR(R[k * n + l], R[l * n + k], 1e-12);
    }
  // Without a kernel the points are independent.
  const auto I = s.noise_correlation(none);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t l = 0; l < n; ++l) EXPECT_EQ(I[k * n + l], k == l ? 1.0 : 0.0);
}
