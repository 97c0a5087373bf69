// The DEM-continuum crosscheck against independent truths: the load moments
// of the FE stress field, the analytic modes of a shear layer, the absolute
// modulus of the triangular lattice, and the fit files it reads.
#include "crosscheck_core/comparison.hpp"
#include "crosscheck_core/fitted_material.hpp"
#include "lattice_layer.hpp"

#include "dem_analysis/coarse_fields.hpp"
#include "dem_analysis/linear_response.hpp"
#include "fem_fe/fe_layer.hpp"
#include "fem_fe/layer_modes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace granular {
namespace {

constexpr double pi = 3.14159265358979323846;

TEST(FeFieldSamples, StressIntegralsAreTheLoadMoments) {
  // integral sigma : grad v = F . v(load) for v = (0, n) and (n, 0), both
  // admissible (zero on the clamped base, periodic): integral s_nn = F_n h and
  // integral s_tn = F_t h for the tension-positive stress, exactly for the FE
  // solution.  Granular sign, F = sin(theta) t - cos(theta) n, h = 1:
  // integral sigma_nn = cos(theta), integral sigma_tn = -sin(theta).
  FiniteElementLayer fe(LayerGeometry{7.0, 0.0});
  OrthotropicMaterial m{0.3, 0.6, 0.3, 20.0};
  fe.base_response(m, {0.0});
  const double theta = 30;
  double area = 0, nn = 0, tn = 0;
  for (const FieldSample& s : fe.field_samples(theta, 3)) {
    area += s.weight;
    nn += s.weight * s.stress.nn;
    tn += s.weight * s.stress.tn;
  }
  EXPECT_NEAR(area, 7.0, 1e-10);
  EXPECT_NEAR(nn, std::cos(theta * pi / 180), 1e-9);
  EXPECT_NEAR(tn, -std::sin(theta * pi / 180), 1e-9);
}

// Uniform-in-t modes of a clamped-free layer: omega = (2k - 1) pi c / (2 h),
// shear (c_s^2 = G / rho) and compression (c_p^2 = E / (1 - nu^2) / rho for
// the 2D law of fem/io/FORMATS.md under uniaxial strain).  On a narrow
// periodic layer (L = h / 4) every mode varying along t is far higher.
std::vector<double> shear_layer_frequencies(double nu) {
  const double cs = std::sqrt(0.5 / (1 + nu)), cp = std::sqrt(1 / (1 - nu * nu));
  std::vector<double> w;
  for (int k = 1; k <= 3; ++k) w.insert(w.end(), {(2 * k - 1) * pi / 2 * cs, (2 * k - 1) * pi / 2 * cp});
  std::sort(w.begin(), w.end());
  return w;
}

TEST(LayerModes, NarrowLayerHasTheAnalyticShearAndCompressionModes) {
  const double nu = 0.25;
  const auto exact = shear_layer_frequencies(nu);
  std::vector<double> error;  // of the 5th mode, per refinement
  for (unsigned r = 0; r <= 3; ++r) {
    ModeOptions o;
    o.refinements = r;
    LayerModes modes(LayerGeometry{0.25, 0.0}, o);
    const auto w = modes.solve(OrthotropicMaterial::isotropic(nu), 5);
    ASSERT_EQ(w.size(), 5u);
    // Measured relative errors of the 5th mode: 8.6e-3, 6.1e-4, 4.0e-5, 2.5e-6.
    for (int k = 0; k < 5; ++k) EXPECT_NEAR(w[k] / exact[k], 1.0, r == 3 ? 5e-6 : 2e-2) << "mode " << k << " level " << r;
    error.push_back(std::abs(w[4] - exact[4]));
  }
  // Q2 eigenvalues converge like h^4: the error falls 16x per refinement.
  for (int r = 0; r < 3; ++r) {
    const double rate = std::log2(error[r] / error[r + 1]);
    EXPECT_GT(rate, 3.5) << "level " << r;
    EXPECT_LT(rate, 4.5) << "level " << r;
  }
}

TEST(LayerModes, ModeShapesAreUnitNormAndTheFirstIsAShear) {
  ModeOptions o;
  LayerModes modes(LayerGeometry{0.25, 0.0}, o);
  modes.solve(OrthotropicMaterial::isotropic(0.25), 2);
  double norm = 0, normal = 0;
  for (const FieldSample& s : modes.shape_samples(0, 4)) {
    norm += s.weight * (s.u_t * s.u_t + s.u_n * s.u_n);
    normal += s.weight * s.u_n * s.u_n;
  }
  EXPECT_NEAR(norm, 1.0, 1e-9);   // M-normalised eigenvector, density 1
  EXPECT_LT(normal, 1e-12);      // the lowest mode moves along t only
}

TEST(Crosscheck, TriangularLatticeGivesItsYoungModulus) {
  // A perfect triangular lattice, kn and kt = 0.75 kn, rotations free, is
  // isotropic with lambda = sqrt(3)/4 (kn - kt), mu = sqrt(3)/4 (kn + kt)
  // (spacing d): E = 4 mu (lambda + mu) / (lambda + 2 mu) = 1.61658 kn,
  // nu = lambda / (lambda + 2 mu) = 1/15.  Its displacement field under a
  // point force, against the FE layer of that material, gives E1/kn.
  const test::LatticeLayer lattice = test::triangular_lattice_layer();
  const dem::Packing& p = lattice.packing;
  const double h = lattice.h;
  const std::size_t loaded = lattice.loaded;
  const dem::LinearResponse r = dem::linear_response(p, loaded, 0.0, -1.0);
  const dem::FieldGrid grid = dem::FieldGrid::covering(p.width, h, 1.0);
  const FieldKernel kernel_d(3.0, 3.0, p.width);
  const auto u = dem::coarse_displacement(p, grid, p.grains[loaded].x, kernel_d, r.ux, r.uy,
                                          std::vector<bool>(p.grains.size(), true));
  const crosscheck::GridPoints points = test::points_in_h(grid, h);
  std::vector<double> dem_t, dem_n;
  for (std::size_t k = 0; k < grid.size(); ++k) {
    dem_t.push_back(u.u_t[k] * p.law.kn);  // F0 = 1: units F0/kn
    dem_n.push_back(u.u_n[k] * p.law.kn);
  }
  const double lambda = std::sqrt(3.0) / 4 * 0.25, mu = std::sqrt(3.0) / 4 * 1.75;
  const double E = 4 * mu * (lambda + mu) / (lambda + 2 * mu), nu = lambda / (lambda + 2 * mu);
  FiniteElementLayer fe(LayerGeometry{p.width / h, 0.0});
  fe.base_response(OrthotropicMaterial::isotropic(nu), {0.0});
  const auto smooth = crosscheck::smooth_samples(fe.field_samples(0.0, 4), points,
                                                 FieldKernel(3.0 / h, 3.0 / h, p.width / h));
  const auto region = crosscheck::displacement_region(points, 0.3, 0.1, 0.9, dem_t);
  const auto fit = crosscheck::fit_modulus({{&dem_t, &dem_n, &smooth.u_t, &smooth.u_n}}, region);
  std::printf("lattice: E1/kn = %.5f (exact %.5f), displacement residual %.4f, %zu points\n", fit.E1_over_kn, E,
              fit.relative_residual, fit.points);
  EXPECT_NEAR(fit.E1_over_kn / E, 1.0, 0.01);  // measured 1.61634: 1.5e-4 off
  EXPECT_LT(fit.relative_residual, 0.05);
  // The fit is a ratio: displacements twice as large mean a modulus half as large.
  for (auto* v : {&dem_t, &dem_n})
    for (double& x : *v) x *= 2;
  EXPECT_NEAR(crosscheck::fit_modulus({{&dem_t, &dem_n, &smooth.u_t, &smooth.u_n}}, region).E1_over_kn,
              fit.E1_over_kn / 2, 1e-12);
}

TEST(FittedMaterial, ReadsTheFitOfTheAlphaAsked) {
  const std::string data = CROSSCHECK_SOURCE_DIR "/data/dem";
  // Values as written in the shipped files: the top-level fit, not the
  // surrogate optimum nested in the same JSON object.
  const auto fit = crosscheck::read_fitted_material(data + "/GG_alpha10/fit/fit.json", 10);
  EXPECT_EQ(fit.G_over_E1, 0.33837614182078596);
  EXPECT_EQ(fit.tau_deg, -14.109859149764446);
  const auto scan = crosscheck::read_fitted_material(data + "/scan_GG.json", 5);
  EXPECT_EQ(scan.E2_over_E1, 0.6508043724748152);
  const auto table = crosscheck::read_fitted_material(data + "/scan_GG.csv", 15);
  EXPECT_EQ(table.nu21, 0.2551675620757131);
  EXPECT_THROW(crosscheck::read_fitted_material(data + "/scan_GG.csv", 7), std::runtime_error);
  EXPECT_THROW(crosscheck::read_fitted_material(data + "/GG_alpha10/fit/fit.json", 5), std::runtime_error);
}

}  // namespace
}  // namespace granular

// deal.II's Trilinos objects need MPI before the first FE layer is built.
int main(int argc, char** argv) {
  granular::MpiSession mpi(argc, argv);
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
