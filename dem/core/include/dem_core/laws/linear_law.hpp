// Linear spring-dashpot with Coulomb friction (Cundall & Strack 1979):
//   fn = kn delta - gamma_n v_n, clipped at 0 (no cohesion),
//   gamma_n = 2 zeta sqrt(m_eff kn), zeta from the restitution (damping_ratio),
//   m_eff = m_i m_j / (m_i + m_j) (m_i against a fixed grain);
//   ft = -kt xi - gamma_t v_t, gamma_t = 2 zeta_t sqrt(m_eff kt), |ft| <= mu fn
//   (capped_spring; with zeta_t = 0, |xi| <= mu fn / kt).
#pragma once

#include "dem_core/contact_model.hpp"

namespace granular::dem {

class LinearLaw {
public:
  static constexpr int constants = 1;  // sqrt(m_eff)
  static constexpr int history = 1;    // xi
  static constexpr bool rolling = false;
  static constexpr double history_parity[history] = {1};

  explicit LinearLaw(const ContactLaw& p)
      : kn_(p.kn),
        kt_(p.kt()),
        mu_(p.mu),
        normal_damping_(2.0 * damping_ratio(p.restitution) * std::sqrt(p.kn)),
        tangential_damping_(2.0 * p.tangential_damping * std::sqrt(p.kt())) {}

  void pair_constants(const PairInfo& pair, double* c) const { c[0] = pair.sqrt_reduced_mass(); }

  PairForce force(const double* c, const ContactKinematics& k, double dt, double* h) const {
    double fn = kn_ * k.delta - normal_damping_ * c[0] * k.vn;
    if (fn < 0) fn = 0;
    return {fn, capped_spring(kt_, tangential_damping_ * c[0], mu_ * fn, k.vt, dt, h[0]), 0.0};
  }

  ContactStiffness stiffness(double, double, double) const { return {kn_, kt_, 0, 0}; }

private:
  double kn_, kt_, mu_;
  double normal_damping_, tangential_damping_;  // gamma / sqrt(m_eff)
};

}  // namespace granular::dem
