// Helpers shared by the DEM tests: hand-built grains and boxes, and the files
// that the runs under test write.
#pragma once

#include "dem_core/engine.hpp"
#include "dem_core/packing.hpp"
#include "dem_response/resume.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>
#include <unistd.h>

namespace granular::dem::test_support {

// A uniform disc (moment of inertia m r^2 / 2) at rest at (x, y).
inline Grain disc(std::int64_t id, double radius, double mass, double x, double y, bool fixed = false) {
  Grain g{id, radius, mass, mass * radius * radius / 2, x, y};
  g.fixed = fixed;
  return g;
}

// A periodic box of this width, gravity and tilt, with no grains yet.
inline Packing empty_box(double width, double gravity, double alpha_deg, const ContactLaw& law) {
  Packing p;
  p.law = law;
  p.width = width;
  p.gravity = gravity;
  p.alpha_deg = alpha_deg;
  return p;
}

// A disc of radius r (m = 1) on the top of a fixed disc of radius base_radius
// >> r (a locally flat base), tilted by alpha and overlapping it by `overlap`:
// grain 0 the base at t = 3 base_radius, grain 1 the disc, no contact yet.
inline Packing disc_on_tilted_base(const ContactLaw& law, double alpha_deg, double base_radius, double r,
                                   double overlap) {
  Packing p = empty_box(6 * base_radius + 10, 1, alpha_deg, law);
  p.grains = {disc(0, base_radius, 1, 3 * base_radius, -base_radius, true),
              disc(1, r, 1, 3 * base_radius, r - overlap)};
  return p;
}

// The acceleration along t of grain k over the next T: the second difference
// of its positions at T/3, 2T/3 and T (positions, unlike velocities, hardly
// feel the undamped oscillation of a tangential spring).
inline double acceleration_along_t(Engine& e, std::size_t k, double T) {
  const long third = long(std::lround(T / 3 / e.dt()));
  double x[3];
  for (double& xk : x) {
    e.run(third);
    xk = e.packing().grains[k].x;
  }
  const double h = double(third) * e.dt();
  return (x[2] - 2 * x[1] + x[0]) / (h * h);
}

// The refusal of a rerun with other settings: the SettingsConflict that
// run() throws, or nothing and a failed expectation ("`what` was accepted").
template <class Run>
std::optional<SettingsConflict> refusal(const Run& run, const std::string& what) {
  try {
    run();
  } catch (const SettingsConflict& e) {
    return e;
  }
  ADD_FAILURE() << what << " was accepted";
  return std::nullopt;
}

// A conflict's differences as "key: wanted, found" lines, for one comparison.
inline std::vector<std::string> difference_lines(const SettingsConflict& conflict) {
  std::vector<std::string> lines;
  for (const SettingDifference& d : conflict.differences()) lines.push_back(d.key + ": " + d.wanted + ", " + d.found);
  return lines;
}

// The whole text of a file; a failed expectation if it cannot be read.
inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// /tmp/<prefix>_<pid>_<name>, emptied: removed, then created if `create`.
inline std::string fresh_dir(const std::string& prefix, const std::string& name, bool create) {
  const std::string d = "/tmp/" + prefix + "_" + std::to_string(::getpid()) + "_" + name;
  std::filesystem::remove_all(d);
  if (create) std::filesystem::create_directories(d);
  return d;
}

}  // namespace granular::dem::test_support
