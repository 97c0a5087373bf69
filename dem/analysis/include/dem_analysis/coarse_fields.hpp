// Coarse-grained fields inside a packing (Goldhirsch): the displacement of the
// grains as a mass-weighted field and the stress carried by the contacts, both
// smoothed by one granular::FieldKernel on a regular grid.
//   u(r)     = sum_g m_g u_g phi(r - r_g) / sum_g m_g phi(r - r_g)
//   sigma(r) = sum_c f_c (x) b_c  integral_0^1 phi(r - r_i - s b_c) ds
// with f_c the force on j from i and b_c = r_j - r_i (granular sign: a
// compressed contact gives a positive sigma_nn); sigma_tn is the symmetric
// part.  Lengths in <d>; t of the grid is measured from an origin along the
// base (periodic), n from the base grain centres.
#pragma once

#include "dem_core/packing.hpp"
#include "granular_io/field_kernel.hpp"

#include <cstddef>
#include <vector>

namespace granular::dem {

// nt x nn points: t_i = origin + (i - (nt-1)/2) L / nt over one period,
// n_j = j dn from the base (n_0 = 0).  Row-major in t: index j * nt + i.
struct FieldGrid {
  std::size_t nt = 0, nn = 0;
  double period = 0, dn = 1;
  double t(std::size_t i) const { return (double(i) - 0.5 * double(nt - 1)) * period / double(nt); }
  double n(std::size_t j) const { return double(j) * dn; }
  std::size_t size() const { return nt * nn; }
  // Points about `step` apart over the period (nt even, so that t = 0 is
  // never a point: a grid point never sits on the load), n from 0 to top.
  static FieldGrid covering(double period, double top, double step);
};

struct DisplacementField {
  std::vector<double> u_t, u_n;  // mass-weighted means; NaN where no grain reaches
  std::vector<double> density;   // sum_g m_g phi: mass per area of the grains that count
};

struct StressField {
  std::vector<double> tt, nn, tn;  // granular sign, force / length
};

// Displacement of grains (per grain index); grains with counts[g] false (e.g.
// rattlers without degrees of freedom, whose displacement is undefined) are
// left out; fixed grains count with whatever displacement is given (zero).
DisplacementField coarse_displacement(const Packing& packing, const FieldGrid& grid, double origin,
                                      const FieldKernel& kernel, const std::vector<double>& ux,
                                      const std::vector<double>& uy, const std::vector<bool>& counts);

// Stress of contact forces given per contact (same order as Packing::contacts):
// normal force fn along n (from i to j) and ft along the tangent, on grain j.
StressField coarse_stress(const Packing& packing, const FieldGrid& grid, double origin, const FieldKernel& kernel,
                          const std::vector<double>& fn, const std::vector<double>& ft);

}  // namespace granular::dem
