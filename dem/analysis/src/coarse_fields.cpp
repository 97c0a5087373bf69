#include "dem_analysis/coarse_fields.hpp"

#include "dem_analysis/stiffness.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace granular::dem {

namespace {

// Calls visit(index) for every grid point within the kernel's reach of the
// box [t0, t1] x [n0, n1] (t relative to the grid origin, periodic).
template <class Visit>
void for_points_near(const FieldGrid& grid, const FieldKernel& kernel, double t0, double t1, double n0, double n1,
                     Visit visit) {
  const double step = grid.period / double(grid.nt);
  const double first = grid.t(0);
  const long i_lo = long(std::floor((t0 - kernel.reach_t() - first) / step));
  const long i_hi = long(std::ceil((t1 + kernel.reach_t() - first) / step));
  const long j_lo = std::max(0L, long(std::floor((n0 - kernel.reach_n()) / grid.dn)));
  const long j_hi = std::min(long(grid.nn) - 1, long(std::ceil((n1 + kernel.reach_n()) / grid.dn)));
  const long nt = long(grid.nt);
  const long span = std::min(i_hi - i_lo + 1, nt);  // each column at most once
  for (long j = j_lo; j <= j_hi; ++j)
    for (long k = 0; k < span; ++k) {
      const long i = ((i_lo + k) % nt + nt) % nt;
      visit(std::size_t(j) * grid.nt + std::size_t(i), std::size_t(i), std::size_t(j));
    }
}

double relative_t(double x, double origin, double period) {
  const double d = x - origin;
  return d - period * std::floor(d / period + 0.5);
}

void check_grid(const Packing& packing, const FieldGrid& grid, const FieldKernel& kernel) {
  if (grid.nt < 2 || grid.nn < 1 || !(grid.dn > 0)) throw std::invalid_argument("field grid is empty");
  if (std::abs(grid.period - packing.width) > 1e-9 * packing.width)
    throw std::invalid_argument("field grid period differs from the packing width");
  if (std::abs(kernel.period() - packing.width) > 1e-9 * packing.width)
    throw std::invalid_argument("field kernel period differs from the packing width");
}

}  // namespace

FieldGrid FieldGrid::covering(double period, double top, double step) {
  if (!(period > 0) || !(top > 0) || !(step > 0)) throw std::invalid_argument("field grid needs positive sizes");
  FieldGrid g;
  g.period = period;
  g.nt = 2 * std::size_t(std::max(1.0, std::round(0.5 * period / step)));
  g.nn = std::size_t(std::ceil(top / step)) + 1;
  g.dn = top / double(g.nn - 1);
  return g;
}

DisplacementField coarse_displacement(const Packing& packing, const FieldGrid& grid, double origin,
                                      const FieldKernel& kernel, const std::vector<double>& ux,
                                      const std::vector<double>& uy, const std::vector<bool>& counts) {
  check_grid(packing, grid, kernel);
  const std::size_t n = packing.grains.size();
  if (ux.size() != n || uy.size() != n || counts.size() != n)
    throw std::invalid_argument("coarse_displacement: one displacement per grain");
  DisplacementField f;
  f.u_t.assign(grid.size(), 0.0);
  f.u_n.assign(grid.size(), 0.0);
  f.density.assign(grid.size(), 0.0);
  for (std::size_t g = 0; g < n; ++g) {
    if (!counts[g]) continue;
    const Grain& grain = packing.grains[g];
    const double t = relative_t(grain.x, origin, packing.width);
    for_points_near(grid, kernel, t, t, grain.y, grain.y, [&](std::size_t k, std::size_t i, std::size_t j) {
      const double w = grain.mass * kernel.point(grid.t(i) - t, grid.n(j) - grain.y);
      f.density[k] += w;
      f.u_t[k] += w * ux[g];
      f.u_n[k] += w * uy[g];
    });
  }
  for (std::size_t k = 0; k < grid.size(); ++k) {
    const double rho = f.density[k];
    f.u_t[k] = rho > 0 ? f.u_t[k] / rho : std::numeric_limits<double>::quiet_NaN();
    f.u_n[k] = rho > 0 ? f.u_n[k] / rho : std::numeric_limits<double>::quiet_NaN();
  }
  return f;
}

StressField coarse_stress(const Packing& packing, const FieldGrid& grid, double origin, const FieldKernel& kernel,
                          const std::vector<double>& fn, const std::vector<double>& ft) {
  check_grid(packing, grid, kernel);
  if (fn.size() != packing.contacts.size() || ft.size() != packing.contacts.size())
    throw std::invalid_argument("coarse_stress: one force per contact");
  StressField s;
  s.tt.assign(grid.size(), 0.0);
  s.nn.assign(grid.size(), 0.0);
  s.tn.assign(grid.size(), 0.0);
  for (std::size_t c = 0; c < packing.contacts.size(); ++c) {
    if (fn[c] == 0 && ft[c] == 0) continue;
    const ContactGeometry geo = contact_geometry(packing, packing.contacts[c]);
    const Grain& a = packing.grains[std::size_t(packing.contacts[c].i)];
    const double bt = geo.r * geo.nx, bn = geo.r * geo.ny;
    const double f_t = fn[c] * geo.nx + ft[c] * geo.tx(), f_n = fn[c] * geo.ny + ft[c] * geo.ty();
    const double t = relative_t(a.x, origin, packing.width);
    for_points_near(grid, kernel, std::min(t, t + bt), std::max(t, t + bt), std::min(a.y, a.y + bn),
                    std::max(a.y, a.y + bn), [&](std::size_t k, std::size_t i, std::size_t j) {
                      const double w = kernel.segment(grid.t(i) - t, grid.n(j) - a.y, bt, bn);
                      s.tt[k] += w * f_t * bt;
                      s.nn[k] += w * f_n * bn;
                      s.tn[k] += w * 0.5 * (f_t * bn + f_n * bt);
                    });
  }
  return s;
}

}  // namespace granular::dem
