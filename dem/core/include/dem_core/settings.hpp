// Every setting of a preparation, by name: the one description of
// PrepareOptions that the snapshot meta, the profile header and the resume
// fingerprints are made of, so that they cannot drift apart.
//
// A settings struct S has a visit_fields(S&, visitor) that names each of its
// data members, in declaration order, exactly once:
//   v.value(key, member)      a setting, written under prefix + key
//   v.nested(prefix, member)  a struct of settings (its own visit_fields)
//   v.callback(member)        not a setting (progress reporting)
// tests/dem/test_settings.cpp checks that the number of names equals the
// number of data members of every such struct, and that changing any one
// setting changes the fingerprints: a new option that is not named here fails
// that test.
#pragma once

#include "dem_core/preparation.hpp"
#include "granular_io/profile.hpp"

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace granular::dem {

// Text of a setting value as written in headers (doubles read back bit-identical).
inline std::string setting_text(double x) { return format_double(x); }
inline std::string setting_text(bool x) { return x ? "true" : "false"; }
inline std::string setting_text(int x) { return std::to_string(x); }
inline std::string setting_text(long x) { return std::to_string(x); }
inline std::string setting_text(unsigned long x) { return std::to_string(x); }
inline std::string setting_text(unsigned long long x) { return std::to_string(x); }
inline std::string setting_text(const std::string& x) { return x; }
inline std::string setting_text(const std::vector<double>& xs) {
  std::string s;
  for (double x : xs) s += (s.empty() ? "" : ",") + format_double(x);
  return s;
}
inline std::string setting_text(Protocol p) { return protocol_name(p); }
inline std::string setting_text(LawKind k) { return law_name(k); }
inline std::string setting_text(FlowRule r) { return flow_rule_name(r); }

// visit_fields overloads take S& or const S& (writers read, tests mutate).
template <class T, class S>
using SettingsOf = std::enable_if_t<std::is_same_v<std::remove_const_t<T>, S>, int>;

template <class L, class V, SettingsOf<L, ContactLaw> = 0>
void visit_fields(L& law, V& v) {
  v.value("contact_law", law.kind);
  v.value("kn", law.kn);
  v.value("kt_over_kn", law.kt_over_kn);
  v.value("mu", law.mu);
  v.value("restitution", law.restitution);
  v.value("tangential_damping", law.tangential_damping);
  v.value("rolling_friction", law.rolling_friction);
  v.value("rolling_stiffness", law.rolling_stiffness);
  v.value("rolling_damping", law.rolling_damping);
}

template <class L, class V, SettingsOf<L, SizeLaw> = 0>
void visit_fields(L& sizes, V& v) {
  v.value("d_min", sizes.d_min);
  v.value("d_max", sizes.d_max);
}

template <class B, class V, SettingsOf<B, BaseOptions> = 0>
void visit_fields(B& base, V& v) {
  v.value("gap", base.gap);
  v.value("size", base.size);
}

template <class R, class V, SettingsOf<R, RestCriterion> = 0>
void visit_fields(R& rest, V& v) {
  v.value("rest_force", rest.force);
  v.value("rest_torque", rest.torque);
  v.value("rest_kinetic_energy", rest.kinetic_energy);
}

template <class R, class V, SettingsOf<R, RelaxOptions> = 0>
void visit_fields(R& relax, V& v) {
  v.nested("", relax.rest);
  v.value("relax_budget_steps", relax.max_steps);
  v.value("rest_check_every", relax.check_every);
  v.value("flow_distance", relax.flow_distance);
  v.value("fire_dt_max_factor", relax.dt_max_factor);
  v.callback(relax.progress);
}

template <class G, class V, SettingsOf<G, GrainByGrainOptions> = 0>
void visit_fields(G& gg, V& v) {
  v.value("spacing", gg.spacing);
  v.value("drop_gap", gg.drop_gap);
  v.value("settle_speed", gg.settle_speed);
  v.value("settle_time", gg.settle_time);
}

template <class G, class V, SettingsOf<G, StrictGrainByGrainOptions> = 0>
void visit_fields(G& strict, V& v) {
  v.value("drop_height", strict.drop_height);
  v.value("rest_speed", strict.rest_speed);
  v.value("max_time", strict.max_time);
  v.value("flowing_fraction", strict.flowing_fraction);
  v.value("active_speed", strict.active_speed);
  v.value("active_force", strict.active_force);
}

template <class R, class V, SettingsOf<R, ShowerOptions> = 0>
void visit_fields(R& rl, V& v) {
  v.value("showers", rl.showers);
  v.value("phi", rl.phi);
}

template <class R, class V, SettingsOf<R, RainOptions> = 0>
void visit_fields(R& rain, V& v) {
  v.value("height", rain.height);
  v.value("phi", rain.phi);
}

template <class F, class V, SettingsOf<F, FreeDynamicsOptions> = 0>
void visit_fields(F& free, V& v) {
  v.value("time", free.time);
  v.value("window", free.window);
  v.value("rest_energy", free.rest_energy);
  v.value("rest_force", free.rest_force);
  v.value("flow_speed", free.flow_speed);
  v.value("creep_distance", free.creep_distance);
}

// Prefixes of the settings groups: those that one protocol or flow rule alone
// reads, and the base's.
namespace settings_prefix {
inline constexpr const char* gg = "gg_";
inline constexpr const char* gg_strict = "strict_";
inline constexpr const char* rl = "rl_";
inline constexpr const char* rain = "rain_";
inline constexpr const char* free = "free_";
inline constexpr const char* base = "base_";
}  // namespace settings_prefix

template <class P, class V, SettingsOf<P, PrepareOptions> = 0>
void visit_fields(P& o, V& v) {
  v.value("preparation", o.protocol);
  v.value("flow_rule", o.flow_rule);
  v.value("alpha_deg", o.alpha_deg);
  v.value("grains", o.grains);
  v.nested("", o.law);
  v.value("gravity", o.gravity);
  v.nested("", o.sizes);
  v.nested(settings_prefix::base, o.base);
  v.value("target_width_over_h", o.width_over_h);  // width_over_h is the measured one
  v.value("phi_guess", o.phi_guess);
  v.value("seed", o.seed);
  v.value("dt_fraction", o.dt_fraction);
  v.nested("", o.relax);
  v.nested(settings_prefix::gg, o.gg);
  v.nested(settings_prefix::gg_strict, o.gg_strict);
  v.nested(settings_prefix::rl, o.rl);
  v.nested(settings_prefix::rain, o.rain);
  v.nested(settings_prefix::free, o.free);
  v.callback(o.progress);
  v.callback(o.counted_progress);
}

// Writes every setting into a Header (existing keys are updated in place).
class SettingsWriter {
public:
  explicit SettingsWriter(Header& out) : out_(out) {}
  template <class T>
  void value(const char* key, const T& x) {
    out_.set(prefix_ + key, setting_text(x));
  }
  template <class S>
  void nested(const char* prefix, const S& s) {
    const std::string outer = prefix_;
    prefix_ += prefix;
    visit_fields(s, *this);
    prefix_ = outer;
  }
  template <class F>
  void callback(const F&) {}

private:
  Header& out_;
  std::string prefix_;
};

template <class S>
void write_settings(const S& settings, Header& out) {
  SettingsWriter w(out);
  visit_fields(settings, w);
}

// Every preparation setting (the ensemble or scan seed included).
inline Header preparation_settings(const PrepareOptions& o) {
  Header h;
  write_settings(o, h);
  return h;
}

// The settings without the groups of the protocols and flow rule that these
// settings do not use (their "preparation" and "flow_rule"): what can change
// a preparation's result.  Resumes compare these, so that an option added to
// one protocol leaves the finished work of the others valid; settings without
// the base_ group (made before the base had options) get the default base,
// and those of free-dynamics without free_creep_distance its default.
inline Header settings_in_use(const Header& settings) {
  struct Group {
    const char* prefix;
    const char* selector;
    std::string user;
  };
  const Group groups[] = {{settings_prefix::gg, "preparation", protocol_name(Protocol::GG)},
                          {settings_prefix::gg_strict, "preparation", protocol_name(Protocol::GG_strict)},
                          {settings_prefix::rl, "preparation", protocol_name(Protocol::RL)},
                          {settings_prefix::rain, "preparation", protocol_name(Protocol::RL_rain)},
                          {settings_prefix::free, "flow_rule", flow_rule_name(FlowRule::free_dynamics)}};
  Header out;
  for (const auto& [key, value] : settings.entries()) {
    bool unused = false;
    for (const Group& g : groups)
      unused = unused || (key.rfind(g.prefix, 0) == 0 && settings.get_or(g.selector, "") != g.user);
    if (!unused) out.set(key, value);
  }
  // Pieces made before the base had options were made on the default base,
  // before free_creep_distance existed with none.
  if (settings.has("preparation") && !settings.has(std::string(settings_prefix::base) + "gap")) {
    SettingsWriter w(out);
    w.nested(settings_prefix::base, BaseOptions{});
  }
  const std::string creep = std::string(settings_prefix::free) + "creep_distance";
  if (settings.get_or("flow_rule", "") == flow_rule_name(FlowRule::free_dynamics) && !settings.has(creep))
    out.set(creep, setting_text(0.0));  // what they were made with, whatever today's default
  return out;
}

// The settings a packing holds as its own fields (law, tilt, gravity), not in meta.
inline Header model_settings(const Packing& p) {
  Header model;
  write_settings(p.law, model);
  model.set("alpha_deg", p.alpha_deg);
  model.set("gravity", p.gravity);
  return model;
}

// Adds to a packing's meta the settings it does not hold yet, neither as a
// field nor in meta (which keeps what the preparation wrote: the realization
// seed, the measured width_over_h), so that meta is what a snapshot read back holds.
inline void add_missing_settings(Packing& p, const Header& settings) {
  const Header model = model_settings(p);
  for (const auto& [key, value] : settings.entries())
    if (!model.has(key) && !p.meta.has(key)) p.meta.set(key, value);
}

// The preparation settings that a snapshot records: the model from the
// packing, the rest from its meta where present (older snapshots hold fewer).
inline Header preparation_settings(const Packing& p) {
  const Header model = model_settings(p);
  const Header every = preparation_settings(PrepareOptions{});
  Header h;
  for (const auto& entry : every.entries()) {
    const std::string& key = entry.first;
    if (model.has(key)) h.set(key, model.get(key));
    else if (p.meta.has(key)) h.set(key, p.meta.get(key));
    else if (key == "preparation" && p.meta.has("protocol")) h.set(key, p.meta.get("protocol"));
  }
  return h;
}

}  // namespace granular::dem
