// The contact stiffness matrix and the linear response: closed forms, zero
// modes, the engine's own force law (finite differences) and the sum rule.
#include "dem_core/contact_forces.hpp"
#include "dem_analysis/linear_response.hpp"
#include "dem_analysis/stiffness.hpp"
#include "dem_analysis/synthetic_packing.hpp"
#include "test_analysis_fixtures.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace granular::dem {
namespace {

using testing::contact;
using testing::disc;

Eigen::MatrixXd dense(const Packing& p, const StiffnessOptions& o = {}) {
  return Eigen::MatrixXd(assemble_stiffness(p, DofMap(p), o));
}

// Seven overlapping discs: a centre and a hexagonal ring, plus (optionally)
// one fixed disc below the ring, with forces that are not in equilibrium
// (the tangent stiffness of a contact does not need it), under the given law,
// the springs loaded to random fractions (< 0.4) of their caps.
Packing hexagon_cluster(bool with_fixed, LawKind kind = LawKind::linear) {
  Packing p;
  p.law.kind = kind;
  p.law.kn = 100;
  p.width = 100;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  p.grains.push_back(disc(50, 10, 0.52));
  for (int k = 0; k < 6; ++k) {
    const double a = k * M_PI / 3 + 0.1;
    p.grains.push_back(disc(50 + 0.97 * std::cos(a) + 0.005 * u(rng), 10 + 0.97 * std::sin(a) + 0.005 * u(rng),
                            0.5 + 0.01 * (k % 3), false, 0.9 + 0.05 * k));
  }
  for (int k = 1; k <= 6; ++k) {
    p.contacts.push_back(contact(0, k));
    p.contacts.push_back(contact(k, k % 6 + 1));
  }
  if (with_fixed) {  // outward from ring grain 5, overlapping it by 0.02
    const Grain& g5 = p.grains[5];
    const double dx = g5.x - 50, dy = g5.y - 10, d = std::hypot(dx, dy);
    p.grains.push_back(disc(g5.x + dx / d * (g5.radius + 0.48), g5.y + dy / d * (g5.radius + 0.48), 0.5, true));
    p.contacts.push_back(contact(7, 5));
  }
  for (std::size_t k = 0; k < p.grains.size(); ++k) p.grains[k].id = static_cast<long>(k);
  p.contacts = compute_contact_forces(p).contacts;  // fn of the overlaps
  for (Contact& c : p.contacts) {
    EXPECT_GT(c.fn, 0) << "fixture: contact " << c.i << "-" << c.j << " does not overlap";
    const ContactGeometry g = contact_geometry(p, c);
    const ContactStiffness k = contact_stiffness(p.law, g.delta, g.r_eff, 0);
    c.elongation = 0.4 * u(rng) * p.law.mu * c.fn / k.kt;
    if (k.kr > 0) c.rolling = 0.4 * u(rng) * rolling_torque_limit(p.law, g.r_eff, c.fn) / k.kr;
  }
  p.contacts = compute_contact_forces(p).contacts;  // ft, mr of the elongations
  return p;
}

TEST(Stiffness, SingleContactBlockMatchesClosedForm) {
  // Disc on a fixed disc, contact along +n: t = (-1, 0), l = 1/2.  By hand
  // (dn = u_y, s = -u_x - w/2): K = [[kt, 0, kt/2], [0, kn, 0], [kt/2, 0, kt/4]].
  const Packing p = testing::disc_on_fixed_disc();
  const Eigen::MatrixXd K = dense(p);
  Eigen::Matrix3d expected;
  expected << 0.75, 0, 0.375, 0, 1, 0, 0.375, 0, 0.1875;
  EXPECT_LT((K - expected).norm(), 1e-15);
}

TEST(Stiffness, RigidMotionsOfAFreeClusterAreZeroModes) {
  const Packing p = hexagon_cluster(false);
  const Eigen::MatrixXd K = dense(p);
  Eigen::VectorXd tx = Eigen::VectorXd::Zero(K.rows()), ty = tx, rot = tx;
  for (std::size_t g = 0; g < p.grains.size(); ++g) {
    tx[3 * g] = 1;
    ty[3 * g + 1] = 1;
    rot[3 * g] = -p.grains[g].y;  // u = z x r, w = 1
    rot[3 * g + 1] = p.grains[g].x;
    rot[3 * g + 2] = 1;
  }
  const double scale = K.norm();
  EXPECT_LT((K * tx).norm(), 1e-13 * scale);
  EXPECT_LT((K * ty).norm(), 1e-13 * scale);
  EXPECT_LT((K * rot).norm(), 1e-12 * scale * rot.norm());
  // ... and the only ones: 12 contacts x 2 springs rigidify the 21 dofs.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(K);
  int zero = 0;
  for (Eigen::Index i = 0; i < eig.eigenvalues().size(); ++i) zero += std::abs(eig.eigenvalues()[i]) < 1e-9 * scale;
  EXPECT_EQ(zero, 3);
}

TEST(Stiffness, WithPrestressARigidRotationTurnsTheContactForces) {
  // Rotating every grain rigidly by phi turns each contact force by phi and
  // leaves every torque unchanged: -K q = phi z x F_k, 0 for the torques.
  const Packing p = hexagon_cluster(false);
  StiffnessOptions o;
  o.prestress = true;
  const Eigen::MatrixXd K = dense(p, o);
  Eigen::VectorXd rot = Eigen::VectorXd::Zero(K.rows()), expected = rot;
  for (std::size_t g = 0; g < p.grains.size(); ++g) {
    rot[3 * g] = -p.grains[g].y;
    rot[3 * g + 1] = p.grains[g].x;
    rot[3 * g + 2] = 1;
  }
  for (const Contact& c : p.contacts) {
    const ContactGeometry g = contact_geometry(p, c);
    const double fx = c.fn * g.nx + c.ft * g.tx(), fy = c.fn * g.ny + c.ft * g.ty();  // on j
    expected[3 * c.j] += -fy;  // z x (fx, fy) = (-fy, fx)
    expected[3 * c.j + 1] += fx;
    expected[3 * c.i] -= -fy;
    expected[3 * c.i + 1] -= fx;
  }
  EXPECT_LT((-K * rot - expected).norm(), 1e-10 * expected.norm());
}

// Generalised forces (fx, fy, torque per mobile grain) from the engine's law
// after moving the grains by eps * dq and carrying the tangential springs
// along (elongation += relative tangential displacement at the contact).
Eigen::VectorXd engine_forces(const Packing& p0, const DofMap& dofs, const Eigen::VectorXd& dq, double eps) {
  Packing p = p0;
  for (std::size_t g = 0; g < p.grains.size(); ++g)
    if (const long d = dofs.first(g); d >= 0) {
      p.grains[g].x += eps * dq[d];
      p.grains[g].y += eps * dq[d + 1];
      p.grains[g].rotation += eps * dq[d + 2];
    }
  for (std::size_t k = 0; k < p.contacts.size(); ++k) {
    const Contact& c = p0.contacts[k];
    const ContactGeometry g = contact_geometry(p0, c);
    auto u = [&](std::size_t grain, int comp) { const long d = dofs.first(grain); return d < 0 ? 0.0 : dq[d + comp]; };
    const std::size_t i = c.i, j = c.j;
    const double s = g.tx() * (u(j, 0) - u(i, 0)) + g.ty() * (u(j, 1) - u(i, 1)) - g.l_i * u(i, 2) - g.l_j * u(j, 2);
    p.contacts[k].elongation += eps * s;
    p.contacts[k].rolling += eps * (u(j, 2) - u(i, 2));
  }
  const ContactForces f = compute_contact_forces(p);
  Eigen::VectorXd q(dofs.size());
  for (std::size_t g = 0; g < p.grains.size(); ++g)
    if (const long d = dofs.first(g); d >= 0) {
      q.segment<3>(d) << f.fx[g], f.fy[g], f.torque[g];
    }
  return q;
}

// For every law: the tangent of the forces of compute_contact_forces (the engine's law).
TEST(Stiffness, FullPrestressIsTheTangentOfTheEngineForces) {
  for (LawKind kind : {LawKind::linear, LawKind::linear_rolling, LawKind::hertz_mindlin}) {
    SCOPED_TRACE(law_name(kind));
    const Packing p = hexagon_cluster(true, kind);
    const DofMap dofs(p);
    std::mt19937_64 rng(3);
    std::normal_distribution<double> n01;
    Eigen::VectorXd dq(dofs.size());
    for (Eigen::Index k = 0; k < dq.size(); ++k) dq[k] = n01(rng);
    const double eps = 1e-6;
    const Eigen::VectorXd tangent = (engine_forces(p, dofs, dq, eps) - engine_forces(p, dofs, dq, -eps)) / (2 * eps);

    StiffnessOptions full;
    full.prestress = true;
    const Eigen::VectorXd full_error = tangent + assemble_stiffness(p, dofs, full) * dq;
    // Central difference error ~ eps^2 kn |dq| / r^2 (Hertz: / delta^2); float noise ~ 1e-16 f / eps.
    EXPECT_LT(full_error.norm(), 1e-6 * tangent.norm());
    // The plain springs miss terms of relative size f / (kn r) ~ 1e-2 here (Hertz:
    // also dft/ddelta, of relative size xi / delta).
    const Eigen::VectorXd plain_error = tangent + assemble_stiffness(p, dofs, {}) * dq;
    EXPECT_GT(plain_error.norm(), 1e-3 * tangent.norm());
  }
}

TEST(Stiffness, SingleContactBlockFollowsTheLaw) {
  // Disc on a fixed disc, overlap delta = 0.01 along +n: t = (-1, 0), l = 1/2 - delta/2,
  // R_eff = 1/4.  dn = u_y, s = -u_x - l w, theta_r = w:
  // K = [[kt, 0, kt l], [0, kn, 0], [kt l, 0, kt l^2 + kr]].
  Packing p = testing::disc_on_fixed_disc();
  const double delta = 0.01, l = 0.5 - delta / 2;
  p.grains[1].y = 1 - delta;
  p.law.rolling_stiffness = 2;
  const auto expected = [&](double kn, double kt, double kr) {
    Eigen::Matrix3d K;
    K << kt, 0, kt * l, 0, kn, 0, kt * l, 0, kt * l * l + kr;
    return K;
  };
  p.law.kind = LawKind::linear_rolling;  // kr = 2 kn R_eff^2
  EXPECT_LT((dense(p) - expected(1, 0.75, 2 * 0.0625)).norm(), 1e-15);
  p.law.kind = LawKind::hertz_mindlin;  // kn(delta) = 1.5 kn sqrt(R_eff delta) = 0.075 kn
  EXPECT_LT((dense(p) - expected(0.075, 0.75 * 0.075, 0)).norm(), 1e-15);
}

TEST(Stiffness, RigidTranslationOfAPeriodicPackingWithoutBaseIsAZeroMode) {
  LatticePackingOptions o;
  o.columns = 6;
  o.rows = 4;
  Packing p = triangular_lattice_packing(o);
  for (Grain& g : p.grains) g.fixed = false;
  bool crosses_boundary = false;
  for (const Contact& c : p.contacts) crosses_boundary |= std::abs(p.grains[c.i].x - p.grains[c.j].x) > 2;
  ASSERT_TRUE(crosses_boundary);
  for (bool prestress : {false, true}) {
    StiffnessOptions so;
    so.prestress = prestress;
    const Eigen::MatrixXd K = dense(p, so);
    Eigen::VectorXd tx = Eigen::VectorXd::Zero(K.rows()), ty = tx;
    for (Eigen::Index d = 0; d < K.rows(); d += 3) {
      tx[d] = 1;
      ty[d + 1] = 1;
    }
    EXPECT_LT((K * tx).norm(), 1e-12 * K.norm()) << "prestress " << prestress;
    EXPECT_LT((K * ty).norm(), 1e-12 * K.norm()) << "prestress " << prestress;
  }
}

// A disc in the groove of two fixed discs, contacts at +-30 deg from n.
Packing disc_in_groove(double ft_over_mu_fn) {
  Packing p = testing::unit_law_packing();
  const double s = 0.5, c = std::sqrt(3.0) / 2;  // sin, cos 30 deg
  p.grains = {disc(10 - s, 0, 0.5, true), disc(10 + s, 0, 0.5, true), disc(10, c)};
  for (std::size_t k = 0; k < p.grains.size(); ++k) p.grains[k].id = static_cast<long>(k);
  p.contacts = {contact(0, 2, 1, ft_over_mu_fn * 0.5), contact(1, 2, 1, -ft_over_mu_fn * 0.5)};
  return p;
}

TEST(LinearResponse, DiscInAGrooveMatchesTheHandSolution) {
  // Vertical load F: by symmetry w = 0, u = (0, u_y); per contact dn = u_y cos30,
  // t.u = +-u_y/2, so F = -u_y (2 kn cos^2 30 + 2 kt / 4) = -u_y (1.5 kn + 0.5 kt).
  const Packing p = disc_in_groove(0.2);
  const LinearResponse r = linear_response(p, 2, 0.0, -1.0);
  const double uy = -1.0 / (1.5 + 0.5 * 0.75);
  EXPECT_NEAR(r.uy[2], uy, 1e-14);
  EXPECT_NEAR(r.ux[2], 0, 1e-14);
  EXPECT_NEAR(r.urot[2], 0, 1e-14);
  // Base grain 0 receives minus the force change on the disc from contact 0:
  // x: u_y cos30 (kn - kt) / 2, y: F_y / 2.
  EXPECT_NEAR(r.base_fx[0], uy * std::sqrt(3.0) / 2 * 0.25 / 2, 1e-14);
  EXPECT_NEAR(r.base_fx[1], -r.base_fx[0], 1e-14);
  EXPECT_NEAR(r.base_fy[0], -0.5, 1e-14);
  EXPECT_NEAR(r.dfn[0], -uy * std::sqrt(3.0) / 2, 1e-14);
  EXPECT_NEAR(r.dft[0], -0.75 * uy / 2, 1e-14);
}

TEST(LinearResponse, DroppingSlidingContactsLeavesTheNormalSprings) {
  StiffnessOptions drop;
  drop.drop_sliding = true;
  // Disc on a fixed disc, at the threshold: only kn on u_y is left.
  Packing p = testing::disc_on_fixed_disc();
  p.contacts[0].fn = 1;
  p.contacts[0].ft = 0.5;  // mu fn
  Eigen::Matrix3d expected = Eigen::Matrix3d::Zero();
  expected(1, 1) = 1;
  EXPECT_LT((dense(p, drop) - expected).norm(), 1e-15);
  // In the groove with both contacts slipping the disc rolls freely (no
  // static answer); kept as springs (the default) it has u_y = -1 / 1.875.
  EXPECT_THROW(linear_response(disc_in_groove(1.0), 2, 0.0, -1.0, drop), std::runtime_error);
  EXPECT_NEAR(linear_response(disc_in_groove(1.0), 2, 0.0, -1.0).uy[2], -1.0 / 1.875, 1e-14);
}

TEST(LinearResponse, BaseForceChangesSumToTheAppliedForce) {
  LatticePackingOptions o;
  o.columns = 12;
  o.rows = 8;
  const Packing p = triangular_lattice_packing(o);
  const std::size_t loaded = p.grains.size() - 5;  // top row
  const double Fx = 0.5, Fy = -std::sqrt(3.0) / 2;  // theta = 30 deg, F0 = 1
  for (int variant = 0; variant < 4; ++variant) {
    StiffnessOptions so;
    so.prestress = variant >= 1;
    so.tangential_prestress = variant == 2;
    so.drop_sliding = variant == 3;
    const LinearResponse r = linear_response(p, loaded, Fx, Fy, so);
    double sx = 0, sy = 0;
    for (std::size_t g = 0; g < p.grains.size(); ++g) {
      sx += r.base_fx[g];
      sy += r.base_fy[g];
      if (!p.grains[g].fixed) {
        EXPECT_EQ(r.base_fx[g], 0.0);
      }
    }
    EXPECT_NEAR(sx, Fx, 1e-9) << "variant " << variant;
    EXPECT_NEAR(sy, Fy, 1e-9) << "variant " << variant;
    EXPECT_LT(r.uy[loaded], 0);  // pushed into the layer
  }
}

TEST(LinearResponse, RejectsBadLoads) {
  const Packing p = disc_in_groove(0.2);
  EXPECT_THROW(linear_response(p, 0, 0, -1), std::invalid_argument);  // fixed grain
  EXPECT_THROW(linear_response(p, 7, 0, -1), std::invalid_argument);
  EXPECT_THROW(linear_response(p, 2, NAN, -1), std::invalid_argument);
  // One disc on one fixed disc rolls freely: a sideways load has no static answer.
  EXPECT_THROW(linear_response(testing::disc_on_fixed_disc(), 1, 1.0, 0.0), std::runtime_error);
}

}  // namespace
}  // namespace granular::dem
