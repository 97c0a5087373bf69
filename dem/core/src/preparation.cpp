#include "dem_core/preparation.hpp"

#include "dem_core/deposition.hpp"
#include "dem_core/random.hpp"
#include "dem_core/settings.hpp"
#include "granular_io/profile.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace granular::dem {

namespace {

const std::pair<Protocol, const char*> protocol_table[] = {
    {Protocol::GG, "GG"}, {Protocol::GG_strict, "GG-strict"}, {Protocol::RL, "RL"}, {Protocol::RL_rain, "RL-rain"}};
const std::pair<FlowRule, const char*> flow_rule_table[] = {{FlowRule::fire_quench, "fire-quench"},
                                                            {FlowRule::free_dynamics, "free-dynamics"}};

template <class Table>
std::string choices(const Table& table) {
  std::string s;
  for (const auto& [value, name] : table) s += (s.empty() ? "" : ", ") + std::string(name);
  return s;
}

// The value of an option's name, refused with the choices when unknown.
template <class Table>
auto value_named(const Table& table, const std::string& name, const char* what) {
  for (const auto& [value, n] : table)
    if (name == n) return value;
  throw std::invalid_argument("unknown " + std::string(what) + " '" + name + "' (" + choices(table) + ")");
}

template <class Table, class Value>
std::string name_of(const Table& table, Value v, const char* what) {
  for (const auto& [value, n] : table)
    if (v == value) return n;
  throw std::logic_error("unnamed " + std::string(what));
}

}  // namespace

Protocol parse_protocol(const std::string& name) { return value_named(protocol_table, name, "protocol"); }

std::string protocol_name(Protocol p) { return name_of(protocol_table, p, "protocol"); }

std::vector<std::string> protocol_names() {
  std::vector<std::string> names;
  for (const auto& entry : protocol_table) names.push_back(entry.second);
  return names;
}

FlowRule parse_flow_rule(const std::string& name) { return value_named(flow_rule_table, name, "flow rule"); }

std::string flow_rule_name(FlowRule r) { return name_of(flow_rule_table, r, "flow rule"); }

double SizeLaw::mean_d2() const {
  if (d_max == d_min) return d_min * d_min;
  return (d_max * d_max * d_max - d_min * d_min * d_min) / (3 * (d_max - d_min));
}
double SizeLaw::mass(double diameter) const { return diameter * diameter / mean_d2(); }
double SizeLaw::mean_area() const { return M_PI * mean_d2() / 4; }

std::vector<PreparationParameter> preparation_parameters(PrepareOptions& o) {
  return {
      {"gg-spacing", "GG: least distance along t between grains in flight, <d>", &o.gg.spacing},
      {"gg-drop-gap", "GG: release height of a grain's bottom above the local surface, <d>", &o.gg.drop_gap, true},
      {"gg-settle-speed", "GG: a grain slower than this has settled, sqrt(g d)", &o.gg.settle_speed},
      {"gg-settle-time", "GG: a grain has settled after this long in flight, sqrt(d/g)", &o.gg.settle_time},
      {"strict-drop-height", "GG-strict: release height of a grain's bottom above the local surface, <d>",
       &o.gg_strict.drop_height, true},
      {"strict-rest-speed", "GG-strict: the next grain enters when all are slower than this, sqrt(g d)",
       &o.gg_strict.rest_speed},
      {"strict-max-time", "GG-strict: ... or after this long, sqrt(d/g)", &o.gg_strict.max_time},
      {"strict-flowing-fraction",
       "GG-strict: a timeout with more than this fraction of the grains moving stops the deposition (the layer flows)",
       &o.gg_strict.flowing_fraction},
      {"strict-active-speed",
       "GG-strict: only grains faster than this (|v|, R|w|), or above --strict-active-force, and their contacts "
       "are integrated, sqrt(g d) (0: the whole layer)",
       &o.gg_strict.active_speed, true},
      {"strict-active-force", "GG-strict: ... or with a net force |F| or torque |T|/<d> above this, <m> g",
       &o.gg_strict.active_force},
      {"rl-showers", "RL: number of showers", &o.rl.showers},
      {"rl-phi", "RL: volume fraction of a shower", &o.rl.phi},
      {"rain-height", "RL-rain: release height above the highest landed grain, <d>", &o.rain.height},
      {"rain-phi", "RL-rain: volume fraction of the falling rain", &o.rain.phi},
      {"flow-distance", "fire-quench (and the FIRE polish): mean displacement along t that means flow, <d>",
       &o.relax.flow_distance},
      {"free-time", "free-dynamics: longest free evolution, sqrt(d/g)", &o.free.time},
      {"free-window", "free-dynamics: averaging window, sqrt(d/g)", &o.free.window},
      {"free-rest-energy", "free-dynamics: rest if the window-averaged kinetic energy per grain is below, <m> g <d>",
       &o.free.rest_energy},
      {"free-rest-force", "free-dynamics: ... and the max residual force is below, <m> g", &o.free.rest_force},
      {"free-flow-speed",
       "free-dynamics: flowing as soon as the window-averaged mean velocity along t exceeds this, sqrt(g d) (0: off)",
       &o.free.flow_speed, true},
      {"free-creep-distance",
       "free-dynamics: not at rest after --free-time but moved less than this along t: static, polished by FIRE, "
       "<d> (0: flowing)",
       &o.free.creep_distance, true},
      {"base-gap", "base: gap between neighbouring base grains along t, <d> (0: touching)", &o.base.gap, true},
      {"base-size", "base: diameter of the base grains / that of the size law", &o.base.size},
  };
}

std::vector<Grain> make_base(double width, const SizeLaw& sizes, std::uint64_t seed, const BaseOptions& base) {
  Random rng(derive_seed(seed, 0));
  std::vector<double> d;
  double total = 0;  // length of the row: diameters plus one gap per grain
  while (total < width) {
    d.push_back(base.size * rng.uniform(sizes.d_min, sizes.d_max));
    total += d.back() + base.gap;
  }
  // Drop the last grain if that brings the length closer to the width.
  if (d.size() > 3 && std::abs(total - d.back() - base.gap - width) < std::abs(total - width)) {
    total -= d.back() + base.gap;
    d.pop_back();
  }
  const double gaps = double(d.size()) * base.gap;
  const double scale = (width - gaps) / (total - gaps);  // on the diameters only: the gaps stay as asked
  std::vector<Grain> base_row;
  double x = 0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    const double dk = d[k] * scale;
    base_row.push_back(deposition::make_grain(std::int64_t(k), dk, sizes, x + dk / 2, 0.0, true));
    x += dk + base.gap;
  }
  return base_row;
}

double layer_thickness(const Packing& p) {
  std::vector<double> x, y, r;
  for (const Grain& g : p.grains) x.push_back(g.x), y.push_back(g.y), r.push_back(g.radius);
  const deposition::SurfaceProfile surface(x, y, r, p.width, 1.0);
  const auto& top = surface.tops();
  double sum = 0;
  for (double t : top) sum += t;
  return sum / double(top.size());
}

namespace {

// The free evolution of the flow rule free-dynamics.
struct FreeEvolution {
  bool at_rest = false;
  long steps = 0;
  double time = 0, displacement = 0;
  double max_speed = 0, max_speed_time = 0;  // window-averaged |<v_t>|
};

FreeEvolution evolve_freely(Engine& e, const FreeDynamicsOptions& f, const PrepareOptions& o) {
  const auto& progress = o.progress;
  FreeEvolution out;
  const long sample = 10;
  const long window = std::max(sample, long(std::lround(f.window / e.dt() / sample)) * sample);
  const double t0 = e.time();
  const long s0 = e.steps();
  const double mobile = double(std::max<std::size_t>(1, e.mobile_count()));
  while (e.time() - t0 < f.time) {
    double ke = 0, v = 0;
    for (long k = 0; k < window; k += sample) {
      e.run(sample);
      double sum_vx = 0;  // fixed grains have zero velocity
      for (double vx : e.vx()) sum_vx += vx;
      const double vt = sum_vx / mobile;
      out.displacement += vt * double(sample) * e.dt();
      v += vt;
      ke += e.kinetic_energy_per_grain();
    }
    const double samples = double(window / sample);
    ke /= samples, v /= samples;
    if (std::abs(v) > out.max_speed) out.max_speed = std::abs(v), out.max_speed_time = e.time() - t0;
    const StaticResidual r = e.static_residual();
    if (o.counted_progress) o.counted_progress("free dynamics", e.steps() - s0, std::lround(f.time / e.dt()));
    if (progress) {
      std::ostringstream msg;
      msg << "free dynamics: t = " << e.time() - t0 << ", <v_t> = " << v << ", <E_k> = " << ke
          << ", max residual force " << r.max_force << ", displacement " << out.displacement;
      progress(msg.str());
    }
    if (ke < f.rest_energy && r.max_force < f.rest_force) {
      out.at_rest = true;
      break;
    }
    if (f.flow_speed > 0 && std::abs(v) > f.flow_speed) break;
  }
  out.time = e.time() - t0;
  out.steps = e.steps() - s0;
  return out;
}

}  // namespace

Preparation prepare_layer(const PrepareOptions& o) {
  if (o.grains < 1) throw std::invalid_argument("need at least one grain");
  if (!(std::abs(o.alpha_deg) < 90)) throw std::invalid_argument("alpha must be in (-90, 90) deg");
  if (!(o.law.kn > 0) || !(o.law.kt_over_kn >= 0) || !(o.law.mu >= 0) || !(o.law.restitution > 0) ||
      !(o.law.restitution <= 1))
    throw std::invalid_argument("contact law needs kn > 0, kt/kn >= 0, mu >= 0, 0 < restitution <= 1");
  if (!(o.sizes.d_min > 0) || !(o.sizes.d_max >= o.sizes.d_min)) throw std::invalid_argument("need 0 < d_min <= d_max");
  if (!(o.base.gap < o.sizes.d_min))
    throw std::invalid_argument("--base-gap must be below d_min (the smallest grain would fall through the base)");
  {
    PrepareOptions copy = o;  // the table points into its argument
    for (const PreparationParameter& p : preparation_parameters(copy)) {
      const double v = std::visit([](auto* x) { return double(*x); }, p.value);
      if (!(p.may_be_zero ? v >= 0 : v > 0))
        throw std::invalid_argument("--" + p.option + " must be " + (p.may_be_zero ? ">= 0" : "> 0"));
    }
  }
  const auto wall0 = std::chrono::steady_clock::now();
  const double area = o.grains * o.sizes.mean_area();
  const double width = std::sqrt(o.width_over_h * area / o.phi_guess);

  Packing model;
  model.law = o.law;
  model.gravity = o.gravity;
  model.alpha_deg = o.alpha_deg;
  model.width = width;
  model.grains = make_base(width, o.sizes, o.seed, o.base);

  EngineOptions eo;
  eo.dt = default_time_step(o.law, o.sizes.lightest_mass(), o.dt_fraction);
  Engine engine(model, eo);
  Preparation out;
  Random rng(derive_seed(o.seed, 1));
  const DepositionRecord dep = make_deposition(o, width, rng)->deposit(engine);
  out.max_overlap = dep.max_overlap;
  out.max_in_flight = dep.max_in_flight;
  out.release_timeouts = dep.release_timeouts;
  out.deposited = int(engine.mobile_count());
  out.mean_active = dep.mean_active;
  out.mean_halo = dep.mean_halo;
  out.deposition_steps = engine.steps();

  bool polish = true;
  if (o.flow_rule == FlowRule::free_dynamics) {
    if (o.progress) o.progress("deposited; free damped dynamics");
    const FreeEvolution fe = evolve_freely(engine, o.free, o);
    out.free_steps = fe.steps;
    out.free_time = fe.time;
    out.free_displacement = fe.displacement;
    out.free_max_speed = fe.max_speed;
    out.free_max_speed_time = fe.max_speed_time;
    polish = fe.at_rest || std::abs(fe.displacement) < o.free.creep_distance;
    out.free_verdict = fe.at_rest ? "rest" : polish ? "still" : "flowing";
  }
  RelaxResult r;
  if (polish) {
    if (o.progress) o.progress("relaxing to rest (FIRE)");
    RelaxOptions ro = o.relax;
    if ((o.progress || o.counted_progress) && !ro.progress)
      ro.progress = [&](long s, double f) {
        if (o.counted_progress) o.counted_progress("relaxation", s, ro.max_steps);
        if (!o.progress) return;
        std::ostringstream msg;
        msg << "relax: " << s << " steps, max residual force " << f;
        o.progress(msg.str());
      };
    r = engine.relax(ro);
  } else {
    const StaticResidual res = engine.static_residual();
    r.max_force = res.max_force;
    r.max_torque = res.max_torque;
    r.kinetic_energy_per_grain = engine.kinetic_energy_per_grain();
  }
  out.status = r.status;
  out.relaxation_steps = r.steps;
  out.max_force = r.max_force;
  out.max_torque = r.max_torque;
  out.kinetic_energy_per_grain = r.kinetic_energy_per_grain;
  out.simulated_time = engine.time();
  out.packing = engine.packing();
  out.h = layer_thickness(out.packing);
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  Header& m = out.packing.meta;
  m = Header{};
  add_missing_settings(out.packing, preparation_settings(o));  // meta as a snapshot read back holds it
  m.set("protocol", protocol_name(o.protocol));  // the snapshot's name of "preparation"
  m.set("status", r.status == RelaxStatus::at_rest ? "static" : "flowing");
  m.set("dt", eo.dt);
  m.set("h_over_d", out.h);
  m.set("width_over_h", width / out.h);
  m.set("max_residual_force", r.max_force);
  m.set("max_residual_torque", r.max_torque);
  m.set("kinetic_energy_per_grain", r.kinetic_energy_per_grain);
  m.set("max_deposition_overlap", out.max_overlap);
  m.set("max_in_flight", out.max_in_flight);
  if (o.protocol == Protocol::GG_strict) {
    m.set("release_timeouts", out.release_timeouts);
    m.set("deposited_grains", out.deposited);
    if (o.gg_strict.active_speed > 0) {
      m.set("mean_active_grains", out.mean_active);
      m.set("mean_halo_grains", out.mean_halo);
    }
  }
  m.set("deposition_steps", out.deposition_steps);
  if (o.flow_rule == FlowRule::free_dynamics) {
    m.set("free_steps", out.free_steps);
    m.set("free_time_run", out.free_time);
    m.set("free_displacement", out.free_displacement);
    m.set("free_max_speed", out.free_max_speed);
    m.set("free_max_speed_time", out.free_max_speed_time);
    m.set("free_verdict", out.free_verdict);
  }
  m.set("relaxation_steps", out.relaxation_steps);
  m.set("simulated_time", out.simulated_time);
  return out;
}

}  // namespace granular::dem
