// RL: showers of grains placed by random sequential addition (no overlap) at
// volume fraction phi in a band of the full width 1 <d> above the highest
// grain, released together, each given the time to land before the next.
#include "protocols/protocols.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granular::dem {
namespace {

class Showers : public DepositionProtocol {
public:
  Showers(const PrepareOptions& o, double width, Random& rng) : DepositionProtocol(o, width, rng), p_(o.rl) {}

  DepositionRecord deposit(Engine& e) override {
    DepositionRecord rec;
    const std::int64_t first_id = std::int64_t(e.size());
    std::int64_t next_id = first_id;
    const int showers = std::max(1, p_.showers);
    const double gap = 1.0;
    for (int s = 0; s < showers; ++s) {
      const int count = o_.grains / showers + (s < o_.grains % showers ? 1 : 0);
      const double area = count * o_.sizes.mean_area();
      const double height = area / (p_.phi * width_);
      double top = -1e300;
      for (std::size_t i = 0; i < e.size(); ++i) top = std::max(top, e.y()[i] + e.radius()[i]);
      place_without_overlap(e, next_id, count, top + gap, height);
      rec.max_in_flight = std::max(rec.max_in_flight, count);
      next_id += count;
      const double fall = std::sqrt(2 * (height + gap) / o_.gravity);
      const long steps = long(std::ceil(1.2 * fall / e.dt()));
      for (long k = 0; k < steps; k += 1000) e.run(std::min(1000L, steps - k));
      rec.max_overlap = std::max(rec.max_overlap, deposition::max_overlap(e));
      report(next_id - first_id);
    }
    return rec;
  }

private:
  const ShowerOptions& p_;

  // Random sequential addition in [0, width) x [y0, y0 + height) with a cell grid.
  void place_without_overlap(Engine& e, std::int64_t first_id, int count, double y0, double height) {
    const double cell = o_.sizes.d_max;
    const int ncx = std::max(1, int(width_ / cell)), ncy = std::max(1, int(std::ceil(height / cell)) + 1);
    const double cw = width_ / ncx;
    std::vector<std::vector<int>> grid(std::size_t(ncx) * ncy);
    std::vector<double> px, py, pr;
    for (int k = 0; k < count; ++k) {
      for (int attempt = 0;; ++attempt) {
        if (attempt > 100000) throw std::runtime_error("RL: cannot place a shower without overlap (--rl-phi too high?)");
        const double d = rng_.uniform(o_.sizes.d_min, o_.sizes.d_max);
        const double x = rng_.uniform(0, width_), y = y0 + d / 2 + rng_.uniform(0, height);
        const int cx = std::min(ncx - 1, int(x / cw)), cy = std::min(ncy - 1, int((y - y0) / cell));
        bool ok = true;
        for (int ox = -1; ox <= 1 && ok; ++ox)
          for (int oy = -1; oy <= 1 && ok; ++oy) {
            const int gx = (cx + ox + ncx) % ncx, gy = cy + oy;
            if (gy < 0 || gy >= ncy) continue;
            for (int q : grid[std::size_t(gy) * ncx + gx]) {
              const double dx = std::remainder(px[q] - x, width_), dy = py[q] - y;
              if (dx * dx + dy * dy < (pr[q] + d / 2) * (pr[q] + d / 2)) {
                ok = false;
                break;
              }
            }
          }
        if (!ok) continue;
        grid[std::size_t(cy) * ncx + cx].push_back(int(px.size()));
        px.push_back(x), py.push_back(y), pr.push_back(d / 2);
        e.add_grain(deposition::make_grain(first_id + k, d, o_.sizes, x, y, false));
        break;
      }
    }
  }
};

}  // namespace

std::unique_ptr<Deposition> make_showers(const PrepareOptions& o, double width, Random& rng) {
  return std::make_unique<Showers>(o, width, rng);
}

}  // namespace granular::dem
