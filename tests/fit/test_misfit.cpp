// The objective: model smoothed like the data, residuals of both components,
// and the correlation that the coarse-graining kernel gives the noise.
#include "fit_test_support.hpp"

#include "fit_core/misfit.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace granular;

TEST(Misfit, VanishesAtTheGeneratingMaterialOnly) {
  const OrthotropicMaterial truth{0.3, 0.6, 0.3, 20};
  const ProfileSet data = test::synthetic_set(truth, 1, 0.0);  // noise-free: unweighted
  EXPECT_FALSE(data.weighted());
  ProfileMisfit misfit(data, layer_model_factory("spectral"));
  EXPECT_EQ(misfit.n_residuals(), data.n_points());
  EXPECT_LT(misfit.chi2(truth), 1e-20);
  // The twin is the same material: the same (zero) misfit.
  EXPECT_LT(misfit.chi2(truth.twin()), 1e-20);
  // A 1 % change of any parameter is seen: the peak is about 0.5 F0/h, so
  // chi2 (uniform weights) is well above roundoff.
  EXPECT_GT(misfit.chi2({0.303, 0.6, 0.3, 20}), 1e-7);
  EXPECT_GT(misfit.chi2({0.3, 0.6, 0.3, 21}), 1e-7);
  EXPECT_EQ(misfit.evaluations(), 4u);
}

TEST(Misfit, ModelProfilesObeyTheSumRules) {
  const ProfileSet data = test::synthetic_set({0.2, 0.4, 0.1, -40}, 2);
  ProfileMisfit misfit(data, layer_model_factory("spectral"));
  const auto profiles = misfit.model_profiles({0.5, 0.9, 0.2, 10});
  ASSERT_EQ(profiles.size(), 3u);
  for (const auto& p : profiles) {
    const double theta = p.header.number("theta_deg") * M_PI / 180;
    EXPECT_NEAR(p.integral_nn(), std::cos(theta), 1e-6);
    EXPECT_NEAR(p.integral_tn(), std::sin(theta), 1e-6);
  }
}

TEST(Misfit, ResidualCorrelationOfTheGaussianKernel) {
  // White noise smoothed by a Gaussian of standard deviation w has the
  // autocorrelation exp(-dx^2 / (4 w^2)) (convolution of two Gaussians).
  const ProfileSet data = test::synthetic_set({0.3, 0.6, 0.3, 20}, 1);
  ProfileMisfit misfit(data, layer_model_factory("spectral"));
  const auto rho = misfit.residual_correlation(0);  // n x n; its first row is rho_m
  const double w = 6.0 / 23.0, dt = data.profiles()[0].spacing();
  const std::size_t n = data.profiles()[0].size();
  ASSERT_EQ(rho.size(), n * n);
  EXPECT_DOUBLE_EQ(rho[0], 1.0);
  for (std::size_t m : {1, 3, 6, 12, 20}) {
    EXPECT_NEAR(rho[m], std::exp(-std::pow(double(m) * dt, 2) / (4 * w * w)), 1e-6) << m;
    EXPECT_NEAR(rho[m], rho[n - m], 1e-12);
  }
}
