// Every setting of a response setup, by name (the protocol of
// dem_core/settings.hpp): profile headers, realization records and the
// ensemble's resume fingerprint are written from these.
#pragma once

#include "dem_core/settings.hpp"
#include "dem_response/ensemble.hpp"

namespace granular::dem {

inline std::string setting_text(ResponseMethod m) { return method_name(m); }

template <class R, class V, SettingsOf<R, LoadRule> = 0>
void visit_fields(R& rule, V& v) {
  v.value("load_window", rule.window);
  v.value("load_surface_depth", rule.surface_depth);
  v.value("load_min_contacts", rule.min_contacts);
  v.value("load_depth", rule.depth);
}

template <class R, class V, SettingsOf<R, ResponseOptions> = 0>
void visit_fields(R& r, V& v) {
  v.value("method", r.method);
  v.value("F0_over_mg", r.F0);
  v.nested("response_", r.relax);
  v.value("max_load_displacement", r.max_load_displacement);
  v.value("prestress", r.prestress);
}

template <class S, class V, SettingsOf<S, ResponseSetup> = 0>
void visit_fields(S& s, V& v) {
  v.value("thetas_deg", s.theta_deg);
  v.value("positions_per_packing", s.positions);
  v.nested("", s.response);
  v.nested("", s.load_rule);
  v.value("cg_kernel", s.kernel);
  v.value("w_over_d", s.w_over_d);
  v.value("grid_spacing_over_d", s.grid_spacing);
}

}  // namespace granular::dem
