// Synthetic data sets for the fit tests: the spectral model's profiles,
// coarse-grained like DEM data, with the noise of a 150-realization ensemble.
#pragma once

#include "fit_core/fit_models.hpp"
#include "fit_core/profile_set.hpp"
#include "fit_core/synthetic_profiles.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace granular::test {

// A test with a fresh folder of its own (named by the process and the test),
// removed afterwards.
class FolderTest : public ::testing::Test {
protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("fit_test_" + std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

// load_depth_over_h: the force buried that deep below the surface (in h).
inline ProfileSet synthetic_set(const OrthotropicMaterial& material, unsigned long seed,
                                double realization_noise = 0.15, std::vector<double> theta = {-60, 0, 60},
                                const std::string& model = "spectral", int n_points = 0,
                                double load_depth_over_h = 0) {
  SyntheticProfileOptions o;
  o.n_points = n_points;
  o.material = material;
  o.seed = seed;
  o.realization_noise = realization_noise;
  o.theta_deg = theta;
  o.load_depth_over_h = load_depth_over_h;
  LayerGeometry g;
  g.width_over_h = o.width_over_h;
  g.load_depth_over_h = load_depth_over_h;
  auto forward = layer_model_factory(model)(g);
  auto profiles = make_synthetic_profiles(*forward, o, "test");
  std::vector<std::string> names;
  for (double t : theta) names.push_back(profile_file_name(t));
  return ProfileSet(std::move(profiles), names);
}

// Profiles as users have them, made from synthetic ones.
// The grid written as linspace(-L/2, L/2, n + 1): t = +L/2 repeats t = -L/2.
inline Profile closed_grid(Profile p) {
  const double width = p.header.number("width_over_h");
  p.t_over_h.push_back(p.t_over_h.front() + width);
  for (auto* column : {&p.sigma_nn, &p.sigma_tn, &p.sigma_nn_err, &p.sigma_tn_err})
    if (!column->empty()) column->push_back(column->front());
  return p;
}

// The points with pick(k) true (a window, a thinned set).
template <class Pick>
Profile keep_points(const Profile& p, Pick pick) {
  Profile q = p;
  for (auto* column : {&q.t_over_h, &q.sigma_nn, &q.sigma_tn, &q.sigma_nn_err, &q.sigma_tn_err}) column->clear();
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!pick(k)) continue;
    q.t_over_h.push_back(p.t_over_h[k]);
    q.sigma_nn.push_back(p.sigma_nn[k]);
    q.sigma_tn.push_back(p.sigma_tn[k]);
    if (p.has_errors) {
      q.sigma_nn_err.push_back(p.sigma_nn_err[k]);
      q.sigma_tn_err.push_back(p.sigma_tn_err[k]);
    }
  }
  return q;
}

// A window |t| < half_width of the period (an experiment, a cropped wider DEM run).
inline Profile window(const Profile& p, double half_width) {
  return keep_points(p, [&](std::size_t k) { return std::abs(p.t_over_h[k]) < half_width; });
}

// Uneven points: of a fine even grid, the points 0, g0, g0 + g1, ... with
// the gaps g cycling through `gaps`.
inline Profile uneven(const Profile& p, const std::vector<std::size_t>& gaps) {
  std::vector<bool> keep(p.size(), false);
  for (std::size_t k = 0, i = 0; k < p.size(); k += gaps[i++ % gaps.size()]) keep[k] = true;
  return keep_points(p, [&](std::size_t k) { return bool(keep[k]); });
}

inline Profile without_errors(Profile p) {
  p.has_errors = false;
  p.sigma_nn_err.clear();
  p.sigma_tn_err.clear();
  return p;
}

}  // namespace granular::test
