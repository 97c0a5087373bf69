#include "fit_core/graded_fit.hpp"

#include "granular_io/profile.hpp"  // format_double
#include "least_squares.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace granular {


// ---------------------------------------------------------------- GradingFamily

GradingFamily GradingFamily::named(const std::string& name, MeasuredLayer measured) {
  const GradingCatalogEntry* entry = grading_catalog_entry(name);
  if (!entry) throw std::invalid_argument("unknown grading '" + name + "' (" + names_text() + ")");
  if (!measured.holds(entry->follows))
    throw std::invalid_argument("grading '" + name + "' follows a measured height profile, and none was given");
  if (!entry->follows_measurement() && !measured.empty())
    throw std::invalid_argument("grading '" + name + "' takes no height profile");
  GradingFamily f;
  f.name_ = name;
  f.measured_ = std::move(measured);
  // Starts: the DEM surface rows with few contacts are ~2 d = 0.1 h thick.
  const Extra delta{"delta", Range::unit, {0.05, 0.1, 0.2}}, stiffness{"stiffness", Range::positive, {0.3, 0.7}};
  const Extra ratio{"surface_ratio", Range::ratio, {0.3, 0.6, 0.9}};
  const Extra rotation{"surface_rotation_deg", Range::angle, {-20, 0, 20}};
  const Extra anisotropy{"surface_anisotropy_ratio", Range::free, {0.5, 1.0, 1.5}};
  if (name == "surface") f.extras_ = {delta, stiffness};
  else if (name == "surface-shear") f.extras_ = {delta, stiffness, {"shear", Range::positive, {0.5, 1.5}}};
  else if (name == "power") f.extras_ = {{"exponent", Range::free, {0.25, 1.0}}, {"d0", Range::positive, {0.05, 0.3}}};
  else if (name == "linear") f.extras_ = {ratio};
  else if (name == "rotation") f.extras_ = {rotation};
  else if (name == "linear-rotation") f.extras_ = {ratio, rotation};
  else if (name == "anisotropy") f.extras_ = {anisotropy};
  else if (name == "linear-anisotropy") f.extras_ = {ratio, anisotropy};
  else if (name == "skin")
    f.extras_ = {{"delta", Range::unit, {0.1, 0.2}}, {"skin_anisotropy_ratio", Range::free, {0.5, 1.5, 2.5}},
                 {"skin_rotation_deg", Range::angle, {-20, 0, 20}}};
  // The DEM's mobilisation varies by about 15 % about its mean: exponents of
  // order 1 change the moduli by as much.
  else if (name == "measured") f.extras_ = {{"measured_exponent", Range::free, {-2, -0.5, 0.5, 2}}};
  // The DEM's a2 by height varies by up to 40 % about its mean, theta2 by up
  // to 30 deg in the top row (90 at alpha = 0).
  else if (name == "fabric")
    f.extras_ = {{"fabric_anisotropy_exponent", Range::free, {0.0, 1.0, 2.0}}, {"fabric_axis_weight", Range::free, {0.0, 1.0}}};
  else throw std::logic_error("grading '" + name + "' is in the catalog but not made here");
  return f;
}

std::vector<std::string> GradingFamily::names() {
  std::vector<std::string> all;
  for (const GradingCatalogEntry& e : grading_catalog) all.emplace_back(e.name);
  return all;
}

std::string GradingFamily::names_text() {
  const auto all = names();
  std::string text;
  for (std::size_t i = 0; i < all.size(); ++i) text += (i == 0 ? "" : i + 1 == all.size() ? " or " : ", ") + all[i];
  return text;
}

namespace {
// Moduli r + (1 - r) d: the power law of exponent 1 with d0 = r / (1 - r); a
// search that drives r to 1 in floating point (logit beyond ~37) has reached
// the homogeneous layer, the family's limit.
GradedMaterial linear_grading(const OrthotropicMaterial& bulk, double r) {
  return r < 1 ? GradedMaterial::power_law(bulk, 1.0, r / (1.0 - r)) : GradedMaterial::homogeneous(bulk);
}
}  // namespace

GradedMaterial GradingFamily::material(const OrthotropicMaterial& bulk, const std::vector<double>& x) const {
  if (x.size() != extras_.size()) throw std::invalid_argument("grading '" + name_ + "' takes " + std::to_string(extras_.size()) + " extra parameters");
  if (name_ == "power") return GradedMaterial::power_law(bulk, x[0], x[1]);
  if (name_ == "linear") return linear_grading(bulk, x[0]);
  if (name_ == "rotation") return GradedMaterial::rotated(GradedMaterial::homogeneous(bulk), x[0]);
  if (name_ == "linear-rotation") return GradedMaterial::rotated(linear_grading(bulk, x[0]), x[1]);
  if (name_ == "anisotropy") return GradedMaterial::graded_anisotropy(GradedMaterial::homogeneous(bulk), x[0]);
  if (name_ == "linear-anisotropy") return GradedMaterial::graded_anisotropy(linear_grading(bulk, x[0]), x[1]);
  if (name_ == "skin") return GradedMaterial::surface_skin(bulk, x[0], x[1], x[2]);
  if (name_ == "measured") return GradedMaterial::following_profile(bulk, *measured_.quantity, x[0]);
  if (name_ == "fabric")
    return GradedMaterial::following_fabric(bulk, *measured_.fabric_c2, *measured_.fabric_s2, x[0], x[1]);
  return GradedMaterial::surface_layer(bulk, x[0], x[1], name_ == "surface-shear" ? x[2] : 1.0);
}

double GradingFamily::to_search(std::size_t i, double v) const {
  switch (extras_.at(i).range) {
    case Range::unit:
    case Range::ratio: return std::log(v / (1 - v));
    case Range::positive: return std::log(v);
    case Range::angle:
    case Range::free: break;
  }
  return v;
}

double GradingFamily::from_search(std::size_t i, double y) const {
  switch (extras_.at(i).range) {
    case Range::unit:
    case Range::ratio: return 1 / (1 + std::exp(-y));
    case Range::positive: return std::exp(y);
    case Range::angle:
    case Range::free: break;
  }
  return y;
}

double GradingFamily::difference_step(std::size_t i, double v) const {
  switch (extras_.at(i).range) {
    case Range::angle: return 0.02;  // degrees, as tau's (moduli_difference_steps)
    case Range::free: return 1e-3 * std::max(0.1, std::abs(v));
    case Range::unit:
    case Range::ratio:
    case Range::positive: break;
  }
  return 1e-3 * v;
}

namespace {
// A profile's nearest approach to a fraction's open ends.
constexpr double fraction_margin = 1e-3;
}  // namespace

double GradingFamily::profile_step(std::size_t i, double v, double step, int direction) const {
  const double to = v + (direction < 0 ? -step : step);
  switch (extras_.at(i).range) {
    case Range::unit: return std::clamp(to, fraction_margin, 1 - fraction_margin);
    case Range::ratio: return std::clamp(to, fraction_margin, 1.0);
    case Range::positive: return std::clamp(to, v / 2, 2 * v);
    case Range::angle:
    case Range::free: break;
  }
  return to;
}

bool GradingFamily::at_range_end(std::size_t i, double v, int direction) const {
  switch (extras_.at(i).range) {
    case Range::unit: return direction < 0 ? v <= fraction_margin : v >= 1 - fraction_margin;
    case Range::ratio: return direction < 0 ? v <= fraction_margin : v >= 1;
    case Range::positive:
    case Range::angle:
    case Range::free: break;
  }
  return false;
}

std::vector<std::vector<double>> GradingFamily::start_grid() const {
  std::vector<std::vector<double>> grid{{}};
  for (const Extra& e : extras_) {
    std::vector<std::vector<double>> next;
    for (const auto& partial : grid)
      for (double v : e.starts) {
        next.push_back(partial);
        next.back().push_back(v);
      }
    grid = std::move(next);
  }
  return grid;
}

// ---------------------------------------------------------------- GradedFit

GradedFit::GradedFit(GradingFamily family, FitOptions options, int axis_starts)
    : family_(std::move(family)), options_(options), axis_starts_(axis_starts) {
  if (axis_starts < 1) throw std::invalid_argument("graded fit: axis starts must be >= 1, not " + std::to_string(axis_starts));
}

GradedMaterial GradedFit::material(const std::vector<double>& p) const {
  if (p.size() != 4 + family_.n_extra()) throw std::invalid_argument("graded fit: wrong number of parameters");
  return family_.material(material_of({{p[0], p[1], p[2], p[3]}}), std::vector<double>(p.begin() + 4, p.end()));
}


namespace {
// The FE work and time a fit spends from its construction on, stamped into
// the result (whatever searches it made).
class WorkMeter {
public:
  explicit WorkMeter(const ProfileMisfit& misfit)
      : misfit_(misfit), start_(std::chrono::steady_clock::now()), evaluations_(misfit.evaluations()),
        model_seconds_(misfit.model_seconds()) {}
  void stamp(GradedFitResult& r) const {
    r.evaluations = misfit_.evaluations() - evaluations_;
    r.model_seconds = misfit_.model_seconds() - model_seconds_;
    r.seconds = seconds_since(start_);
  }

private:
  const ProfileMisfit& misfit_;
  std::chrono::steady_clock::time_point start_;
  std::size_t evaluations_;
  double model_seconds_;
};

// The bulk with its stiff axis turned by `degrees`, tau kept in (-90, 90]
// (the material has period 180 deg in tau).
OrthotropicMaterial turned(const OrthotropicMaterial& bulk, double degrees) {
  OrthotropicMaterial m = bulk;
  m.tau_deg = std::remainder(m.tau_deg + degrees, 180.0);
  if (m.tau_deg <= -90) m.tau_deg += 180;
  return m;
}
}  // namespace

void GradedFit::say(const std::string& line) const {
  if (options_.progress) options_.progress("graded (" + family_.name() + "): " + line);
}

GradedFitResult GradedFit::fit(ProfileMisfit& misfit, const OrthotropicMaterial& homogeneous) const {
  const WorkMeter meter(misfit);
  const OrthotropicMaterial canonical = homogeneous.canonical();
  const auto grid = family_.start_grid();
  GradedFitResult best;
  std::vector<double> start_tau, start_chi2;
  for (int k = 0; k < axis_starts_; ++k) {
    // Start k: the bulk's axis turned by k 180/n, with the best extras of the grid there.
    const OrthotropicMaterial bulk = turned(canonical, 180.0 * k / axis_starts_);
    GradedFitResult r;
    r.start_chi2 = std::numeric_limits<double>::infinity();
    for (const auto& extras : grid) {
      const double c = safe_chi2(misfit, family_.material(bulk, extras));
      if (c < r.start_chi2) {
        r.start_chi2 = c;
        r.start_extras = extras;
      }
    }
    if (!(r.start_chi2 < failed_chi2)) {
      say("the model failed at every start of axis start " + std::to_string(k + 1));
      continue;
    }
    start_tau.push_back(bulk.tau_deg);
    say("start chi2 = " + format_double(r.start_chi2) + " (bulk tau " + format_double(start_tau.back()) + " deg, best of " +
        std::to_string(grid.size()) + " gradings)");
    r = search(misfit, bulk, r);
    start_chi2.push_back(r.chi2);
    if (start_chi2.size() == 1 || r.chi2 < best.chi2) best = r;
  }
  if (start_chi2.empty()) throw std::runtime_error("graded fit: the model failed at every start point");
  best = describe(misfit, best);
  best.axis_start_tau = start_tau;
  best.axis_start_chi2 = start_chi2;
  meter.stamp(best);
  return best;
}

GradedFitResult GradedFit::fit_from(ProfileMisfit& misfit, const std::vector<double>& p) const {
  if (p.size() != 4 + family_.n_extra()) throw std::invalid_argument("graded fit: wrong number of parameters");
  const WorkMeter meter(misfit);
  GradedFitResult r;
  r.start_extras.assign(p.begin() + 4, p.end());
  r.start_chi2 = safe_chi2(misfit, material(p));
  if (!(r.start_chi2 < failed_chi2)) throw std::runtime_error("graded fit: the model failed at the start point");
  r = describe(misfit, search(misfit, material_of({{p[0], p[1], p[2], p[3]}}).canonical(), r));
  meter.stamp(r);
  return r;
}

GradedFitResult GradedFit::search(ProfileMisfit& misfit, const OrthotropicMaterial& bulk, GradedFitResult r) const {
  const std::size_t evaluations_before = misfit.evaluations();
  const std::size_t n_extra = family_.n_extra(), n_parameters = 4 + n_extra;

  // Search coordinates: the admissible ones of the bulk, then the extras'.
  auto material_at_search = [&](const Eigen::VectorXd& y) {
    std::vector<double> extras(n_extra);
    for (std::size_t i = 0; i < n_extra; ++i) extras[i] = family_.from_search(i, y[long(4 + i)]);
    return family_.material(material_at({{y[0], y[1], y[2], y[3]}}), extras);
  };
  Eigen::VectorXd y = Eigen::VectorXd::Zero(long(n_parameters));
  const SearchPoint x = search_point_of(bulk);
  for (int a = 0; a < 4; ++a) y[a] = x[std::size_t(a)];
  // A ratio of 1 (the homogeneous layer) is an infinite logit: the search
  // starts where 1 is reached in floating point.
  for (std::size_t i = 0; i < n_extra; ++i) y[long(4 + i)] = std::clamp(family_.to_search(i, r.start_extras[i]), -37.0, 37.0);
  auto residuals = [&](const Eigen::VectorXd& z) -> Eigen::VectorXd {
    try {
      const auto v = misfit.residuals(material_at_search(z));
      return Eigen::Map<const Eigen::VectorXd>(v.data(), long(v.size()));
    } catch (const std::exception&) {  // not admissible or not solvable: a rejected step
      return Eigen::VectorXd::Constant(long(misfit.n_residuals()), std::numeric_limits<double>::quiet_NaN());
    }
  };
  // Budget: 40 FE solves per parameter (~40 s of one core at 0.17 s per solve
  // for 6 parameters); a nearly degenerate family crawls along its valley.
  const int budget = std::min(options_.max_local_evaluations, 40 * int(n_parameters));
  y = levenberg_marquardt(residuals, y, 1e-6, budget, [&] { return misfit.evaluations(); });

  // The optimum in the reported parameters, bulk canonical (a twin bulk is the
  // same layer: every family acts alike on a material and its twin).
  r.parameters.assign(n_parameters, 0.0);
  const Parameters bulk_p = parameters_of(material_at({{y[0], y[1], y[2], y[3]}}).canonical());
  for (int a = 0; a < 4; ++a) r.parameters[std::size_t(a)] = bulk_p[std::size_t(a)];
  for (std::size_t i = 0; i < n_extra; ++i) r.parameters[4 + i] = family_.from_search(i, y[long(4 + i)]);
  const GradedMaterial optimum = material(r.parameters);
  r.chi2 = misfit.chi2(optimum);
  say("optimum chi2 = " + format_double(r.chi2) + " at " + optimum.describe() + ", " +
      std::to_string(misfit.evaluations() - evaluations_before) + " evaluations");
  return r;
}

GradedFitResult GradedFit::describe(ProfileMisfit& misfit, GradedFitResult r) const {
  const std::size_t n_extra = family_.n_extra(), n_parameters = 4 + n_extra;
  const std::vector<double>& p = r.parameters;
  const GradedMaterial optimum = material(p);

  // Jacobian in the reported parameters, central differences.
  std::vector<double> h(n_parameters);
  const Parameters bulk_h = moduli_difference_steps({{p[0], p[1], p[2], p[3]}});
  for (int a = 0; a < 4; ++a) h[std::size_t(a)] = bulk_h[std::size_t(a)];
  for (std::size_t i = 0; i < n_extra; ++i) h[4 + i] = family_.difference_step(i, p[4 + i]);
  Eigen::MatrixXd J(long(misfit.n_residuals()), long(n_parameters));
  for (std::size_t a = 0; a < n_parameters; ++a) {
    std::vector<double> plus = p, minus = p;
    plus[a] += h[a];
    minus[a] -= h[a];
    const auto r_plus = misfit.residuals(material(plus)), r_minus = misfit.residuals(material(minus));
    for (long k = 0; k < J.rows(); ++k) J(k, long(a)) = (r_plus[std::size_t(k)] - r_minus[std::size_t(k)]) / (2 * h[a]);
  }
  const ParameterCovariance pc = parameter_covariance(J, misfit, options_.correlated_noise, r.chi2);
  for (std::size_t a = 0; a < n_parameters; ++a) {
    const double curvature = pc.curvature_inverse(long(a), long(a));
    r.profile_threshold.push_back(curvature > 0 ? pc.covariance(long(a), long(a)) / curvature
                                                : std::numeric_limits<double>::quiet_NaN());
  }

  r.family = family_.name();
  r.parameter_names = {parameter_names.begin(), parameter_names.end()};
  for (std::size_t i = 0; i < n_extra; ++i) r.parameter_names.push_back(family_.extra_name(i));
  r.identifiable = pc.identifiable;
  r.covariance.assign(n_parameters, std::vector<double>(n_parameters));
  r.correlation = r.covariance;
  for (std::size_t a = 0; a < n_parameters; ++a) {
    const double v = pc.covariance(long(a), long(a));
    const bool lost = !pc.identifiable && std::abs(pc.weakest(long(a))) > 0.5;
    r.errors.push_back(v > 0 && !lost ? std::sqrt(v) : std::numeric_limits<double>::infinity());
    for (std::size_t b = 0; b < n_parameters; ++b) {
      r.covariance[a][b] = pc.covariance(long(a), long(b));
      r.correlation[a][b] =
          pc.covariance(long(a), long(b)) / std::sqrt(pc.covariance(long(a), long(a)) * pc.covariance(long(b), long(b)));
    }
  }
  r.grading = optimum.describe();
  r.n_points = misfit.n_residuals();
  r.chi2_per_dof = r.chi2 / std::max(1.0, double(r.n_points) - double(n_parameters));
  return r;
}

namespace {
// Where a chi2 profile, ascending in value and with its minimum at m, rises
// by `threshold` on the side `direction`: linear interpolation of the signed
// square root of the rise (exact for a quadratic profile).  nullopt: no
// point of that side rises that far.
std::optional<double> crossing(const std::vector<double>& v, const std::vector<double>& c, std::size_t m, double chi2_min,
                               double threshold, int direction) {
  const double target = std::sqrt(threshold);
  for (long j = long(m) + direction; j >= 0 && j < long(v.size()); j += direction) {
    const double u = std::sqrt(c[std::size_t(j)] - chi2_min);
    if (u < target) continue;
    const std::size_t inner = std::size_t(j - direction);
    const double u_inner = std::sqrt(std::max(0.0, c[inner] - chi2_min));
    return v[inner] + (v[std::size_t(j)] - v[inner]) * (target - u_inner) / (u - u_inner);
  }
  return std::nullopt;
}
}  // namespace

ExtraProfile GradedFit::profile(ProfileMisfit& misfit, const GradedFitResult& optimum, std::size_t extra) const {
  const std::size_t n_extra = family_.n_extra(), index = 4 + extra, n_free = 3 + n_extra;
  if (extra >= n_extra) throw std::invalid_argument("grading '" + family_.name() + "' has no extra parameter " + std::to_string(extra));
  if (optimum.parameters.size() != 4 + n_extra || optimum.profile_threshold.size() != 4 + n_extra)
    throw std::invalid_argument("graded profile: the optimum is not a fit of grading '" + family_.name() + "'");
  const std::size_t evaluations_before = misfit.evaluations();
  ExtraProfile out;
  out.parameter = family_.extra_name(extra);
  out.index = index;
  // Without a curvature (an unidentifiable fit) the rise of one error is unknown: the raw rise of 1.
  out.threshold = std::isfinite(optimum.profile_threshold[index]) ? optimum.profile_threshold[index] : 1.0;

  // Free coordinates: the bulk's admissible ones, then the other extras' search coordinates.
  auto material_at_free = [&](const Eigen::VectorXd& z, double value) {
    std::vector<double> extras(n_extra);
    for (std::size_t k = 0, free = 4; k < n_extra; ++k)
      extras[k] = k == extra ? value : family_.from_search(k, z[long(free++)]);
    return family_.material(material_at({{z[0], z[1], z[2], z[3]}}), extras);
  };
  Eigen::VectorXd z0 = Eigen::VectorXd::Zero(long(n_free));
  const SearchPoint x = search_point_of(material_of({{optimum.parameters[0], optimum.parameters[1],
                                                       optimum.parameters[2], optimum.parameters[3]}}));
  for (int a = 0; a < 4; ++a) z0[a] = x[std::size_t(a)];
  for (std::size_t k = 0, free = 4; k < n_extra; ++k)
    if (k != extra) z0[long(free++)] = family_.to_search(k, optimum.parameters[4 + k]);

  // Every parameter at a profile point: the bulk canonical, as the fit reports it.
  auto parameters_at_free = [&](const Eigen::VectorXd& z, double value) {
    const Parameters bulk = parameters_of(material_at({{z[0], z[1], z[2], z[3]}}).canonical());
    std::vector<double> p(bulk.begin(), bulk.end());
    for (std::size_t k = 0, free = 4; k < n_extra; ++k) p.push_back(k == extra ? value : family_.from_search(k, z[long(free++)]));
    return p;
  };
  struct Point {
    double value, chi2;
    std::vector<double> parameters;
    bool operator<(const Point& o) const { return value < o.value; }
  };
  const double v_hat = optimum.parameters[index], chi2_hat = optimum.chi2;
  std::vector<Point> points{{v_hat, chi2_hat, optimum.parameters}};
  const double error = optimum.errors[index];
  const double first_step = std::isfinite(error) && error > 0 ? error : 0.05 * std::max(0.1, std::abs(v_hat));
  const int budget = 20 * int(n_free);
  for (int direction : {-1, 1}) {
    Eigen::VectorXd z = z0;
    double v = v_hat, step = first_step;
    for (int n = 0; n < 12 && !family_.at_range_end(extra, v, direction); ++n, step *= 1.6) {
      const double next = family_.profile_step(extra, v, step, direction);
      if (next == v) break;
      const ResidualFunction residuals = [&](const Eigen::VectorXd& y) -> Eigen::VectorXd {
        try {
          const auto r = misfit.residuals(material_at_free(y, next));
          return Eigen::Map<const Eigen::VectorXd>(r.data(), long(r.size()));
        } catch (const std::exception&) {
          return Eigen::VectorXd::Constant(long(misfit.n_residuals()), std::numeric_limits<double>::quiet_NaN());
        }
      };
      Eigen::VectorXd fitted;
      double c = failed_chi2;
      try {
        fitted = levenberg_marquardt(residuals, z, 1e-6, budget, [&] { return misfit.evaluations(); });
        c = misfit.chi2(material_at_free(fitted, next));
      } catch (const std::exception&) {
      }
      if (!(std::isfinite(c) && c < failed_chi2)) break;  // the model cannot go further this way
      z = fitted;
      v = next;
      points.push_back({v, c, parameters_at_free(z, v)});
      if (c - chi2_hat >= 4 * out.threshold) break;
    }
  }
  std::stable_sort(points.begin(), points.end());
  for (const Point& point : points) {
    out.values.push_back(point.value);
    out.chi2.push_back(point.chi2);
  }
  const std::size_t m = std::size_t(std::min_element(out.chi2.begin(), out.chi2.end()) - out.chi2.begin());
  out.chi2_min = out.chi2[m];
  out.at_min = points[m].parameters;
  const auto low = crossing(out.values, out.chi2, m, out.chi2_min, out.threshold, -1);
  const auto high = crossing(out.values, out.chi2, m, out.chi2_min, out.threshold, 1);
  out.low_open = !low;
  out.high_open = !high;
  out.low = low.value_or(out.values.front());
  out.high = high.value_or(out.values.back());
  out.evaluations = misfit.evaluations() - evaluations_before;
  if (options_.progress) {
    std::string line = "profile of " + out.parameter + ": [" + format_double(out.low) +
                       (out.low_open ? " or below" : "") + ", " + format_double(out.high) + (out.high_open ? " or above" : "") +
                       "] where chi2 rises by " + format_double(out.threshold) + ", " + std::to_string(out.values.size()) +
                       " points, " + std::to_string(out.evaluations) + " evaluations";
    if (out.chi2_min < chi2_hat)
      line += "; the profile found chi2 " + format_double(chi2_hat - out.chi2_min) + " below the optimum at " +
              out.parameter + " = " + format_double(out.values[m]);
    say(line);
  }
  return out;
}

}  // namespace granular
