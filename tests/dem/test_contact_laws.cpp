// The contact laws against closed forms: rolling resistance on an incline,
// the Hertz collision, tangential damping, energy conservation; their
// records in snapshots and the carrying of their history.
#include "dem_core/contact_forces.hpp"
#include "dem_core/engine.hpp"
#include "dem_core/random.hpp"
#include "dem_core/snapshot.hpp"
#include "dem_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

using namespace granular::dem;
using namespace granular::dem::test_support;

namespace {

ContactLaw rolling_law(double mu_r) {
  ContactLaw law;
  law.kind = LawKind::linear_rolling;
  law.rolling_friction = mu_r;
  return law;
}

// ---------------------------------------------------------------- rolling resistance

// A disc (R = 1/2, m = 1, I = m R^2/2) on top of a fixed disc of radius 1000 (a locally
// flat base) tilted by alpha, its springs preloaded at the static values.  Contact i = base,
// j = disc: n = +y, t = (-1, 0).  Along the slope m x'' = m g sin(alpha) - ft; torque on the
// disc -l ft + M_r, l = R - delta/2.  At rest ft = m g sin(alpha), M_r = l m g sin(alpha),
// and the cap |M_r| <= mu_r R_eff fn, fn = m g cos(alpha), holds while
//   tan(alpha) <= mu_r R_eff / l   (R_eff = R Rb / (R + Rb)).
// Above it M_r stays at the cap and the disc rolls without slipping (x' = -l w):
//   x'' (m + I / l^2) = m g sin(alpha) - mu_r (R_eff / l) m g cos(alpha).
struct Roll {
  double displacement, acceleration, omega;
};
Roll roll_on_incline(double alpha_deg, double mu_r, double T) {
  const ContactLaw law = rolling_law(mu_r);
  const double Rb = 1000, R = 0.5, a = alpha_deg * M_PI / 180;
  const double delta = std::cos(a) / law.kn, l = R - delta / 2, r_eff = R * Rb / (R + Rb);
  Packing p = disc_on_tilted_base(law, alpha_deg, Rb, R, delta);
  Contact c;
  c.i = 0, c.j = 1;
  c.elongation = -std::sin(a) / law.kt();
  c.rolling = -l * std::sin(a) / (law.rolling_stiffness * law.kn * r_eff * r_eff);
  p.contacts = {c};
  Engine e(p, {default_time_step(law, 1.0)});
  const double acceleration = acceleration_along_t(e, 1, T);
  const Grain g = e.packing().grains[1];
  return {g.x - 3 * Rb, acceleration, g.omega};
}

TEST(RollingResistance, DiscStaysBelowAndRollsAboveThePredictedIncline) {
  const double mu_r = 0.1, R = 0.5, Rb = 1000, T = 1.0;
  const double r_eff = R * Rb / (R + Rb);
  for (double ratio : {0.5, 0.97, 1.03, 1.5, 3.0}) {
    // l depends on alpha through delta = cos(alpha) / kn: solve tan(alpha_c) = mu_r R_eff / l.
    double alpha_c = std::atan(mu_r * r_eff / R);
    for (int it = 0; it < 5; ++it) alpha_c = std::atan(mu_r * r_eff / (R - 0.5 * std::cos(alpha_c) / 1e4));
    const double alpha = std::atan(ratio * std::tan(alpha_c));
    const Roll r = roll_on_incline(alpha * 180 / M_PI, mu_r, T);
    if (ratio < 1) {
      EXPECT_LT(std::abs(r.displacement), 1e-6) << ratio;
      EXPECT_LT(std::abs(r.omega), 1e-4) << ratio;
    } else {
      const double l = R - 0.5 * std::cos(alpha) / 1e4;
      const double expected =
          (std::sin(alpha) - mu_r * r_eff / l * std::cos(alpha)) / (1 + 0.5 * R * R / (l * l));
      EXPECT_GT(r.displacement, 0.2 * expected * T * T) << ratio;
      EXPECT_LT(r.omega, 0) << ratio;  // rolls (clockwise) downhill
      if (ratio >= 1.5) {
        EXPECT_NEAR(r.acceleration, expected, 3e-3 * expected) << ratio;
      }
    }
  }
}

// ---------------------------------------------------------------- Hertz-Mindlin

ContactLaw hertz_law(double restitution) {
  ContactLaw law;
  law.kind = LawKind::hertz_mindlin;
  law.kn = 1e4;
  law.mu = 0;
  law.restitution = restitution;
  return law;
}

struct Collision {
  double restitution, duration;
};

// Head-on collision of two equal discs (m = 1, R = 1/2: m_eff = 1/2, R_eff = 1/4) at
// relative speed v0; the overlap's start and end are interpolated within their steps.
Collision collide(const ContactLaw& law, double v0, double dt) {
  Packing p = empty_box(20, 0, 0, law);
  p.grains = {disc(0, 0.5, 1, 5.0, 3), disc(1, 0.5, 1, 6.0 + 0.5 * v0 * dt, 3)};
  p.grains[0].vx = 0.5 * v0;
  p.grains[1].vx = -0.5 * v0;
  Engine e(p, {dt});
  double t_in = -1, t_out = -1, gap_prev = 0.5 * v0 * dt;
  for (int s = 0; s < 10000000 && t_out < 0; ++s) {
    e.step();
    const double gap = std::abs(e.x()[e.index_of(1)] - e.x()[e.index_of(0)]) - 1.0;
    if (t_in < 0 && gap < 0) t_in = e.time() - dt * gap / (gap - gap_prev);
    if (t_in >= 0 && gap >= 0) t_out = e.time() - dt * gap / (gap - gap_prev);
    gap_prev = gap;
  }
  const Packing q = e.packing();
  return {(q.grains[1].vx - q.grains[0].vx) / v0, t_out - t_in};
}

// Undamped Hertz, fn = K delta^1.5 with K = (4/3) E* sqrt(R_eff): energy gives
// delta_max = (5 m_eff v0^2 / (4 K))^(2/5), and
//   t_c = 2 (delta_max / v0) int_0^1 dx / sqrt(1 - x^2.5) = 2 sqrt(pi) G(7/5)/G(9/10) (delta_max / v0)
//       = 2.8683 (m_eff^2 / (R_eff E*^2 v0))^(1/5)   (2 * 1.47164 * (15/16)^(2/5)).
TEST(HertzMindlin, BinaryCollisionTimeMatchesHertzAndConvergesWithDt) {
  const ContactLaw law = hertz_law(1.0);
  const double m_eff = 0.5, r_eff = 0.25, E = 0.75 * law.kn;
  const double c = 2 * std::sqrt(M_PI) * std::tgamma(1.4) / std::tgamma(0.9) * std::pow(15.0 / 16.0, 0.4);
  EXPECT_NEAR(c, 2.8683, 1e-4);
  for (double v0 : {0.1, 1.0}) {
    const double tc = c * std::pow(m_eff * m_eff / (r_eff * E * E * v0), 0.2);
    double previous = 0;
    for (int n : {25, 50, 100}) {
      const Collision k = collide(law, v0, tc / n);
      const double error = std::abs(k.duration - tc) / tc;
      std::printf("v0 %.2f, dt = t_c/%d: duration error %.3g, restitution %.8f\n", v0, n, error, k.restitution);
      EXPECT_NEAR(k.restitution, 1.0, 2e-5);
      if (n == 100) {
        EXPECT_LT(error, 1e-4);  // stated tolerance at t_c / 100
      }
      if (previous > 0) {
        EXPECT_GT(previous / error, 3.0);  // second order: ratio 4
      }
      previous = error;
    }
  }
}

// Tsuji's damping gamma_n ~ sqrt(m_eff K) delta^(1/4) makes the restitution independent of
// the impact speed, and a(e) is calibrated for it to be the given e.
// In the engine the damping sees the half-step velocity (velocity Verlet), an O(dt) error:
// it must shrink with dt.  With dt a fixed fraction of the collision time, collisions at
// two impact speeds are the same discrete motion rescaled (Tsuji's scaling).
TEST(HertzMindlin, RestitutionIsTheGivenOneAtEveryImpactSpeed) {
  for (double e : {0.3, 0.8}) {
    const ContactLaw law = hertz_law(e);
    double at_slow = 0;
    for (double v0 : {0.05, 2.0}) {
      const double tc = hertz_contact_duration(law.kn * std::sqrt(0.25), 0.5, v0);
      const double coarse = collide(law, v0, tc / 200).restitution, fine = collide(law, v0, tc / 800).restitution;
      const double extrapolated = fine + (fine - coarse) / 3;  // Richardson, first order
      std::printf("e %.1f v0 %.2f: restitution %.6f (dt = t_c/200), %.6f (t_c/800), extrapolated %.6f\n", e, v0,
                  coarse, fine, extrapolated);
      EXPECT_NEAR(fine, e, 5e-4) << "e " << e << " v0 " << v0;
      EXPECT_NEAR(extrapolated, e, 3e-5) << "e " << e << " v0 " << v0;
      if (at_slow > 0) {
        EXPECT_NEAR(fine, at_slow, 1e-9) << "e " << e;
      }
      at_slow = fine;
    }
  }
}

// ---------------------------------------------------------------- tangential damping

// A disc (m = 1, R = 1/2) pressed by a constant force F onto a fixed disc below it
// (no gravity).  With n = +y, t = (-1, 0): v_t = -vx - l w = xi', ft = -kt xi - gamma_t xi',
// force -ft along x and torque -l ft on the disc: m vx' = -ft, I w' = -l ft, so
//   xi'' = -(kt xi + gamma_t xi') (1/m + l^2/I):
// a damped oscillator whose amplitude decays as exp(-lambda t), lambda = gamma_t (1/m + l^2/I) / 2,
// gamma_t = 2 zeta_t sqrt(m_eff kt), m_eff = m (fixed partner).  I w - l m vx is conserved;
// started with I w = l m vx, the disc does not drift (roll) away.
TEST(TangentialDamping, TangentialOscillationDecaysAtThePredictedRate) {
  ContactLaw law;
  law.tangential_damping = 0.05;
  const double R = 0.5, m = 1, I = m * R * R / 2, F = 1, delta = F / law.kn, l = R - delta / 2;
  Packing p = empty_box(20, 0, 0, law);
  p.grains = {disc(0, R, m, 10, 0, true), disc(1, R, m, 10, 2 * R - delta)};
  p.grains[1].vx = 1e-3;
  p.grains[1].omega = l * m * p.grains[1].vx / I;
  p.contacts = {Contact{0, 1}};
  const double lambda = 2 * law.tangential_damping * std::sqrt(m * law.kt()) * (1 / m + l * l / I) / 2;
  const double omega = std::sqrt(law.kt() * (1 / m + l * l / I));
  Engine e(p, {2 * M_PI / omega / 400});
  e.set_external_force(1, 0, -F);
  // Peaks of |xi| over 8 periods, then the slope of log|peak| against time.
  std::vector<double> t, logs;
  double a = 0, b = 0;  // two previous samples
  for (int s = 0; s < 8 * 400; ++s) {
    e.step();
    const double xi = std::abs(e.packing().contacts.at(0).elongation);
    if (s > 2 && b > a && b > xi) t.push_back(e.time() - e.dt()), logs.push_back(std::log(b));
    a = b, b = xi;
  }
  ASSERT_GE(t.size(), 12u);
  double st = 0, sl = 0, stt = 0, stl = 0;
  for (std::size_t k = 0; k < t.size(); ++k) st += t[k], sl += logs[k], stt += t[k] * t[k], stl += t[k] * logs[k];
  const double n = double(t.size()), slope = (n * stl - st * sl) / (n * stt - st * st);
  EXPECT_NEAR(-slope, lambda, 0.01 * lambda);
}

// ---------------------------------------------------------------- energy

// Stiffnesses of a contact at its current overlap.
ContactStiffness stiffness_of(const Packing& q, const Contact& c, double& delta) {
  const Grain &a = q.grains[c.i], &b = q.grains[c.j];
  delta = a.radius + b.radius - std::hypot(periodic_dx(b.x - a.x, q.width), b.y - a.y);
  return contact_stiffness(q.law, delta, a.radius * b.radius / (a.radius + b.radius), c.ft);
}

// Kinetic + gravity + contact energy, the contacts' with the stored (static) elongations:
// linear: kn delta^2/2 + kt xi^2/2 (+ kr theta_r^2/2); Hertz: (2/5) K delta^2.5 + kt(delta) xi^2/2.
double total_energy(const Packing& q) {
  double E = 0;
  for (const Grain& g : q.grains)
    if (!g.fixed)
      E += 0.5 * g.mass * (g.vx * g.vx + g.vy * g.vy) + 0.5 * g.inertia * g.omega * g.omega + g.mass * q.gravity * g.y;
  for (const Contact& c : q.contacts) {
    double delta;
    const ContactStiffness s = stiffness_of(q, c, delta);
    const double normal = q.law.kind == LawKind::hertz_mindlin ? 0.4 / 1.5 * s.kn * delta * delta  // (2/5) K delta^2.5
                                                               : 0.5 * s.kn * delta * delta;
    E += normal + 0.5 * s.kt * c.elongation * c.elongation + 0.5 * s.kr * c.rolling * c.rolling;
  }
  return E;
}

// Two discs stacked on a fixed one in gravity (alpha = 0) at their static overlaps, kicked
// in every direction but gently enough that no contact opens, slides or reaches the rolling
// cap; no damping.  Returns the largest energy error over the kick's kinetic energy.
// Mindlin's ft = -kt(delta) xi is not the derivative of a potential: when the overlap
// changes under a loaded tangential spring the forces do the work W = int (1/2) xi^2 dkt
// more than the spring stores (d/dt (KE + kt xi^2 / 2) = xi^2 dkt/dt / 2).  The energy
// minus W is conserved (W = 0 for the linear laws).
double max_energy_error(const ContactLaw& law, double dt_fraction) {
  Packing p = empty_box(20, 1, 0, law);
  p.law.restitution = 1;
  p.law.mu = 10;
  p.law.rolling_friction = 10;
  const auto overlap = [&](double load, double r_eff) {
    return law.kind == LawKind::hertz_mindlin ? std::pow(load / (law.kn * std::sqrt(r_eff)), 2.0 / 3.0)
                                              : load / law.kn;
  };
  const double y1 = 1.0 - overlap(1.8, 0.25), y2 = y1 + 0.95 - overlap(0.8, 0.5 * 0.45 / 0.95);
  p.grains = {disc(0, 0.5, 1, 10, 0, true), disc(1, 0.5, 1, 10, y1), disc(2, 0.45, 0.8, 10, y2)};
  p.contacts = {Contact{0, 1}, Contact{1, 2}};
  const double kick = 0.003;
  p.grains[1].vx = kick, p.grains[1].vy = -kick, p.grains[1].omega = 2 * kick;
  p.grains[2].vx = -kick, p.grains[2].vy = kick, p.grains[2].omega = -3 * kick;
  Engine e(p, {dt_fraction * default_time_step(p.law, 0.8)});
  const double E0 = total_energy(e.packing()), K0 = 0.5 * (3 + 4 * 0.5 * 0.25) * kick * kick + 0.5 * 0.8 * (2 + 9 * 0.5 * 0.45 * 0.45) * kick * kick;
  double worst = 0, W = 0;
  std::vector<double> kt(2), xi(2);
  for (int k = 0; k < 2; ++k) {
    const Packing q = e.packing();
    double delta;
    kt[k] = stiffness_of(q, q.contacts[k], delta).kt, xi[k] = q.contacts[k].elongation;
  }
  const long steps = long(std::lround(2.0 / e.dt()));
  for (long s = 0; s < steps; ++s) {
    e.step();
    const Packing q = e.packing();
    EXPECT_EQ(q.contacts.size(), 2u);
    for (int k = 0; k < 2; ++k) {
      double delta;
      const double kt_now = stiffness_of(q, q.contacts[k], delta).kt, xi_now = q.contacts[k].elongation;
      const double xi_mid = 0.5 * (xi[k] + xi_now);
      W += 0.5 * xi_mid * xi_mid * (kt_now - kt[k]);
      kt[k] = kt_now, xi[k] = xi_now;
    }
    worst = std::max(worst, std::abs(total_energy(q) - W - E0));
  }
  if (law.kind != LawKind::hertz_mindlin) {
    EXPECT_EQ(W, 0);
  }
  return worst / K0;
}

TEST(Conservation, EachLawConservesEnergyWithoutDamping) {
  for (LawKind kind : {LawKind::linear, LawKind::linear_rolling, LawKind::hertz_mindlin}) {
    ContactLaw law;
    law.kind = kind;
    const double e1 = max_energy_error(law, 1.0), e2 = max_energy_error(law, 0.5);
    std::printf("%s: max relative energy error %.3g at dt, %.3g at dt/2 (ratio %.2f)\n", law_name(kind).c_str(), e1,
                e2, e1 / e2);
    EXPECT_LT(e1, 2e-3) << law_name(kind);  // measured 8e-4 (linear) to 9e-4 (linear-rolling)
    EXPECT_GT(e1 / e2, 3.0) << law_name(kind);  // velocity Verlet: dt^2
  }
}

// ---------------------------------------------------------------- records and history

std::string temp_path(const std::string& name) { return ::testing::TempDir() + name; }

// Contact k of b in the orientation (i, j): theta_r and M_r change sign with it.
Contact oriented(const Packing& b, std::int64_t i, std::int64_t j) {
  for (Contact c : b.contacts) {
    if (c.i == i && c.j == j) return c;
    if (c.i == j && c.j == i) {
      std::swap(c.i, c.j);
      c.rolling = -c.rolling, c.mr = -c.mr;
      return c;
    }
  }
  ADD_FAILURE() << "no contact " << i << "-" << j;
  return {};
}

// A small cluster of the rolling law on a fixed row, run until its contacts carry history.
Engine rolling_cluster(double skin) {
  ContactLaw law = rolling_law(0.05);
  law.rolling_damping = 0.1;
  Packing p = empty_box(12, 1, 0, law);
  for (int k = 0; k < 12; ++k) p.grains.push_back(disc(k, 0.5, 1, 0.5 + k, 0, true));
  Random rng(11);
  for (int k = 0; k < 14; ++k) {
    const double r = rng.uniform(0.4, 0.55);
    Grain g = disc(12 + k, r, 4 * r * r, 0.6 + 1.6 * (k % 7), 1.1 + 1.05 * (k / 7));
    g.omega = rng.uniform(-1, 1);
    p.grains.push_back(g);
  }
  EngineOptions o;
  o.dt = default_time_step(law, 0.64);
  o.skin = skin;
  o.renumber_every = 2;
  return Engine(p, o);
}

TEST(RollingResistance, HistoryIsCarriedOverRebuildsAndThroughSnapshots) {
  // Many rebuilds (and renumberings) or almost none: the same motion.
  Engine often = rolling_cluster(0.02), rarely = rolling_cluster(1.0);
  often.run(8000), rarely.run(8000);
  const Packing a = often.packing(), b = rarely.packing();
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  int rolling_history = 0;
  for (const Contact& c : a.contacts) {
    const Contact d = oriented(b, c.i, c.j);
    EXPECT_NEAR(c.rolling, d.rolling, 1e-9);
    EXPECT_NEAR(c.mr, d.mr, 1e-9);
    EXPECT_NEAR(c.ft, d.ft, 1e-9);
    rolling_history += c.rolling != 0;
  }
  std::printf("%zu contacts, %d with rolling history\n", a.contacts.size(), rolling_history);
  EXPECT_GE(rolling_history, 8);
  for (std::size_t g = 0; g < a.grains.size(); ++g) EXPECT_NEAR(a.grains[g].omega, b.grains[g].omega, 1e-8);

  // Snapshot: law, parameters and history back; forces recompute bit-identically.
  const std::string path = temp_path("rolling.snap");
  write_snapshot(path, a);
  const Packing r = read_snapshot(path);
  EXPECT_EQ(r.law.kind, LawKind::linear_rolling);
  EXPECT_EQ(r.law.rolling_friction, 0.05);
  EXPECT_EQ(r.law.rolling_damping, 0.1);
  const ContactForces f = compute_contact_forces(r);
  for (std::size_t k = 0; k < a.contacts.size(); ++k) {
    EXPECT_EQ(r.contacts[k].rolling, a.contacts[k].rolling);
    EXPECT_EQ(f.contacts[k].mr, a.contacts[k].mr);
    EXPECT_EQ(f.contacts[k].ft, a.contacts[k].ft);
  }
  // An engine built from the snapshot starts from the same history (pairs may be
  // listed the other way round: theta_r changes sign with the orientation).  At rest,
  // so that the engine's first force evaluation does not advance the springs.
  Packing still = r;
  for (Grain& g : still.grains) g.vx = g.vy = g.omega = 0;
  Engine resumed(still, {often.dt()});
  const Packing back = resumed.packing();
  for (const Contact& c : a.contacts) EXPECT_EQ(oriented(back, c.i, c.j).rolling, c.rolling);
}

TEST(Snapshot, AFileWithoutContactLawIsTheLinearLaw) {
  Packing p;
  p.width = 4;
  p.law.kn = 123;
  p.law.tangential_damping = 0.3;
  p.grains = {disc(0, 0.5, 1, 1, 0, true), disc(1, 0.5, 1, 1, 0.99)};
  p.contacts = {Contact{0, 1, 1.23, 0.1, -0.001}};
  const std::string path = temp_path("old.snap"), stripped = temp_path("old_stripped.snap");
  write_snapshot(path, p);
  {
    std::ifstream in(path);
    std::ofstream out(stripped);
    std::string line;
    int dropped = 0;
    while (std::getline(in, line))
      if (line.rfind("# contact_law:", 0) == 0 || line.rfind("# tangential_damping:", 0) == 0) ++dropped;
      else out << line << "\n";
    ASSERT_EQ(dropped, 2);
  }
  const Packing q = read_snapshot(stripped);
  EXPECT_EQ(q.law.kind, LawKind::linear);
  EXPECT_EQ(q.law.kn, 123);
  EXPECT_EQ(q.law.tangential_damping, 0);
  EXPECT_EQ(read_snapshot(path).law.tangential_damping, 0.3);
  EXPECT_FALSE(q.meta.has("contact_law"));
}

TEST(Snapshot, UnknownLawOrMissingLawParameterIsRefusedWithTheKey) {
  Packing p;
  p.width = 4;
  p.law = rolling_law(0.2);
  p.grains = {disc(0, 0.5, 1, 1, 0, true)};
  const std::string path = temp_path("law.snap"), bad = temp_path("law_bad.snap");
  write_snapshot(path, p);
  const auto rewrite = [&](const std::string& from, const std::string& to) {
    std::ifstream in(path);
    std::ofstream out(bad);
    std::string line;
    while (std::getline(in, line)) {
      if (line.rfind(from, 0) == 0) line = to;
      if (!line.empty()) out << line << "\n";
    }
  };
  const auto message = [&] {
    try {
      read_snapshot(bad);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  rewrite("# contact_law:", "# contact_law: stokes");
  EXPECT_NE(message().find("unknown contact law 'stokes'"), std::string::npos) << message();
  rewrite("# rolling_friction:", "");
  EXPECT_NE(message().find("rolling_friction"), std::string::npos) << message();
  rewrite("# rolling_stiffness:", "# rolling_stiffness: -1");
  EXPECT_NE(message().find("rolling_stiffness must be > 0"), std::string::npos) << message();
}

}  // namespace
