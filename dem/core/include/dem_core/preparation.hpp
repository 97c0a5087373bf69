// Preparation of a layer on the rough base tilted at alpha: a deposition
// protocol (one class per protocol, dem_core/deposition.hpp) fills the box,
// then a flow rule decides whether the deposited layer is static (and brings
// it to the rest criterion) or flowing.  Exact protocols in dem/README.md.
#pragma once

#include "dem_core/engine.hpp"
#include "dem_core/packing.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <variant>
#include <vector>

namespace granular::dem {

// GG: grain by grain, many grains in flight at separate places.
// GG-strict: one grain at a time, each at rest before the next.
// RL: showers of grains just above the growing surface.
// RL-rain: a dilute steady rain from a height.
enum class Protocol { GG, GG_strict, RL, RL_rain };
Protocol parse_protocol(const std::string& name);  // throws std::invalid_argument naming the choices
std::string protocol_name(Protocol p);
std::vector<std::string> protocol_names();

// fire-quench: FIRE from the deposited state; flowing if it moves flow_distance or
// exhausts its budget.  free-dynamics: the layer evolves under its own damped
// dynamics; static only if it comes to rest by itself within the free time.
enum class FlowRule { fire_quench, free_dynamics };
FlowRule parse_flow_rule(const std::string& name);
std::string flow_rule_name(FlowRule r);

// Diameters uniform in [d_min, d_max]; mass proportional to the area,
// normalised so that the mean mass of the law is 1; inertia m R^2 / 2.
struct SizeLaw {
  double d_min = 0.8, d_max = 1.2;
  double mean_d2() const;             // <d^2> of the law
  double mass(double diameter) const;  // d^2 / <d^2>
  double lightest_mass() const { return mass(d_min); }
  double mean_area() const;  // pi <d^2> / 4
};

// The rough base: one row of fixed grains at n = 0 whose diameters are size
// times draws of the size law, gap apart along t (0: touching), closing the
// periodic width (make_base).
struct BaseOptions {
  double gap = 0, size = 1;
};

// GG: grains enter at random t, spacing apart from every grain still in flight,
// drop_gap above the local surface, with zero velocity; a grain has settled when
// slower than settle_speed (after 0.5 time units in flight) or after settle_time.
struct GrainByGrainOptions {
  double spacing = 2.0, drop_gap = 0.25, settle_speed = 0.3, settle_time = 1.5;
};
// GG-strict: one grain at random t, bottom drop_height above the local surface
// (impact energy m g drop_height), zero velocity; the next one enters when
// every mobile grain is slower than rest_speed (or after max_time, counted).
// A timeout with more than flowing_fraction of the mobile grains faster than
// rest_speed, once L / <d> grains are down: the layer flows; the deposition stops there and the flow rule
// judges the layer deposited so far.  The engine integrates only the active
// grains (Engine::begin_active_set), with the thresholds active_speed and
// active_force; active_speed 0: the whole layer is integrated.  The
// thresholds sit above the ringing the impacts leave in the layer (1e-3 to
// 1e-2 sqrt(g d)), which would otherwise keep it all active, and the force
// one below the weight of the lightest grain, so a falling grain is never quiet.
struct StrictGrainByGrainOptions {
  double drop_height = 0.25, rest_speed = 0.05, max_time = 20, flowing_fraction = 0.5;
  double active_speed = 1e-2, active_force = 0.3;
};
// RL: showers of grains placed at random, without overlap, at volume fraction
// phi, just above the growing surface, released together.
struct ShowerOptions {
  int showers = 4;
  double phi = 0.3;
};
// RL-rain: grains released one by one at random t, height above the highest
// landed grain, at the rate of a rain of volume fraction phi falling at
// sqrt(2 g height).
struct RainOptions {
  double height = 10, phi = 0.05;
};
// free-dynamics: MD with the contact law's damping (no FIRE) for at most time.
// Every window, the window-averaged kinetic energy per grain and the max
// residual force at the window's end are tested: both below rest_energy and
// rest_force -> at rest by itself, then FIRE polishes to the rest criterion.
// Still not at rest after time -> flowing, unless the layer moved less than
// creep_distance along t: then it did not flow, only its vibrations outlasted
// time (at mu = 10 most layers below alpha_c: dem/FINDINGS.md), and FIRE
// polishes it as a static one (0: off, flowing).  The default, 1 <d>, is the
// displacement that means flow for the FIRE polish and the fire-quench rule.
// flow_speed > 0 ends it earlier: flowing once the window-averaged mean
// velocity along t exceeds it (0: off).
struct FreeDynamicsOptions {
  double time = 100, window = 2, rest_energy = 1e-7, rest_force = 1e-2, flow_speed = 0, creep_distance = 1;
};

struct PrepareOptions {
  Protocol protocol = Protocol::GG;
  FlowRule flow_rule = FlowRule::free_dynamics;  // dem/README.md: why
  double alpha_deg = 0;
  int grains = 3600;  // mobile grains
  ContactLaw law;
  double gravity = 1;
  SizeLaw sizes;
  BaseOptions base;
  double width_over_h = 7;  // the width is set from the expected thickness
  double phi_guess = 0.82;  // volume fraction used for that estimate
  std::uint64_t seed = 1;
  double dt_fraction = 1.0 / 50;  // dt = this * contact duration of the lightest pair
  RelaxOptions relax;             // FIRE: the quench, or the polish after free dynamics
  GrainByGrainOptions gg;
  StrictGrainByGrainOptions gg_strict;
  ShowerOptions rl;
  RainOptions rain;
  FreeDynamicsOptions free;
  std::function<void(const std::string&)> progress;  // one-line messages, optional
  // Counted progress, optional: (stage, done, total) with the stages
  // "deposition" (grains deposited of o.grains), "free dynamics" (steps of the
  // longest free evolution) and "relaxation" (FIRE steps of the budget).
  std::function<void(const std::string&, long, long)> counted_progress;
};

// The tunables of the protocols, flow rules and base, for the command line
// (--option, help) and the checks; each one's header key (dem_core/settings.hpp)
// is the option with '-' -> '_'.
struct PreparationParameter {
  std::string option, help;
  std::variant<double*, int*> value;
  bool may_be_zero = false;  // otherwise it must be > 0
};
std::vector<PreparationParameter> preparation_parameters(PrepareOptions& o);

struct Preparation {
  Packing packing;  // meta: every setting (dem_core/settings.hpp), status, h_over_d, residuals, steps
  RelaxStatus status = RelaxStatus::flowing;
  long deposition_steps = 0, free_steps = 0, relaxation_steps = 0;
  double simulated_time = 0, wall_seconds = 0;
  double h = 0;  // mean thickness (surface height above the base centres), <d>
  double max_force = 0, max_torque = 0, kinetic_energy_per_grain = 0;
  double max_overlap = 0;  // largest overlap seen at the checks during deposition, <d>
  int max_in_flight = 0;   // most grains in flight at a release (deposition)
  int release_timeouts = 0;  // GG-strict: grains released before the layer was at rest
  int deposited = 0;         // mobile grains deposited (GG-strict stops early in a flowing layer)
  // GG-strict with the active set: mean numbers of integrated and halo grains per step.
  double mean_active = 0, mean_halo = 0;
  // free-dynamics: time to rest (or the time run), mean displacement along t, <d>;
  // the largest window-averaged mean speed along t and when it was reached
  // (what an early flowing verdict, --free-flow-speed, would be set against).
  double free_time = 0, free_displacement = 0;
  double free_max_speed = 0, free_max_speed_time = 0;
  // What the free evolution decided: "rest" (came to rest by itself), "still"
  // (not at rest, moved less than the creep distance), "flowing".
  std::string free_verdict;
};

Preparation prepare_layer(const PrepareOptions& options);

// The base: one row of fixed grains, centres at n = 0, diameters base.size
// times draws of the size law, surfaces base.gap apart along t; grains are
// drawn until the row spans the periodic width, and the diameters (not the
// gaps) rescaled so that it closes exactly (dem/README.md, Model).
std::vector<Grain> make_base(double width, const SizeLaw& sizes, std::uint64_t seed, const BaseOptions& base = {});

// Mean height of the free surface above the base centres: the top of the
// highest grain in bins of 1 <d> along t, averaged.
double layer_thickness(const Packing& packing);

}  // namespace granular::dem
