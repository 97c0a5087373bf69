#include "dem_app/options.hpp"

#include "dem_core/snapshot.hpp"

#include <cmath>
#include <iostream>
#include <stdexcept>

namespace granular::dem {

void PrepareArgs::declare(CommandLine& cl, bool with_alpha) {
  cl.option("protocol", "preparation: GG (grain by grain) or RL (rain-like)", protocol);
  if (with_alpha) cl.option("alpha", "tilt of the base, deg", o.alpha_deg);
  cl.option("grains", "number of mobile grains", o.grains);
  cl.option("mu", "Coulomb friction coefficient", o.law.mu);
  cl.option("kn", "normal contact stiffness, <m> g / <d>", o.law.kn);
  cl.option("kt-over-kn", "tangential / normal stiffness", o.law.kt_over_kn);
  cl.option("restitution", "normal restitution (sets the normal damping)", o.law.restitution);
  cl.option("width-over-h", "periodic width over the expected thickness", o.width_over_h);
  cl.option("dt-fraction", "time step / contact duration of the lightest pair", o.dt_fraction);
  cl.option("rest-force", "rest criterion: max net force per grain, <m> g", o.relax.rest.force);
  cl.option("rest-torque", "rest criterion: max net torque per grain, <m> g <d>", o.relax.rest.torque);
  cl.option("rest-energy", "rest criterion: kinetic energy per grain, <m> g <d>", o.relax.rest.kinetic_energy);
  cl.option("budget", "relaxation steps after which a layer not at rest is declared flowing", budget);
  cl.option("seed", "random seed", seed);
}

PrepareOptions PrepareArgs::get() {
  o.protocol = parse_protocol(protocol);
  o.seed = seed;
  o.relax.max_steps = long(budget);
  if (o.grains < 1) throw UsageError("--grains must be >= 1");
  if (!(std::abs(o.alpha_deg) < 90)) throw UsageError("--alpha must be in (-90, 90) deg");
  if (!(o.law.kn > 0)) throw UsageError("--kn must be > 0");
  if (!(o.law.kt_over_kn >= 0)) throw UsageError("--kt-over-kn must be >= 0");
  if (!(o.law.mu >= 0)) throw UsageError("--mu must be >= 0");
  if (!(o.law.restitution > 0 && o.law.restitution <= 1)) throw UsageError("--restitution must be in (0, 1]");
  if (!(o.width_over_h > 0)) throw UsageError("--width-over-h must be > 0");
  if (!(o.dt_fraction > 0 && o.dt_fraction <= 0.2)) throw UsageError("--dt-fraction must be in (0, 0.2]");
  if (!(o.relax.rest.force > 0 && o.relax.rest.torque > 0 && o.relax.rest.kinetic_energy > 0))
    throw UsageError("rest thresholds must be > 0");
  return o;
}

void ResponseArgs::declare(CommandLine& cl) {
  cl.option("theta", "overload angles from the inward normal, deg, positive downhill", s.theta_deg);
  cl.option("method", "md (relax to the new equilibrium) or linear (stiffness matrix)", method);
  cl.option("positions", "load positions per packing (spaced by >= h)", s.positions);
  cl.option("F0", "overload, <m> g", s.response.F0);
  cl.option("response-tolerance", "rest criterion (force, torque) of the response relaxations",
            s.response.relax.rest.force);
  cl.option("w", "Gaussian coarse-graining width (standard deviation), <d>", s.w_over_d);
  cl.flag("prestress", "linear method: include the geometric stiffness of the contact forces", s.response.prestress);
}

ResponseSetup ResponseArgs::get() {
  s.response.method = parse_method(method);
  for (double t : s.theta_deg)
    if (!(std::abs(t) < 90)) throw UsageError("--theta " + format_double(t) + " is out of (-90, 90) deg");
  if (s.positions < 1) throw UsageError("--positions must be >= 1");
  if (!(s.response.F0 > 0)) throw UsageError("--F0 must be > 0");
  if (!(s.w_over_d > 0)) throw UsageError("--w must be > 0");
  if (!(s.response.relax.rest.force > 0)) throw UsageError("--response-tolerance must be > 0");
  s.response.relax.rest.torque = s.response.relax.rest.force;
  return s;
}

Packing read_static_snapshot(const std::string& path) {
  Packing p = read_snapshot(path);
  const std::string status = p.meta.get_or("status", "static");
  if (status != "static")
    throw std::runtime_error(path + ": not a static layer (status: " + status + ")");
  return p;
}

void log_line(const std::string& line) { std::cerr << line << std::endl; }

}  // namespace granular::dem
