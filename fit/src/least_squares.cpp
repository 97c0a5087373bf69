#include "least_squares.hpp"

#include <algorithm>
#include <cmath>

namespace granular {

Eigen::VectorXd levenberg_marquardt(const ResidualFunction& residuals, Eigen::VectorXd x, double ftol,
                                    int max_evaluations, const std::function<std::size_t()>& evaluations) {
  const long n = x.size();
  const std::size_t budget_end = evaluations() + std::size_t(max_evaluations);
  Eigen::VectorXd r = residuals(x);
  double chi2 = r.squaredNorm(), lambda = 1e-3;
  while (evaluations() + std::size_t(n) + 1 <= budget_end) {
    Eigen::MatrixXd J(r.size(), n);
    for (long a = 0; a < n; ++a) {
      Eigen::VectorXd y = x;
      y[a] += 1e-5;
      J.col(a) = (residuals(y) - r) / 1e-5;
    }
    const Eigen::MatrixXd A = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool improved = false;
    const double previous = chi2;
    for (int attempt = 0; attempt < 8 && !improved && evaluations() < budget_end; ++attempt) {
      Eigen::MatrixXd damped = A;
      damped.diagonal() *= 1.0 + lambda;
      const Eigen::VectorXd y = x + damped.ldlt().solve(-g);
      const Eigen::VectorXd r_trial = residuals(y);
      if (r_trial.allFinite() && r_trial.squaredNorm() < chi2) {
        x = y;
        r = r_trial;
        chi2 = r_trial.squaredNorm();
        lambda = std::max(1e-7, lambda / 4);
        improved = true;
      } else {
        lambda *= 8;
      }
    }
    if (!improved || previous - chi2 <= ftol * chi2) break;
  }
  return x;
}

Parameters moduli_difference_steps(const Parameters& p) {
  return {{1e-3 * p[0], 1e-3 * p[1], 1e-3 * std::max(0.1, std::abs(p[2])), 0.02}};
}

ParameterCovariance parameter_covariance(const Eigen::MatrixXd& J, const ProfileMisfit& misfit,
                                         bool correlated_noise, double chi2) {
  const long p = J.cols();
  const Eigen::MatrixXd A = J.transpose() * J;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(A);
  const Eigen::VectorXd& lambda = eig.eigenvalues();  // ascending
  const double floor = 1e-12 * lambda(p - 1);
  ParameterCovariance out;
  out.identifiable = lambda(0) > floor;
  out.weakest = eig.eigenvectors().col(0);
  Eigen::MatrixXd A_inv = Eigen::MatrixXd::Zero(p, p);
  for (long i = 0; i < p; ++i)
    if (lambda(i) > floor) A_inv += eig.eigenvectors().col(i) * eig.eigenvectors().col(i).transpose() / lambda(i);

  Eigen::MatrixXd C = A_inv;
  if (correlated_noise) {
    // J^T R J, R block-diagonal: one block per file and component.
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(p, p);
    long row = 0;
    const auto& data = misfit.data();
    for (std::size_t file = 0; file < data.size(); ++file) {
      const auto rho = misfit.residual_correlation(file);
      const long n = long(data.profiles()[file].size());
      const Eigen::Map<const Eigen::MatrixXd> R(rho.data(), n, n);  // symmetric: row- or column-major alike
      for (int component = 0; component < 2; ++component, row += n) {
        const Eigen::MatrixXd Jb = J.middleRows(row, n);
        B += Jb.transpose() * (R * Jb);
      }
    }
    C = A_inv * B * A_inv;
  }
  // Without standard errors the noise level is estimated from the residuals.
  const double dof = double(misfit.n_residuals()) - double(p);
  if (!misfit.data().weighted() && dof > 0) C *= chi2 / dof;
  out.covariance = C;
  out.curvature_inverse = A_inv;
  return out;
}

}  // namespace granular
