// FiniteElementLayer with moduli graded in depth, against truths independent
// of it: a two-layer isotropic layer solved mode by mode in closed form (the
// reference below, written from the Navier equations, uses neither the FE code
// nor the spectral model), a uniform grading equal to the homogeneous layer,
// equilibrium, the mirror symmetry, and convergence under refinement.
#include "fem_fe/fe_layer.hpp"
#include "fem_models/graded_material.hpp"
#include "fem_models/spectral_layer.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

using namespace granular;

namespace {

constexpr double pi = 3.14159265358979323846;

std::vector<double> grid(int n, double width = 7.0) {
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) t[i] = (i - 0.5 * (n - 1)) * width / n;
  return t;
}

double relative_difference(const BaseResponse& a, const BaseResponse& b) { return a.max_difference(b) / b.peak(); }

// ---------------------------------------------------------------------------
// Reference: isotropic layers stacked on a clamped base, periodic in t with
// period L, unit point force at (t = 0, n = 1).  The plane convention is that
// of OrthotropicMaterial (and PlaneStress): the 2D stiffness is the inverse of
// the in-plane compliance, i.e. sigma = lambda tr(eps) + 2 mu eps with
// lambda = E nu / (1 - nu^2), mu = E / (2 (1 + nu)) (plane stress).
//
// Mode e^{ikt}, k > 0: with u_t = i U(n) e^{ikt}, u_n = W(n) e^{ikt} the Navier
// equations mu lap u + (lambda + mu) grad div u = 0 are solved by
//   U = (a1 + b1 v) e^{s v},  W = (a2 + b2 v) e^{s v},  s = sgm k, sgm = +-1,
//   b2 = sgm b1,  b1 = (lambda + mu) k (sgm a1 - a2) / (lambda + 3 mu),
// (a1, a2) free: four solutions per layer.  The local variable v is measured
// from the layer's bottom for the decaying pair (sgm = -1) and from its top for
// the growing pair (sgm = +1), so that every basis function is <= 1 in the
// layer and the system stays well conditioned at large k h.  Tractions on a
// plane n = const (tension positive): sigma_tn = i T e^{ikt}, sigma_nn = S e^{ikt},
//   T = mu (U' + k W),  S = -lambda k U + (lambda + 2 mu) W'.
// The layers are joined by continuity of (U, W, T, S), the base is clamped
// (U = W = 0), the surface carries the mode's share of the force; the 4 x
// n_layers real system is solved for each k = 2 pi m / L.
struct IsotropicSheet {
  double top;  // upper height of the layer
  double E, nu;
};

class LayeredIsotropicReference {
public:
  LayeredIsotropicReference(std::vector<IsotropicSheet> sheets, double width) : sheets_(sheets), L_(width) {}

  BaseResponse base_response(const std::vector<double>& t) const {
    BaseResponse r;
    r.t_over_h = t;
    // Mode 0: the mean traction passes unchanged (equilibrium).
    r.nn_normal.assign(t.size(), 1.0 / L_);
    r.tn_normal.assign(t.size(), 0.0);
    r.nn_tangential.assign(t.size(), 0.0);
    r.tn_tangential.assign(t.size(), 1.0 / L_);
    for (int m = 1; m <= 2000; ++m) {
      const double k = 2 * pi * m / L_;
      // Normal force F = -n: surface S = -2/L cos(kt) (delta = 1/L + 2/L sum cos).
      const auto normal = base_state(k, 0.0, -2.0 / L_);
      // Tangential force F = +t: surface T = 2/L, the mode times -i, so that
      // sigma_tn = T cos(kt) and sigma_nn = S sin(kt).
      const auto tangential = base_state(k, 2.0 / L_, 0.0);
      for (std::size_t i = 0; i < t.size(); ++i) {
        const double c = std::cos(k * t[i]), s = std::sin(k * t[i]);
        // Profile: sigma_nn = -S (granular sign), sigma_tn = +sigma_tn (tension): fem/io/FORMATS.md.
        r.nn_normal[i] += -normal[1] * c;
        r.tn_normal[i] += -normal[0] * s;
        r.nn_tangential[i] += -tangential[1] * s;
        r.tn_tangential[i] += tangential[0] * c;
      }
      if (std::abs(normal[1]) + std::abs(tangential[0]) < 1e-16) break;
    }
    return r;
  }

private:
  std::vector<IsotropicSheet> sheets_;
  double L_;

  // Row of (U, W, T, S) of basis function j (0, 1 decaying; 2, 3 growing) of
  // sheet `layer` at height n.
  Eigen::Vector4d basis(std::size_t layer, int j, double k, double n) const {
    const IsotropicSheet& sh = sheets_[layer];
    const double bottom = layer == 0 ? 0.0 : sheets_[layer - 1].top;
    const double lambda = sh.E * sh.nu / (1 - sh.nu * sh.nu), mu = sh.E / (2 * (1 + sh.nu));
    const double sgm = j < 2 ? -1.0 : 1.0, s = sgm * k;
    const double v = j < 2 ? n - bottom : n - sh.top;
    const double a1 = j % 2 == 0 ? 1.0 : 0.0, a2 = 1.0 - a1;
    const double b1 = (lambda + mu) * k * (sgm * a1 - a2) / (lambda + 3 * mu), b2 = sgm * b1;
    const double e = std::exp(s * v);
    const double U = (a1 + b1 * v) * e, W = (a2 + b2 * v) * e;
    const double dU = (b1 + s * (a1 + b1 * v)) * e, dW = (b2 + s * (a2 + b2 * v)) * e;
    return {U, W, mu * (dU + k * W), -lambda * k * U + (lambda + 2 * mu) * dW};
  }

  // (T, S) at the base for surface tractions (T_top, S_top) of mode k.
  std::array<double, 2> base_state(double k, double T_top, double S_top) const {
    const std::size_t n_layers = sheets_.size(), n = 4 * n_layers;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(long(n), long(n));
    Eigen::VectorXd b = Eigen::VectorXd::Zero(long(n));
    long row = 0;
    for (int j = 0; j < 4; ++j) {  // clamped base
      const Eigen::Vector4d f = basis(0, j, k, 0.0);
      A(row, j) = f[0];
      A(row + 1, j) = f[1];
    }
    row += 2;
    for (std::size_t l = 0; l + 1 < n_layers; ++l, row += 4) {  // continuity at the interfaces
      const double n_i = sheets_[l].top;
      for (int j = 0; j < 4; ++j) {
        const Eigen::Vector4d below = basis(l, j, k, n_i), above = basis(l + 1, j, k, n_i);
        for (int c = 0; c < 4; ++c) {
          A(row + c, long(4 * l) + j) = below[c];
          A(row + c, long(4 * (l + 1)) + j) = -above[c];
        }
      }
    }
    for (int j = 0; j < 4; ++j) {  // loaded surface
      const Eigen::Vector4d f = basis(n_layers - 1, j, k, 1.0);
      A(row, long(4 * (n_layers - 1)) + j) = f[2];
      A(row + 1, long(4 * (n_layers - 1)) + j) = f[3];
    }
    b(row) = T_top;
    b(row + 1) = S_top;
    const Eigen::VectorXd c = A.fullPivLu().solve(b);
    double T = 0, S = 0;
    for (int j = 0; j < 4; ++j) {
      const Eigen::Vector4d f = basis(0, j, k, 0.0);
      T += c(j) * f[2];
      S += c(j) * f[3];
    }
    return {{T, S}};
  }
};

GradedMaterial two_isotropic_layers(double interface, double E_low, double nu_low, double E_high, double nu_high) {
  return GradedMaterial::layered({interface}, {DepthModuli::of(OrthotropicMaterial::isotropic(nu_low), E_low),
                                               DepthModuli::of(OrthotropicMaterial::isotropic(nu_high), E_high)});
}

}  // namespace

// The reference itself: one material in both sheets is the homogeneous
// isotropic layer, which the exact periodic layer (SpectralLayer, a different
// derivation: orthotropic eigen-solutions) gives independently.
TEST(GradedLayerReference, EqualSheetsAreTheHomogeneousLayer) {
  const auto t = grid(141);
  const LayeredIsotropicReference reference({{0.4, 1.0, 0.3}, {1.0, 1.0, 0.3}}, 7.0);
  const BaseResponse exact = SpectralLayer().base_response(OrthotropicMaterial::isotropic(0.3), t);
  EXPECT_LT(relative_difference(reference.base_response(t), exact), 1e-9);
}

// A soft surface sheet (E 5x lower, nu 0.1, above n = 0.75) and a stiff upper
// half (E 4x higher, nu 0.45, above n = 0.5), interfaces on mesh lines, on the
// uniform mesh of level 2 (14850 dofs, where the homogeneous layer is within
// 1.8e-4 of the exact one): within 1e-3 of the peak of the closed form.  And
// the fit's use: the mesh adapted to the homogeneous bulk, re-solved with a
// soft sheet whose interface (n = 0.9) cuts its cells: within 1e-3 too.
TEST(GradedFiniteElementLayer, TwoIsotropicLayersMatchTheModeByModeSolution) {
  const auto t = grid(281);
  struct Case {
    double interface, E_low, nu_low, E_high, nu_high;
    bool adapted_to_bulk;
  };
  for (const Case& c : {Case{0.75, 1.0, 0.3, 0.2, 0.1, false}, Case{0.5, 1.0, 0.3, 4.0, 0.45, false},
                        Case{0.9, 1.0, 0.3, 0.3, 0.2, true}}) {
    const LayeredIsotropicReference reference(
        {{c.interface, c.E_low, c.nu_low}, {1.0, c.E_high, c.nu_high}}, 7.0);
    const BaseResponse exact = reference.base_response(t);
    FiniteElementLayer fe(LayerGeometry{});
    if (c.adapted_to_bulk) fe.base_response(OrthotropicMaterial::isotropic(c.nu_low), t);
    else fe.use_uniform_mesh(2);
    const BaseResponse r = fe.base_response(two_isotropic_layers(c.interface, c.E_low, c.nu_low, c.E_high, c.nu_high), t);
    const double error = relative_difference(r, exact);
    std::printf("[ figures  ] two layers (interface %.2f, E %.2f / %.2f, %s): %lu dofs, error %.2e of the peak\n",
                c.interface, c.E_low, c.E_high, c.adapted_to_bulk ? "mesh of the bulk" : "uniform", fe.statistics().n_dofs,
                error);
    EXPECT_LT(error, 1e-3);
    // The grading matters at this level: the homogeneous lower material is far off.
    const BaseResponse lower = SpectralLayer().base_response(OrthotropicMaterial::isotropic(c.nu_low), t);
    EXPECT_GT(relative_difference(lower, exact), 1e-2);
  }
}

// A grading that does not vary (an expression, and two equal sheets, whose
// interface splits the quadrature) goes through the per-row integration, and
// must give the homogeneous layer (cached per-level parts) to round-off on the
// same mesh; the scale E1 = 2 does not change the tractions.
TEST(GradedFiniteElementLayer, UniformGradingEqualsTheHomogeneousLayer) {
  const auto t = grid(281);
  const OrthotropicMaterial rotated{0.3, 0.6, 0.3, 20.0};
  FiniteElementLayer fe(LayerGeometry{});
  fe.base_response(rotated, t);  // adapts the mesh
  const BaseResponse homogeneous = fe.base_response(rotated, t);
  const FiniteElementStatistics h = fe.statistics();
  const BaseResponse expression = fe.base_response(graded_material_from_expressions({{"2", "1.2", "0.6", "0.3", "20"}}), t);
  const FiniteElementStatistics g = fe.statistics();
  std::printf("[ figures  ] %lu dofs: re-solve homogeneous assembly %.4f s + solve %.4f s, graded (expression) "
              "assembly %.4f s + solve %.4f s\n",
              h.n_dofs, h.assembly_seconds, h.solve_seconds, g.assembly_seconds, g.solve_seconds);
  EXPECT_LT(relative_difference(expression, homogeneous), 1e-11);
  const DepthModuli m = DepthModuli::of(rotated);
  const BaseResponse split = fe.base_response(GradedMaterial::layered({0.3}, {m, m}), t);
  EXPECT_LT(relative_difference(split, homogeneous), 1e-11);
  // Not a statement about nothing: a 10 % softer surface sheet is seen.
  const BaseResponse softer = fe.base_response(GradedMaterial::surface_layer(rotated, 0.1, 0.9), t);
  EXPECT_GT(relative_difference(softer, homogeneous), 1e-3);
}

// Equilibrium holds for any grading: the reactions balance the load exactly.
TEST(GradedFiniteElementLayer, SumRules) {
  FiniteElementLayer fe(LayerGeometry{});
  fe.use_uniform_mesh(1);
  const auto t = grid(141);
  for (const auto& g : {GradedMaterial::power_law({0.3, 0.6, 0.3, 20.0}, 1.0, 0.05),
                        GradedMaterial::surface_layer({0.3, 0.6, 0.3, -20.0}, 0.13, 0.2, 0.5),
                        graded_material_from_expressions({{"1+n", "0.6", "0.3*(1+n^2)", "0.2", "40*n"}})}) {
    fe.base_response(g, t);
    const auto s = fe.base_integrals();
    EXPECT_NEAR(s[0], 1.0, 1e-10) << g.describe();
    EXPECT_NEAR(s[1], 0.0, 1e-10) << g.describe();
    EXPECT_NEAR(s[2], 0.0, 1e-10) << g.describe();
    EXPECT_NEAR(s[3], 1.0, 1e-10) << g.describe();
  }
}

// The mirror t -> -t maps tau(n) to -tau(n) and theta to -theta: on the
// symmetric uniform mesh the responses map onto each other to round-off.
// One axis is written as an expression, its mirror by GradedMaterial::rotated.
TEST(GradedFiniteElementLayer, MirrorSymmetryOfAGradedAxis) {
  const auto t = grid(141);
  FiniteElementLayer fe(LayerGeometry{});
  fe.use_uniform_mesh(1);
  const BaseResponse a = fe.base_response(graded_material_from_expressions({{"1", "0.6", "0.3", "0.3", "-10+50*n"}}), t);
  const BaseResponse b = fe.base_response(GradedMaterial::rotated(GradedMaterial::homogeneous({0.3, 0.6, 0.3, 10}), -50), t);
  double worst = 0, asymmetry = 0;
  for (double theta : {-50.0, 20.0}) {
    std::vector<double> nn_a, tn_a, nn_b, tn_b;
    a.at_theta(theta, nn_a, tn_a);
    b.at_theta(-theta, nn_b, tn_b);
    const std::size_t n = t.size();
    for (std::size_t i = 0; i < n; ++i) {
      worst = std::max({worst, std::abs(nn_a[i] - nn_b[n - 1 - i]), std::abs(tn_a[i] + tn_b[n - 1 - i])});
      asymmetry = std::max(asymmetry, std::abs(nn_a[i] - nn_a[n - 1 - i]));
    }
  }
  EXPECT_LT(worst, 1e-10 * a.peak());
  EXPECT_GT(asymmetry, 1e-2 * a.peak());  // the response itself is not symmetric
}

// Q2 under uniform refinement for a smooth grading (a power law of the depth,
// moduli falling 10x toward the surface, and a rotating axis): successive
// differences fall like h^3, as for the homogeneous layer (rates 2.6 to 2.9);
// the two-layer case converges at the same rate to its closed form (the
// interface is a mesh line).
TEST(GradedFiniteElementLayer, ConvergenceUnderUniformRefinement) {
  const auto t = grid(141);
  const GradedMaterial power = GradedMaterial::power_law({0.3, 0.6, 0.3, 20.0}, 1.0, 0.1);
  const GradedMaterial layers = two_isotropic_layers(0.75, 1.0, 0.3, 0.2, 0.1);
  const BaseResponse exact = LayeredIsotropicReference({{0.75, 1.0, 0.3}, {1.0, 0.2, 0.1}}, 7.0).base_response(t);
  std::vector<BaseResponse> power_levels;
  std::vector<double> layer_error;
  for (unsigned level = 0; level <= 3; ++level) {
    FiniteElementLayer fe(LayerGeometry{});
    fe.use_uniform_mesh(level);
    power_levels.push_back(fe.base_response(power, t));
    layer_error.push_back(relative_difference(fe.base_response(layers, t), exact));
  }
  std::vector<double> power_change;
  for (std::size_t l = 0; l + 1 < power_levels.size(); ++l)
    power_change.push_back(relative_difference(power_levels[l], power_levels[l + 1]));
  for (std::size_t l = 1; l < power_change.size(); ++l) {
    const double rate = std::log2(power_change[l - 1] / power_change[l]);
    std::printf("[ figures  ] power law: change level %zu -> %zu %.3e of the peak, rate %.2f\n", l, l + 1,
                power_change[l], rate);
    EXPECT_GT(rate, 2.4);
    EXPECT_LT(rate, 3.6);
  }
  for (std::size_t l = 1; l < layer_error.size(); ++l) {
    const double rate = std::log2(layer_error[l - 1] / layer_error[l]);
    std::printf("[ figures  ] two layers: level %zu error %.3e of the peak, rate %.2f\n", l, layer_error[l], rate);
    EXPECT_GT(rate, 2.4);
    EXPECT_LT(rate, 3.6);
  }
}

// Bad gradings stop before any mesh is built, with a reason (E2 = 0.5 - n
// with nu21 = 0.2 leaves the admissible set, nu21^2 < E2/E1, at n = 0.46).
TEST(GradedFiniteElementLayer, BadGradingsAreRefused) {
  FiniteElementLayer fe(LayerGeometry{});
  const auto t = grid(11);
  try {
    fe.base_response(graded_material_from_expressions({{"1", "0.5-n", "0.3", "0.2", "0"}}), t);
    FAIL() << "nu21^2 > E2/E1 near the surface accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("n/h = 0.46"), std::string::npos) << e.what();
  }
  EXPECT_THROW(graded_material_from_expressions({{"1", "0.6", "0.3*", "0.2", "0"}}), std::invalid_argument);
  EXPECT_THROW(graded_material_from_expressions({{"1", "0.6", "0.3", "m", "0"}}), std::invalid_argument);
  EXPECT_THROW(fe.base_response(GradedMaterial::surface_layer({0.3, 0.6, 0.3, 0.0}, 0.1, -1.0), t),
               std::invalid_argument);
  EXPECT_THROW(GradedMaterial::surface_layer({0.3, 0.6, 0.3, 0.0}, 1.5, 0.5), std::invalid_argument);
  EXPECT_THROW(GradedMaterial::power_law({0.3, 0.6, 0.3, 0.0}, 1.0, 0.0), std::invalid_argument);
  EXPECT_EQ(fe.statistics().n_dofs, 0u);
}

// A rotated grading turns the axis linearly with the height, from the base's
// tau to tau + rotation at the surface, and leaves every modulus of the
// grading it turns as it was; no rotation is the grading itself.
TEST(GradedMaterial, RotatedTurnsTheAxisAndKeepsTheModuli) {
  const GradedMaterial power = GradedMaterial::power_law({0.3, 0.6, 0.25, 20.0}, 1.0, 0.5);
  const GradedMaterial turned = GradedMaterial::rotated(power, 30);
  for (double n : {0.0, 0.25, 0.5, 1.0}) {
    const DepthModuli a = power.at(n), b = turned.at(n);
    EXPECT_DOUBLE_EQ(b.tau_deg, 20 + 30 * n) << n;
    EXPECT_EQ(b.E1, a.E1);
    EXPECT_EQ(b.E2, a.E2);
    EXPECT_EQ(b.G, a.G);
    EXPECT_EQ(b.nu21, a.nu21);
  }
  EXPECT_NE(turned.describe(), power.describe());
  EXPECT_EQ(GradedMaterial::rotated(power, 0).describe(), power.describe());
  const OrthotropicMaterial bulk{0.3, 0.6, 0.25, 20.0};
  EXPECT_TRUE(GradedMaterial::rotated(GradedMaterial::homogeneous(bulk), 0).is_homogeneous());
  EXPECT_FALSE(GradedMaterial::rotated(GradedMaterial::homogeneous(bulk), 1e-3).is_homogeneous());
  EXPECT_THROW(GradedMaterial::rotated(power, std::nan("")), std::invalid_argument);
}

// A graded anisotropy scales ln(E1/E2) by 1 + (q - 1) n and keeps sqrt(E1 E2),
// G, tau and nu12 nu21 (the invariants of the swap of E1 and E2): the bulk at
// the base, q times its anisotropy at the surface; the twin bulk (E1, E2
// swapped, tau + 90: OrthotropicMaterial::canonical) is the same layer at
// every height, up to the unit of the moduli; q = 1 is the homogeneous layer.
TEST(GradedMaterial, GradedAnisotropyScalesLnE1OverE2AndIsTwinInvariant) {
  const OrthotropicMaterial bulk{0.3, 1.6, 0.4, 20.0};  // E2 > E1: its canonical twin has E2/E1 = 1/1.6
  const OrthotropicMaterial twin = bulk.canonical();
  ASSERT_NEAR(twin.E2_over_E1, 1 / 1.6, 1e-12);
  const double q = 0.3, a0 = std::log(1 / 1.6);
  const GradedMaterial layer = GradedMaterial::graded_anisotropy(GradedMaterial::homogeneous(bulk), q), twin_layer = GradedMaterial::graded_anisotropy(GradedMaterial::homogeneous(twin), q);
  const DepthModuli base = layer.at(0);
  EXPECT_NEAR(base.E1, 1, 1e-12);
  EXPECT_NEAR(base.E2, 1.6, 1e-12);
  EXPECT_NEAR(base.nu21, 0.4, 1e-12);
  for (double n : {0.0, 0.3, 0.7, 1.0}) {
    const DepthModuli a = layer.at(n), b = twin_layer.at(n);
    EXPECT_NEAR(std::log(a.E1 / a.E2), a0 * (1 + (q - 1) * n), 1e-12) << n;
    EXPECT_NEAR(a.E1 * a.E2, 1.6, 1e-12) << n;
    EXPECT_EQ(a.G, base.G);
    EXPECT_EQ(a.tau_deg, 20.0);
    EXPECT_NEAR(a.nu21 * a.nu21 * a.E1 / a.E2, 0.4 * 0.4 / 1.6, 1e-12) << n;  // nu12 nu21
    // The twin, in units of the bulk's E2: the same moduli on swapped axes.
    EXPECT_NEAR(b.E1 * 1.6, a.E2, 1e-12) << n;
    EXPECT_NEAR(b.E2 * 1.6, a.E1, 1e-12) << n;
    EXPECT_NEAR(b.G * 1.6, a.G, 1e-12) << n;
    EXPECT_NEAR(b.nu21, a.nu21 * a.E1 / a.E2, 1e-12) << n;  // the twin's nu21 is nu12
    EXPECT_NEAR(std::remainder(b.tau_deg - a.tau_deg - 90, 180.0), 0, 1e-12) << n;
  }
  EXPECT_NO_THROW(layer.validate());
  EXPECT_NEAR(std::log(GradedMaterial::graded_anisotropy(GradedMaterial::homogeneous(bulk), -1).at(1).E1 / GradedMaterial::graded_anisotropy(GradedMaterial::homogeneous(bulk), -1).at(1).E2),
              -a0, 1e-12);  // q = -1: the surface's stiff axis turned by 90 deg
  EXPECT_TRUE(GradedMaterial::graded_anisotropy(GradedMaterial::homogeneous(bulk), 1).is_homogeneous());
  EXPECT_THROW(GradedMaterial::graded_anisotropy(GradedMaterial::homogeneous(bulk), std::nan("")), std::invalid_argument);
}

// A surface skin is the bulk below 1 - delta and, above, the bulk with its
// ln(E1/E2) times q and its axis turned, the invariants of the twin kept;
// the interface is where the FE quadrature splits.
TEST(GradedMaterial, SurfaceSkinHasItsOwnAnisotropyAndAxisAboveTheInterface) {
  const OrthotropicMaterial bulk{0.3, 0.6, 0.25, -30.0};
  const GradedMaterial skin = GradedMaterial::surface_skin(bulk, 0.15, 2.0, -25.0);
  ASSERT_EQ(skin.interfaces(), std::vector<double>{0.85});
  const DepthModuli below = skin.at(0.5), above = skin.at(0.9);
  EXPECT_NEAR(below.E2, 0.6, 1e-12);
  EXPECT_EQ(below.tau_deg, -30.0);
  EXPECT_NEAR(std::log(above.E1 / above.E2), 2 * std::log(1 / 0.6), 1e-12);
  EXPECT_NEAR(above.E1 * above.E2, 0.6, 1e-12);
  EXPECT_NEAR(above.G, below.G, 1e-15);
  EXPECT_NEAR(above.nu21 * above.nu21 * above.E1 / above.E2, 0.25 * 0.25 / 0.6, 1e-12);
  EXPECT_EQ(above.tau_deg, -55.0);
  EXPECT_NO_THROW(skin.validate());
  EXPECT_THROW(GradedMaterial::surface_skin(bulk, 0.0, 2.0, 0.0), std::invalid_argument);
  EXPECT_THROW(GradedMaterial::surface_skin(bulk, 0.1, std::nan(""), 0.0), std::invalid_argument);
}

// On a graded base the anisotropy is graded at each height and the rest is
// the base's: on the linear softening (E1, E2, G times r + (1 - r)(1 - n)),
// sqrt(E1 E2) and G keep the softening, ln(E1/E2) is the bulk's times
// 1 + (q - 1) n; on a surface layer the interface is kept; and the operation
// commutes with a rotation of the axis, which touches tau alone.
TEST(GradedMaterial, GradedAnisotropyOfAGradedBaseKeepsItsGrading) {
  const OrthotropicMaterial bulk{0.35, 0.6, 0.3, -40.0};
  const double r = 0.4, q = -0.2, a0 = std::log(1 / 0.6);
  const GradedMaterial linear = GradedMaterial::power_law(bulk, 1.0, r / (1 - r));
  const GradedMaterial layer = GradedMaterial::graded_anisotropy(linear, q);
  for (double n : {0.0, 0.25, 0.6, 1.0}) {
    const double softening = r + (1 - r) * (1 - n);
    const DepthModuli m = layer.at(n);
    EXPECT_NEAR(std::sqrt(m.E1 * m.E2), softening * std::sqrt(0.6), 1e-12) << n;
    EXPECT_NEAR(std::log(m.E1 / m.E2), a0 * (1 + (q - 1) * n), 1e-12) << n;
    EXPECT_NEAR(m.G, softening * 0.35, 1e-12) << n;
    EXPECT_EQ(m.tau_deg, -40.0);
    EXPECT_NEAR(m.nu21 * m.nu21 * m.E1 / m.E2, 0.3 * 0.3 / 0.6, 1e-12) << n;
  }
  EXPECT_NO_THROW(layer.validate());
  const GradedMaterial surface = GradedMaterial::surface_layer(bulk, 0.15, 0.5);
  EXPECT_EQ(GradedMaterial::graded_anisotropy(surface, q).interfaces(), surface.interfaces());
  const GradedMaterial turned_then_graded = GradedMaterial::graded_anisotropy(GradedMaterial::rotated(linear, 25), q);
  const GradedMaterial graded_then_turned = GradedMaterial::rotated(layer, 25);
  for (double n : {0.1, 0.5, 0.9}) {
    const DepthModuli a = turned_then_graded.at(n), b = graded_then_turned.at(n);
    EXPECT_NEAR(a.E1, b.E1, 1e-12);
    EXPECT_NEAR(a.E2, b.E2, 1e-12);
    EXPECT_NEAR(a.nu21, b.nu21, 1e-12);
    EXPECT_NEAR(a.tau_deg, b.tau_deg, 1e-12);
  }
}
