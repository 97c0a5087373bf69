// The graded fit (FE only): its search coordinates, the recovery of a known
// surface layer from noisy synthetic profiles, started from the homogeneous
// optimum, within the stated (sandwich) errors, and the chi2 profile of the
// linear grading's r.
#include "fit_core/fit_models.hpp"
#include "fit_core/graded_fit.hpp"
#include "fit_core/synthetic_profiles.hpp"
#ifdef GRANULAR_FIT_WITH_FE
#include "fem_fe/fe_layer.hpp"
#endif

#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <cstdio>
#include <memory>

using namespace granular;

namespace {
// The mobilisation and the contact fabric by height of the study's GG 16.5
// deg layer (bins of 3 d, h = 22.75 d; data/dem/fabric_by_height/GG/
// micro_profiles.csv, rounded): a2 0.23 to 0.32, theta2 -54 to -63 deg.
std::vector<double> bin_heights() {
  std::vector<double> heights;
  for (int b = 0; b < 8; ++b) heights.push_back((1.5 + 3 * b) / 22.75);
  return heights;
}
MeasuredLayer measured_layer() {
  MeasuredLayer m;
  m.quantity = std::make_shared<const HeightProfile>(
      "mobilisation", bin_heights(), std::vector<double>{0.375, 0.344, 0.336, 0.324, 0.306, 0.280, 0.260, 0.257});
  m.fabric_c2 = std::make_shared<const HeightProfile>(
      "fabric_c2", bin_heights(), std::vector<double>{-0.0375, -0.0225, -0.0216, -0.0268, -0.0214, -0.0270, -0.0271, -0.0959});
  m.fabric_s2 = std::make_shared<const HeightProfile>(
      "fabric_s2", bin_heights(), std::vector<double>{-0.1102, -0.1090, -0.1114, -0.1170, -0.1171, -0.1145, -0.1166, -0.1278});
  return m;
}

// Families that follow a measured layer are made with one, the others without.
GradingFamily family_named(const std::string& name) {
  return GradingFamily::named(name, grading_catalog_entry(name)->follows_measurement() ? measured_layer() : MeasuredLayer{});
}
}  // namespace

TEST(GradingFamily, SearchCoordinatesRoundTripAndStayInRange) {
  for (const std::string& name : GradingFamily::names()) {
    const GradingFamily f = family_named(name);
    ASSERT_GE(f.n_extra(), 1u) << name;
    for (const auto& start : f.start_grid())
      for (std::size_t i = 0; i < f.n_extra(); ++i)
        EXPECT_NEAR(f.from_search(i, f.to_search(i, start[i])), start[i], 1e-12) << name << " " << f.extra_name(i);
    // Far out in the search coordinates every grading is still admissible.
    for (double y : {-30.0, 30.0}) {
      std::vector<double> extras;
      for (std::size_t i = 0; i < f.n_extra(); ++i) extras.push_back(f.from_search(i, f.extra_name(i) == "exponent" ? y / 10 : y));
      if (name != "power") extras[0] = std::clamp(extras[0], 1e-9, 1 - 1e-9);  // delta, r in (0, 1)
      EXPECT_NO_THROW(f.material({0.3, 0.6, 0.3, 20}, extras).validate()) << name << " at " << y;
    }
  }
  EXPECT_THROW(GradingFamily::named("base"), std::invalid_argument);
  // The catalog that the study reads holds every family with its size.
  ASSERT_EQ(GradingFamily::names().size(), grading_catalog.size());
  for (const GradingCatalogEntry& e : grading_catalog)
    EXPECT_EQ(family_named(std::string(e.name)).n_extra(), e.n_extra) << e.name;
  EXPECT_EQ(grading_catalog_entry("base"), nullptr);
  EXPECT_EQ(grading_names_joined("|"), "surface|surface-shear|power|linear|rotation|linear-rotation|anisotropy|linear-anisotropy|skin|measured|fabric");
  EXPECT_EQ(grading_names_joined("|", false), "surface|surface-shear|power|linear|rotation|linear-rotation|anisotropy|linear-anisotropy|skin");
  // The profile goes with the family that follows it, and with no other.
  EXPECT_THROW(GradingFamily::named("measured"), std::invalid_argument);
  MeasuredLayer quantity_only;
  quantity_only.quantity = measured_layer().quantity;
  EXPECT_THROW(GradingFamily::named("fabric", quantity_only), std::invalid_argument);
  EXPECT_THROW(GradingFamily::named("linear", measured_layer()), std::invalid_argument);
  EXPECT_EQ(family_named("measured").material({0.3, 0.6, 0.3, 20}, {-2.0}).describe(),
            GradedMaterial::following_profile({0.3, 0.6, 0.3, 20}, *measured_layer().quantity, -2.0).describe());
  // A search that drives r to 1 in floating point has reached the linear
  // family's limit, the homogeneous layer (it threw, as a power law of d0 = inf).
  const GradingFamily linear = GradingFamily::named("linear");
  ASSERT_EQ(linear.from_search(0, 40), 1.0);
  EXPECT_EQ(linear.material({0.3, 0.6, 0.3, 20}, {1.0}).describe(),
            GradedMaterial::homogeneous({0.3, 0.6, 0.3, 20}).describe());
  // A profile walks r up to the homogeneous layer itself, a thickness and a
  // factor only as far as their ranges allow.
  EXPECT_EQ(linear.profile_step(0, 0.95, 0.1, +1), 1.0);
  EXPECT_TRUE(linear.at_range_end(0, 1.0, +1));
  EXPECT_FALSE(linear.at_range_end(0, 1.0, -1));
  EXPECT_EQ(linear.profile_step(0, 0.05, 0.1, -1), 1e-3);
  const GradingFamily surface = GradingFamily::named("surface");
  EXPECT_EQ(surface.profile_step(0, 0.95, 0.1, +1), 0.999);
  EXPECT_TRUE(surface.at_range_end(0, 0.999, +1));
  EXPECT_EQ(surface.profile_step(1, 0.4, 1.0, -1), 0.2);  // stiffness: at most halved per step
  EXPECT_EQ(surface.profile_step(1, 0.4, 0.1, +1), 0.5);
  EXPECT_EQ(surface.start_grid().size(), 6u);
  EXPECT_EQ(surface.material({0.3, 0.6, 0.3, 20}, {0.1, 0.4}).describe(),
            GradedMaterial::surface_layer({0.3, 0.6, 0.3, 20}, 0.1, 0.4).describe());
}

TEST(GradedFit, SpectralModelRefusesAGrading) {
  SyntheticProfileOptions o;
  o.n_realizations = 4;
  LayerGeometry g;
  g.width_over_h = o.width_over_h;
  auto spectral = layer_model_factory("spectral")(g);
  const ProfileSet data(make_synthetic_profiles(*spectral, o, "test"), {"a", "b", "c"});
  ProfileMisfit misfit(data, layer_model_factory("spectral"));
  EXPECT_THROW(misfit.residuals(GradedMaterial::surface_layer(o.material, 0.1, 0.5)), std::invalid_argument);
}

#ifdef GRANULAR_FIT_WITH_FE
namespace {

// A coarse FE layer: the test's model of record (fast), and the synthetic data's generator.
FiniteElementOptions coarse() {
  FiniteElementOptions o;
  o.profile_tolerance = 3e-3;
  return o;
}

std::vector<Profile> synthetic_profiles(const GradedMaterial& truth, double realization_noise, unsigned long seed) {
  SyntheticProfileOptions o;
  o.seed = seed;
  o.realization_noise = realization_noise;
  o.theta_deg = {-60, 0, 60};
  LayerGeometry g;
  g.width_over_h = o.width_over_h;
  FiniteElementLayer generator(g, coarse());
  return make_synthetic_profiles(generator, truth, o, "test");
}

// Synthetic profiles of `truth` at theta -60, 0 and 60 deg (the noise of 150
// realizations of standard deviation `realization_noise`, seed `seed`), the
// coarse FE and the spectral misfits on them, and their homogeneous fit
// (spectral search, FE polish): where every graded fit here starts.
struct SyntheticLayer {
  SyntheticLayer(const GradedMaterial& truth, double realization_noise, unsigned long seed)
      : data(synthetic_profiles(truth, realization_noise, seed), {"theta-60", "theta+0", "theta+60"}),
        fem(data,
            [](const LayerGeometry& geometry) -> std::unique_ptr<LayerModel> {
              return std::make_unique<FiniteElementLayer>(geometry, coarse());
            }),
        spectral(data, layer_model_factory("spectral")),
        homogeneous(OrthotropicFit().fit(fem, spectral)) {}
  SyntheticLayer(const SyntheticLayer&) = delete;  // the misfits hold the data by reference
  ProfileSet data;
  ProfileMisfit fem, spectral;
  FitResult homogeneous;
};

// Every parameter of `g` within 3.5 stated sigma of `truth` (bulk 4, then the extras).
void expect_recovered(const GradedFitResult& g, const std::vector<double>& truth) {
  ASSERT_EQ(g.parameters.size(), truth.size());
  for (std::size_t a = 0; a < truth.size(); ++a)
    EXPECT_LT(std::abs(g.parameters[a] - truth[a]), 3.5 * g.errors[a]) << g.parameter_names[a];
}

// The homogeneous layer more than 3 stated errors of extra `index` away:
// chi2 rises by more than 9 times the rise of one error.
void expect_far_from_homogeneous(const SyntheticLayer& layer, const GradedFitResult& g, std::size_t index) {
  std::printf("[ figures  ] chi2 rise to the homogeneous layer %.1f, one error's rise %.2f\n",
              layer.homogeneous.chi2 - g.chi2, g.profile_threshold[index]);
  EXPECT_GT(layer.homogeneous.chi2 - g.chi2, 9 * g.profile_threshold[index]);
}

}  // namespace

// Profiles of a soft surface sheet (delta = 0.15, moduli x 0.2) with the noise
// of 150 realizations: a homogeneous material mimics them fairly well
// (chi2/dof 1.26; a sheet 0.12 h thick with moduli x 0.4: 1.11), but the two
// extra parameters lower chi2 by far more than noise would (measured 312 for
// 972 points; the fall of an unneeded pair is of the order of the kernel's
// correlation length, ~10 points), and the graded fit recovers the six
// parameters within 3.5 stated sigma with chi2/dof near 1 (spread ~0.2).
TEST(GradedFit, RecoversASurfaceLayerFromTheHomogeneousOptimum) {
  const OrthotropicMaterial bulk{0.3, 0.6, 0.3, 20};
  const std::vector<double> truth{0.3, 0.6, 0.3, 20, 0.15, 0.2};
  SyntheticLayer layer(GradedMaterial::surface_layer(bulk, 0.15, 0.2), 0.15, 7);
  const FitResult& homogeneous = layer.homogeneous;

  const GradedFitResult r = GradedFit(GradingFamily::named("surface")).fit(layer.fem, homogeneous.material);
  std::printf("[ figures  ] homogeneous chi2/dof %.3f, graded %.3f after %zu FE evaluations\n", homogeneous.chi2_per_dof,
              r.chi2_per_dof, r.evaluations);
  expect_recovered(r, truth);
  EXPECT_LT(r.chi2, homogeneous.chi2 - 100);
  EXPECT_LT(r.chi2_per_dof, 1.6);
  EXPECT_GT(r.chi2_per_dof, 0.5);
  EXPECT_TRUE(r.identifiable);
  EXPECT_LE(r.evaluations, 6u * 40u + 6u + 12u);  // the budget, the start grid, the Jacobian
}

namespace {

struct LinearGradingCase {
  FitResult homogeneous;
  GradedFitResult graded;
  ExtraProfile profile;
  GradedFitResult refit;  // fit_from the profile's lowest point
};

// Synthetic profiles of a linearly graded layer (surface over base r_true),
// fitted homogeneous, then graded 'linear', then profiled along r.
LinearGradingCase fit_and_profile_linear(double r_true, double realization_noise, unsigned long seed) {
  const GradingFamily linear = GradingFamily::named("linear");
  SyntheticLayer layer(linear.material({0.3, 0.6, 0.3, 20}, {r_true}), realization_noise, seed);
  ProfileMisfit& fem = layer.fem;
  LinearGradingCase c;
  c.homogeneous = layer.homogeneous;
  const GradedFit fit(linear);
  c.graded = fit.fit(fem, c.homogeneous.material);
  c.profile = fit.profile(fem, c.graded, 0);
  c.refit = fit.fit_from(fem, c.profile.at_min);
  std::printf("[ figures  ] r = %.4f +- %.4f, profile [%.4f, %.4f] at a rise of %.3f, %zu points, %zu evaluations\n",
              c.graded.parameters[4], c.graded.errors[4], c.profile.low, c.profile.high, c.profile.threshold,
              c.profile.values.size(), c.profile.evaluations);
  return c;
}

}  // namespace

// With little noise a correctly modelled fit is in its quadratic regime: the
// profile-likelihood interval is then the Gauss-Newton one (Wilks; e.g.
// Pawitan, "In All Likelihood", sec. 9.4), r_hat -+ the stated error on
// both sides, whatever the noise's correlation, since the threshold is the
// rise of one stated error.  Measured (seed 3): r = 0.524 +- 0.022, the
// interval's sides 0.97 and 1.00 errors (set: within 10 %).
TEST(GradedFit, ProfileOfSmallNoiseIsTheGaussNewtonInterval) {
  const LinearGradingCase c = fit_and_profile_linear(0.5, 0.015, 3);
  const double r = c.graded.parameters[4], error = c.graded.errors[4];
  ASSERT_TRUE(std::isfinite(error) && error > 0);
  EXPECT_LT(std::abs(r - 0.5), 3.5 * error);
  ASSERT_FALSE(c.profile.low_open);
  ASSERT_FALSE(c.profile.high_open);
  EXPECT_NEAR((r - c.profile.low) / error, 1.0, 0.1);
  EXPECT_NEAR((c.profile.high - r) / error, 1.0, 0.1);
  // The optimum is the profile's minimum, and the threshold is the sandwich's
  // inflation of (J^T J)^-1: above 1 for kernel-correlated noise.
  EXPECT_GE(c.profile.chi2_min, c.graded.chi2 * (1 - 1e-9));
  EXPECT_GT(c.profile.threshold, 1.0);
  EXPECT_TRUE(std::is_sorted(c.profile.values.begin(), c.profile.values.end()));
  // Searched again from the profile's lowest point (the optimum itself
  // here), the fit stays where it was: chi2 no higher, r within 0.1 error.
  ASSERT_EQ(c.profile.at_min.size(), 5u);
  EXPECT_LE(c.refit.chi2, c.graded.chi2 * (1 + 1e-9));
  EXPECT_LT(std::abs(c.refit.parameters[4] - r), 0.1 * error);
}

// On a homogeneous layer the profile walks to r = 1, where the linear family
// is the homogeneous layer: its chi2 there is the homogeneous FE fit's, found
// by another search (BOBYQA on the spectral model, then the FE polish) from
// another start.  Measured (seed 5): 923.796656 and 923.796669, 1.4e-8 apart
// relatively (set: 1e-6).
TEST(GradedFit, ProfileEndsAtTheHomogeneousFitWhereTheRatioIsOne) {
  const LinearGradingCase c = fit_and_profile_linear(1.0, 0.15, 5);
  ASSERT_EQ(c.profile.values.back(), 1.0);
  const double chi2_at_one = c.profile.chi2.back();
  std::printf("[ figures  ] chi2 at r = 1: profile %.6f, homogeneous fit %.6f\n", chi2_at_one, c.homogeneous.chi2);
  EXPECT_NEAR(chi2_at_one, c.homogeneous.chi2, 1e-6 * c.homogeneous.chi2);
  EXPECT_EQ(c.profile.high_open, chi2_at_one - c.profile.chi2_min < c.profile.threshold);
  // The truth lies within three stated errors' worth of rise.
  EXPECT_LT(chi2_at_one - c.profile.chi2_min, 9 * c.profile.threshold);
}
namespace {

// The graded fit of `family` from the layer's homogeneous optimum, printed.
GradedFitResult fit_family(SyntheticLayer& layer, const std::string& family) {
  const GradedFitResult g = GradedFit(family_named(family)).fit(layer.fem, layer.homogeneous.material);
  std::printf("[ figures  ] %s: homogeneous chi2 %.1f, graded %.1f;", family.c_str(), layer.homogeneous.chi2, g.chi2);
  for (std::size_t a = 0; a < g.parameters.size(); ++a)
    std::printf(" %s %.4f +- %.4f", g.parameter_names[a].c_str(), g.parameters[a], g.errors[a]);
  std::printf("\n");
  return g;
}

}  // namespace

// A layer whose axis turns from tau = 20 deg at the base to 50 deg at the
// surface, with the bulk's moduli at every height (noise a third of the usual,
// as from ~1350 realizations): the 'rotation' family recovers the five
// parameters within 3.5 stated sigma (measured: tau 12.6 +- 4.7, rotation
// 42.8 +- 7.6: the mean axis is well fixed, its gradient less), and
// 'linear-rotation' (r and the rotation together) finds no softening: r = 1
// (+- 0.20).  A soft surface (linear, r = 0.5) seen by 'linear-rotation' is
// the converse: r 0.504 +- 0.070, rotation 1.6 +- 6.2, within 3.5 sigma of 0.
// These are the premises of reading the DEM's linear r, correlated 0.9 and
// more with tau, with the decoupled family.  ('linear' alone on the turning
// axis stays at r = 1 here, chi2 that of the homogeneous fit.)
TEST(GradedFit, TheDecoupledFamilyTellsATurningAxisFromASoftSurface) {
  const OrthotropicMaterial bulk{0.3, 0.6, 0.3, 20};
  SyntheticLayer turning(GradedMaterial::rotated(GradedMaterial::homogeneous(bulk), 30), 0.05, 11);

  const GradedFitResult rotation = fit_family(turning, "rotation");
  const std::vector<double> truth{0.3, 0.6, 0.3, 20, 30};
  expect_recovered(rotation, truth);
  EXPECT_LT(rotation.chi2, turning.homogeneous.chi2 - 100);

  const GradedFitResult both = fit_family(turning, "linear-rotation");
  ASSERT_EQ(both.parameter_names[4], "surface_ratio");
  EXPECT_LT(1 - both.parameters[4], 3.5 * both.errors[4]);
  EXPECT_LT(std::abs(both.parameters[5] - 30), 3.5 * both.errors[5]);
  // The families are nested: linear-rotation holds rotation (r = 1) and
  // linear (no rotation), so its optimum lies at or below both of theirs.
  const GradedFitResult linear = fit_family(turning, "linear");
  EXPECT_LE(both.chi2, rotation.chi2 * (1 + 1e-6));
  EXPECT_LE(both.chi2, linear.chi2 * (1 + 1e-6));

  SyntheticLayer soft(GradingFamily::named("linear").material(bulk, {0.5}), 0.05, 12);
  const GradedFitResult soft_fit = fit_family(soft, "linear-rotation");
  EXPECT_LT(std::abs(soft_fit.parameters[4] - 0.5), 3.5 * soft_fit.errors[4]);
  EXPECT_LT(std::abs(soft_fit.parameters[5]), 3.5 * soft_fit.errors[5]);
}

// Axis starts: a search begun 60 deg off the layer's axis (the homogeneous
// optimum, tau 14.1 for a layer of tau 20, turned by hand to 74.1) is turned
// by 0, 60 and 120 deg; the lowest of the three searches is the result, and
// it recovers the linear layer (r = 0.5) within 3.5 stated sigma.  Measured
// (seed 13): all three reach chi2 867.83, since this layer has one valley of
// tau; the DEM layer with two (GG 9 deg, fit/README.md) is data, not a test.
TEST(GradedFit, AxisStartsTurnTheBulkAndKeepTheLowestSearch) {
  const GradingFamily linear = GradingFamily::named("linear");
  const std::vector<double> truth{0.3, 0.6, 0.3, 20, 0.5};
  SyntheticLayer layer(linear.material({0.3, 0.6, 0.3, 20}, {0.5}), 0.05, 13);
  OrthotropicMaterial off = layer.homogeneous.material;
  off.tau_deg += 60;
  const GradedFitResult g = GradedFit(linear, {}, 3).fit(layer.fem, off);
  ASSERT_EQ(g.axis_start_tau.size(), 3u);
  ASSERT_EQ(g.axis_start_chi2.size(), 3u);
  std::printf("[ figures  ] axis starts at tau %.2f, %.2f, %.2f deg reach chi2 %.2f, %.2f, %.2f\n", g.axis_start_tau[0],
              g.axis_start_tau[1], g.axis_start_tau[2], g.axis_start_chi2[0], g.axis_start_chi2[1], g.axis_start_chi2[2]);
  EXPECT_NEAR(g.axis_start_tau[0], off.tau_deg, 1e-9);
  EXPECT_NEAR(g.axis_start_tau[1], off.tau_deg + 60 - 180, 1e-9);
  EXPECT_NEAR(g.axis_start_tau[2], off.tau_deg + 120 - 180, 1e-9);
  EXPECT_EQ(g.chi2, *std::min_element(g.axis_start_chi2.begin(), g.axis_start_chi2.end()));
  expect_recovered(g, truth);
  EXPECT_THROW(GradedFit(linear, {}, 0), std::invalid_argument);
}

// A layer whose anisotropy vanishes at the surface (q = 0: E2/E1 0.60 at the
// base, 1 at the surface; noise a third of the usual) is recovered by the
// 'anisotropy' family within 3.5 stated sigma, and the homogeneous layer
// lies more than 3 stated errors away (chi2 rises by more than 9 times the
// rise of one error from the graded optimum to the homogeneous fit).
// Measured (seed 14): q = -0.06 +- 0.12; the rise 192.4, one error's 15.5.
TEST(GradedFit, RecoversAnAnisotropyVanishingAtTheSurface) {
  const OrthotropicMaterial bulk{0.3, 0.6, 0.3, 20};
  SyntheticLayer layer(GradedMaterial::graded_anisotropy(GradedMaterial::homogeneous(bulk), 0.0), 0.05, 14);
  const GradedFitResult g = fit_family(layer, "anisotropy");
  const std::vector<double> truth{0.3, 0.6, 0.3, 20, 0.0};
  ASSERT_EQ(g.parameter_names[4], "surface_anisotropy_ratio");
  expect_recovered(g, truth);
  expect_far_from_homogeneous(layer, g, 4);
}

// A uniform bulk under a skin of 0.15 h twice as anisotropic and turned by
// -25 deg (noise a third of the usual): 'skin' recovers the seven parameters
// within 3.5 stated sigma.  Measured (seed 16): delta 0.125 +- 0.053, ratio
// 2.33 +- 0.84, rotation -33.0 +- 4.7; chi2 624.3 against 1943.5 homogeneous.
TEST(GradedFit, RecoversASkinOfItsOwnAnisotropyAndAxis) {
  const OrthotropicMaterial bulk{0.3, 0.6, 0.3, 20};
  SyntheticLayer layer(GradedMaterial::surface_skin(bulk, 0.15, 2.0, -25.0), 0.05, 16);
  const GradedFitResult g = fit_family(layer, "skin");
  const std::vector<double> truth{0.3, 0.6, 0.3, 20, 0.15, 2.0, -25.0};
  ASSERT_EQ(g.parameter_names[6], "skin_rotation_deg");
  expect_recovered(g, truth);
  EXPECT_LT(g.chi2, layer.homogeneous.chi2);
}

// The height of a skin's step is not fixed by the responses.  The truth is
// the shape the DEM at 16.5 deg gave at 100 packings (data/README.md): a
// skin over most of the layer (delta 0.7, anisotropy ratio 0.7, turned by
// -47 deg), i.e. a base layer 0.3 h thick of its own axis; noise a third of
// the usual.  The search ends below the truth's chi2 (it is sound) at a
// step more than 3 stated errors higher up, on a bulk of another axis.
// Measured (seed 17): delta 0.290 +- 0.108, ratio 1.92, rotation -43.4,
// bulk tau 6.6 deg; chi2 1031.5 against 1197.2 at the truth, 2398.0
// homogeneous.  A start at delta 0.7 ends at the same optimum.
TEST(GradedFit, TheHeightOfASkinsStepIsNotFixedByTheResponses) {
  const OrthotropicMaterial bulk{0.3, 0.6, 0.3, 20};
  const GradedMaterial truth = GradedMaterial::surface_skin(bulk, 0.7, 0.7, -47.0);
  SyntheticLayer layer(truth, 0.05, 17);
  const GradedFitResult g = fit_family(layer, "skin");
  ASSERT_EQ(g.parameter_names[4], "delta");
  const double chi2_truth = layer.fem.chi2(truth);
  std::printf("[ figures  ] delta %.3f +- %.3f; chi2 %.1f against %.1f at the truth, %.1f homogeneous\n",
              g.parameters[4], g.errors[4], g.chi2, chi2_truth, layer.homogeneous.chi2);
  EXPECT_LE(g.chi2, chi2_truth);
  EXPECT_GT(std::abs(g.parameters[4] - 0.7), 3 * g.errors[4]);
}

// A layer both soft at the surface (linear, r = 0.5) and isotropic there
// (q = 0), noise a third of the usual: 'linear-anisotropy' recovers the six
// parameters within 3.5 stated sigma, and, holding 'linear' (q = 1) and
// 'anisotropy' (r = 1), reaches a chi2 at or below both of theirs.
// Measured (seed 15): r 0.535 +- 0.075, q 0.02 +- 0.15; chi2 941.4 against
// 1142.0 (linear), 1234.3 (anisotropy), 1306.3 (homogeneous).
TEST(GradedFit, TheSofteningAndTheAnisotropyGradedTogetherAreToldApart) {
  const OrthotropicMaterial bulk{0.3, 0.6, 0.3, 20};
  const GradingFamily both = GradingFamily::named("linear-anisotropy");
  SyntheticLayer layer(both.material(bulk, {0.5, 0.0}), 0.05, 15);
  const GradedFitResult g = fit_family(layer, "linear-anisotropy");
  const std::vector<double> truth{0.3, 0.6, 0.3, 20, 0.5, 0.0};
  ASSERT_EQ(g.parameter_names[4], "surface_ratio");
  ASSERT_EQ(g.parameter_names[5], "surface_anisotropy_ratio");
  expect_recovered(g, truth);
  for (const char* one : {"linear", "anisotropy"}) EXPECT_LE(g.chi2, fit_family(layer, one).chi2 * (1 + 1e-6)) << one;
}

// A layer whose moduli follow the DEM's measured mobilisation as its power
// -2 (0.68 times the bulk's at the base, 1.45 times at the surface; noise a
// third of the usual): 'measured' recovers the five parameters within 3.5
// stated sigma, and the homogeneous layer lies more than 3 stated errors away.
// Measured (seed 17): exponent -2.24 +- 0.27; chi2 1017.8 against 1489.3
// homogeneous, a rise of 471.5 where one error's is 17.3.
TEST(GradedFit, RecoversModuliThatFollowAMeasuredProfile) {
  const OrthotropicMaterial bulk{0.3, 0.6, 0.3, 20};
  SyntheticLayer layer(GradedMaterial::following_profile(bulk, *measured_layer().quantity, -2.0), 0.05, 17);
  const GradedFitResult g = fit_family(layer, "measured");
  const std::vector<double> truth{0.3, 0.6, 0.3, 20, -2.0};
  ASSERT_EQ(g.parameter_names[4], "measured_exponent");
  expect_recovered(g, truth);
  expect_far_from_homogeneous(layer, g, 4);
}

// A layer whose anisotropy is twice the fabric's relative grading (exponent
// 2) and whose axis turns as the contacts' do (weight 1), on the GG 16.5 deg
// fabric (noise a third of the usual): 'fabric' recovers the six parameters
// within 3.5 stated sigma.  Measured (seed 18): exponent 2.37 +- 0.57,
// weight 1.30 +- 0.58 (the fabric's axis turns by 8 deg in the top row
// alone: the weight is loosely fixed); chi2 906.6 against 1211.4 homogeneous.
TEST(GradedFit, RecoversAnAnisotropyAndAxisThatFollowTheFabric) {
  const OrthotropicMaterial bulk{0.3, 0.6, 0.3, -50};
  const MeasuredLayer m = measured_layer();
  SyntheticLayer layer(GradedMaterial::following_fabric(bulk, *m.fabric_c2, *m.fabric_s2, 2.0, 1.0), 0.05, 18);
  const GradedFitResult g = fit_family(layer, "fabric");
  const std::vector<double> truth{0.3, 0.6, 0.3, -50, 2.0, 1.0};
  ASSERT_EQ(g.parameter_names[5], "fabric_axis_weight");
  expect_recovered(g, truth);
  EXPECT_LT(g.chi2, layer.homogeneous.chi2);
}
#endif
