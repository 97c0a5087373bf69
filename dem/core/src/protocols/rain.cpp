// RL-rain: a dilute, steady rain.  Grains are released one by one at random t,
// at rest, `height` above the top of the highest landed grain, at the rate
// phi sqrt(2 g height) L / <a> of a rain of volume fraction phi falling at its
// impact speed; a release point is redrawn if it overlaps a grain in flight.
// A grain counts as in flight for 1.2 times its free-fall time.
#include "protocols/protocols.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granular::dem {
namespace {

class Rain : public DepositionProtocol {
public:
  Rain(const PrepareOptions& o, double width, Random& rng) : DepositionProtocol(o, width, rng), p_(o.rain) {}

  DepositionRecord deposit(Engine& e) override {
    struct InFlight {
      std::int64_t id;
      double since;
    };
    DepositionRecord rec;
    std::vector<InFlight> flying;
    const std::int64_t first_id = std::int64_t(e.size());
    const double feed = 0.05;
    const long feed_steps = std::max(1L, long(std::lround(feed / e.dt())));
    const double land_time = 1.2 * std::sqrt(2 * (p_.height + o_.sizes.d_max) / o_.gravity);
    const double rate = p_.phi * std::sqrt(2 * o_.gravity * p_.height) * width_ / o_.sizes.mean_area();
    double owed = 0;
    int released = 0;
    std::vector<char> skip;
    while (released < o_.grains) {
      flying.erase(std::remove_if(flying.begin(), flying.end(),
                                  [&](const InFlight& f) { return e.time() - f.since > land_time; }),
                   flying.end());
      skip.assign(e.size(), 0);
      for (const InFlight& f : flying) skip[e.index_of(f.id)] = 1;
      const double y0 = deposition::SurfaceProfile(e.x(), e.y(), e.radius(), width_, 1.0, skip).highest() + p_.height;
      owed += rate * e.dt() * double(feed_steps);
      for (; owed >= 1 && released < o_.grains; owed -= 1) {
        const double d = rng_.uniform(o_.sizes.d_min, o_.sizes.d_max);
        double x = 0;
        for (int attempt = 0;; ++attempt) {
          if (attempt > 10000) throw std::runtime_error("RL-rain: no free release point (--rain-phi too high?)");
          x = rng_.uniform(0, width_);
          if (clear(e, flying, x, y0 + d / 2, d / 2)) break;
        }
        e.add_grain(deposition::make_grain(first_id + released, d, o_.sizes, x, y0 + d / 2, false));
        flying.push_back({first_id + released, e.time()});
        rec.max_in_flight = std::max(rec.max_in_flight, int(flying.size()));
        ++released;
      }
      e.run(feed_steps);
      report(released);
      if (e.steps() % (feed_steps * 200) < feed_steps)
        rec.max_overlap = std::max(rec.max_overlap, deposition::max_overlap(e));
    }
    const long land_steps = long(std::ceil(land_time / e.dt()));
    for (long k = 0; k < land_steps; k += 1000) e.run(std::min(1000L, land_steps - k));
    rec.max_overlap = std::max(rec.max_overlap, deposition::max_overlap(e));
    return rec;
  }

private:
  const RainOptions& p_;

  template <class List>
  bool clear(const Engine& e, const List& flying, double x, double y, double r) const {
    for (const auto& f : flying) {
      const std::int32_t i = e.index_of(f.id);
      const double dx = std::remainder(e.x()[i] - x, width_), dy = e.y()[i] - y, rs = e.radius()[i] + r;
      if (dx * dx + dy * dy < rs * rs) return false;
    }
    return true;
  }
};

}  // namespace

std::unique_ptr<Deposition> make_rain(const PrepareOptions& o, double width, Random& rng) {
  return std::make_unique<Rain>(o, width, rng);
}

}  // namespace granular::dem
