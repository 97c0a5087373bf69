#include "dem_analysis/micro.hpp"

#include "dem_core/contact_forces.hpp"
#include "dem_core/gravity.hpp"
#include "dem_core/preparation.hpp"
#include "dem_analysis/stiffness.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace granular::dem {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool carries(const Contact& c) { return c.fn > 0; }

// Area of a disc (centre height y, radius R) between the heights lo and hi.
double strip_area(double y, double R, double lo, double hi) {
  auto below = [&](double level) {
    const double u = std::clamp((level - y) / R, -1.0, 1.0);
    return R * R * (u * std::sqrt(1 - u * u) + std::asin(u) + M_PI / 2);
  };
  return below(hi) - below(lo);
}

double volume_fraction(const Packing& p, double lo, double hi) {
  double area = 0;
  for (const Grain& g : p.grains) area += strip_area(g.y, g.radius, lo, hi);
  return area / (p.width * (hi - lo));
}

std::vector<int> contact_counts(const Packing& p) {
  std::vector<int> z(p.grains.size(), 0);
  for (const Contact& c : p.contacts)
    if (carries(c)) {
      ++z[static_cast<std::size_t>(c.i)];
      ++z[static_cast<std::size_t>(c.j)];
    }
  return z;
}

// What the bulk statistics and the height profiles read of one load-bearing contact.
struct ContactSample {
  double y;      // height of the contact point
  double angle;  // of the normal from n, positive toward +t (rad)
  double ratio;  // mobilisation |ft| / (mu fn), at most 1
};

std::vector<ContactSample> load_bearing_contacts(const Packing& p) {
  std::vector<ContactSample> samples;
  samples.reserve(p.contacts.size());
  for (const Contact& c : p.contacts) {
    if (!carries(c)) continue;
    const ContactGeometry geo = contact_geometry(p, c);
    samples.push_back({p.grains[static_cast<std::size_t>(c.i)].y + geo.l_i * geo.ny, std::atan2(geo.nx, geo.ny),
                       std::min(1.0, std::abs(c.ft) / (p.law.mu * c.fn))});
  }
  return samples;
}

// Angle in degrees reduced to (-90, 90].
double reduce_half_turn(double deg) {
  double a = std::fmod(deg, 180.0);
  if (a <= -90) a += 180;
  if (a > 90) a -= 180;
  return a;
}

}  // namespace

std::vector<std::size_t> surface_grains(const Packing& p) {
  if (!(p.width > 0)) throw std::invalid_argument("surface grains need a periodic width");
  double r_max = 0;
  for (const Grain& g : p.grains) r_max = std::max(r_max, g.radius);
  // Columns at least 2 R_max wide: a grain's overlapping neighbours in t lie
  // in its own or the adjacent columns.
  const int columns = std::max(1, static_cast<int>(std::floor(p.width / (2 * r_max))));
  const double column_width = p.width / columns;
  std::vector<std::vector<std::size_t>> column(static_cast<std::size_t>(columns));
  auto column_of = [&](double x) {
    const double wrapped = x - p.width * std::floor(x / p.width);
    return std::min(columns - 1, static_cast<int>(wrapped / column_width));
  };
  for (std::size_t k = 0; k < p.grains.size(); ++k)
    if (!p.grains[k].fixed) column[static_cast<std::size_t>(column_of(p.grains[k].x))].push_back(k);
  std::vector<std::size_t> top;
  for (std::size_t k = 0; k < p.grains.size(); ++k) {
    const Grain& g = p.grains[k];
    if (g.fixed) continue;
    const int c = column_of(g.x);
    std::vector<int> near{c, (c + 1) % columns, (c + columns - 1) % columns};
    std::sort(near.begin(), near.end());
    near.erase(std::unique(near.begin(), near.end()), near.end());  // few columns: visit each once
    bool covered = false;
    for (int nc : near)
      for (std::size_t m : column[static_cast<std::size_t>(nc)]) {
        const Grain& o = p.grains[m];
        covered |= m != k && o.y > g.y && std::abs(periodic_dx(o.x - g.x, p.width)) < g.radius + o.radius;
      }
    if (!covered) top.push_back(k);
  }
  return top;
}

std::size_t surface_grain_near(const Packing& p, double x_target, int min_contacts) {
  const std::vector<int> z = contact_counts(p);
  std::size_t best = p.grains.size();
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t k : surface_grains(p)) {
    const double d = std::abs(periodic_dx(p.grains[k].x - x_target, p.width));
    if (z[k] >= min_contacts && d < best_distance) {
      best = k;
      best_distance = d;
    }
  }
  if (best == p.grains.size())
    throw std::runtime_error("no surface grain with at least " + std::to_string(min_contacts) + " contacts");
  return best;
}

std::vector<char> find_rattlers(const Packing& p, double rattler_load) {
  const std::size_t n = p.grains.size();
  const Vec2 g = gravity_vector(1.0, p.alpha_deg);  // unit vector along gravity
  std::vector<double> pushed_down(n, 0.0);
  for (const Contact& c : p.contacts) {
    if (!carries(c)) continue;
    const ContactGeometry geo = contact_geometry(p, c);
    const double fx = c.fn * geo.nx + c.ft * geo.tx(), fy = c.fn * geo.ny + c.ft * geo.ty();  // on j
    const double along_g = fx * g.x + fy * g.y;
    pushed_down[static_cast<std::size_t>(c.j)] += std::max(0.0, along_g);
    pushed_down[static_cast<std::size_t>(c.i)] += std::max(0.0, -along_g);
  }
  std::vector<char> rattler(n, 0);
  for (std::size_t k = 0; k < n; ++k)
    rattler[k] = !p.grains[k].fixed && pushed_down[k] < rattler_load * p.grains[k].mass * p.gravity;
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<int> held(n, 0);
    for (const Contact& c : p.contacts) {
      const auto i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
      if (!carries(c) || rattler[i] || rattler[j]) continue;
      ++held[i];
      ++held[j];
    }
    for (std::size_t k = 0; k < n; ++k)
      if (!p.grains[k].fixed && !rattler[k] && held[k] < 2) rattler[k] = changed = true;
  }
  return rattler;
}

double FabricFit::density(double a) const {
  return (1 + 2 * (c2 * std::cos(2 * a) + s2 * std::sin(2 * a) + c4 * std::cos(4 * a) + s4 * std::sin(4 * a))) /
         (2 * M_PI);
}

FabricFit fit_fabric(double c2, double s2, double c4, double s4) {
  FabricFit f;
  f.c2 = c2;
  f.s2 = s2;
  f.c4 = c4;
  f.s4 = s4;
  f.a2 = 2 * std::hypot(c2, s2);
  f.theta2_deg = reduce_half_turn(std::atan2(s2, c2) / 2 * 180 / M_PI);
  f.a4 = 2 * std::hypot(c4, s4);
  f.theta4_deg = std::atan2(s4, c4) / 4 * 180 / M_PI;
  // Extrema of P over one period, on a 0.01 deg grid (P has at most two maxima).
  const int steps = 18000;
  std::vector<double> value(steps);
  for (int k = 0; k < steps; ++k) value[static_cast<std::size_t>(k)] = f.density((-90 + 0.01 * k) * M_PI / 180);
  std::vector<std::pair<double, double>> maxima, minima;  // (value, angle)
  for (int k = 0; k < steps; ++k) {
    const double v = value[static_cast<std::size_t>(k)], prev = value[static_cast<std::size_t>((k + steps - 1) % steps)],
                 next = value[static_cast<std::size_t>((k + 1) % steps)];
    const double angle = reduce_half_turn(-90 + 0.01 * k);
    if (v > prev && v >= next) maxima.emplace_back(v, angle);
    if (v < prev && v <= next) minima.emplace_back(v, angle);
  }
  auto pick = [](std::vector<std::pair<double, double>> extrema, bool largest) {
    std::sort(extrema.begin(), extrema.end(), [&](auto& a, auto& b) { return largest ? a.first > b.first : a.first < b.first; });
    std::array<double, 2> out{kNaN, kNaN};
    if (extrema.size() >= 2) out = {extrema[0].second, extrema[1].second};
    else if (extrema.size() == 1) out[0] = extrema[0].second;
    if (out[0] > out[1]) std::swap(out[0], out[1]);
    return out;
  };
  f.lobes_deg = pick(maxima, true);
  f.gaps_deg = pick(minima, false);
  return f;
}

SnapshotMicro analyse_microstructure(const Packing& p, const MicroOptions& o) {
  if (!(p.width > 0)) throw std::invalid_argument("microstructure: packing without a periodic width");
  if (o.mobilisation_bins < 1 || o.angle_bins < 1 || !(o.profile_bin > 0))
    throw std::invalid_argument("microstructure: bin counts and widths must be positive");
  SnapshotMicro m;
  double base_top = 0, lowest = std::numeric_limits<double>::infinity();
  std::size_t fixed = 0;
  for (const Grain& g : p.grains) {
    lowest = std::min(lowest, g.y - g.radius);
    if (g.fixed) {
      base_top += g.y + g.radius;
      ++fixed;
    }
  }
  m.base_level = fixed ? base_top / static_cast<double>(fixed) : lowest;
  const std::vector<std::size_t> top = surface_grains(p);
  if (top.empty()) throw std::runtime_error("microstructure: packing has no mobile grain");
  for (std::size_t k : top) m.surface_level += p.grains[k].y + p.grains[k].radius;
  m.surface_level /= static_cast<double>(top.size());
  m.h = layer_thickness(p);
  const double lo = m.base_level + o.exclude_base, hi = m.surface_level - o.exclude_surface;
  if (!(hi > lo))
    throw std::runtime_error("microstructure: layer (h = " + std::to_string(m.h) + ") too thin for the bulk band");

  m.phi = volume_fraction(p, lo, hi);
  const std::vector<int> z = contact_counts(p);
  const std::vector<char> rattler = find_rattlers(p, o.rattler_load);
  std::vector<int> z_star(p.grains.size(), 0);
  for (const Contact& c : p.contacts)
    if (carries(c) && !rattler[static_cast<std::size_t>(c.i)] && !rattler[static_cast<std::size_t>(c.j)]) {
      ++z_star[static_cast<std::size_t>(c.i)];
      ++z_star[static_cast<std::size_t>(c.j)];
    }
  long bulk = 0, rattlers = 0, sum_z = 0, sum_z_star = 0;
  for (std::size_t k = 0; k < p.grains.size(); ++k) {
    const Grain& g = p.grains[k];
    if (g.fixed || g.y < lo || g.y >= hi) continue;
    ++bulk;
    sum_z += z[k];
    if (rattler[k]) ++rattlers;
    else sum_z_star += z_star[k];
  }
  m.bulk_grains = bulk;
  m.Z = bulk ? double(sum_z) / double(bulk) : kNaN;
  m.Z_star = bulk > rattlers ? double(sum_z_star) / double(bulk - rattlers) : kNaN;
  m.rattler_fraction = bulk ? double(rattlers) / double(bulk) : kNaN;

  // Bulk contacts: mobilisation and orientation.
  m.mobilisation_density.assign(static_cast<std::size_t>(o.mobilisation_bins), 0.0);
  m.angle_density.assign(static_cast<std::size_t>(o.angle_bins), 0.0);
  double sum_ratio = 0, c2 = 0, s2 = 0, c4 = 0, s4 = 0;
  long above = 0, sliding = 0;
  const double angle_bin = 2 * M_PI / o.angle_bins;
  const std::vector<ContactSample> samples = load_bearing_contacts(p);
  for (const ContactSample& c : samples) {
    if (c.y < lo || c.y >= hi) continue;
    ++m.bulk_contacts;
    sum_ratio += c.ratio;
    above += c.ratio > 0.9;
    sliding += c.ratio >= 1 - o.sliding_tolerance;
    m.mobilisation_density[std::min<std::size_t>(m.mobilisation_density.size() - 1,
                                                 static_cast<std::size_t>(c.ratio * o.mobilisation_bins))] += 1;
    const double a = c.angle;
    c2 += std::cos(2 * a);
    s2 += std::sin(2 * a);
    c4 += std::cos(4 * a);
    s4 += std::sin(4 * a);
    for (double b : {a, a + M_PI}) {  // n and -n
      const double wrapped = b - 2 * M_PI * std::floor((b + M_PI) / (2 * M_PI));
      const auto bin = std::min<std::size_t>(m.angle_density.size() - 1, static_cast<std::size_t>((wrapped + M_PI) / angle_bin));
      m.angle_density[bin] += 0.5;
    }
  }
  const double nc = static_cast<double>(m.bulk_contacts);
  if (m.bulk_contacts > 0) {
    m.mobilisation = sum_ratio / nc;
    m.above_09 = double(above) / nc;
    m.at_threshold = double(sliding) / nc;
    for (double& d : m.mobilisation_density) d *= o.mobilisation_bins / nc;
    for (double& d : m.angle_density) d /= nc * angle_bin;
    m.fabric = fit_fabric(c2 / nc, s2 / nc, c4 / nc, s4 / nc);
  } else {
    m.mobilisation = m.above_09 = m.at_threshold = kNaN;
    m.fabric = fit_fabric(kNaN, kNaN, kNaN, kNaN);
  }

  // Profiles versus height above the base level.
  const int bins = static_cast<int>(std::ceil((m.surface_level - m.base_level) / o.profile_bin));
  std::vector<long> count(static_cast<std::size_t>(std::max(bins, 0)), 0), contacts(count.size(), 0),
      fabric_contacts(count.size(), 0);
  std::vector<double> bin_c2(count.size(), 0), bin_s2(count.size(), 0), bin_ratio(count.size(), 0);
  std::vector<long> bin_above(count.size(), 0);
  for (const ContactSample& c : samples) {
    const double height = c.y - m.base_level;
    if (height < 0 || height >= bins * o.profile_bin) continue;
    const auto b = static_cast<std::size_t>(height / o.profile_bin);
    ++fabric_contacts[b];
    bin_c2[b] += std::cos(2 * c.angle);
    bin_s2[b] += std::sin(2 * c.angle);
    bin_ratio[b] += c.ratio;
    bin_above[b] += c.ratio > 0.9;
  }
  for (std::size_t k = 0; k < p.grains.size(); ++k) {
    const Grain& g = p.grains[k];
    const double height = g.y - m.base_level;
    if (g.fixed || height < 0 || height >= bins * o.profile_bin) continue;
    const auto b = static_cast<std::size_t>(height / o.profile_bin);
    ++count[b];
    contacts[b] += z[k];
  }
  for (int b = 0; b < bins; ++b) {
    ProfileRow row;
    row.y_lo = b * o.profile_bin;
    row.y_hi = (b + 1) * o.profile_bin;
    row.phi = volume_fraction(p, m.base_level + row.y_lo, m.base_level + row.y_hi);
    row.grains = count[static_cast<std::size_t>(b)];
    row.Z = row.grains ? double(contacts[static_cast<std::size_t>(b)]) / double(row.grains) : kNaN;
    row.contacts = fabric_contacts[static_cast<std::size_t>(b)];
    if (row.contacts > 0) {
      row.c2 = bin_c2[static_cast<std::size_t>(b)] / double(row.contacts);
      row.s2 = bin_s2[static_cast<std::size_t>(b)] / double(row.contacts);
      row.mobilisation = bin_ratio[static_cast<std::size_t>(b)] / double(row.contacts);
      row.above_09 = double(bin_above[static_cast<std::size_t>(b)]) / double(row.contacts);
    }
    m.profile.push_back(row);
  }
  return m;
}

}  // namespace granular::dem
