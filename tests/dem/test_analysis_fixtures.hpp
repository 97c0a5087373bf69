// Small hand-built packings for the dem/analysis tests.
#pragma once

#include "dem_core/packing.hpp"
#include "dem_test_support.hpp"

namespace granular::dem::testing {

// A uniform disc placed by position (id 0: the packings below number them).
inline Grain disc(double x, double y, double radius = 0.5, bool fixed = false, double mass = 1.0) {
  return test_support::disc(0, radius, mass, x, y, fixed);
}

inline Contact contact(long i, long j, double fn = 0, double ft = 0) { return Contact{i, j, fn, ft}; }

// The closed-form cases of dem/analysis/README.md: kn = 1, kt = 0.75, m = 1, R = 1/2,
// touching discs (no overlap: lever arms R), in a box too wide for any image.
inline Packing unit_law_packing() {
  Packing p;
  p.law.kn = 1;
  p.law.kt_over_kn = 0.75;
  p.width = 100;
  return p;
}

inline Packing two_free_discs() {
  Packing p = unit_law_packing();
  p.grains = {disc(10, 0), disc(11, 0)};
  for (std::size_t k = 0; k < p.grains.size(); ++k) p.grains[k].id = static_cast<long>(k);
  p.contacts = {contact(0, 1)};
  return p;
}

inline Packing disc_on_fixed_disc() {
  Packing p = unit_law_packing();
  p.grains = {disc(10, 0, 0.5, true), disc(10, 1)};
  for (std::size_t k = 0; k < p.grains.size(); ++k) p.grains[k].id = static_cast<long>(k);
  p.contacts = {contact(0, 1)};
  return p;
}

}  // namespace granular::dem::testing
