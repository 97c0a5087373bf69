// The arithmetic of one pair of the engine's Verlet list, shared by the
// all-grain force loop (engine.cpp) and the active-set one (active_set.cpp),
// so that both give bit-identical forces.  Inlined into both loops.
#pragma once

#include "dem_core/contact_model.hpp"

#include <cmath>
#include <cstdint>

namespace granular::dem::detail {

// Grain i of the pair, hoisted out of the loop over its partners.
struct PairGrain {
  double x, y, r, vx, vy, w;
};

// Force on j (on i: the opposite), the torques of the tangential force on i
// and j, and the rolling torque mr (on j; -mr on i; 0 without rolling).
struct PairResult {
  double fx, fy, tq_i, tq_j, mr;
};

// Pair k = (i, j); j's state from the arrays.  Returns false (and forgets the
// history unless Static) when the pair is not in contact.
template <class Law, bool Static>
[[gnu::always_inline]] inline bool pair_force(const Law& law, const PairGrain& gi, std::int32_t j, double shift,
                                              const double* __restrict x, const double* __restrict y,
                                              const double* __restrict vx, const double* __restrict vy,
                                              const double* __restrict w, const double* __restrict r,
                                              const double* __restrict constants, double* __restrict history,
                                              double dt, PairResult& out) {
  constexpr int NH = Law::history;
  const double dx = x[j] + shift - gi.x, dy = y[j] - gi.y;
  const double rsum = gi.r + r[j];
  const double d2 = dx * dx + dy * dy;
  if (d2 >= rsum * rsum) {
    if (!Static)  // contact lost: history forgotten
      for (int q = 0; q < NH; ++q) history[q] = 0;
    return false;
  }
  const double dist = std::sqrt(d2);
  const double inv = 1.0 / dist;
  const double nx = dx * inv, ny = dy * inv;
  const double delta = rsum - dist;
  const double li = gi.r - 0.5 * delta, lj = r[j] - 0.5 * delta;
  ContactKinematics kin{delta, 0, 0, 0};
  if (!Static) {
    const double rvx = vx[j] - gi.vx, rvy = vy[j] - gi.vy;
    kin.vn = rvx * nx + rvy * ny;
    kin.vt = -rvx * ny + rvy * nx - (li * gi.w + lj * w[j]);
    if constexpr (Law::rolling) kin.wr = w[j] - gi.w;
  }
  double h[NH];
  for (int q = 0; q < NH; ++q) h[q] = history[q];
  const PairForce f = law.force(constants, kin, Static ? 0.0 : dt, h);
  if (!Static)
    for (int q = 0; q < NH; ++q) history[q] = h[q];
  out.fx = f.fn * nx - f.ft * ny;
  out.fy = f.fn * ny + f.ft * nx;
  out.tq_j = -lj * f.ft;
  out.tq_i = -li * f.ft;
  out.mr = f.mr;
  return true;
}

}  // namespace granular::dem::detail
