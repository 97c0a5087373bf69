// The linear law plus rolling resistance after Estrada, Taboada & Radjai
// (PRE 78, 021301, 2008: a rolling threshold mu_r times a length times fn,
// the rolling analogue of Coulomb friction), regularised as a rolling
// spring-dashpot with that cap (the elastic-plastic form of Ai et al.,
// Powder Technol. 206, 269, 2011):
//   M_r = -kr theta_r - gamma_r w_r on j (and -M_r on i), |M_r| <= mu_r R_eff fn,
//   w_r = w_j - w_i, theta_r its accumulation (history, capped like xi),
//   kr = rolling_stiffness kn R_eff^2, gamma_r = 2 zeta_r sqrt(I_eff kr),
//   R_eff = R_i R_j / (R_i + R_j), I_eff = I_i I_j / (I_i + I_j).
// theta_r changes sign under i <-> j.
#pragma once

#include "dem_core/laws/linear_law.hpp"

namespace granular::dem {

class LinearRollingLaw {
public:
  static constexpr int constants = 4;  // sqrt(m_eff), kr, mu_r R_eff, gamma_r
  static constexpr int history = 2;    // xi, theta_r
  static constexpr bool rolling = true;
  static constexpr double history_parity[history] = {1, -1};

  explicit LinearRollingLaw(const ContactLaw& p)
      : linear_(p), kr_over_r2_(p.rolling_stiffness * p.kn), mu_r_(p.rolling_friction), zeta_r_(p.rolling_damping) {}

  void pair_constants(const PairInfo& pair, double* c) const {
    linear_.pair_constants(pair, c);
    const double r_eff = pair.effective_radius();
    c[1] = kr_over_r2_ * r_eff * r_eff;
    c[2] = mu_r_ * r_eff;
    c[3] = 2.0 * zeta_r_ * std::sqrt(c[1] / (pair.inv_Ii + pair.inv_Ij));
  }

  PairForce force(const double* c, const ContactKinematics& k, double dt, double* h) const {
    PairForce f = linear_.force(c, k, dt, h);
    f.mr = capped_spring(c[1], c[3], c[2] * f.fn, k.wr, dt, h[1]);
    return f;
  }

  ContactStiffness stiffness(double delta, double r_eff, double ft) const {
    ContactStiffness s = linear_.stiffness(delta, r_eff, ft);
    s.kr = kr_over_r2_ * r_eff * r_eff;
    return s;
  }

private:
  LinearLaw linear_;
  double kr_over_r2_, mu_r_, zeta_r_;
};

}  // namespace granular::dem
