// Forces of a Packing recomputed from its state with exactly the engine's
// arithmetic for the packing's contact law (dem_core/laws/): for checking
// equilibrium and for the prestress of the stiffness matrix.
#pragma once

#include "dem_core/packing.hpp"

#include <cmath>
#include <vector>

namespace granular::dem {

struct ContactForces {
  std::vector<Contact> contacts;  // same pairs as the packing; fn, ft (mr), capped history recomputed
  // Per grain (index into grains): net force and torque = contacts + gravity
  // (+ nothing on fixed grains' gravity: fixed grains feel only contacts).
  std::vector<double> fx, fy, torque;
};

struct ForceEvaluation {
  // false: the static (undamped) law, velocities ignored: for the linear
  // law fn = kn delta, ft = -kt xi with the cap; what static equilibrium is
  // judged on.  true: the dynamic law with the damping of the grains' velocities.
  bool damping = false;
};

// Contacts are those listed in packing.contacts (a pair no longer
// overlapping gets fn = ft = 0 and elongation 0).  Throws std::invalid_argument
// on an index out of range.
ContactForces compute_contact_forces(const Packing& packing, const ForceEvaluation& how = {});

// Largest |net force| and |net torque| over mobile grains, from compute_contact_forces.
struct Residual {
  double max_force = 0, max_torque = 0;
  double kinetic_energy_per_grain = 0;  // translational + rotational, mobile grains
};
Residual residual(const Packing& packing, const ContactForces& forces);

// Minimum-image separation x_j - x_i along the periodic t axis.
inline double periodic_dx(double dx, double width) { return dx - width * std::nearbyint(dx / width); }

}  // namespace granular::dem
