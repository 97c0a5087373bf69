// The engine's active set (dem/README.md "Active set"): velocity Verlet on the
// active grains only, forces on the active grains and their halo.  Per step
// the work is proportional to the active and halo grains and their pairs; the
// Verlet list is rebuilt (O(N)) only when an active grain has moved half the
// skin or a grain was added, a few times per deposited grain.
#include "dem_core/engine.hpp"

#include "pair_force.hpp"

#include <stdexcept>

namespace granular::dem {

void Engine::begin_active_set(const ActiveSetOptions& o) {
  if (!(o.speed > 0) || !(o.force > 0)) throw std::invalid_argument("active-set thresholds must be > 0");
  active_options_ = o;
  const std::size_t n = x_.size();
  activity_.assign(n, frozen);
  for (std::size_t i = 0; i < n; ++i) {
    if (invm_[i] == 0) continue;
    if (!quiet(i)) activity_[i] = active;
    else vx_[i] = vy_[i] = w_[i] = 0;
  }
  active_stats_ = {};
  if (need_rebuild_) rebuild();  // reindexes
  else reindex_active_set();
}

void Engine::end_active_set() {
  activity_.clear();
  active_.clear();
  halo_.clear();
  set_pairs_.clear();
}

bool Engine::is_active(std::int64_t id) const { return activity_.empty() || activity_[index_of(id)] == active; }

bool Engine::quiet(std::size_t i) const {
  const double s2 = active_options_.speed * active_options_.speed, f2 = active_options_.force * active_options_.force;
  return vx_[i] * vx_[i] + vy_[i] * vy_[i] < s2 && r_[i] * r_[i] * w_[i] * w_[i] < s2 &&
         fx_[i] * fx_[i] + fy_[i] * fy_[i] < f2 && tq_[i] * tq_[i] < f2;
}

// After a rebuild (grains may be renumbered, pairs are new): the active list
// from the flags, each pair's first grain, and each grain's pairs as second grain.
void Engine::reindex_active_set() {
  const std::size_t n = x_.size(), np = pairs_.j.size();
  active_.clear();
  halo_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (activity_[i] == halo) activity_[i] = frozen;
    if (activity_[i] == active) active_.push_back(std::int32_t(i));
  }
  owner_.resize(np);
  as_j_start_.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::int32_t k = pairs_.start[i]; k < pairs_.start[i + 1]; ++k) {
      owner_[k] = std::int32_t(i);
      ++as_j_start_[pairs_.j[k] + 1];
    }
  for (std::size_t i = 0; i < n; ++i) as_j_start_[i + 1] += as_j_start_[i];
  as_j_.resize(np);
  std::vector<std::int32_t> fill(as_j_start_.begin(), as_j_start_.end() - 1);
  for (std::size_t k = 0; k < np; ++k) as_j_[fill[pairs_.j[k]]++] = std::int32_t(k);
  quiet_.assign(n, 0);
  for (const std::int32_t a : active_) quiet_[a] = quiet(std::size_t(a));
  blocked_.assign(n, 0);
  to_wake_.assign(n, 0);
  collect_active_set();
}

// The halo (frozen mobile Verlet neighbours of active grains) and every pair
// with a grain active or halo, once, from active_.
void Engine::collect_active_set() {
  for (const std::int32_t h : halo_)
    if (activity_[h] == halo) activity_[h] = frozen;
  halo_.clear();
  const auto mark = [&](std::int32_t p) {
    if (activity_[p] == frozen && invm_[p] > 0) {
      activity_[p] = halo;
      halo_.push_back(p);
    }
  };
  for (const std::int32_t a : active_) {
    for (std::int32_t k = pairs_.start[a]; k < pairs_.start[a + 1]; ++k) mark(pairs_.j[k]);
    for (std::int32_t q = as_j_start_[a]; q < as_j_start_[a + 1]; ++q) mark(owner_[as_j_[q]]);
  }
  set_pairs_.clear();
  const auto add_pairs_of = [&](std::int32_t g) {
    for (std::int32_t k = pairs_.start[g]; k < pairs_.start[g + 1]; ++k) set_pairs_.push_back(k);
    for (std::int32_t q = as_j_start_[g]; q < as_j_start_[g + 1]; ++q)
      if (activity_[owner_[as_j_[q]]] == frozen) set_pairs_.push_back(as_j_[q]);  // else listed from its owner
  };
  for (const std::int32_t a : active_) add_pairs_of(a);
  for (const std::int32_t h : halo_) add_pairs_of(h);
}

template <class Law>
void Engine::active_force_loop(const Law& law) {
  constexpr int NC = Law::constants, NH = Law::history;
  double* __restrict fx = fx_.data();
  double* __restrict fy = fy_.data();
  double* __restrict tq = tq_.data();
  for (const auto* list : {&active_, &halo_})
    for (const std::int32_t g : *list) {
      fx[g] = gfx_[g];
      fy[g] = gfy_[g];
      tq[g] = 0;
    }
  for (const External& e : external_) {
    const std::int32_t i = index_of_id_[e.id];
    if (activity_[i] != frozen) fx[i] += e.fx, fy[i] += e.fy;
  }
  const double* x = x_.data();
  const double* y = y_.data();
  const double* vx = vx_.data();
  const double* vy = vy_.data();
  const double* w = w_.data();
  const double* r = r_.data();
  const char* activity = activity_.data();
  for (const std::int32_t k : set_pairs_) {
    const std::int32_t i = owner_[k], j = pairs_.j[k];
    const detail::PairGrain gi{x[i], y[i], r[i], vx[i], vy[i], w[i]};
    detail::PairResult f;
    const bool touching =
        detail::pair_force<Law, false>(law, gi, j, pairs_.shift[k], x, y, vx, vy, w, r,
                                       &constants_[std::size_t(k) * NC], &history_[std::size_t(k) * NH], dt_, f);
    if (!touching) continue;
    // A grain not quiet at the end of the previous step wakes its halo
    // contacts and keeps its active contacts active.
    for (const auto& [loud, other] : {std::pair{i, j}, std::pair{j, i}})
      if (activity[loud] == active && !quiet_[loud]) {
        if (activity[other] == halo) to_wake_[other] = 1;
        else if (activity[other] == active) blocked_[other] = 1;
      }
    if (activity[j] != frozen) {  // a frozen grain's force stays what it was
      fx[j] += f.fx;
      fy[j] += f.fy;
      tq[j] += f.tq_j;
      if constexpr (Law::rolling) tq[j] += f.mr;
    }
    if (activity[i] != frozen) {
      fx[i] -= f.fx;
      fy[i] -= f.fy;
      tq[i] += f.tq_i;
      if constexpr (Law::rolling) tq[i] -= f.mr;
    }
  }
}

void Engine::step_active() {
  const double h = 0.5 * dt_;
  const auto kick = [&] {
    for (const std::int32_t i : active_) {
      vx_[i] += h * fx_[i] * invm_[i];
      vy_[i] += h * fy_[i] * invm_[i];
      w_[i] += h * tq_[i] * invI_[i];
    }
  };
  kick();
  double max_d2 = 0, sum_vx = 0;
  for (const std::int32_t i : active_) {
    x_[i] += dt_ * vx_[i];
    y_[i] += dt_ * vy_[i];
    rot_[i] += dt_ * w_[i];
    sum_vx += vx_[i];
    const double ddx = x_[i] - xref_[i], ddy = y_[i] - yref_[i];
    max_d2 = std::max(max_d2, ddx * ddx + ddy * ddy);
  }
  if (mobile_) mean_disp_t_ += dt_ * sum_vx / double(mobile_);
  if (max_d2 > 0.25 * skin_ * skin_) need_rebuild_ = true;
  if (need_rebuild_) rebuild();
  std::visit([&](const auto& law) { active_force_loop(law); }, law_);
  kick();
  time_ += dt_;
  ++steps_;
  ++active_stats_.steps;
  active_stats_.active_grain_steps += double(active_.size());
  active_stats_.halo_grain_steps += double(halo_.size());
  update_activity();
}

// Wakes the halo grains whose force is above the threshold or that touched
// an active grain that was not quiet (marked by the force loop); freezes the
// quiet active grains none of whose active contacts was loud.  The quiet flags
// are then those of the end of this step, for the next force loop.
void Engine::update_activity() {
  for (const std::int32_t g : halo_)
    if (!quiet(std::size_t(g))) to_wake_[g] = 1;
  bool changed = false;
  std::size_t kept = 0;
  for (const std::int32_t a : active_) {
    const bool blocked = blocked_[a];
    blocked_[a] = 0;
    quiet_[a] = quiet(std::size_t(a));
    if (quiet_[a] && !blocked) {
      activity_[a] = frozen;
      vx_[a] = vy_[a] = w_[a] = 0;
      changed = true;
    } else {
      active_[kept++] = a;
    }
  }
  active_.resize(kept);
  for (const std::int32_t g : halo_)
    if (to_wake_[g]) {
      to_wake_[g] = 0;
      activity_[g] = active;
      // The closing half kick of this step, with the force just computed: as
      // if it had been integrated in this step (it was at rest before it).
      vx_[g] += 0.5 * dt_ * fx_[g] * invm_[g];
      vy_[g] += 0.5 * dt_ * fy_[g] * invm_[g];
      w_[g] += 0.5 * dt_ * tq_[g] * invI_[g];
      quiet_[g] = quiet(std::size_t(g));
      active_.push_back(g);
      changed = true;
    }
  if (changed) collect_active_set();
}

}  // namespace granular::dem
