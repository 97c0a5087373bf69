// The stiffness inside the layer read from its own coarse-grained fields,
// without fitting the responses: per band of height, the symmetric Voigt
// stiffness C with sigma = C eps by least squares over the grid points of
// every response (theta), eps the strain of the coarse-grained displacement;
// then the orthotropic material nearest to C (fem/io/FORMATS.md parameters).
// Voigt order [tt, nn, tn], engineering shear (gamma_tn = 2 eps_tn), granular
// sign (compression positive, for the strain as for the stress).
#pragma once

#include "crosscheck_core/comparison.hpp"  // GridPoints
#include "fem_models/graded_material.hpp"
#include "fem_models/orthotropic.hpp"  // Matrix3, OrthotropicMaterial

#include <vector>

namespace granular::crosscheck {

// eps = -sym grad u of a row-major grid field (np.gradient's differences:
// central inside, one-sided on the first and last row and column).  Lengths in
// the grid's unit: for t, n in h and u in F0/kn the strain is in F0/(kn h).
struct GridStrain {
  std::vector<double> tt, nn, tn;  // tn: engineering shear
};
GridStrain granular_strain(const GridPoints& grid, const std::vector<double>& u_t, const std::vector<double>& u_n);

// The grid points of one band: n/h in [n_min, n_max), |t/h| <= t_max, at
// least exclude_radius (h) from the load point (t = 0, n = 1).
struct BandRegion {
  double n_min = 0, n_max = 1, t_max = 1.5, exclude_radius = 0.3;
};
std::vector<bool> band_points(const GridPoints& grid, const BandRegion& band);

// One response's fields on the grid: strain and stress change (granular sign).
struct ResponseFields {
  GridStrain strain;
  const std::vector<double>*sigma_tt, *sigma_nn, *sigma_tn;
};

// sigma = C eps over the points of `in` of every response whose seven values
// are finite; relative_residual = |sigma - C eps| / |sigma| over those points.
// Throws std::runtime_error when fewer than two responses or points leave C
// undetermined (a rank-deficient system).
struct LocalStiffness {
  Matrix3 C{};
  double relative_residual = 0;
  std::size_t points = 0;
};
LocalStiffness fit_local_stiffness(const std::vector<ResponseFields>& responses, const std::vector<bool>& in);

// The orthotropic material nearest to a stiffness: the axis angle at which the
// compliance's normal-shear couplings S13, S23 are smallest (relative to the
// diagonal), the moduli read from the compliance in those axes, in canonical
// form.  E1 is in the unit of C; non_orthotropy = sqrt(S13^2 + S23^2) /
// |diag S| at that angle (0 for an orthotropic C).  Throws
// std::runtime_error if C is not positive definite.
struct OrthotropicReading {
  OrthotropicMaterial material;
  double E1 = 0, non_orthotropy = 0;
};
OrthotropicReading nearest_orthotropic(const Matrix3& C);

// The readings of an ensemble: the mean C of the packings, its standard error
// per entry, the material nearest to the mean, and the jackknife errors of
// that reading (leave one packing out; tau's differences reduced to (-90, 90]).
// With one packing the errors are NaN.
struct EnsembleStiffness {
  Matrix3 C_mean{}, C_error{};
  OrthotropicReading reading;
  double E1_error = 0, G_over_E1_error = 0, E2_over_E1_error = 0, nu21_error = 0, tau_deg_error = 0;
  std::size_t packings = 0;
};
EnsembleStiffness ensemble_stiffness(const std::vector<Matrix3>& per_packing);

// The layer stacked from the readings of contiguous bands (edges: one more
// than readings, increasing): each band's material from its lower edge to the
// next band's, the first from the base, the last to the surface; E1 as read.
GradedMaterial stacked_layers(const std::vector<double>& edges, const std::vector<OrthotropicReading>& bands);

// A reading less the bias of the kernel, to first order: the deviation of the
// control (the fitted homogeneous layer read through the same kernel and band)
// from the fitted material, taken off in G/E1, nu21 and tau, and as a factor in
// E2/E1 and E1 (the control's E1 is in units of the fitted E1).  A reading
// equal to the control gives the fitted material, E1 = 1 of the control's.
OrthotropicReading less_kernel_bias(const OrthotropicReading& reading, const OrthotropicReading& control,
                                    const OrthotropicMaterial& fitted);

}  // namespace granular::crosscheck
