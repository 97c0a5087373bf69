// The local stiffness read from coarse-grained fields, against independent
// truths: a material's own stiffness read back, affine fields (exact), a
// homogeneous FE layer seen through the DEM's kernel (its material in mid-layer),
// the triangular lattice's analytic isotropic moduli, and the ensemble's errors.
#include "crosscheck_core/local_stiffness.hpp"
#include "lattice_layer.hpp"

#include "dem_analysis/linear_response.hpp"
#include "fem_fe/fe_layer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <tuple>

namespace granular {
namespace {

using crosscheck::BandRegion;
using crosscheck::GridPoints;
using crosscheck::ResponseFields;

constexpr double pi = 3.14159265358979323846;

Matrix3 scaled(Matrix3 c, double f) {
  for (auto& row : c)
    for (double& v : row) v *= f;
  return c;
}

void expect_material(const OrthotropicMaterial& got, const OrthotropicMaterial& want, double tol, double tau_tol,
                     const char* what) {
  EXPECT_NEAR(got.G_over_E1, want.G_over_E1, tol) << what;
  EXPECT_NEAR(got.E2_over_E1, want.E2_over_E1, tol) << what;
  EXPECT_NEAR(got.nu21, want.nu21, tol) << what;
  EXPECT_NEAR(reduce_axis_angle_deg(got.tau_deg - want.tau_deg), 0.0, tau_tol) << what;
}

TEST(LocalStiffness, ReadsBackTheMaterialOfItsStiffness) {
  // OrthotropicMaterial::stiffness_voigt (units E1) times E1 = 2.5: the reading
  // is the material in canonical form, E1 = 2.5, exactly orthotropic.
  for (const OrthotropicMaterial m : {OrthotropicMaterial{0.33, 0.62, 0.27, -44}, OrthotropicMaterial{0.4, 0.7, 0.2, 80},
                                      OrthotropicMaterial{0.25, 0.5, 0.3, 3}, OrthotropicMaterial{0.3, 0.9, 0.1, -89.5}}) {
    const auto r = crosscheck::nearest_orthotropic(scaled(m.stiffness_voigt(), 2.5));
    expect_material(r.material, m, 1e-9, 1e-7, m.describe().c_str());
    EXPECT_NEAR(r.E1, 2.5, 1e-9);
    EXPECT_LT(r.non_orthotropy, 1e-12);
    // The twin (axes swapped, E2/E1 > 1) is the same material: its stiffness is
    // in units of its own E1 (our E2), so the reading's E1 is 1 / (E2/E1) of it.
    const OrthotropicMaterial twin = m.twin();
    const auto t = crosscheck::nearest_orthotropic(twin.stiffness_voigt());
    expect_material(t.material, m, 1e-9, 1e-7, "twin");
    EXPECT_NEAR(t.E1, twin.E2_over_E1, 1e-9);
  }
  // A coupling that no rotation removes is reported, not hidden.
  Matrix3 c = OrthotropicMaterial{0.33, 0.62, 0.27, 0}.stiffness_voigt();
  c[0][2] = c[2][0] = 0.05;
  c[1][2] = c[2][1] = 0.05;
  EXPECT_GT(crosscheck::nearest_orthotropic(c).non_orthotropy, 0.01);
  Matrix3 negative{{{{1, 0, 0}}, {{0, -1, 0}}, {{0, 0, 1}}}};
  EXPECT_THROW(crosscheck::nearest_orthotropic(negative), std::runtime_error);
}

// A grid of 21 x 11 points and the affine displacement of a granular-sign strain e.
GridPoints small_grid() {
  GridPoints g;
  g.nt = 21;
  for (int j = 0; j < 11; ++j)
    for (int i = 0; i < 21; ++i) {
      g.t.push_back(-1 + 0.1 * i);
      g.n.push_back(0.1 * j);
    }
  return g;
}

TEST(LocalStiffness, AffineFieldsGiveTheirStiffnessExactly) {
  const GridPoints g = small_grid();
  // A general (not orthotropic) positive definite C.
  const Matrix3 C{{{{3.0, 0.8, 0.3}}, {{0.8, 2.0, -0.2}}, {{0.3, -0.2, 0.9}}}};
  const double strains[3][3] = {{0.01, 0.0, 0.0}, {0.0, 0.02, 0.005}, {0.003, -0.004, 0.01}};
  std::vector<std::vector<double>> stress(9, std::vector<double>(g.t.size()));
  std::vector<ResponseFields> responses;
  for (int r = 0; r < 3; ++r) {
    const double* e = strains[r];
    // Granular sign: eps = -sym grad u, so compression along n (e_nn > 0) moves the top down.
    std::vector<double> ut(g.t.size()), un(g.t.size());
    for (std::size_t p = 0; p < g.t.size(); ++p) {
      ut[p] = -(e[0] * g.t[p] + 0.5 * e[2] * g.n[p]);
      un[p] = -(e[1] * g.n[p] + 0.5 * e[2] * g.t[p]);
      for (int k = 0; k < 3; ++k) stress[3 * r + k][p] = C[k][0] * e[0] + C[k][1] * e[1] + C[k][2] * e[2];
    }
    const auto strain = crosscheck::granular_strain(g, ut, un);
    for (std::size_t p = 0; p < g.t.size(); ++p) {
      ASSERT_NEAR(strain.tt[p], e[0], 1e-12);
      ASSERT_NEAR(strain.nn[p], e[1], 1e-12);
      ASSERT_NEAR(strain.tn[p], e[2], 1e-12);
    }
    responses.push_back({strain, &stress[3 * r], &stress[3 * r + 1], &stress[3 * r + 2]});
  }
  const auto in = crosscheck::band_points(g, BandRegion{0.2, 0.8, 0.5, 0.0});
  const auto fit = crosscheck::fit_local_stiffness(responses, in);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(fit.C[i][j], C[i][j], 1e-9) << i << j;
  EXPECT_LT(fit.relative_residual, 1e-9);
  EXPECT_EQ(fit.points, 3u * 6u * 11u);  // n in {0.2 .. 0.7}, |t| <= 0.5, three responses
  // One uniform strain cannot fix the six entries of C.
  EXPECT_THROW(crosscheck::fit_local_stiffness({responses[0]}, in), std::runtime_error);
}

struct BandReading {
  double n_min, n_max;
  crosscheck::OrthotropicReading reading;
  double residual;
};

// Bands of one layer's fields at thetas -60..60: the local stiffness per band.
template <class Fields>
std::vector<BandReading> read_bands(const GridPoints& g, const std::vector<Fields>& fields,
                                    const std::vector<double>& bands, double exclude) {
  std::vector<ResponseFields> responses;
  for (const auto& f : fields) responses.push_back({crosscheck::granular_strain(g, f.u_t, f.u_n), &f.tt, &f.nn, &f.tn});
  std::vector<BandReading> out;
  for (std::size_t b = 0; b + 1 < bands.size(); ++b) {
    const auto fit =
        crosscheck::fit_local_stiffness(responses, crosscheck::band_points(g, {bands[b], bands[b + 1], 1.5, exclude}));
    out.push_back({bands[b], bands[b + 1], crosscheck::nearest_orthotropic(fit.C), fit.relative_residual});
  }
  return out;
}

TEST(LocalStiffness, HomogeneousLayerThroughTheDemKernelGivesItsMaterialInMidLayer) {
  // Smoothing is linear and, where the kernel lies inside the layer, commutes
  // with the gradient: the smoothed stress is C times the strain of the
  // smoothed displacement.  The DEM's kernel (w = 3 <d>, h = 23 <d>) reaches
  // 3 w = 0.39 h: the band 0.4-0.6 h sees the material itself.  Near the base
  // and the surface the kernel is cut (the stress is a plain convolution, the
  // displacement a normalised one), which is the bias this test measures.
  const double h = 23, width = 6.8;
  const OrthotropicMaterial m{0.33, 0.62, 0.27, -44};
  FiniteElementLayer fe(LayerGeometry{width, 0.0});
  fe.base_response(m, {0.0});
  const GridPoints g = test::points_in_h(dem::FieldGrid::covering(width * h, h, 0.5), h);
  const FieldKernel kernel(3.0 / h, 3.0 / h, width);
  std::vector<crosscheck::SmoothedFields> fields;
  for (double theta : {-60.0, -30.0, 0.0, 30.0, 60.0})
    fields.push_back(crosscheck::smooth_samples(fe.field_samples(theta, 5), g, kernel));
  const auto bands = read_bands(g, fields, {0.1, 0.3, 0.4, 0.6, 0.7, 0.9}, 0.3);
  for (const auto& b : bands)
    std::printf("FE %s through w = 3 <d>: n/h %.1f-%.1f: %s E1 %.4f non-orthotropy %.4f residual %.4f\n",
                m.describe().c_str(), b.n_min, b.n_max, b.reading.material.describe().c_str(), b.reading.E1,
                b.reading.non_orthotropy, b.residual);
  // Measured in mid-layer (0.4-0.6): tau -43.80, E2/E1 0.6198, G/E1 0.3296,
  // nu21 0.2697, E1 1.0030, residual 0.0032.  The cut kernel alone turns the
  // axis toward n at the ends: tau -31.4 at 0.1-0.3 and -39.3 at 0.7-0.9.
  const auto& mid = bands[2].reading;
  expect_material(mid.material, m, 0.005, 0.3, "mid-layer");
  EXPECT_NEAR(mid.E1, 1.0, 0.005);
  EXPECT_LT(bands[2].residual, 0.01);
}

TEST(LocalStiffness, TriangularLatticeHasItsAnalyticIsotropicModuli) {
  // The triangular lattice of Crosscheck.TriangularLatticeGivesItsYoungModulus:
  // E = 1.61658 kn, nu = 1/15, isotropic (G/E = 1/(2 (1 + nu)) = 0.46875).
  // Its linear responses coarse-grained as dem-layer fields does, read in
  // mid-layer.  h = 17.8 <d>: the band 0.35-0.65 h is 6.2 <d> from the ends,
  // 3 w for w = 2 <d>.  (At w = 3 <d> the cut kernel reads E2/E1 0.952 and
  // E1/kn 1.681; with 40 rows at w = 3 <d>, 0.9997 and 1.617.)
  const test::LatticeLayer lattice = test::triangular_lattice_layer();
  const dem::Packing& p = lattice.packing;
  const double h = lattice.h;
  const std::size_t loaded = lattice.loaded;
  const dem::FieldGrid grid = dem::FieldGrid::covering(p.width, h, 0.5);
  const FieldKernel kernel(2.0, 2.0, p.width);
  struct Fields {
    std::vector<double> u_t, u_n, tt, nn, tn;
  };
  std::vector<Fields> fields;
  const GridPoints g = test::points_in_h(grid, h);
  for (double theta : {-45.0, 0.0, 45.0}) {
    const double th = theta * pi / 180;
    const dem::LinearResponse r = dem::linear_response(p, loaded, std::sin(th), -std::cos(th));
    const auto u = dem::coarse_displacement(p, grid, p.grains[loaded].x, kernel, r.ux, r.uy,
                                            std::vector<bool>(p.grains.size(), true));
    const auto s = dem::coarse_stress(p, grid, p.grains[loaded].x, kernel, r.dfn, r.dft);
    Fields f;  // units of dem-layer fields: u in F0/kn, sigma in F0/h (F0 = 1)
    for (std::size_t k = 0; k < grid.size(); ++k) {
      f.u_t.push_back(u.u_t[k] * p.law.kn);
      f.u_n.push_back(u.u_n[k] * p.law.kn);
      f.tt.push_back(s.tt[k] * h);
      f.nn.push_back(s.nn[k] * h);
      f.tn.push_back(s.tn[k] * h);
    }
    fields.push_back(std::move(f));
  }
  const auto bands = read_bands(g, fields, {0.35, 0.65}, 0.3);
  const auto& r = bands[0].reading;
  std::printf("lattice, n/h 0.35-0.65: %s E1/kn %.5f non-orthotropy %.4f residual %.4f\n",
              r.material.describe().c_str(), r.E1, r.non_orthotropy, bands[0].residual);
  // Measured: E1/kn 1.61969, E2/E1 0.99887, nu21 0.06635, G/E1 0.46891, residual 0.0027.
  const double nu = 1.0 / 15;
  EXPECT_NEAR(r.E1 / 1.61658, 1.0, 0.005);
  EXPECT_NEAR(r.material.E2_over_E1, 1.0, 0.005);
  EXPECT_NEAR(r.material.nu21, nu, 0.003);
  EXPECT_NEAR(r.material.G_over_E1, 1 / (2 * (1 + nu)), 0.002);
  EXPECT_LT(bands[0].residual, 0.01);
}

TEST(LocalStiffness, EnsembleErrorsAreThoseOfTheSpread) {
  const OrthotropicMaterial m{0.33, 0.62, 0.27, -44};
  const Matrix3 c = m.stiffness_voigt();
  // Identical packings: the mean is the material, every error zero.
  const auto same = crosscheck::ensemble_stiffness({c, c, c});
  expect_material(same.reading.material, m, 1e-9, 1e-7, "identical");
  EXPECT_NEAR(same.tau_deg_error, 0.0, 1e-9);
  EXPECT_NEAR(same.C_error[0][0], 0.0, 1e-12);
  // Two packings 0.9 and 1.1 times c: the mean is c, the standard error of
  // each entry half the difference (0.1 c), and a scale moves E1 only.
  const auto two = crosscheck::ensemble_stiffness({scaled(c, 0.9), scaled(c, 1.1)});
  EXPECT_NEAR(two.C_error[1][1], 0.1 * c[1][1], 1e-12);
  EXPECT_NEAR(two.reading.E1, 1.0, 1e-9);
  EXPECT_NEAR(two.E1_error, 0.1, 1e-9);  // jackknife of a mean: its standard error
  EXPECT_NEAR(two.tau_deg_error, 0.0, 1e-6);
  // Axes at 89 and 91 (= -89) deg: an error of about 1 deg, not 89.
  OrthotropicMaterial a = m, b = m;
  a.tau_deg = 89;
  b.tau_deg = -89;
  const auto wrap = crosscheck::ensemble_stiffness({a.stiffness_voigt(), b.stiffness_voigt()});
  EXPECT_NEAR(std::abs(wrap.reading.material.tau_deg), 90.0, 1e-6);
  EXPECT_GT(wrap.tau_deg_error, 0.5);
  EXPECT_LT(wrap.tau_deg_error, 1.5);
  EXPECT_TRUE(std::isnan(crosscheck::ensemble_stiffness({c}).tau_deg_error));
}

TEST(LocalStiffness, BandsStackIntoLayersFromTheBaseToTheSurface) {
  // Three bands 0.1-0.3-0.7-0.9: the first reaches down to the base, the last
  // up to the surface, the interfaces at the inner edges 0.3 and 0.7.
  const OrthotropicMaterial a{0.3, 0.6, 0.25, -40}, b{0.35, 0.7, 0.2, -50}, c{0.4, 0.8, 0.3, -20};
  const std::vector<crosscheck::OrthotropicReading> bands{{a, 0.8, 0}, {b, 0.6, 0}, {c, 0.5, 0}};
  const GradedMaterial layers = crosscheck::stacked_layers({0.1, 0.3, 0.7, 0.9}, bands);
  EXPECT_EQ(layers.interfaces(), (std::vector<double>{0.3, 0.7}));
  for (const auto& [n, m, E1] : {std::tuple{0.0, a, 0.8}, std::tuple{0.29, a, 0.8}, std::tuple{0.31, b, 0.6},
                                 std::tuple{0.69, b, 0.6}, std::tuple{0.71, c, 0.5}, std::tuple{1.0, c, 0.5}}) {
    const DepthModuli d = layers.at(n);
    EXPECT_NEAR(d.E1, E1, 1e-12) << n;
    expect_material(d.material(), m, 1e-12, 1e-12, "layer");
  }
  EXPECT_THROW(crosscheck::stacked_layers({0.1, 0.9}, bands), std::invalid_argument);
}

TEST(LocalStiffness, KernelBiasIsTheControlsDeviationFromTheFit) {
  const OrthotropicMaterial fitted{0.33, 0.62, 0.27, -44};
  const crosscheck::OrthotropicReading control{{0.29, 0.57, 0.25, -31.4}, 1.16, 0};
  // A reading equal to the control is the fitted material, E1 that of the fit.
  const auto same = crosscheck::less_kernel_bias(control, control, fitted);
  expect_material(same.material, fitted, 1e-12, 1e-12, "control");
  EXPECT_NEAR(same.E1, 1.0, 1e-12);
  // A reading 10 deg beyond the control and 0.05 more in E2/E1 keeps those offsets.
  const crosscheck::OrthotropicReading dem{{0.30, 0.57 * 1.05, 0.22, -41.4}, 0.8, 0};
  const auto r = crosscheck::less_kernel_bias(dem, control, fitted);
  EXPECT_NEAR(r.material.tau_deg, -54.0, 1e-12);
  EXPECT_NEAR(r.material.E2_over_E1, 0.62 * 1.05, 1e-12);
  EXPECT_NEAR(r.material.G_over_E1, 0.34, 1e-12);
  EXPECT_NEAR(r.material.nu21, 0.24, 1e-12);
  EXPECT_NEAR(r.E1, 0.8 / 1.16, 1e-12);
}

}  // namespace
}  // namespace granular
