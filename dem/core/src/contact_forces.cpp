#include "dem_core/contact_forces.hpp"

#include "dem_core/contact_laws.hpp"
#include "dem_core/gravity.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granular::dem {

namespace {

// The engine's arithmetic (Engine::force_loop) on the packing's listed contacts.
template <class Law>
void add_contact_forces(const Law& law, const Packing& p, const ForceEvaluation& how, ContactForces& out) {
  static_assert(Law::history <= 2, "a contact stores at most two history values");
  for (Contact& c : out.contacts) {
    const Grain& a = p.grains[c.i];
    const Grain& b = p.grains[c.j];
    const double dx = periodic_dx(b.x - a.x, p.width), dy = b.y - a.y;
    const double r = std::sqrt(dx * dx + dy * dy);
    const double delta = a.radius + b.radius - r;
    if (!(delta > 0)) {
      c.fn = c.ft = c.elongation = c.mr = c.rolling = 0;
      continue;
    }
    const double nx = dx / r, ny = dy / r;
    const double li = a.radius - 0.5 * delta, lj = b.radius - 0.5 * delta;
    ContactKinematics k{delta, 0, 0, 0};
    if (how.damping) {
      const double rvx = b.vx - a.vx, rvy = b.vy - a.vy;
      k.vn = rvx * nx + rvy * ny;
      k.vt = -rvx * ny + rvy * nx - (li * a.omega + lj * b.omega);
      k.wr = b.omega - a.omega;
    }
    const PairInfo pair{a.radius, b.radius, inverse_mass(a.mass, a.fixed), inverse_mass(b.mass, b.fixed),
                        a.fixed ? 0.0 : 1.0 / a.inertia, b.fixed ? 0.0 : 1.0 / b.inertia};
    double constants[Law::constants];
    law.pair_constants(pair, constants);
    double history[2] = {c.elongation, c.rolling};
    const PairForce f = law.force(constants, k, 0.0, history);
    c.fn = f.fn;
    c.ft = f.ft;
    c.elongation = history[0];
    if constexpr (Law::rolling) {
      c.mr = f.mr;
      c.rolling = history[1];
    }
    const double Fx = f.fn * nx - f.ft * ny, Fy = f.fn * ny + f.ft * nx;  // on j
    out.fx[c.j] += Fx;
    out.fy[c.j] += Fy;
    out.fx[c.i] -= Fx;
    out.fy[c.i] -= Fy;
    out.torque[c.i] -= li * f.ft;
    out.torque[c.j] -= lj * f.ft;
    if constexpr (Law::rolling) {
      out.torque[c.i] -= f.mr;
      out.torque[c.j] += f.mr;
    }
  }
}

}  // namespace

ContactForces compute_contact_forces(const Packing& p, const ForceEvaluation& how) {
  const std::size_t n = p.grains.size();
  ContactForces out;
  out.contacts = p.contacts;
  out.fx.assign(n, 0.0);
  out.fy.assign(n, 0.0);
  out.torque.assign(n, 0.0);
  const Vec2 g = gravity_vector(p.gravity, p.alpha_deg);
  for (std::size_t k = 0; k < n; ++k) {
    const Grain& a = p.grains[k];
    if (a.fixed) continue;
    out.fx[k] = a.mass * g.x;
    out.fy[k] = a.mass * g.y;
  }
  for (const Contact& c : out.contacts)
    if (c.i < 0 || c.j < 0 || std::size_t(c.i) >= n || std::size_t(c.j) >= n || c.i == c.j)
      throw std::invalid_argument("contact (" + std::to_string(c.i) + ", " + std::to_string(c.j) +
                                  ") refers to no grain pair");
  with_law(p.law, [&](const auto& law) { add_contact_forces(law, p, how, out); });
  return out;
}

Residual residual(const Packing& p, const ContactForces& f) {
  Residual r;
  std::size_t mobile = 0;
  double ke = 0;
  for (std::size_t k = 0; k < p.grains.size(); ++k) {
    const Grain& a = p.grains[k];
    if (a.fixed) continue;
    ++mobile;
    r.max_force = std::max(r.max_force, std::hypot(f.fx[k], f.fy[k]));
    r.max_torque = std::max(r.max_torque, std::abs(f.torque[k]));
    ke += 0.5 * a.mass * (a.vx * a.vx + a.vy * a.vy) + 0.5 * a.inertia * a.omega * a.omega;
  }
  r.kinetic_energy_per_grain = mobile ? ke / double(mobile) : 0.0;
  return r;
}

}  // namespace granular::dem
