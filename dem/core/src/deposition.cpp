#include "dem_core/deposition.hpp"

#include "protocols/protocols.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granular::dem {

std::unique_ptr<Deposition> make_deposition(const PrepareOptions& o, double width, Random& rng) {
  switch (o.protocol) {
    case Protocol::GG: return make_grain_by_grain(o, width, rng);
    case Protocol::GG_strict: return make_strict_grain_by_grain(o, width, rng);
    case Protocol::RL: return make_showers(o, width, rng);
    case Protocol::RL_rain: return make_rain(o, width, rng);
  }
  throw std::logic_error("unhandled protocol");
}

namespace deposition {

Grain make_grain(std::int64_t id, double diameter, const SizeLaw& sizes, double x, double y, bool fixed) {
  Grain g;
  g.id = id;
  g.radius = diameter / 2;
  g.mass = sizes.mass(diameter);
  g.inertia = g.mass * g.radius * g.radius / 2;
  g.x = x;
  g.y = y;
  g.fixed = fixed;
  return g;
}

SurfaceProfile::SurfaceProfile(const std::vector<double>& x, const std::vector<double>& y,
                               const std::vector<double>& r, double width, double bin_width,
                               const std::vector<char>& skip)
    : width_(width) {
  const int nb = std::max(1, int(std::round(width / bin_width)));
  bin_w_ = width / nb;
  top_.assign(nb, -1e300);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!skip.empty() && skip[i]) continue;
    const double xc = x[i] - width * std::floor(x[i] / width);
    const int b0 = int(std::floor((xc - r[i]) / bin_w_)), b1 = int(std::floor((xc + r[i]) / bin_w_));
    for (int b = b0; b <= b1; ++b) {
      const double dx = (b + 0.5) * bin_w_ - xc;
      const double t = y[i] + std::sqrt(std::max(0.0, r[i] * r[i] - dx * dx));
      double& slot = top_[((b % nb) + nb) % nb];
      slot = std::max(slot, t);
    }
  }
}

double SurfaceProfile::ground(double x, double d) const {
  const int nb = int(top_.size());
  const int b0 = int(std::floor((x - d / 2) / bin_w_)), b1 = int(std::floor((x + d / 2) / bin_w_));
  double g = -1e300;
  for (int b = b0; b <= b1; ++b) g = std::max(g, top_[((b % nb) + nb) % nb]);
  return g;
}

double SurfaceProfile::highest() const { return *std::max_element(top_.begin(), top_.end()); }

double max_overlap(const Engine& e) {
  const Packing p = e.packing();
  double worst = 0;
  for (const Contact& c : p.contacts) worst = std::max(worst, c.fn / p.law.kn);
  return worst;
}

double max_speed(const Engine& e) {
  double v2 = 0;  // fixed and frozen grains have zero velocity
  const auto speed2 = [&](std::size_t i) { return e.vx()[i] * e.vx()[i] + e.vy()[i] * e.vy()[i]; };
  if (e.active_set_on())
    for (const std::int32_t i : e.active_grains()) v2 = std::max(v2, speed2(std::size_t(i)));
  else
    for (std::size_t i = 0; i < e.size(); ++i) v2 = std::max(v2, speed2(i));
  return std::sqrt(v2);
}

int count_faster(const Engine& e, double speed) {
  int n = 0;
  for (std::size_t i = 0; i < e.size(); ++i) n += e.vx()[i] * e.vx()[i] + e.vy()[i] * e.vy()[i] > speed * speed;
  return n;
}

}  // namespace deposition
}  // namespace granular::dem
