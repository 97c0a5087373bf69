// GG-strict: one grain at a time.  A grain enters at random t, its bottom
// drop_height above the local surface, at rest; the next one enters only when
// every mobile grain has been slower than rest_speed for 0.25 sqrt(d/g) (five
// checks: longer than a bouncing grain stays that slow at its apex), or after
// max_time (counted as a timeout).  A timeout while most grains move
// (flowing_fraction), once a row's worth of grains (L / <d>) is down, means
// the layer flows: the deposition stops.  Only the active grains are integrated
// (Engine::begin_active_set) unless active_speed is 0.
#include "protocols/protocols.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace granular::dem {
namespace {

class StrictGrainByGrain : public DepositionProtocol {
public:
  StrictGrainByGrain(const PrepareOptions& o, double width, Random& rng)
      : DepositionProtocol(o, width, rng), p_(o.gg_strict) {}

  DepositionRecord deposit(Engine& e) override {
    DepositionRecord rec;
    const std::int64_t first_id = std::int64_t(e.size());
    const long check_every = std::max(1L, long(std::lround(0.05 / e.dt())));
    const int quiet_checks = 5;
    const bool active_set = p_.active_speed > 0;
    if (active_set) e.begin_active_set({p_.active_speed, p_.active_force});
    for (int k = 0; k < o_.grains; ++k) {
      rec.max_in_flight = std::max(rec.max_in_flight, 1 + deposition::count_faster(e, p_.rest_speed));
      const deposition::SurfaceProfile surface(e.x(), e.y(), e.radius(), width_, 0.25);
      const double x = rng_.uniform(0, width_);
      const double d = rng_.uniform(o_.sizes.d_min, o_.sizes.d_max);
      const double y = surface.ground(x, d) + p_.drop_height + d / 2;
      e.add_grain(deposition::make_grain(first_id + k, d, o_.sizes, x, y, false));
      const double released = e.time();
      for (int quiet = 0; quiet < quiet_checks;) {
        e.run(check_every);
        quiet = deposition::max_speed(e) < p_.rest_speed ? quiet + 1 : 0;
        if (e.time() - released > p_.max_time) {
          ++rec.release_timeouts;
          if (o_.progress) o_.progress(timeout_message(e, k));
          // Once a row's worth of grains is down (before, lone grains roll on the bare base).
          const bool covered = (k + 1) * (o_.sizes.d_min + o_.sizes.d_max) / 2 >= width_;
          rec.stopped_flowing = covered && deposition::count_faster(e, p_.rest_speed) >
                                               p_.flowing_fraction * double(e.mobile_count());
          break;
        }
      }
      if (rec.stopped_flowing) {
        if (o_.progress) o_.progress("GG-strict: the layer flows; deposition stopped at " + std::to_string(k + 1) + " grains");
        break;
      }
      report(k + 1);
      if ((k + 1) % 100 == 0) rec.max_overlap = std::max(rec.max_overlap, deposition::max_overlap(e));
    }
    if (active_set) {
      const ActiveSetStats& s = e.active_set_stats();
      rec.mean_active = s.steps ? s.active_grain_steps / double(s.steps) : 0.0;
      rec.mean_halo = s.steps ? s.halo_grain_steps / double(s.steps) : 0.0;
      e.end_active_set();
    }
    return rec;
  }

private:
  const StrictGrainByGrainOptions& p_;

  static std::string timeout_message(const Engine& e, int k) {
    std::size_t fastest = 0;
    double v2 = 0;
    for (std::size_t i = 0; i < e.size(); ++i) {
      const double w2 = e.vx()[i] * e.vx()[i] + e.vy()[i] * e.vy()[i];
      if (w2 > v2) v2 = w2, fastest = i;
    }
    std::ostringstream msg;
    msg << "GG-strict: grain " << k << " released on timeout; grain " << e.ids()[fastest] << " at ("
        << e.x()[fastest] << ", " << e.y()[fastest] << ") still moves at " << std::sqrt(v2);
    return msg.str();
  }
};

}  // namespace

std::unique_ptr<Deposition> make_strict_grain_by_grain(const PrepareOptions& o, double width, Random& rng) {
  return std::make_unique<StrictGrainByGrain>(o, width, rng);
}

}  // namespace granular::dem
