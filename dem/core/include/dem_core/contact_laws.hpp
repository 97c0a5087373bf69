// The one switch on the law kind: with_law(law, f) calls f with the law's
// class (dem_core/laws/), so that the caller's loop over contacts is
// compiled once per law, with no dispatch inside it.
#pragma once

#include "dem_core/laws/hertz_mindlin_law.hpp"
#include "dem_core/laws/linear_law.hpp"
#include "dem_core/laws/linear_rolling_law.hpp"

namespace granular::dem {

// Largest history and constants of any law (fixed-size scratch).
inline constexpr int max_law_history = 2;

template <class F>
decltype(auto) with_law(const ContactLaw& law, F&& f) {
  switch (law.kind) {
    case LawKind::linear_rolling: return f(LinearRollingLaw(law));
    case LawKind::hertz_mindlin: return f(HertzMindlinLaw(law));
    case LawKind::linear: break;
  }
  return f(LinearLaw(law));
}

}  // namespace granular::dem
