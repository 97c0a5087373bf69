// The least-squares machinery shared by the homogeneous and the graded fits
// (internal to fit_core): Levenberg-Marquardt on residual vectors of any
// dimension, and the Gauss-Newton covariance of the parameters from the
// Jacobian of the weighted residuals.
#pragma once

#include "fit_core/admissible_coordinates.hpp"
#include "fit_core/misfit.hpp"

#include <Eigen/Dense>

#include <chrono>
#include <cmath>
#include <cstddef>
#include <exception>
#include <functional>

namespace granular {

// Returned for a material the forward model cannot solve: large but finite,
// so that BOBYQA's quadratic models stay finite.
constexpr double failed_chi2 = 1e30;

// chi2 of a homogeneous or graded material, failed_chi2 where the model
// cannot solve it (a rejected point of a search).
template <class Material>
double safe_chi2(ProfileMisfit& misfit, const Material& material) {
  try {
    const double c = misfit.chi2(material);
    return std::isfinite(c) ? c : failed_chi2;
  } catch (const std::exception&) {
    return failed_chi2;
  }
}

inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Residuals at a search point; NaN entries mark a point the model cannot solve.
using ResidualFunction = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;

// Levenberg-Marquardt with a forward-difference Jacobian (step 1e-5 in the
// search coordinates).  Stops when chi2 changes by less than ftol relatively,
// no step helps, or `evaluations()` (the model's counter) would pass
// max_evaluations more than at the start.
Eigen::VectorXd levenberg_marquardt(const ResidualFunction& residuals, Eigen::VectorXd x, double ftol,
                                    int max_evaluations, const std::function<std::size_t()>& evaluations);

// Finite-difference steps in the canonical parameters: relative for the
// moduli, absolute for nu21 and tau (deg); small enough for the central
// difference to be exact to ~1e-6, large enough to stay above solver noise.
Parameters moduli_difference_steps(const Parameters& p);

struct ParameterCovariance {
  Eigen::MatrixXd covariance;
  // (J^T J)^-1, the inverse curvature of chi2 / 2: a profile of chi2 along
  // parameter i rises by (dx)^2 / [this]_ii near the optimum.
  Eigen::MatrixXd curvature_inverse;
  bool identifiable = true;  // false when J^T J is singular
  Eigen::VectorXd weakest;   // eigenvector of the smallest eigenvalue of J^T J
};

// Covariance of the parameters whose Jacobian of `misfit`'s weighted residuals
// is J (one column per parameter): (J^T J)^-1, or the sandwich
// A^-1 J^T R J A^-1 with R the correlation that each file's kernel gives white
// noise (correlated_noise), scaled by chi2 / dof when the data carry no
// standard errors.  Pseudo-inverse: an unidentifiable direction gets no finite
// variance but does not spoil the others.
ParameterCovariance parameter_covariance(const Eigen::MatrixXd& J, const ProfileMisfit& misfit,
                                         bool correlated_noise, double chi2);

}  // namespace granular
