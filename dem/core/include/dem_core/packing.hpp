// A packing as the analyses see it: grains, contacts and the model parameters
// that produced them.  It is what a snapshot file holds (dem/README.md
// "Files") and what the engine exports once it has reached static
// equilibrium.  Conventions (also in dem/README.md):
//  - frame (t, n) = (x, y): x along the base downhill, y normal to it, up;
//    positions x wrapped into [0, width).
//  - rotations and torques counter-clockwise from +t to +n are positive.
//  - a contact's normal points from grain i to grain j (minimum image);
//    the tangent is the normal turned by +90 deg.
//  - lever arms to the contact point: l_i = R_i - delta/2, l_i + l_j = r_ij.
#pragma once

#include "dem_core/contact_law.hpp"
#include "granular_io/profile.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace granular::dem {

struct Grain {
  std::int64_t id = 0;
  double radius = 0.5, mass = 1.0, inertia = 0.125;  // inertia = m R^2 / 2
  double x = 0, y = 0, rotation = 0;
  double vx = 0, vy = 0, omega = 0;
  bool fixed = false;  // base grain
};

struct Contact {
  std::int64_t i = 0, j = 0;  // indices into Packing::grains (not ids)
  double fn = 0;              // normal force, >= 0 (repulsive)
  double ft = 0;              // tangential force on j along the tangent
  double elongation = 0;      // tangential spring elongation xi
  // Rolling resistance (linear-rolling law): torque on j (-mr on i) and
  // the rolling spring's angular elongation theta_r (changes sign under i <-> j).
  double mr = 0, rolling = 0;
};

struct Packing {
  ContactLaw law;
  double gravity = 1.0;    // g in <m>, <d> units
  double alpha_deg = 0.0;  // tilt of the base
  double width = 0.0;      // periodic width along t, in <d>
  std::vector<Grain> grains;
  std::vector<Contact> contacts;
  Header meta;  // seed, command, protocol, status ... kept verbatim
};

}  // namespace granular::dem
