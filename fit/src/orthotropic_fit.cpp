#include "fit_core/orthotropic_fit.hpp"

#include "granular_io/profile.hpp"
#include "least_squares.hpp"

#include <Eigen/Dense>
#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

namespace granular {

namespace {

constexpr double pi = 3.14159265358979323846;

// BOBYQA in the unconstrained admissible coordinates.  The box only keeps
// exp/tanh finite; it lies far outside any granular material (G/E1 and E2/E1
// between 1e-4 and 1e3, |nu21| up to 0.99998 sqrt(E2/E1), tau over 4 turns).
SearchPoint bobyqa(ProfileMisfit& misfit, SearchPoint x, double xtol, int max_evaluations) {
  nlopt::opt opt(nlopt::LN_BOBYQA, 4);
  opt.set_lower_bounds({std::log(1e-4), std::log(1e-3), -6.0, -4 * pi});
  opt.set_upper_bounds({std::log(1e3), std::log(1e3), 6.0, 4 * pi});
  opt.set_initial_step({0.2, 0.2, 0.2, 0.15});
  opt.set_xtol_abs(xtol);
  opt.set_ftol_rel(1e-14);
  opt.set_maxeval(max_evaluations);
  auto objective = [](unsigned, const double* x, double*, void* data) {
    return safe_chi2(*static_cast<ProfileMisfit*>(data), material_at({{x[0], x[1], x[2], x[3]}}));
  };
  opt.set_min_objective(objective, &misfit);
  std::vector<double> v(x.begin(), x.end());
  for (int i = 0; i < 4; ++i) v[i] = std::clamp(v[i], opt.get_lower_bounds()[i], opt.get_upper_bounds()[i]);
  double value = 0;
  try {
    opt.optimize(v, value);
  } catch (const nlopt::roundoff_limited&) {
    // The best point so far is in v: at this precision it is the optimum.
  }
  return {{v[0], v[1], v[2], v[3]}};
}

// Levenberg-Marquardt in the admissible coordinates (every step admissible).
SearchPoint levenberg_marquardt_search(ProfileMisfit& misfit, const SearchPoint& x, double ftol, int max_evaluations) {
  auto residuals = [&](const Eigen::VectorXd& y) -> Eigen::VectorXd {
    try {
      const auto v = misfit.residuals(material_at({{y[0], y[1], y[2], y[3]}}));
      return Eigen::Map<const Eigen::VectorXd>(v.data(), long(v.size()));
    } catch (const std::exception&) {  // a material the model cannot solve: a rejected step
      return Eigen::VectorXd::Constant(long(misfit.n_residuals()), std::numeric_limits<double>::quiet_NaN());
    }
  };
  const Eigen::Vector4d end = levenberg_marquardt(residuals, Eigen::Vector4d(x[0], x[1], x[2], x[3]), ftol,
                                                  max_evaluations, [&] { return misfit.evaluations(); });
  return {{end[0], end[1], end[2], end[3]}};
}

SearchPoint local_search(const FitOptions& options, ProfileMisfit& misfit, const SearchPoint& x, bool final) {
  if (options.local_search == FitOptions::LocalSearch::levenberg_marquardt)
    return levenberg_marquardt_search(misfit, x, final ? 1e-10 : 1e-6, options.max_local_evaluations);
  return bobyqa(misfit, x, final ? options.polish_xtol : options.start_xtol, options.max_local_evaluations);
}

// d residuals / d canonical parameters, one column per parameter.
Eigen::MatrixXd jacobian(ProfileMisfit& misfit, const OrthotropicMaterial& at) {
  const Parameters p = parameters_of(at);
  const Parameters h = moduli_difference_steps(p);
  Eigen::MatrixXd J(long(misfit.n_residuals()), 4);
  for (int a = 0; a < 4; ++a) {
    Parameters plus = p, minus = p;
    plus[a] += h[a];
    minus[a] -= h[a];
    const bool up = material_of(plus).admissible(), down = material_of(minus).admissible();
    if (!up && !down) throw std::runtime_error("cannot differentiate at " + at.describe());
    const auto r_plus = misfit.residuals(up ? material_of(plus) : at);
    const auto r_minus = misfit.residuals(down ? material_of(minus) : at);
    const double span = (up ? h[a] : 0.0) + (down ? h[a] : 0.0);
    for (long k = 0; k < J.rows(); ++k) J(k, a) = (r_plus[std::size_t(k)] - r_minus[std::size_t(k)]) / span;
  }
  return J;
}

Eigen::VectorXd as_vector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), long(v.size()));
}

}  // namespace

OrthotropicFit::OrthotropicFit(FitOptions options) : options_(options) {
  if (options_.n_starts < 1 || options_.n_screen < options_.n_starts)
    throw std::invalid_argument("fit needs 1 <= n_starts <= n_screen");
}

OrthotropicMaterial OrthotropicFit::global_search(ProfileMisfit& misfit,
                                                  std::vector<OrthotropicMaterial>* start_optima) const {
  // Screening box: every canonical material of a granular layer and its twin
  // (E2/E1 from 0.1 to 10, so both branches are sampled), any tau.
  std::mt19937_64 rng(options_.seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto in = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
  std::vector<std::pair<double, SearchPoint>> screened;
  for (int i = 0; i < options_.n_screen; ++i) {
    // The first point is the box centre (G/E1 = 0.2, E2 = E1, nu21 = 0,
    // tau = 0): a moderate material, where an adaptive FE model sets its mesh.
    const SearchPoint x = i == 0 ? SearchPoint{{std::log(0.2), 0.0, 0.0, 0.0}}
                                 : SearchPoint{{in(std::log(0.02), std::log(2.0)), in(std::log(0.1), std::log(10.0)),
                                                in(-1.5, 1.5), in(-pi / 2, pi / 2)}};
    screened.emplace_back(safe_chi2(misfit, material_at(x)), x);
  }
  std::sort(screened.begin(), screened.end(), [](const auto& a, const auto& b) { return a.first < b.first; });

  OrthotropicMaterial best;
  double best_chi2 = std::numeric_limits<double>::infinity();
  for (int s = 0; s < options_.n_starts; ++s) {
    const SearchPoint x = local_search(options_, misfit, screened[std::size_t(s)].second, false);
    const OrthotropicMaterial m = material_at(x).canonical();
    const double c = safe_chi2(misfit, m);
    if (start_optima) start_optima->push_back(m);
    if (options_.progress)
      options_.progress("global stage (" + misfit.model_name() + "): start " + std::to_string(s + 1) + "/" +
                        std::to_string(options_.n_starts) + " chi2 = " + format_double(c) + " at " + m.describe() +
                        ", " + std::to_string(misfit.evaluations()) + " evaluations so far");
    if (c < best_chi2) {
      best_chi2 = c;
      best = m;
    }
  }
  if (!(best_chi2 < failed_chi2)) throw std::runtime_error("the forward model failed at every start point");
  return best;
}

OrthotropicMaterial OrthotropicFit::polish(ProfileMisfit& misfit, const OrthotropicMaterial& start) const {
  const SearchPoint x = local_search(options_, misfit, search_point_of(start.canonical()), true);
  return material_at(x).canonical();
}

OrthotropicMaterial OrthotropicFit::refine(ProfileMisfit& record, ProfileMisfit& surrogate,
                                           const OrthotropicMaterial& start) const {
  Parameters p = parameters_of(start.canonical());
  Eigen::VectorXd r = as_vector(record.residuals(material_of(p)));
  double chi2 = r.squaredNorm();
  for (int iteration = 0; iteration < 10; ++iteration) {
    const Eigen::MatrixXd J = jacobian(surrogate, material_of(p));
    const Eigen::Matrix4d A = J.transpose() * J;
    const Eigen::Vector4d step = A.ldlt().solve(-J.transpose() * r);
    const Eigen::Vector4d sd = A.inverse().diagonal().cwiseSqrt();
    bool accepted = false;
    for (double lambda = 1.0; lambda > 1e-3 && !accepted; lambda *= 0.5) {
      Parameters trial = p;
      for (int a = 0; a < 4; ++a) trial[a] += lambda * step[a];
      if (!material_of(trial).admissible()) continue;
      const Eigen::VectorXd r_trial = as_vector(record.residuals(material_of(trial)));
      if (r_trial.squaredNorm() <= chi2) {
        p = trial;
        r = r_trial;
        chi2 = r_trial.squaredNorm();
        accepted = true;
      }
    }
    if (options_.progress)
      options_.progress("refine (" + record.model_name() + "): iteration " + std::to_string(iteration + 1) +
                        " chi2 = " + format_double(chi2) + " at " + material_of(p).describe());
    // Converged when the step is a hundredth of the parameters' spread.
    if (!accepted || (step.cwiseQuotient(sd)).cwiseAbs().maxCoeff() < 1e-2) break;
  }
  return material_of(p).canonical();
}

Uncertainty OrthotropicFit::uncertainty(ProfileMisfit& misfit, const OrthotropicMaterial& at, double chi2) const {
  const ParameterCovariance pc = parameter_covariance(jacobian(misfit, at), misfit, options_.correlated_noise, chi2);
  const Eigen::MatrixXd& C = pc.covariance;
  Uncertainty u;
  u.identifiable = pc.identifiable;
  for (int a = 0; a < 4; ++a) {
    u.error[a] = C(a, a) > 0 ? std::sqrt(C(a, a)) : std::numeric_limits<double>::infinity();
    if (!u.identifiable && std::abs(pc.weakest(a)) > 0.5) u.error[a] = std::numeric_limits<double>::infinity();
  }
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) {
      u.covariance[a][b] = C(a, b);
      u.correlation[a][b] = C(a, b) / std::sqrt(C(a, a) * C(b, b));
    }
  return u;
}

FitResult OrthotropicFit::report(ProfileMisfit& record, ProfileMisfit& jacobian_model,
                                 const OrthotropicMaterial& optimum, double seconds) const {
  FitResult r;
  r.material = optimum.canonical();
  r.chi2 = record.chi2(r.material);
  r.n_points = record.n_residuals();
  r.chi2_per_dof = r.chi2 / std::max(1.0, double(r.n_points) - 4.0);
  r.model = record.model_name();
  r.uncertainty = uncertainty(jacobian_model, r.material, r.chi2);
  r.seconds = seconds;
  return r;
}

FitResult OrthotropicFit::fit(ProfileMisfit& misfit) const {
  const auto start = std::chrono::steady_clock::now();
  std::vector<OrthotropicMaterial> ends;
  const OrthotropicMaterial optimum = polish(misfit, global_search(misfit, &ends));
  FitResult r = report(misfit, misfit, optimum, 0.0);
  r.seconds = seconds_since(start);
  r.evaluations = misfit.evaluations();
  r.model_seconds = misfit.model_seconds();
  r.start_optima = std::move(ends);
  return r;
}

FitResult OrthotropicFit::fit(ProfileMisfit& record, ProfileMisfit& surrogate) const {
  const auto start = std::chrono::steady_clock::now();
  std::vector<OrthotropicMaterial> ends;
  const OrthotropicMaterial cheap = polish(surrogate, global_search(surrogate, &ends));
  const OrthotropicMaterial optimum = refine(record, surrogate, cheap);
  // The surrogate's Jacobian at the record optimum: the record model's
  // residuals set chi2, its derivatives differ only at second order.
  FitResult r = report(record, surrogate, optimum, 0.0);
  r.seconds = seconds_since(start);
  r.evaluations = record.evaluations() + surrogate.evaluations();
  r.model_seconds = record.model_seconds() + surrogate.model_seconds();
  r.start_optima = std::move(ends);
  r.has_surrogate = true;
  r.record_evaluations = record.evaluations();
  r.record_model_seconds = record.model_seconds();
  r.surrogate_model = surrogate.model_name();
  r.surrogate_optimum = cheap;
  return r;
}

}  // namespace granular
