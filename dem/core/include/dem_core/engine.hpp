// The DEM engine: velocity-Verlet integration of discs with the packing's
// contact law (dem_core/laws/), gravity tilted by alpha, periodic along t.
// State in contiguous arrays per quantity; Verlet list with skin rebuilt when
// a grain has moved half the skin; contact history (tangential elongation,
// and the rolling one for rolling resistance) stored with the list's pairs
// and carried over at rebuilds; grains renumbered by cell (space-filling
// order) every few rebuilds.  Each contact is computed once per step, in a
// loop compiled once per law (the law is chosen once per step, outside it).
#pragma once

#include "dem_core/contact_laws.hpp"
#include "dem_core/gravity.hpp"
#include "dem_core/neighbor_list.hpp"
#include "dem_core/packing.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <variant>
#include <vector>

namespace granular::dem {

// Duration of a binary collision with reduced mass m_eff.  Linear laws:
// pi / (omega0 sqrt(1 - zeta^2)), omega0 = sqrt(kn / m_eff).  Hertz-Mindlin:
// the undamped collision at impact speed 1 (sqrt(g <d>)) of two equal discs
// of the project's density (R_eff = sqrt(2 m_eff) / 4).
double contact_duration(const ContactLaw& law, double m_eff);
// The project's time step: contact duration of the lightest pair (two grains
// of the lightest mass) times fraction (1/50 by default).
double default_time_step(const ContactLaw& law, double lightest_mass, double fraction = 1.0 / 50);

struct EngineOptions {
  double dt = 0;            // required, > 0
  double skin = 0.2;        // Verlet skin, <d>
  int renumber_every = 16;  // rebuilds between renumberings
};

// Static-equilibrium criterion (dem/README.md "Rest criterion"), thresholds in <m> g, <m> g <d>.
struct RestCriterion {
  double force = 1e-4, torque = 1e-4, kinetic_energy = 1e-10;
};

// Thresholds of the active set (dem/README.md "Active set"): a grain is quiet
// when its speed |v| and R |w| are below speed (sqrt(g d)) and its net force
// |F| and torque |T| / <d> below force (<m> g).  Both required, > 0 (the
// GG-strict defaults and why: StrictGrainByGrainOptions).
struct ActiveSetOptions {
  double speed = 0, force = 0;
};

// Integrated and watched grain-steps since the active set was switched on.
struct ActiveSetStats {
  long steps = 0;
  double active_grain_steps = 0, halo_grain_steps = 0;
};

struct RelaxOptions {
  RestCriterion rest;
  long max_steps = 400000;      // budget; not at rest by then -> flowing
  int check_every = 25;         // steps between residual evaluations
  double flow_distance = 1.0;   // mean displacement along t (in <d>) that means flow
  double dt_max_factor = 4.0;   // FIRE's largest step, in units of the MD step
  std::function<void(long, double)> progress;  // (steps, max residual force), optional
};

enum class RelaxStatus { at_rest, flowing };

struct RelaxResult {
  RelaxStatus status = RelaxStatus::flowing;
  long steps = 0;
  double max_force = 0, max_torque = 0, kinetic_energy_per_grain = 0;
};

struct StaticResidual {
  double max_force = 0, max_torque = 0;
};

class Engine {
public:
  Engine(const Packing& packing, const EngineOptions& options);

  // One velocity-Verlet step of dt.
  void step();
  void run(long steps);
  // FIRE minimisation (velocities mixed toward the force, zeroed on uphill
  // moves, adaptive step up to dt_max_factor dt) until the rest criterion
  // holds for the undamped contact law, or the budget is spent, or the layer
  // moves by flow_distance along t (flowing).  Restores dt afterwards.
  RelaxResult relax(const RelaxOptions& options);

  // Active set: from here on step() integrates only the active grains (the
  // grains not quiet, and those in contact with one) and computes the forces
  // of those and of their frozen Verlet neighbours (the halo).  A frozen grain
  // keeps its position, has zero velocity, and its force is constant, since
  // nothing around it moves; a halo grain whose force leaves the threshold,
  // or that touches a grain that is not quiet, becomes active; an active grain
  // that is quiet, as are all its active contacts, is frozen (velocity set to
  // zero).  New grains are active.  end_active_set() returns to the
  // all-grain integration, whose state (forces included) is then exact.
  void begin_active_set(const ActiveSetOptions& options);
  void end_active_set();
  bool active_set_on() const { return !activity_.empty(); }
  // Internal indices of the integrated grains (active set on).
  const std::vector<std::int32_t>& active_grains() const { return active_; }
  bool is_active(std::int64_t id) const;
  const ActiveSetStats& active_set_stats() const { return active_stats_; }

  // Appends a grain (deposition); id must be new.
  void add_grain(const Grain& grain);
  // Constant external force on a grain (the overload), by id.
  void set_external_force(std::int64_t id, double fx, double fy);
  void zero_velocities();

  double time() const { return time_; }
  double dt() const { return dt_; }
  long steps() const { return steps_; }
  std::size_t size() const { return x_.size(); }
  std::size_t mobile_count() const { return mobile_; }
  double kinetic_energy_per_grain() const;
  // Max |force|, |torque| over mobile grains with the undamped law at the
  // current state (velocities ignored, history untouched).
  StaticResidual static_residual();

  // Current state, grains sorted by id, contacts with the undamped forces.
  Packing packing() const;

  // Read access for preparation and response (by internal index).
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }
  const std::vector<double>& vx() const { return vx_; }
  const std::vector<double>& vy() const { return vy_; }
  const std::vector<double>& radius() const { return r_; }
  const std::vector<std::int64_t>& ids() const { return id_; }
  // Internal index of a grain id (changes at renumberings).
  std::int32_t index_of(std::int64_t id) const;

private:
  Packing model_;  // parameters and meta (grains/contacts emptied)
  std::variant<LinearLaw, LinearRollingLaw, HertzMindlinLaw> law_;
  int law_constants_, law_history_;  // per-pair strides of the law
  Vec2 g_;
  double width_, dt_, skin_, max_radius_ = 0;
  int renumber_every_;
  double time_ = 0, mean_disp_t_ = 0;
  long steps_ = 0, rebuilds_ = 0;
  std::size_t mobile_ = 0;

  std::vector<std::int64_t> id_;
  std::vector<double> x_, y_, rot_, vx_, vy_, w_, fx_, fy_, tq_;
  std::vector<double> r_, m_, invm_, inertia_, invI_, gfx_, gfy_;
  std::vector<double> xref_, yref_;
  std::vector<std::int32_t> index_of_id_;  // id -> index (ids are dense 0..n-1 after import)
  struct External {
    std::int64_t id;
    double fx, fy;
  };
  std::vector<External> external_;

  NeighborList cells_;
  PairList pairs_;
  std::vector<double> history_;    // law_history_ values per pair of pairs_ (xi first)
  std::vector<double> constants_;  // law_constants_ values per pair
  bool need_rebuild_ = true;
  std::vector<double> sfx_, sfy_, stq_;  // scratch for static_residual

  // Active set (active_set.cpp).  activity_ per grain: frozen, halo, active.
  enum Activity : char { frozen = 0, halo = 1, active = 2 };
  ActiveSetOptions active_options_;
  std::vector<char> activity_, quiet_, blocked_, to_wake_;
  std::vector<std::int32_t> active_, halo_;
  std::vector<std::int32_t> set_pairs_;             // pairs with a grain active or halo
  std::vector<std::int32_t> owner_;                 // grain i of each pair of pairs_
  std::vector<std::int32_t> as_j_start_, as_j_;     // pairs of each grain as j (CSR)
  ActiveSetStats active_stats_;
  void step_active();
  void reindex_active_set();
  void collect_active_set();
  void update_activity();
  bool quiet(std::size_t i) const;
  template <class Law>
  void active_force_loop(const Law& law);

  void rebuild();
  void renumber();
  template <bool Static>
  void compute_forces(double* fx, double* fy, double* tq);
  template <class Law, bool Static>
  void force_loop(const Law& law, double* fx, double* fy, double* tq);
  void apply_body_forces(double* fx, double* fy, double* tq) const;
  void half_kick(double h);
  void drift(double h);
};

}  // namespace granular::dem
