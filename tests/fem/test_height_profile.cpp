// A measured profile by height and the graded layer that follows it, against
// values worked out by hand from their definitions.
#include "fem_models/graded_material.hpp"
#include "fem_models/height_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace granular;

// Points (0.25, 1) and (0.75, 3): 1 below 0.25, 3 above 0.75, linear between.
// Its layer mean is 0.25 x 1 + 0.5 x 2 + 0.25 x 3 = 2 (the trapezoid of each
// piece); heights beyond [0, 1] (a top bin centred above h) count only inside.
TEST(HeightProfile, InterpolatesLinearlyAndAveragesOverTheLayerExactly) {
  const HeightProfile x("test", {0.25, 0.75}, {1.0, 3.0});
  EXPECT_EQ(x.at(0.0), 1.0);
  EXPECT_EQ(x.at(0.25), 1.0);
  EXPECT_DOUBLE_EQ(x.at(0.5), 2.0);
  EXPECT_DOUBLE_EQ(x.at(0.625), 2.5);
  EXPECT_EQ(x.at(1.0), 3.0);
  EXPECT_DOUBLE_EQ(x.layer_mean(), 2.0);
  // (0.5, 2), (1.5, 4): x(1) = 3, mean over [0, 1] = 0.5 x 2 + 0.5 x 2.5 = 2.25.
  EXPECT_DOUBLE_EQ(HeightProfile("beyond", {0.5, 1.5}, {2.0, 4.0}).layer_mean(), 2.25);
  EXPECT_NE(x.describe().find("0.25:1 0.75:3"), std::string::npos) << x.describe();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(HeightProfile("one", {0.5}, {1.0}), std::invalid_argument);
  EXPECT_THROW(HeightProfile("down", {0.5, 0.25}, {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(HeightProfile("nan", {0.25, 0.5}, {1.0, nan}), std::invalid_argument);
  EXPECT_NO_THROW(HeightProfile("signed", {0.25, 0.5}, {-1.0, 0.0}));  // a fabric moment
  EXPECT_THROW(HeightProfile("ragged", {0.25, 0.5}, {1.0}), std::invalid_argument);
}

// E1, E2 and G are the bulk's times (x(n) / <x>)^k at every height; their
// ratios, nu21 and tau are the bulk's; k = 0 is the bulk everywhere, and the
// twin bulk (E1, E2 swapped, tau + 90) gives the twin layer.
TEST(GradedMaterial, FollowingAProfileScalesTheModuliAsAPowerOfIt) {
  const HeightProfile x("test", {0.25, 0.75}, {1.0, 3.0});  // mean 2
  const OrthotropicMaterial bulk{0.3, 0.6, 0.25, -30.0};
  const double k = 1.5;
  const GradedMaterial layer = GradedMaterial::following_profile(bulk, x, k);
  for (double n : {0.0, 0.5, 0.625, 1.0}) {
    const double factor = std::pow(x.at(n) / 2.0, k);
    const DepthModuli m = layer.at(n);
    EXPECT_NEAR(m.E1, factor, 1e-12) << n;
    EXPECT_NEAR(m.E2, 0.6 * factor, 1e-12) << n;
    EXPECT_NEAR(m.G, 0.3 * factor, 1e-12) << n;
    EXPECT_EQ(m.nu21, 0.25);
    EXPECT_EQ(m.tau_deg, -30.0);
  }
  EXPECT_NEAR(layer.at(0.5).E1, 1.0, 1e-12);  // where x is its mean: the bulk
  EXPECT_NO_THROW(layer.validate());
  EXPECT_TRUE(layer.interfaces().empty());
  const DepthModuli flat = GradedMaterial::following_profile(bulk, x, 0.0).at(0.9);
  EXPECT_EQ(flat.E1, 1.0);
  EXPECT_EQ(flat.G, 0.3);
  const OrthotropicMaterial twin{0.3 / 0.6, 1 / 0.6, 0.25 / 0.6, 60.0};  // in units of E2: nu21 its nu12
  const DepthModuli a = layer.at(0.625), b = GradedMaterial::following_profile(twin, x, k).at(0.625);
  EXPECT_NEAR(b.E1 * 0.6, a.E2, 1e-12);
  EXPECT_NEAR(b.E2 * 0.6, a.E1, 1e-12);
  EXPECT_NEAR(b.G * 0.6, a.G, 1e-12);
  EXPECT_NE(layer.describe(), GradedMaterial::following_profile(bulk, HeightProfile("test", {0.25, 0.75}, {1.0, 3.5}), k).describe());
  EXPECT_THROW(GradedMaterial::following_profile(bulk, x, std::nan("")), std::invalid_argument);
  EXPECT_THROW(GradedMaterial::following_profile(bulk, HeightProfile("zero", {0.25, 0.5}, {1.0, 0.0}), k),
               std::invalid_argument);  // a power of it needs it positive
}

// The fabric (0.1 cos 2(a - theta2)) below 0.25 h along n, a2 = 0.2; above
// 0.75 h at theta2 = -30 deg with a2 = 0.4: <cos 2a> = a2/2 cos 2 theta2,
// <sin 2a> = a2/2 sin 2 theta2.  At the base and the surface the moduli's
// ln(E1/E2) is the bulk's times (a2 / <a2>)^k, <a2> that of the layer-mean
// moments; tau the bulk's plus w (theta2 - <theta2>); sqrt(E1 E2), G and
// nu12 nu21 the bulk's everywhere.
TEST(GradedMaterial, FollowingTheFabricTurnsTheAxisAndScalesTheAnisotropyAsTheContacts) {
  const double pi = 3.14159265358979323846, top = -30 * pi / 180;
  const HeightProfile c2("c2", {0.25, 0.75}, {0.1, 0.2 * std::cos(2 * top)}), s2("s2", {0.25, 0.75}, {0.0, 0.2 * std::sin(2 * top)});
  const double mc = c2.layer_mean(), ms = s2.layer_mean();
  const double mean_a2 = 2 * std::hypot(mc, ms), mean_theta2 = 0.5 * std::atan2(ms, mc) * 180 / pi;
  const OrthotropicMaterial bulk{0.3, 0.6, 0.25, -40.0};
  const double k = 1.5, w = 0.8, a0 = std::log(1 / 0.6);
  const GradedMaterial layer = GradedMaterial::following_fabric(bulk, c2, s2, k, w);
  const std::pair<double, std::pair<double, double>> ends[] = {{0.0, {0.2, 0.0}}, {1.0, {0.4, -30.0}}};
  for (const auto& [n, fabric] : ends) {
    const DepthModuli m = layer.at(n);
    EXPECT_NEAR(std::log(m.E1 / m.E2), a0 * std::pow(fabric.first / mean_a2, k), 1e-12) << n;
    EXPECT_NEAR(m.tau_deg, -40.0 + w * (fabric.second - mean_theta2), 1e-9) << n;
    EXPECT_NEAR(m.E1 * m.E2, 0.6, 1e-12) << n;
    EXPECT_NEAR(m.G, 0.3, 1e-12) << n;
    EXPECT_NEAR(m.nu21 * m.nu21 * m.E1 / m.E2, 0.25 * 0.25 / 0.6, 1e-12) << n;
  }
  EXPECT_NO_THROW(layer.validate());
  const DepthModuli flat = GradedMaterial::following_fabric(bulk, c2, s2, 0.0, 0.0).at(0.9);
  EXPECT_NEAR(flat.E2, 0.6, 1e-12);
  EXPECT_EQ(flat.tau_deg, -40.0);
  // An isotropic layer has no axis to follow.
  EXPECT_THROW(GradedMaterial::following_fabric(bulk, HeightProfile("c2", {0.25, 0.75}, {0.0, 0.0}),
                                                HeightProfile("s2", {0.25, 0.75}, {0.0, 0.0}), 1.0, 1.0),
               std::invalid_argument);
}
