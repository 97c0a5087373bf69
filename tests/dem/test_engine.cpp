// Engine tests against closed-form mechanics.
#include "dem_core/contact_forces.hpp"
#include "dem_core/engine.hpp"
#include "dem_core/random.hpp"
#include "dem_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace granular::dem;
using namespace granular::dem::test_support;

namespace {

struct Collision {
  double restitution, duration;
};

// Head-on collision of two equal discs (m = 1, R = 1/2) at relative speed 1.
Collision collide(const ContactLaw& law, double dt) {
  Packing p = empty_box(20, 0, 0, law);
  p.grains = {disc(0, 0.5, 1, 5.0, 3), disc(1, 0.5, 1, 6.05, 3)};
  p.grains[0].vx = 0.5;
  p.grains[1].vx = -0.5;
  Engine e(p, {dt});
  double t_in = -1, t_out = -1;
  for (int s = 0; s < 1000000 && t_out < 0; ++s) {
    e.step();
    const double dx = std::abs(e.x()[e.index_of(1)] - e.x()[e.index_of(0)]);
    if (t_in < 0 && dx < 1.0) t_in = e.time();
    if (t_in >= 0 && dx >= 1.0) t_out = e.time();
  }
  const Packing q = e.packing();
  return {(q.grains[1].vx - q.grains[0].vx) / 1.0, t_out - t_in};
}

}  // namespace

// Linear spring-dashpot, m_eff = 1/2: omega0 = sqrt(2 kn), omega_d = omega0 sqrt(1 - zeta^2).
// Without the no-cohesion clip: e = exp(-pi zeta / sqrt(1 - zeta^2)), overlap lasts pi / omega_d.
// With fn >= 0 (as here) the force vanishes at t* with tan(omega_d t*) = -2 a omega_d / (omega0^2 - 2 a^2),
// a = zeta omega0, before the overlap does (Schwager & Poeschel, PRE 75, 051304, 2007); the grains
// then fly apart at the speed of t*, and the overlap ends at t* + delta(t*)/v(t*).
TEST(Collision, RestitutionAndDurationMatchTheSpringDashpot) {
  ContactLaw law;
  law.kn = 1e4;
  law.mu = 0;
  law.restitution = 0.5;
  const double m_eff = 0.5, w0 = std::sqrt(law.kn / m_eff), zeta = damping_ratio(law.restitution);
  const double wd = w0 * std::sqrt(1 - zeta * zeta), a = zeta * w0;
  EXPECT_NEAR(std::exp(-M_PI * zeta / std::sqrt(1 - zeta * zeta)), 0.5, 1e-14);
  double ts = std::atan2(-2 * a * wd, w0 * w0 - 2 * a * a) / wd;
  if (ts < 0) ts += M_PI / wd;
  const double v0 = 1;  // delta(t) = v0/wd e^{-a t} sin(wd t)
  const double delta_s = v0 / wd * std::exp(-a * ts) * std::sin(wd * ts);
  const double v_s = -v0 * std::exp(-a * ts) * (std::cos(wd * ts) - a / wd * std::sin(wd * ts));
  ASSERT_GT(v_s, 0);
  const double e_expected = v_s / v0, duration_expected = ts + delta_s / v_s;
  const double tc = contact_duration(law, m_eff);
  EXPECT_NEAR(tc, M_PI / wd, 1e-15);
  const Collision c = collide(law, tc / 2000);
  EXPECT_NEAR(c.restitution, e_expected, 2e-3);
  EXPECT_NEAR(c.duration, duration_expected, 2 * tc / 2000 + 1e-4 * tc);
  EXPECT_GT(c.restitution, 0.5);  // the clip raises e above the unclipped formula
}

TEST(Collision, ElasticCollisionLastsHalfAPeriodAndKeepsTheSpeed) {
  ContactLaw law;
  law.kn = 1e4;
  law.mu = 0;
  law.restitution = 1;
  const double tc = contact_duration(law, 0.5);
  EXPECT_NEAR(tc, M_PI / std::sqrt(2e4), 1e-15);
  const Collision c = collide(law, tc / 2000);
  EXPECT_NEAR(c.restitution, 1.0, 1e-6);
  EXPECT_NEAR(c.duration, tc, 2 * tc / 2000);
}

namespace {

// A random, overlapping, undamped frictionless cluster over a fixed base, in gravity (alpha = 0
// so the potential is m g y despite the periodic x).
Packing elastic_cluster() {
  ContactLaw law;
  law.kn = 1e3;
  law.mu = 0;
  law.restitution = 1;
  Packing p = empty_box(12, 1, 0, law);
  for (int k = 0; k < 12; ++k) p.grains.push_back(disc(k, 0.5, 1, 0.5 + k, 0, true));
  Random rng(7);
  int id = 12;
  for (int row = 0; row < 4; ++row)
    for (int k = 0; k < 10; ++k) {
      const double r = rng.uniform(0.4, 0.6);
      Grain g = disc(id++, r, 4 * r * r, 0.6 + 1.1 * k + 0.2 * rng.uniform(), 1.05 + 1.0 * row, false);
      g.vx = rng.uniform(-0.5, 0.5);
      g.vy = rng.uniform(-0.5, 0.5);
      p.grains.push_back(g);
    }
  return p;
}

double total_energy(const Engine& e, const Packing& q) {
  double E = 0;
  for (const Grain& g : q.grains)
    if (!g.fixed) E += 0.5 * g.mass * (g.vx * g.vx + g.vy * g.vy) + 0.5 * g.inertia * g.omega * g.omega + g.mass * q.gravity * g.y;
  for (const Contact& c : q.contacts) E += 0.5 * c.fn * c.fn / q.law.kn;
  (void)e;
  return E;
}

double max_energy_error(double dt, double duration) {
  const Packing p = elastic_cluster();
  Engine e(p, {dt});
  const double E0 = total_energy(e, e.packing());
  double worst = 0;
  const long steps = long(std::lround(duration / dt));
  for (long s = 0; s < steps; ++s) {
    e.step();
    if (s % 5 == 0) worst = std::max(worst, std::abs(total_energy(e, e.packing()) - E0));
  }
  return worst / E0;
}

}  // namespace

// Velocity Verlet is symplectic: the energy error stays bounded and scales as dt^2.
TEST(Conservation, UndampedFrictionlessEnergyErrorIsSmallAndScalesAsDtSquared) {
  ContactLaw law;
  law.kn = 1e3;
  law.restitution = 1;
  const double dt = default_time_step(law, 4 * 0.4 * 0.4);
  const double e1 = max_energy_error(dt, 3.0), e2 = max_energy_error(dt / 2, 3.0);
  std::printf("max relative energy error: %.3g at dt, %.3g at dt/2 (ratio %.2f)\n", e1, e2, e1 / e2);
  EXPECT_LT(e1, 5e-4);  // stated tolerance at the project dt (contact time / 50); measured 1.35e-4
  EXPECT_GT(e1 / e2, 3.0);  // dt^2: ratio 4
  EXPECT_LT(e1 / e2, 5.5);
}

TEST(Conservation, MomentumIsConservedWithoutGravityAndBase) {
  ContactLaw law;  // friction and damping on
  Packing p = empty_box(10, 0, 0, law);
  Random rng(3);
  for (int k = 0; k < 60; ++k) {
    const double r = rng.uniform(0.4, 0.6);
    Grain g = disc(k, r, 4 * r * r, 0.8 * (k % 12) + 0.3, 0.9 * (k / 12), false);
    g.vx = rng.uniform(-1, 1), g.vy = rng.uniform(-1, 1), g.omega = rng.uniform(-2, 2);
    p.grains.push_back(g);
  }
  Engine e(p, {default_time_step(law, 0.64)});
  EXPECT_GT(e.packing().contacts.size(), 10u);
  const auto momentum = [&](const Packing& q) {
    double px = 0, py = 0;
    for (const Grain& g : q.grains) px += g.mass * g.vx, py += g.mass * g.vy;
    return std::pair{px, py};
  };
  const auto [px0, py0] = momentum(p);
  e.run(5000);
  const auto [px, py] = momentum(e.packing());
  EXPECT_NEAR(px, px0, 1e-11);
  EXPECT_NEAR(py, py0, 1e-11);
}

namespace {

// A disc (R = 1/2, m = 1, I = m R^2/2) on a locally flat tilted surface (the top of a fixed disc
// of radius 1000), released at rest.  Returns its acceleration along the slope, from the second
// difference of its positions at T/3, 2T/3, T (after the tangential spring has loaded; positions,
// unlike velocities, hardly feel the spring's undamped oscillation), and the slip speed of the
// contact point (v - omega R) at T.
struct Motion {
  double acceleration, slip_speed;
};
Motion roll_down(double alpha_deg, double mu, double T) {
  ContactLaw law;
  law.kn = 1e4;
  law.mu = mu;
  const double Rb = 1000;
  const double overlap = std::cos(alpha_deg * M_PI / 180) / law.kn;
  Engine e(disc_on_tilted_base(law, alpha_deg, Rb, 0.5, overlap), {default_time_step(law, 1.0)});
  const double acceleration = acceleration_along_t(e, 1, T);
  const Grain g = e.packing().grains[1];
  return {acceleration, g.vx + g.omega * 0.5};
}

}  // namespace

// Coulomb: rolling without slipping needs the friction m g sin(alpha) / 3 (I = m R^2/2), so the
// disc rolls, a = 2/3 g sin(alpha), while tan(alpha) < 3 mu, and slips above, with
// a = g (sin(alpha) - mu cos(alpha)).  mu = 0.2: threshold tan(alpha) = 0.6, alpha = 30.96 deg.
TEST(Friction, DiscRollsBelowAndSlipsAboveTheCoulombThreshold) {
  const double mu = 0.2, T = 1.0;
  for (double alpha : {10.0, 25.0, 29.5}) {
    const Motion m = roll_down(alpha, mu, T);
    const double s = std::sin(alpha * M_PI / 180);
    EXPECT_NEAR(m.acceleration / s, 2.0 / 3.0, 1e-3) << alpha;
    EXPECT_LT(std::abs(m.slip_speed), 1e-3) << alpha;
  }
  for (double alpha : {32.5, 40.0, 60.0}) {
    const Motion m = roll_down(alpha, mu, T);
    const double a = std::sin(alpha * M_PI / 180) - mu * std::cos(alpha * M_PI / 180);
    EXPECT_NEAR(m.acceleration, a, 1e-3 * a) << alpha;
    EXPECT_GT(m.slip_speed, 0.01) << alpha;
  }
}
