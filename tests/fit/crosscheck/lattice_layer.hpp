// Shared by the crosscheck tests: the perfect triangular lattice layer whose
// elastic constants are known in closed form, and the DEM field grid in h.
#pragma once

#include "crosscheck_core/comparison.hpp"
#include "dem_analysis/coarse_fields.hpp"
#include "dem_analysis/synthetic_packing.hpp"

#include <cmath>
#include <cstddef>

namespace granular::test {

// 126 columns x 20 rows of grains of radius 0.51, kt = 0.75 kn, rotations
// free: isotropic with E = 1.61658 kn, nu = 1/15 (test_crosscheck.cpp).  Base
// grain centres at n = 0; the load on the middle grain of the top row.
struct LatticeLayer {
  dem::Packing packing;
  double h = 0;             // thickness: the top row's strip of sqrt(3)/2 ends a quarter spacing above it
  std::size_t loaded = 0;   // index of the loaded grain
};

inline LatticeLayer triangular_lattice_layer() {
  dem::LatticePackingOptions o;
  o.columns = 126;
  o.rows = 20;
  o.radius_min = o.radius_max = 0.51;
  o.jitter = 0;
  LatticeLayer l{dem::triangular_lattice_packing(o), (o.rows + 0.5) * std::sqrt(3.0) / 2,
                 std::size_t(o.rows) * o.columns + o.columns / 2};
  for (auto& g : l.packing.grains) g.y -= 0.5;
  return l;
}

// The points of a DEM field grid (lengths in <d>) in units of h.
inline crosscheck::GridPoints points_in_h(const dem::FieldGrid& grid, double h) {
  crosscheck::GridPoints points;
  points.nt = grid.nt;
  for (std::size_t j = 0; j < grid.nn; ++j)
    for (std::size_t i = 0; i < grid.nt; ++i) {
      points.t.push_back(grid.t(i) / h);
      points.n.push_back(grid.n(j) / h);
    }
  return points;
}

}  // namespace granular::test
