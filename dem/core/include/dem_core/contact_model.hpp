// What every contact law shares, used by the engine's force loop and by
// compute_contact_forces() alike, so that both give bit-identical forces.
//
// Pair (i, j), normal n from i to j, tangent t = n turned by +90 deg.
//  - elongation xi: the accumulated tangential displacement of j's contact
//    point relative to i's, along the current tangent (a scalar in 2D, so it
//    is rigidly carried along as the contact rotates).  ft is the tangential
//    force on j along t.
//  - lever arms l_i = R_i - delta/2, l_j = R_j - delta/2: the tangential
//    velocity of the contact point of j relative to i is
//    v_t = (v_j - v_i).t - (l_i w_i + l_j w_j); torques: -l_i ft on i, -l_j ft on j.
//  - rolling: w_r = w_j - w_i, theta_r its accumulation; a rolling torque M_r
//    acts on j and -M_r on i.
// A law is a class (dem_core/laws/) with
//   static constexpr int constants, history;   per-pair numbers
//   static constexpr bool rolling;             whether it makes a rolling torque
//   static constexpr double history_parity[];  sign of each history value under i <-> j
//   void pair_constants(const PairInfo&, double* c) const;   at neighbour-list builds
//   PairForce force(const double* c, const ContactKinematics&, double dt, double* history) const;
//   ContactStiffness stiffness(double delta, double r_eff, double ft) const;
// and dem_core/contact_laws.hpp picks the class from ContactLaw::kind.
#pragma once

#include "dem_core/contact_law.hpp"

#include <cmath>

namespace granular::dem {

// Damping ratio zeta for a restitution coefficient e of the linear spring-dashpot.
inline double damping_ratio(double restitution) {
  if (restitution >= 1.0) return 0.0;
  const double l = std::log(restitution);
  return -l / std::sqrt(M_PI * M_PI + l * l);
}

// Constant properties of a pair (inverse masses and inertias 0 for a fixed grain).
struct PairInfo {
  double ri, rj, inv_mi, inv_mj, inv_Ii, inv_Ij;
  double sqrt_reduced_mass() const { return 1.0 / std::sqrt(inv_mi + inv_mj); }
  double effective_radius() const { return ri * rj / (ri + rj); }
};

// delta > 0 the overlap; vn, vt, wr the normal, tangential and rolling
// relative velocities (zero for a static evaluation).
struct ContactKinematics {
  double delta, vn, vt, wr;
};

struct PairForce {
  double fn, ft, mr;  // mr: rolling torque on j (0 without rolling resistance)
};

// A spring k with a dashpot gamma on one relative motion (rate), its
// elongation x advanced by rate dt, under the Coulomb-like limit |f| <= limit.
// Without dashpot the elongation is capped at limit / k.  With it the total
// is capped and the spring reset so that spring + dashpot = the limit (as
// LAMMPS's history models do).  Returns the force -k x - gamma rate.
inline double capped_spring(double k, double gamma, double limit, double rate, double dt, double& x) {
  x += rate * dt;
  if (gamma == 0) {
    const double cap = limit / k;
    if (x > cap) x = cap;
    else if (x < -cap) x = -cap;
    return -k * x;
  }
  double f = -k * x - gamma * rate;
  if (std::abs(f) > limit) {
    f = std::copysign(limit, f);
    x = -(f + gamma * rate) / k;
  }
  return f;
}

}  // namespace granular::dem
