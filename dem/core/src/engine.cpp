#include "dem_core/engine.hpp"

#include "dem_core/contact_forces.hpp"

#include "pair_force.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <tuple>

namespace granular::dem {

double contact_duration(const ContactLaw& law, double m_eff) {
  if (law.kind == LawKind::hertz_mindlin)
    return hertz_contact_duration(law.kn * std::sqrt(std::sqrt(2 * m_eff) / 4), m_eff, 1.0);
  const double zeta = damping_ratio(law.restitution);
  return M_PI / (std::sqrt(law.kn / m_eff) * std::sqrt(1 - zeta * zeta));
}

double default_time_step(const ContactLaw& law, double lightest_mass, double fraction) {
  return fraction * contact_duration(law, 0.5 * lightest_mass);
}

namespace {

std::variant<LinearLaw, LinearRollingLaw, HertzMindlinLaw> make_law(const ContactLaw& law) {
  validate(law);
  return with_law(law, [](const auto& l) -> std::variant<LinearLaw, LinearRollingLaw, HertzMindlinLaw> { return l; });
}

// Per-pair constants of pair (i, j) from the grain arrays.
PairInfo pair_info(const std::vector<double>& r, const std::vector<double>& invm, const std::vector<double>& invI,
                   std::size_t i, std::size_t j) {
  return {r[i], r[j], invm[i], invm[j], invI[i], invI[j]};
}

}  // namespace

Engine::Engine(const Packing& p, const EngineOptions& o)
    : model_(p),
      law_(make_law(p.law)),
      law_constants_(std::visit([](const auto& l) { return l.constants; }, law_)),
      law_history_(std::visit([](const auto& l) { return l.history; }, law_)),
      g_(gravity_vector(p.gravity, p.alpha_deg)),
      width_(p.width),
      dt_(o.dt),
      skin_(o.skin),
      renumber_every_(std::max(1, o.renumber_every)) {
  if (!(dt_ > 0)) throw std::invalid_argument("time step must be > 0");
  if (!(width_ > 0)) throw std::invalid_argument("periodic width must be > 0");
  if (!(skin_ > 0)) throw std::invalid_argument("Verlet skin must be > 0");
  model_.grains.clear();
  model_.contacts.clear();
  for (const Grain& g : p.grains) add_grain(g);
  rebuild();
  // Carry the packing's contact history over to the pair list (in the
  // list's orientation of the pair).
  const double* parity = std::visit([](const auto& l) -> const double* { return l.history_parity; }, law_);
  for (const Contact& c : p.contacts) {
    const std::int32_t a = index_of(p.grains.at(c.i).id), b = index_of(p.grains.at(c.j).id);
    const double h[max_law_history] = {c.elongation, c.rolling};
    bool found = false;
    for (const auto& [u, v, sign] : {std::tuple{a, b, false}, std::tuple{b, a, true}})
      for (std::int32_t k = pairs_.start[u]; k < pairs_.start[u + 1] && !found; ++k)
        if (pairs_.j[k] == v) {
          for (int q = 0; q < law_history_; ++q) history_[k * law_history_ + q] = sign ? parity[q] * h[q] : h[q];
          found = true;
        }
  }
  compute_forces<false>(fx_.data(), fy_.data(), tq_.data());
}

void Engine::add_grain(const Grain& g) {
  if (g.id < 0) throw std::invalid_argument("grain ids must be >= 0");
  if (!(g.radius > 0) || !(g.mass > 0) || !(g.inertia > 0))
    throw std::invalid_argument("grain " + std::to_string(g.id) + " has a non-positive radius, mass or inertia");
  if (std::size_t(g.id) >= index_of_id_.size()) index_of_id_.resize(std::size_t(g.id) + 1, -1);
  if (index_of_id_[g.id] >= 0) throw std::invalid_argument("duplicate grain id " + std::to_string(g.id));
  index_of_id_[g.id] = std::int32_t(x_.size());
  id_.push_back(g.id);
  x_.push_back(g.x - width_ * std::floor(g.x / width_));
  y_.push_back(g.y);
  rot_.push_back(g.rotation);
  vx_.push_back(g.fixed ? 0.0 : g.vx);
  vy_.push_back(g.fixed ? 0.0 : g.vy);
  w_.push_back(g.fixed ? 0.0 : g.omega);
  fx_.push_back(0);
  fy_.push_back(0);
  tq_.push_back(0);
  r_.push_back(g.radius);
  m_.push_back(g.mass);
  inertia_.push_back(g.inertia);
  invm_.push_back(inverse_mass(g.mass, g.fixed));
  invI_.push_back(g.fixed ? 0.0 : 1.0 / g.inertia);
  gfx_.push_back(g.fixed ? 0.0 : g.mass * g_.x);
  gfy_.push_back(g.fixed ? 0.0 : g.mass * g_.y);
  xref_.push_back(x_.back());
  yref_.push_back(g.y);
  max_radius_ = std::max(max_radius_, g.radius);
  if (!g.fixed) ++mobile_;
  if (!activity_.empty()) {  // a new grain is active (its pairs come with the next rebuild)
    activity_.push_back(g.fixed ? frozen : active);
    if (!g.fixed) active_.push_back(std::int32_t(x_.size() - 1));
  }
  need_rebuild_ = true;
}

std::int32_t Engine::index_of(std::int64_t id) const {
  if (id < 0 || std::size_t(id) >= index_of_id_.size() || index_of_id_[id] < 0)
    throw std::invalid_argument("no grain with id " + std::to_string(id));
  return index_of_id_[id];
}

void Engine::set_external_force(std::int64_t id, double fx, double fy) {
  index_of(id);
  for (External& e : external_)
    if (e.id == id) {
      e.fx = fx, e.fy = fy;
      return;
    }
  external_.push_back({id, fx, fy});
}

void Engine::zero_velocities() {
  std::fill(vx_.begin(), vx_.end(), 0.0);
  std::fill(vy_.begin(), vy_.end(), 0.0);
  std::fill(w_.begin(), w_.end(), 0.0);
}

void Engine::renumber() {
  const auto order = cells_.cell_order(x_, y_, width_, 2 * max_radius_ + skin_);
  const auto permute = [&](auto& v) {
    auto old = v;
    for (std::size_t k = 0; k < order.size(); ++k) v[k] = old[order[k]];
  };
  permute(id_), permute(x_), permute(y_), permute(rot_), permute(vx_), permute(vy_), permute(w_);
  permute(fx_), permute(fy_), permute(tq_), permute(r_), permute(m_), permute(inertia_), permute(invm_);
  permute(invI_), permute(gfx_), permute(gfy_);
  if (!activity_.empty()) permute(activity_);
  for (std::size_t k = 0; k < id_.size(); ++k) index_of_id_[id_[k]] = std::int32_t(k);
}

void Engine::rebuild() {
  const std::size_t n = x_.size();
  // Old history, per grain id, both directions (the elongation is symmetric
  // under i <-> j: normal and tangent both flip; the rolling elongation
  // changes sign: the law's history_parity).
  struct Slot {
    std::int64_t partner;
    double h[max_law_history];
  };
  const int nh = law_history_;
  const double* parity = std::visit([](const auto& l) -> const double* { return l.history_parity; }, law_);
  std::vector<std::vector<Slot>> history;
  if (!pairs_.start.empty()) {
    history.resize(index_of_id_.size());
    const std::size_t old_n = pairs_.start.size() - 1;
    for (std::size_t i = 0; i < old_n; ++i)
      for (std::int32_t k = pairs_.start[i]; k < pairs_.start[i + 1]; ++k) {
        const double* h = &history_[std::size_t(k) * nh];
        if (std::all_of(h, h + nh, [](double v) { return v == 0; })) continue;
        Slot forward{id_[pairs_.j[k]], {}}, backward{id_[i], {}};
        for (int q = 0; q < nh; ++q) forward.h[q] = h[q], backward.h[q] = parity[q] * h[q];
        history[id_[i]].push_back(forward);
        history[id_[pairs_.j[k]]].push_back(backward);
      }
  }
  for (std::size_t i = 0; i < n; ++i) x_[i] -= width_ * std::floor(x_[i] / width_);
  if (rebuilds_ % renumber_every_ == 0) renumber();
  cells_.build(x_, y_, r_, invm_, width_, skin_, max_radius_, pairs_);
  history_.assign(pairs_.j.size() * std::size_t(nh), 0.0);
  constants_.resize(pairs_.j.size() * std::size_t(law_constants_));
  std::visit(
      [&](const auto& law) {
        for (std::size_t i = 0; i < n; ++i)
          for (std::int32_t k = pairs_.start[i]; k < pairs_.start[i + 1]; ++k)
            law.pair_constants(pair_info(r_, invm_, invI_, i, std::size_t(pairs_.j[k])),
                               &constants_[std::size_t(k) * law_constants_]);
      },
      law_);
  if (!history.empty())
    for (std::size_t i = 0; i < n; ++i) {
      const auto& h = history[id_[i]];
      if (h.empty()) continue;
      for (std::int32_t k = pairs_.start[i]; k < pairs_.start[i + 1]; ++k) {
        const std::int64_t pj = id_[pairs_.j[k]];
        for (const Slot& s : h)
          if (s.partner == pj) std::copy(s.h, s.h + nh, &history_[std::size_t(k) * nh]);
      }
    }
  xref_ = x_;
  yref_ = y_;
  ++rebuilds_;
  need_rebuild_ = false;
  if (!activity_.empty()) reindex_active_set();
}

void Engine::apply_body_forces(double* fx, double* fy, double* tq) const {
  const std::size_t n = x_.size();
  for (std::size_t i = 0; i < n; ++i) {
    fx[i] = gfx_[i];
    fy[i] = gfy_[i];
    tq[i] = 0;
  }
  for (const External& e : external_) {
    const std::int32_t i = index_of_id_[e.id];
    fx[i] += e.fx;
    fy[i] += e.fy;
  }
}

template <bool Static>
void Engine::compute_forces(double* fx, double* fy, double* tq) {
  std::visit([&](const auto& law) { force_loop<std::decay_t<decltype(law)>, Static>(law, fx, fy, tq); }, law_);
}

template <class Law, bool Static>
void Engine::force_loop(const Law& law, double* __restrict fx, double* __restrict fy, double* __restrict tq) {
  constexpr int NC = Law::constants, NH = Law::history;
  apply_body_forces(fx, fy, tq);
  const std::size_t n = x_.size();
  const double* __restrict x = x_.data();
  const double* __restrict y = y_.data();
  const double* __restrict vx = vx_.data();
  const double* __restrict vy = vy_.data();
  const double* __restrict w = w_.data();
  const double* __restrict r = r_.data();
  const double* __restrict constants = constants_.data();
  const std::int32_t* __restrict start = pairs_.start.data();
  const std::int32_t* __restrict pj = pairs_.j.data();
  const double* __restrict shift = pairs_.shift.data();
  double* __restrict history = history_.data();
  const double dt = dt_;
  for (std::size_t i = 0; i < n; ++i) {
    const detail::PairGrain gi{x[i], y[i], r[i], vx[i], vy[i], w[i]};
    double fxi = 0, fyi = 0, tqi = 0;
    for (std::int32_t k = start[i]; k < start[i + 1]; ++k) {
      const std::int32_t j = pj[k];
      detail::PairResult f;
      if (!detail::pair_force<Law, Static>(law, gi, j, shift[k], x, y, vx, vy, w, r, constants + std::size_t(k) * NC,
                                           history + std::size_t(k) * NH, dt, f))
        continue;
      fx[j] += f.fx;
      fy[j] += f.fy;
      tq[j] += f.tq_j;
      fxi -= f.fx;
      fyi -= f.fy;
      tqi += f.tq_i;
      if constexpr (Law::rolling) {
        tq[j] += f.mr;
        tqi -= f.mr;
      }
    }
    fx[i] += fxi;
    fy[i] += fyi;
    tq[i] += tqi;
  }
}

void Engine::half_kick(double h) {
  const std::size_t n = x_.size();
  double* __restrict vx = vx_.data();
  double* __restrict vy = vy_.data();
  double* __restrict w = w_.data();
  const double* __restrict fx = fx_.data();
  const double* __restrict fy = fy_.data();
  const double* __restrict tq = tq_.data();
  const double* __restrict invm = invm_.data();
  const double* __restrict invI = invI_.data();
  for (std::size_t i = 0; i < n; ++i) {
    vx[i] += h * fx[i] * invm[i];
    vy[i] += h * fy[i] * invm[i];
    w[i] += h * tq[i] * invI[i];
  }
}

void Engine::drift(double h) {
  const std::size_t n = x_.size();
  double* __restrict x = x_.data();
  double* __restrict y = y_.data();
  double* __restrict rot = rot_.data();
  const double* __restrict vx = vx_.data();
  const double* __restrict vy = vy_.data();
  const double* __restrict w = w_.data();
  const double* __restrict xr = xref_.data();
  const double* __restrict yr = yref_.data();
  double max_d2 = 0, sum_vx = 0;
  for (std::size_t i = 0; i < n; ++i) {
    x[i] += h * vx[i];
    y[i] += h * vy[i];
    rot[i] += h * w[i];
    sum_vx += vx[i];
    const double ddx = x[i] - xr[i], ddy = y[i] - yr[i];
    max_d2 = std::max(max_d2, ddx * ddx + ddy * ddy);
  }
  if (mobile_) mean_disp_t_ += h * sum_vx / double(mobile_);
  if (max_d2 > 0.25 * skin_ * skin_) need_rebuild_ = true;
}

void Engine::step() {
  if (!activity_.empty()) return step_active();
  half_kick(0.5 * dt_);
  drift(dt_);
  if (need_rebuild_) rebuild();
  compute_forces<false>(fx_.data(), fy_.data(), tq_.data());
  half_kick(0.5 * dt_);
  time_ += dt_;
  ++steps_;
}

void Engine::run(long steps) {
  for (long s = 0; s < steps; ++s) step();
}

double Engine::kinetic_energy_per_grain() const {
  double ke = 0;
  for (std::size_t i = 0; i < x_.size(); ++i)
    if (invm_[i] > 0) ke += 0.5 * m_[i] * (vx_[i] * vx_[i] + vy_[i] * vy_[i]) + 0.5 * inertia_[i] * w_[i] * w_[i];
  return mobile_ ? ke / double(mobile_) : 0.0;
}

StaticResidual Engine::static_residual() {
  if (need_rebuild_) rebuild();
  const std::size_t n = x_.size();
  sfx_.resize(n), sfy_.resize(n), stq_.resize(n);
  compute_forces<true>(sfx_.data(), sfy_.data(), stq_.data());
  StaticResidual r;
  for (std::size_t i = 0; i < n; ++i) {
    if (invm_[i] == 0) continue;
    r.max_force = std::max(r.max_force, sfx_[i] * sfx_[i] + sfy_[i] * sfy_[i]);
    r.max_torque = std::max(r.max_torque, std::abs(stq_[i]));
  }
  r.max_force = std::sqrt(r.max_force);
  return r;
}

RelaxResult Engine::relax(const RelaxOptions& o) {
  // FIRE (Bitzek et al., PRL 97, 170201, 2006) on translations and rotations;
  // rotations enter the power and the mixing with the lever length 1/2.
  const double dt0 = dt_, dt_max = o.dt_max_factor * dt0;
  const double alpha0 = 0.1, f_inc = 1.1, f_dec = 0.5, f_alpha = 0.99;
  const int n_min = 5;
  double alpha = alpha0;
  int since_negative = 0;
  const double disp0 = mean_disp_t_;
  RelaxResult out;
  const std::size_t n = x_.size();
  const double L = 0.5;
  for (long s = 0;; ++s) {
    if (s % o.check_every == 0) {
      const StaticResidual res = static_residual();
      out.steps = s;
      out.max_force = res.max_force;
      out.max_torque = res.max_torque;
      out.kinetic_energy_per_grain = kinetic_energy_per_grain();
      if (o.progress && s % (o.check_every * 400) == 0) o.progress(s, res.max_force);
      if (res.max_force < o.rest.force && res.max_torque < o.rest.torque &&
          out.kinetic_energy_per_grain < o.rest.kinetic_energy) {
        out.status = RelaxStatus::at_rest;
        break;
      }
      if (s >= o.max_steps || std::abs(mean_disp_t_ - disp0) > o.flow_distance) {
        out.status = RelaxStatus::flowing;
        break;
      }
    }
    // One velocity-Verlet step, then FIRE's velocity modification.
    step();
    double P = 0, vv = 0, ff = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (invm_[i] == 0) continue;
      P += fx_[i] * vx_[i] + fy_[i] * vy_[i] + tq_[i] * w_[i];
      vv += vx_[i] * vx_[i] + vy_[i] * vy_[i] + L * L * w_[i] * w_[i];
      ff += fx_[i] * fx_[i] + fy_[i] * fy_[i] + tq_[i] * tq_[i] / (L * L);
    }
    if (P > 0) {
      const double scale = ff > 0 ? alpha * std::sqrt(vv / ff) : 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        if (invm_[i] == 0) continue;
        vx_[i] = (1 - alpha) * vx_[i] + scale * fx_[i];
        vy_[i] = (1 - alpha) * vy_[i] + scale * fy_[i];
        w_[i] = (1 - alpha) * w_[i] + scale * tq_[i] / (L * L);
      }
      if (++since_negative > n_min) {
        dt_ = std::min(dt_ * f_inc, dt_max);
        alpha *= f_alpha;
      }
    } else {
      since_negative = 0;
      dt_ *= f_dec;
      alpha = alpha0;
      zero_velocities();
    }
  }
  dt_ = dt0;
  return out;
}

Packing Engine::packing() const {
  Packing p = model_;
  const std::size_t n = x_.size();
  std::vector<std::int32_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) { return id_[a] < id_[b]; });
  std::vector<std::int64_t> rank(n);
  p.grains.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::int32_t i = order[k];
    rank[i] = std::int64_t(k);
    Grain& g = p.grains[k];
    g.id = id_[i];
    g.radius = r_[i];
    g.mass = m_[i];
    g.inertia = inertia_[i];
    g.x = x_[i] - width_ * std::floor(x_[i] / width_);
    if (g.x >= width_) g.x = 0;  // -tiny + width rounds to width
    g.y = y_[i];
    g.rotation = rot_[i];
    g.vx = vx_[i];
    g.vy = vy_[i];
    g.omega = w_[i];
    g.fixed = invm_[i] == 0;
  }
  for (std::size_t i = 0; i < n; ++i)
    for (std::int32_t k = pairs_.start[i]; k < pairs_.start[i + 1]; ++k) {
      const std::int32_t j = pairs_.j[k];
      const double dx = x_[j] + pairs_.shift[k] - x_[i], dy = y_[j] - y_[i], rs = r_[i] + r_[j];
      if (dx * dx + dy * dy < rs * rs) {
        const double* h = &history_[std::size_t(k) * law_history_];
        p.contacts.push_back({rank[i], rank[j], 0, 0, h[0], 0, law_history_ > 1 ? h[1] : 0.0});
      }
    }
  std::sort(p.contacts.begin(), p.contacts.end(),
            [](const Contact& a, const Contact& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
  // fn, ft (and mr) from the exported (wrapped) state with the undamped law.
  p.contacts = compute_contact_forces(p).contacts;
  return p;
}

}  // namespace granular::dem
