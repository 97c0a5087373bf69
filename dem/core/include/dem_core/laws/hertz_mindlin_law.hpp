// Hertz-Mindlin with Tsuji's damping (Tsuji, Tanaka & Ishida, Powder
// Technol. 71, 239, 1992), in LAMMPS's gran/hertz/history form:
//   fn = K delta^1.5 - gamma_n v_n, clipped at 0, K = kn sqrt(R_eff)
//     (kn = (4/3) E*: fn = (4/3) E* sqrt(R_eff) delta^1.5);
//   gamma_n = a(e) sqrt(m_eff K) delta^(1/4): with it the restitution of a
//     binary collision is the same at every impact speed, and a(e) is
//     computed so that it equals e exactly (tsuji_damping);
//   Mindlin: kt(delta) = kt_over_kn kn(delta), kn(delta) = dfn/ddelta =
//     1.5 K sqrt(delta) (kt_over_kn = 2 (1 - nu) / (2 - nu) for one material);
//   ft = -kt(delta) xi - gamma_t v_t, gamma_t = 2 zeta_t sqrt(m_eff kt(delta)),
//     |ft| <= mu fn (capped_spring).
#pragma once

#include "dem_core/contact_model.hpp"

namespace granular::dem {

// a(e) of gamma_n = a sqrt(m_eff K) delta^(1/4); 0 for e = 1.
double tsuji_damping(double restitution);
// Duration of an undamped Hertz collision fn = K delta^1.5 at impact speed v:
// 2 (delta_max / v) int_0^1 dx / sqrt(1 - x^2.5), delta_max = (5 m_eff v^2 / (4 K))^(2/5).
double hertz_contact_duration(double K, double m_eff, double v);

class HertzMindlinLaw {
public:
  static constexpr int constants = 2;  // K, sqrt(m_eff K)
  static constexpr int history = 1;    // xi
  static constexpr bool rolling = false;
  static constexpr double history_parity[history] = {1};

  explicit HertzMindlinLaw(const ContactLaw& p)
      : kn_(p.kn),
        kt_over_kn_(p.kt_over_kn),
        mu_(p.mu),
        normal_damping_(tsuji_damping(p.restitution)),
        tangential_damping_(2.0 * p.tangential_damping * std::sqrt(1.5 * p.kt_over_kn)) {}

  void pair_constants(const PairInfo& pair, double* c) const {
    c[0] = kn_ * std::sqrt(pair.effective_radius());
    c[1] = std::sqrt(c[0]) * pair.sqrt_reduced_mass();
  }

  PairForce force(const double* c, const ContactKinematics& k, double dt, double* h) const {
    const double root = std::sqrt(k.delta), quarter = std::sqrt(root);
    double fn = c[0] * k.delta * root - normal_damping_ * c[1] * quarter * k.vn;
    if (fn < 0) fn = 0;
    const double kt = 1.5 * kt_over_kn_ * c[0] * root;
    return {fn, capped_spring(kt, tangential_damping_ * c[1] * quarter, mu_ * fn, k.vt, dt, h[0]), 0.0};
  }

  // ft = -kt(delta) xi with kt ~ sqrt(delta): dft/ddelta = ft / (2 delta) at fixed xi.
  ContactStiffness stiffness(double delta, double r_eff, double ft) const {
    const double kn = 1.5 * kn_ * std::sqrt(r_eff * delta);
    return {kn, kt_over_kn_ * kn, 0, ft / (2 * delta)};
  }

private:
  double kn_, kt_over_kn_, mu_;
  double normal_damping_, tangential_damping_;  // gamma / (sqrt(m_eff K) delta^(1/4))
};

}  // namespace granular::dem
