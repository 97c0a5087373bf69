// GG: grains at random t, each spacing apart from every grain still in flight,
// so that many fall at once at well separated places (about 40 for 3600 grains).
#include "protocols/protocols.hpp"

#include <algorithm>
#include <cmath>

namespace granular::dem {
namespace {

class GrainByGrain : public DepositionProtocol {
public:
  GrainByGrain(const PrepareOptions& o, double width, Random& rng) : DepositionProtocol(o, width, rng), p_(o.gg) {}

  DepositionRecord deposit(Engine& e) override {
    struct InFlight {
      std::int64_t id;
      double x, since;
    };
    DepositionRecord rec;
    std::vector<InFlight> flying;
    const std::int64_t first_id = std::int64_t(e.size());
    std::int64_t next_id = first_id;
    const std::int64_t last_id = next_id + o_.grains;
    const long feed_every = std::max(1L, long(std::lround(0.05 / e.dt())));
    const int tries = std::max(1, int(width_ / p_.spacing));
    while (next_id < last_id || !flying.empty()) {
      flying.erase(std::remove_if(flying.begin(), flying.end(),
                                  [&](const InFlight& f) {
                                    const std::int32_t i = e.index_of(f.id);
                                    const double v = std::hypot(e.vx()[i], e.vy()[i]);
                                    return (e.time() - f.since > 0.5 && v < p_.settle_speed) ||
                                           e.time() - f.since > p_.settle_time;
                                  }),
                    flying.end());
      if (next_id < last_id) {
        const deposition::SurfaceProfile surface(e.x(), e.y(), e.radius(), width_, 0.25);
        for (int t = 0; t < tries && next_id < last_id; ++t) {
          const double x = rng_.uniform(0, width_);
          bool free = true;
          for (const InFlight& f : flying)
            if (std::abs(std::remainder(x - f.x, width_)) < p_.spacing) free = false;
          if (!free) continue;
          const double d = rng_.uniform(o_.sizes.d_min, o_.sizes.d_max);
          const double y = surface.ground(x, d) + p_.drop_gap + d / 2;
          e.add_grain(deposition::make_grain(next_id, d, o_.sizes, x, y, false));
          flying.push_back({next_id, x, e.time()});
          rec.max_in_flight = std::max(rec.max_in_flight, int(flying.size()));
          ++next_id;
        }
      }
      e.run(feed_every);
      report(next_id - first_id);
      if (e.steps() % (feed_every * 200) < feed_every)
        rec.max_overlap = std::max(rec.max_overlap, deposition::max_overlap(e));
    }
    return rec;
  }

private:
  const GrainByGrainOptions& p_;
};

}  // namespace

std::unique_ptr<Deposition> make_grain_by_grain(const PrepareOptions& o, double width, Random& rng) {
  return std::make_unique<GrainByGrain>(o, width, rng);
}

}  // namespace granular::dem
