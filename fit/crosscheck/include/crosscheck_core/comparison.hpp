// The DEM fields against the continuum's, on the DEM's grid and with the DEM's
// kernel: the continuum's Gauss-point samples (FiniteElementLayer::
// field_samples, LayerModes::shape_samples) smoothed exactly as the DEM's
// grains and contacts are (granular::FieldKernel, lengths in h), the absolute
// modulus E1/kn from the displacements, relative L2 differences along depth
// cuts, and the overlap of mode shapes.
#pragma once

#include "fem_fe/fe_layer.hpp"  // FieldSample
#include "granular_io/field_kernel.hpp"

#include <vector>

namespace granular::crosscheck {

struct GridPoints {
  std::vector<double> t, n;  // t/h, n/h of each point (row-major in t, nt per row)
  std::size_t nt = 0;
};

struct SmoothedFields {
  // Mass-weighted displacement (uniform density): integral u phi / integral phi.
  std::vector<double> u_t, u_n;
  // Stress: integral sigma phi over the layer (no normalisation: the DEM's
  // Goldhirsch stress is the same convolution of a field that vanishes outside).
  std::vector<double> tt, nn, tn;
};

SmoothedFields smooth_samples(const std::vector<FieldSample>& samples, const GridPoints& grid,
                              const FieldKernel& kernel);

// Points where the displacements are compared: n/h in [n_min, n_max] and at
// least exclude_radius (h) from the load point (t = 0, n = 1), DEM value finite.
std::vector<bool> displacement_region(const GridPoints& grid, double exclude_radius, double n_min, double n_max,
                                      const std::vector<double>& dem_u_t);

// Least squares of u_dem = (kn/E1) u_fe over the region points of every
// response (u_dem in F0/kn, u_fe in F0/E1): returns E1/kn = sum u_fe^2 /
// sum u_fe . u_dem, and the relative residual |u_dem - u_fe kn/E1| / |u_dem|.
struct ModulusFit {
  double E1_over_kn = 0, relative_residual = 0;
  std::size_t points = 0;
};
struct DisplacementPair {
  const std::vector<double>*dem_t, *dem_n, *fe_t, *fe_n;
};
ModulusFit fit_modulus(const std::vector<DisplacementPair>& responses, const std::vector<bool>& region);

// Values of row-major fields linearly interpolated in n at n/h = cut.
std::vector<double> depth_cut(const GridPoints& grid, const std::vector<double>& field, double cut);

// |a - b| / |b| over the concatenated components.
double relative_l2(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b);

// Fraction of |a|^2 in the span of the fields b_k (least squares), points in region.
double captured_fraction(const std::vector<double>& a_t, const std::vector<double>& a_n,
                         const std::vector<std::vector<double>>& b_t, const std::vector<std::vector<double>>& b_n,
                         const std::vector<bool>& region);
// (a . b)^2 / (|a|^2 |b|^2) over the region.
double mode_overlap(const std::vector<double>& a_t, const std::vector<double>& a_n, const std::vector<double>& b_t,
                    const std::vector<double>& b_n, const std::vector<bool>& region);

}  // namespace granular::crosscheck
