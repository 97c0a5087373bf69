#include "fit_core/graded_report.hpp"

#include "fit_core/fit_models.hpp"
#include "granular_io/header_lines.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace granular {

namespace {

constexpr int moduli_heights = 200;  // GradedRun::moduli_by_height: the optimum at n/h = k / 200
using json = nlohmann::ordered_json;

json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

// Restarts of the graded fit from a profile below its optimum: at most this
// many, when the profile is lower by more than this fraction of chi2 (the
// Levenberg-Marquardt tolerance is 1e-6).
constexpr int max_profile_restarts = 3;
constexpr double profile_restart_tolerance = 1e-5;

std::string header_comment(const std::string& key, const std::string& value) { return "# " + key + ": " + value + "\n"; }

// Which bounds of a profile interval are open: "low", "high", "both" or "".
std::string open_sides(const ExtraProfile& p) {
  return p.low_open && p.high_open ? "both" : p.low_open ? "low" : p.high_open ? "high" : "";
}
}  // namespace

GradedRun fit_graded_layer(const ProfileSet& data, const GradingFamily& family, const FitOptions& options,
                           const GradedSearch& search) {
  if (!fe_model_available()) throw std::invalid_argument("the graded fit needs the FE model (deal.II build)");
  ProfileMisfit fem(data, layer_model_factory("fem")), spectral(data, layer_model_factory("spectral"));
  const OrthotropicFit homogeneous(options);
  GradedRun run;
  run.homogeneous.result = homogeneous.fit(fem, spectral);
  run.homogeneous_residuals = fem.residuals(run.homogeneous.result.material);
  const GradedFit graded(family, options, search.axis_starts);
  run.graded = graded.fit(fem, run.homogeneous.result.material);
  const std::vector<double> axis_start_tau = run.graded.axis_start_tau, axis_start_chi2 = run.graded.axis_start_chi2;
  // A profile that finds chi2 below the optimum has found the search stopped
  // short on a valley: the fit is made again from that point, then profiled
  // again (each round lowers chi2; measured on the shipped studies, one round
  // at most).
  for (int round = 0; search.profile; ++round) {
    run.profiles.clear();
    for (std::size_t i = 0; i < family.n_extra(); ++i) run.profiles.push_back(graded.profile(fem, run.graded, i));
    const auto lowest = std::min_element(run.profiles.begin(), run.profiles.end(),
                                         [](const ExtraProfile& a, const ExtraProfile& b) { return a.chi2_min < b.chi2_min; });
    if (round == max_profile_restarts || !(lowest->chi2_min < run.graded.chi2 * (1 - profile_restart_tolerance))) break;
    run.graded = graded.fit_from(fem, lowest->at_min);
    run.graded.restarts = round + 1;
    run.graded.axis_start_tau = axis_start_tau;
    run.graded.axis_start_chi2 = axis_start_chi2;
  }
  const GradedMaterial optimum = graded.material(run.graded.parameters);
  run.graded_residuals = fem.residuals(optimum);
  run.fitted = fem.model_profiles(optimum);
  for (int k = 0; k <= moduli_heights; ++k) run.moduli_by_height.push_back(optimum.at(double(k) / moduli_heights));
  for (Profile& p : run.fitted) {
    p.header.set("source", "fem");
    p.header.set("grading", optimum.describe());
    for (std::size_t a = 0; a < run.graded.parameters.size(); ++a)
      p.header.set(run.graded.parameter_names[a], run.graded.parameters[a]);
  }
  return run;
}

std::vector<ResidualSummary> residual_summary(const ProfileSet& data, const GradedRun& run) {
  std::vector<ResidualSummary> out;
  std::size_t k = 0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    ResidualSummary s;
    s.file = data.names()[i];
    s.theta_deg = data.theta_deg(i);
    s.n_points = data.profiles()[i].size();
    for (double* sums : {&s.homogeneous_nn, &s.homogeneous_tn}) {
      const bool nn = sums == &s.homogeneous_nn;
      for (std::size_t j = 0; j < s.n_points; ++j, ++k) {
        const double h = run.homogeneous_residuals.at(k), g = run.graded_residuals.at(k);
        *sums += h * h;
        (nn ? s.graded_nn : s.graded_tn) += g * g;
      }
    }
    for (double* v : {&s.homogeneous_nn, &s.homogeneous_tn, &s.graded_nn, &s.graded_tn}) *v /= double(s.n_points);
    out.push_back(s);
  }
  return out;
}

void print_graded_table(std::ostream& out, const ProfileSet& data, const GradedRun& run) {
  const GradedFitResult& g = run.graded;
  const FitResult& h = run.homogeneous.result;
  char line[200];
  std::snprintf(line, sizeof line, "homogeneous (fem): chi2/dof = %.3f; graded '%s' (fem): chi2/dof = %.3f (%zu points)\n",
                h.chi2_per_dof, g.family.c_str(), g.chi2_per_dof, g.n_points);
  out << line;
  for (std::size_t a = 0; a < g.parameters.size(); ++a) {
    std::snprintf(line, sizeof line, "  %-11s %10.5f +- %.5f\n", g.parameter_names[a].c_str(), g.parameters[a], g.errors[a]);
    out << line;
  }
  std::snprintf(line, sizeof line, "  %zu FE evaluations, %.1f s (%.1f s in the model)\n", g.evaluations, g.seconds,
                g.model_seconds);
  out << line;
  if (g.axis_start_tau.size() > 1) {
    out << "  axis starts (bulk tau deg: chi2 reached):";
    for (std::size_t k = 0; k < g.axis_start_tau.size(); ++k)
      out << (k ? ", " : " ") << format_double(g.axis_start_tau[k]) << ": " << format_double(g.axis_start_chi2[k]);
    out << "\n";
  }
  if (g.restarts > 0) out << "  searched again from a profile's lower point " << g.restarts << " time(s)\n";
  for (const ExtraProfile& p : run.profiles) {
    std::snprintf(line, sizeof line, "  profile of %s: [%.5f%s, %.5f%s], where chi2 rises by %.3f (one stated error); %zu FE evaluations\n",
                  p.parameter.c_str(), p.low, p.low_open ? " or below" : "", p.high, p.high_open ? " or above" : "",
                  p.threshold, p.evaluations);
    out << line;
    for (std::size_t k = 0; k < p.values.size(); ++k) {
      std::snprintf(line, sizeof line, "    %-11s %10.5f  chi2 - min %12.3f\n", p.parameter.c_str(), p.values[k],
                    p.chi2[k] - p.chi2_min);
      out << line;
    }
  }
  out << "chi2 per point by theta (homogeneous -> graded):\n";
  for (const ResidualSummary& s : residual_summary(data, run)) {
    std::snprintf(line, sizeof line, "  theta %+5.0f  sigma_nn %6.2f -> %6.2f   sigma_tn %6.2f -> %6.2f\n", s.theta_deg,
                  s.homogeneous_nn, s.graded_nn, s.homogeneous_tn, s.graded_tn);
    out << line;
  }
}

void write_graded_json(std::ostream& out, const ProfileSet& data, const GradedRun& run) {
  const GradedFitResult& g = run.graded;
  json j;
  j["alpha_deg"] = data.alpha_deg();
  j["preparation"] = data.preparation();
  j["model"] = "fem-graded";
  j["grading_family"] = g.family;
  j["grading"] = g.grading;
  for (std::size_t a = 0; a < g.parameters.size(); ++a) {
    j[g.parameter_names[a]] = number(g.parameters[a]);
    j[g.parameter_names[a] + "_err"] = number(g.errors[a]);
  }
  j["chi2_per_dof"] = g.chi2_per_dof;
  j["chi2"] = g.chi2;
  j["n_points"] = g.n_points;
  j["n_parameters"] = g.parameters.size();
  j["parameter_order"] = g.parameter_names;
  json corr = json::array(), cov = json::array();
  for (std::size_t a = 0; a < g.parameters.size(); ++a) {
    json rc = json::array(), rv = json::array();
    for (std::size_t b = 0; b < g.parameters.size(); ++b) {
      rc.push_back(number(g.correlation[a][b]));
      rv.push_back(number(g.covariance[a][b]));
    }
    corr.push_back(rc);
    cov.push_back(rv);
  }
  j["correlations"] = corr;
  j["covariance"] = cov;
  j["identifiable"] = g.identifiable;
  j["restarts_from_profile"] = g.restarts;
  json axis_starts = json::array();
  for (std::size_t k = 0; k < g.axis_start_tau.size(); ++k)
    axis_starts.push_back({{"tau_deg", g.axis_start_tau[k]}, {"chi2", g.axis_start_chi2[k]}});
  j["axis_starts"] = axis_starts;
  json profiles = json::array();
  for (const ExtraProfile& p : run.profiles) {
    json points = json::array();
    for (std::size_t k = 0; k < p.values.size(); ++k)
      points.push_back({{"value", p.values[k]}, {"chi2", p.chi2[k]}, {"delta_chi2", p.chi2[k] - p.chi2_min}});
    profiles.push_back({{"parameter", p.parameter}, {"threshold", p.threshold}, {"low", p.low}, {"high", p.high},
                        {"low_open", p.low_open}, {"high_open", p.high_open}, {"chi2_min", p.chi2_min},
                        {"evaluations", p.evaluations}, {"points", points}});
  }
  if (!run.profiles.empty()) j["profiles"] = profiles;
  j["start_extras"] = g.start_extras;
  j["start_chi2"] = g.start_chi2;
  j["evaluations"] = g.evaluations;
  j["time_s"] = g.seconds;
  j["model_time_s"] = g.model_seconds;
  j["model_time_per_evaluation_s"] = g.evaluations ? g.model_seconds / double(g.evaluations) : 0.0;
  json per_theta = json::array();
  for (const ResidualSummary& s : residual_summary(data, run))
    per_theta.push_back({{"file", s.file}, {"theta_deg", s.theta_deg}, {"n_points", s.n_points},
                         {"chi2_per_point_nn_homogeneous", s.homogeneous_nn}, {"chi2_per_point_tn_homogeneous", s.homogeneous_tn},
                         {"chi2_per_point_nn_graded", s.graded_nn}, {"chi2_per_point_tn_graded", s.graded_tn}});
  j["residuals_per_theta"] = per_theta;
  // The fitted moduli versus the height (to compare with micro_profiles.csv).
  json profile = {{"n_over_h", json::array()}, {"E1", json::array()}, {"E2", json::array()}, {"G", json::array()},
                  {"nu21", json::array()}, {"tau_deg", json::array()}};
  for (std::size_t i = 0; i < run.moduli_by_height.size(); ++i) {
    const DepthModuli& m = run.moduli_by_height[i];
    profile["n_over_h"].push_back(double(i) / moduli_heights);
    profile["E1"].push_back(m.E1);
    profile["E2"].push_back(m.E2);
    profile["G"].push_back(m.G);
    profile["nu21"].push_back(m.nu21);
    profile["tau_deg"].push_back(m.tau_deg);
  }
  j["moduli_profile"] = profile;
  std::ostringstream homogeneous;
  write_json(homogeneous, run.homogeneous);
  j["homogeneous"] = json::parse(homogeneous.str());
  j["seed"] = run.homogeneous.seed;
  j["command"] = run.homogeneous.command;
  j["version"] = source_version();
  out << j.dump(2) << "\n";
}

void write_graded_scan_table(std::ostream& out, const std::vector<GradedRun>& runs, const std::string& command) {
  Header h;
  h.set("kind", "orthotropic-fit-scan");
  if (!runs.empty()) {
    h.set("seed", std::to_string(runs.front().homogeneous.seed));
    h.set("grading", runs.front().graded.family);
  }
  h.set("command", command);
  write_header_lines(out, h);
  out << scan_table_columns;
  const std::vector<std::string>& names = runs.empty() ? std::vector<std::string>{} : runs.front().graded.parameter_names;
  for (std::size_t a = 4; a < names.size(); ++a) out << ',' << names[a] << ',' << names[a] << "_err";
  for (std::size_t a = 4; a < names.size(); ++a)
    for (std::size_t b = 0; b < 4; ++b) out << ",corr_" << names[a] << '_' << names[b];
  const bool profiled = !runs.empty() && !runs.front().profiles.empty();
  if (profiled)
    for (std::size_t a = 4; a < names.size(); ++a)
      for (const char* column : {"_profile_low", "_profile_high", "_profile_open", "_profile_threshold"}) out << ',' << names[a] << column;
  out << ",homogeneous_chi2_per_dof\n";
  for (const GradedRun& run : runs) {
    const GradedFitResult& g = run.graded;
    if (g.parameter_names != names) throw std::invalid_argument("write_graded_scan_table: runs of different gradings");
    out << format_double(run.homogeneous.alpha_deg) << ',' << run.homogeneous.preparation;
    for (std::size_t a = 0; a < 4; ++a) out << ',' << format_double(g.parameters[a]) << ',' << format_double(g.errors[a]);
    out << ',' << format_double(g.chi2_per_dof) << ',' << g.n_points << ",fem-graded,"
        << format_double(run.homogeneous.load_depth_over_h);
    for (std::size_t a = 4; a < names.size(); ++a)
      out << ',' << format_double(g.parameters[a]) << ',' << format_double(g.errors[a]);
    for (std::size_t a = 4; a < names.size(); ++a)
      for (std::size_t b = 0; b < 4; ++b) out << ',' << format_double(g.correlation[a][b]);
    if (run.profiles.size() != (profiled ? names.size() - 4 : 0))
      throw std::invalid_argument("write_graded_scan_table: runs profiled and not");
    for (const ExtraProfile& p : run.profiles)
      out << ',' << format_double(p.low) << ',' << format_double(p.high) << ',' << open_sides(p) << ','
          << format_double(p.threshold);
    out << ',' << format_double(run.homogeneous.result.chi2_per_dof) << '\n';
  }
}

void write_graded_scan_json(std::ostream& out, const std::vector<ProfileSet>& data, const std::vector<GradedRun>& runs) {
  json scan = json::array();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    std::ostringstream one;
    write_graded_json(one, data.at(i), runs[i]);
    scan.push_back(json::parse(one.str()));
  }
  out << scan.dump(2) << "\n";
}

void write_residual_table(std::ostream& out, const ProfileSet& data, const GradedRun& run) {
  out << header_comment("kind", "fit-residuals") << header_comment("preparation", data.preparation())
      << header_comment("alpha_deg", format_double(data.alpha_deg()))
      << header_comment("residual", "(model - data) / err, fem, homogeneous and graded optima")
      << header_comment("grading", run.graded.grading)
      << header_comment("h_over_d", data.profiles().front().header.has("h_over_d")
                                        ? data.profiles().front().header.get("h_over_d") : "")
      << header_comment("seed", std::to_string(run.homogeneous.seed))
      << header_comment("command", run.homogeneous.command) << header_comment("version", source_version())
      << "theta_deg,t_over_h,nn_homogeneous,tn_homogeneous,nn_graded,tn_graded\n";
  std::size_t k = 0;
  for (std::size_t i = 0; i < data.size(); ++i) {
    const Profile& p = data.profiles()[i];
    const std::size_t n = p.size();
    for (std::size_t j = 0; j < n; ++j)
      out << format_double(data.theta_deg(i)) << ',' << format_double(p.t_over_h[j]) << ','
          << format_double(run.homogeneous_residuals.at(k + j)) << ',' << format_double(run.homogeneous_residuals.at(k + n + j))
          << ',' << format_double(run.graded_residuals.at(k + j)) << ',' << format_double(run.graded_residuals.at(k + n + j))
          << '\n';
    k += 2 * n;
  }
}

}  // namespace granular
