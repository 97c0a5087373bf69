// Coarse-grained fields of a packing (dem_analysis/coarse_fields.hpp) against
// exact statements: a uniform lattice under a uniform surface load carries the
// applied stress at every depth, with the lateral stress of uniaxial strain.
#include "dem_analysis/coarse_fields.hpp"
#include "dem_analysis/linear_response.hpp"
#include "dem_analysis/synthetic_packing.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace granular::dem {
namespace {

// A perfect triangular lattice (no jitter, equal radii): isotropic, with the
// moduli of the triangular spring network (kn, kt, rotations free).
Packing perfect_lattice(int columns, int rows) {
  LatticePackingOptions o;
  o.columns = columns;
  o.rows = rows;
  o.radius_min = o.radius_max = 0.51;
  o.jitter = 0;
  return triangular_lattice_packing(o);
}

// Response to the force (fx, fy) on every grain of the top row, by superposing
// single-grain linear responses: per contact dfn, dft.
void uniform_top_load(const Packing& p, int columns, int rows, double fx, double fy, std::vector<double>& dfn,
                      std::vector<double>& dft) {
  dfn.assign(p.contacts.size(), 0.0);
  dft.assign(p.contacts.size(), 0.0);
  for (int i = 0; i < columns; ++i) {
    const LinearResponse r = linear_response(p, std::size_t(rows) * columns + i, fx, fy);
    for (std::size_t c = 0; c < p.contacts.size(); ++c) {
      dfn[c] += r.dfn[c];
      dft[c] += r.dft[c];
    }
  }
}

TEST(CoarseFields, UniformLatticeCarriesTheAppliedStress) {
  const int columns = 24, rows = 24;
  const Packing p = perfect_lattice(columns, rows);
  std::vector<double> dfn, dft;
  // Pressure p0 = 1 per unit length: force 1 on each grain (spacing 1), pushing in.
  uniform_top_load(p, columns, rows, 0.0, -1.0, dfn, dft);
  const FieldGrid grid = FieldGrid::covering(p.width, 22.0, 0.5);
  const FieldKernel kernel(4.0, 1.5, p.width);
  const StressField s = coarse_stress(p, grid, 0.0, kernel, dfn, dft);
  // Uniaxial strain of the isotropic lattice: sigma_tt / sigma_nn = lambda / (lambda + 2 mu)
  // with lambda = sqrt(3)/4 (kn - kt), mu = sqrt(3)/4 (kn + kt): (kn - kt) / (3 kn + kt) = 1/15 for kt = 0.75 kn.
  const double lateral = (1 - 0.75) / (3 + 0.75);
  // Rows whose kernel (1.5 d along n, cut at 6 standard deviations) lies
  // inside the layer: base row at n = 0.5, top row at 0.5 + 24 sqrt(3)/2 = 21.28.
  int checked = 0;
  for (std::size_t j = 0; j < grid.nn; ++j) {
    if (grid.n(j) < 0.5 + 9 || grid.n(j) > 21.28 - 9) continue;
    ++checked;
    for (std::size_t i = 0; i < grid.nt; i += 7) {
      const std::size_t k = j * grid.nt + i;
      EXPECT_NEAR(s.nn[k], 1.0, 1e-6) << "n = " << grid.n(j);
      EXPECT_NEAR(s.tn[k], 0.0, 1e-6);
      EXPECT_NEAR(s.tt[k], lateral, 1e-6);
    }
  }
  EXPECT_GE(checked, 4);
}

TEST(CoarseFields, UniformShearLoadGivesMinusTheTraction) {
  const int columns = 24, rows = 24;
  const Packing p = perfect_lattice(columns, rows);
  std::vector<double> dfn, dft;
  uniform_top_load(p, columns, rows, 1.0, 0.0, dfn, dft);  // +t traction 1 per length
  const FieldGrid grid = FieldGrid::covering(p.width, 22.0, 0.5);
  const StressField s = coarse_stress(p, grid, 0.0, FieldKernel(4.0, 1.5, p.width), dfn, dft);
  // The material above drags the material below along +t with force -sigma_tn
  // per length (fem/io/FORMATS.md): sigma_tn = -1, no normal stress.
  for (std::size_t j = 0; j < grid.nn; ++j) {
    if (grid.n(j) < 0.5 + 9 || grid.n(j) > 21.28 - 9) continue;
    for (std::size_t i = 0; i < grid.nt; i += 7) {
      const std::size_t k = j * grid.nt + i;
      EXPECT_NEAR(s.tn[k], -1.0, 1e-6);
      EXPECT_NEAR(s.nn[k], 0.0, 1e-6);
    }
  }
}

TEST(CoarseFields, RigidDisplacementIsReproducedWhereGrainsAre) {
  const Packing p = perfect_lattice(30, 8);
  const FieldGrid grid = FieldGrid::covering(p.width, 7.0, 1.0);
  std::vector<double> ux(p.grains.size(), 0.3), uy(p.grains.size(), -0.2);
  const DisplacementField f =
      coarse_displacement(p, grid, 0.0, FieldKernel(3.0, 0.8, p.width), ux, uy, std::vector<bool>(p.grains.size(), true));
  // A mass-weighted mean of a constant is that constant, wherever the kernel reaches a grain.
  for (std::size_t k = 0; k < grid.size(); ++k) {
    EXPECT_NEAR(f.u_t[k], 0.3, 1e-12);
    EXPECT_NEAR(f.u_n[k], -0.2, 1e-12);
  }
  // Inside (n = 4, 4 kernel widths from the base and top rows), the mass
  // density is that of the lattice: m / (sqrt(3)/2 d^2), m = 4 r^2.
  const std::size_t mid = 4 * grid.nt + 5;
  ASSERT_NEAR(grid.n(4), 4.0, 1e-12);
  EXPECT_NEAR(f.density[mid], 4 * 0.51 * 0.51 / (std::sqrt(3.0) / 2), 1e-4);
}

TEST(CoarseFields, KernelSegmentWeightIsTheLineIntegralOfThePointKernel) {
  const FieldKernel kernel(2.0, 1.0, 50.0);
  // Segment from the origin to (bt, bn), field point (dt, dn): midpoint rule with 20000 points.
  const double dt = 0.7, dn = -0.4, bt = 1.1, bn = 0.6;
  double sum = 0;
  const int m = 20000;
  for (int k = 0; k < m; ++k) {
    const double s = (k + 0.5) / m;
    sum += kernel.point(dt - s * bt, dn - s * bn) / m;
  }
  EXPECT_NEAR(kernel.segment(dt, dn, bt, bn), sum, 1e-9 * sum);
  // Periodic: a shift by the period changes nothing.
  EXPECT_NEAR(kernel.segment(dt + 50.0, dn, bt, bn), sum, 1e-9 * sum);
}

}  // namespace
}  // namespace granular::dem
