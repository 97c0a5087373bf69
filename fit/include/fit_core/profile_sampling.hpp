// Where a profile's t points sit on the period of the layer, and how a model
// curve computed on an even periodic grid is carried to them.  Users' profiles
// come on the periodic grid of a DEM run, on a window of a wider run, or on
// uneven points; the model is always evaluated and smoothed on its own
// periodic grid (the data's own points when they are that grid) and read at
// the data's points by 4-point Lagrange interpolation (error O(dt^4)).
#pragma once

#include "granular_io/kernel.hpp"

#include <cstddef>
#include <vector>

namespace granular {

class ProfileSampling {
public:
  // Finest model grid spacing in units of h when the data do not set a finer
  // one: the base response of a layer of thickness h varies on the scale h.
  static constexpr double max_model_spacing = 0.05;
  // Coarsest model grid spacing in units of the kernel width (Gaussian
  // standard deviation or box width): the discrete smoothing then matches the
  // continuous one.
  static constexpr double max_spacing_over_kernel = 0.25;
  static constexpr std::size_t max_model_points = 1024;

  // t_over_h strictly increasing, inside [-period/2, period/2], spanning less
  // than the period (a closing point at +period/2 removed beforehand).
  ProfileSampling(std::vector<double> t_over_h, double period, const CoarseGrainingKernel& kernel);

  // The even periodic grid the model is evaluated and smoothed on: the data's
  // own points when they are such a grid, otherwise the spacing of the
  // closest data points (at most max_model_spacing and the kernel bound),
  // shifted so that the first data point is a node.
  const std::vector<double>& model_grid() const { return grid_; }
  double model_spacing() const { return spacing_; }
  double period() const { return period_; }
  const std::vector<double>& t_over_h() const { return t_; }
  // True when the data's points are the model grid (no interpolation).
  bool on_model_grid() const { return on_grid_; }
  // True when the points sample the whole period (no gap wider than four
  // median spacings, the wrap-around included): the sum rules can be checked.
  bool covers_period() const { return covers_period_; }
  // Length of t that the points sample: the period, or the window's extent.
  double sampled_length() const;

  // Values at the data's points of a periodic curve given on model_grid().
  std::vector<double> at_points(const std::vector<double>& on_grid) const;
  // Trapezoid weights, integral f dt/h ~ sum_k weight_k f(t_k): over the
  // period when the points cover it, else over the window they span.
  std::vector<double> quadrature_weights() const;
  // Correlation matrix (n x n, row-major) of noise that is white below the
  // model grid scale and smoothed by `kernel` (the DEM coarse graining), at
  // the data's points: rho(t_l - t_k) from the kernel's discrete
  // autocorrelation on the model grid, interpolated between nodes.  A
  // stationary noise's correlation depends only on the separation, so this
  // holds for windows and uneven points alike.  No kernel: independent points.
  std::vector<double> noise_correlation(const CoarseGrainingKernel& kernel) const;

private:
  struct Stencil {
    std::size_t first;  // model grid node of the leftmost of the 4 weights
    double weight[4];
  };
  std::vector<double> t_;
  double period_;
  std::vector<double> grid_;
  double spacing_ = 0;
  bool on_grid_ = false, covers_period_ = false;
  std::vector<Stencil> stencils_;  // one per data point (none on the grid)
};

// True when the last point closes the period: t_back - t_front = period (a
// grid written as linspace(-L/2, L/2, n) repeats its end point).
bool closes_period(const std::vector<double>& t_over_h, double period);

}  // namespace granular
