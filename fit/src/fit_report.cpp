#include "fit_core/fit_report.hpp"

#include "granular_io/header_lines.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace granular {

namespace {

using Json = nlohmann::ordered_json;

// JSON has no infinity or NaN: an unidentifiable parameter's error is null.
Json number(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }

Json material_json(const OrthotropicMaterial& m) {
  const Parameters p = parameters_of(m);
  Json j = Json::object();
  for (int a = 0; a < 4; ++a) j[parameter_names[a]] = number(p[a]);
  return j;
}

Json matrix_json(const Matrix4& m) {
  Json j = Json::array();
  for (const auto& row : m) {
    Json r = Json::array();
    for (double x : row) r.push_back(number(x));
    j.push_back(r);
  }
  return j;
}

// Record minus surrogate optimum, tau reduced as an axis angle.
Parameters optima_difference(const FitResult& r) {
  const Parameters p = parameters_of(r.material), s = parameters_of(r.surrogate_optimum);
  Parameters d{};
  for (int a = 0; a < 4; ++a) d[a] = a == 3 ? reduce_axis_angle_deg(p[a] - s[a]) : p[a] - s[a];
  return d;
}

// The largest |difference| / standard error over the identifiable parameters.
double optima_distance_in_sigma(const FitResult& r) {
  const Parameters d = optima_difference(r);
  double worst = 0;
  for (int a = 0; a < 4; ++a)
    if (std::isfinite(r.uncertainty.error[a]) && r.uncertainty.error[a] > 0)
      worst = std::max(worst, std::abs(d[a]) / r.uncertainty.error[a]);
  return worst;
}

Json run_json(const FitRun& run) {
  const FitResult& r = run.result;
  Json j;
  j["alpha_deg"] = number(run.alpha_deg);
  j["preparation"] = run.preparation;
  const Parameters p = parameters_of(r.material);
  for (int a = 0; a < 4; ++a) {
    j[parameter_names[a]] = number(p[a]);
    j[std::string(parameter_names[a]) + "_err"] = number(r.uncertainty.error[a]);
  }
  j["chi2_per_dof"] = number(r.chi2_per_dof);
  j["chi2"] = number(r.chi2);
  j["n_points"] = r.n_points;
  j["n_parameters"] = 4;
  j["model"] = r.model;
  j["load_depth_over_h"] = number(run.load_depth_over_h);
  j["load_depth_source"] = run.load_depth_source;
  j["inputs"] = run.inputs;
  j["command"] = run.command;
  j["version"] = source_version();
  j["seed"] = run.seed;
  j["weights"] = run.weighted ? "standard errors" : "uniform (no errors in the input)";
  j["noise_model"] = run.correlated_noise ? "white below the grid, smoothed by the cg kernel" : "independent points";
  j["notices"] = run.notices;
  j["identifiable"] = r.uncertainty.identifiable;
  j["evaluations"] = r.evaluations;
  j["time_s"] = number(r.seconds);
  j["model_time_s"] = number(r.model_seconds);
  j["model_time_per_evaluation_s"] = number(r.evaluations ? r.model_seconds / double(r.evaluations) : 0.0);
  j["parameter_order"] = parameter_names;
  j["correlations"] = matrix_json(r.uncertainty.correlation);
  j["covariance"] = matrix_json(r.uncertainty.covariance);
  if (r.has_surrogate) {
    const Parameters diff = optima_difference(r);
    Json d;
    d["surrogate"] = r.surrogate_model;
    d["record"] = r.model;
    d["surrogate_optimum"] = material_json(r.surrogate_optimum);
    for (int a = 0; a < 4; ++a) d[parameter_names[a]] = number(diff[a]);
    d["max_in_sigma"] = number(optima_distance_in_sigma(r));
    j["model_optima_distance"] = d;
    j["record_evaluations"] = r.record_evaluations;
    j["record_model_time_s"] = number(r.record_model_seconds);
  }
  Json rules = Json::array();
  for (const auto& c : run.sum_rules)
    rules.push_back({{"file", c.name},
                     {"theta_deg", number(c.theta_deg)},
                     {"checked", c.checked},
                     {"sampled_length_over_h", number(c.sampled_length)},
                     {"integral_nn", number(c.integral_nn)},
                     {"expected_nn", number(c.expected_nn)},
                     {"integral_tn", number(c.integral_tn)},
                     {"expected_tn", number(c.expected_tn)},
                     {"ok", c.ok}});
  j["sum_rules"] = rules;
  Json starts = Json::array();
  for (const auto& m : r.start_optima) starts.push_back(material_json(m));
  j["start_optima"] = starts;
  return j;
}

}  // namespace

void write_json(std::ostream& out, const FitRun& run) { out << run_json(run).dump(2); }

void write_scan_json(std::ostream& out, const std::vector<FitRun>& runs, const std::string& command) {
  Json j;
  j["command"] = command;
  j["version"] = source_version();
  j["fits"] = Json::array();
  for (const auto& run : runs) j["fits"].push_back(run_json(run));
  out << j.dump(2) << "\n";
}

void print_sum_rules(std::ostream& out, const std::vector<SumRuleCheck>& checks) {
  for (const auto& c : checks) {
    std::ostringstream line;
    line << std::fixed << std::setprecision(4) << "sum rules " << c.name << ": int sigma_nn = " << c.integral_nn;
    if (c.checked)
      line << " (cos theta = " << c.expected_nn << "), int sigma_tn = " << c.integral_tn
           << " (sin theta = " << c.expected_tn << ")" << (c.ok ? "  ok" : "  VIOLATED (beyond 0.02 F0)");
    else
      line << ", int sigma_tn = " << c.integral_tn << " over a window of " << c.sampled_length
           << " h: not checked (the period is not sampled)";
    out << line.str() << "\n";
  }
}

void print_table(std::ostream& out, const FitRun& run) {
  const FitResult& r = run.result;
  const Parameters p = parameters_of(r.material);
  const char* labels[4] = {"G/E1", "E2/E1", "nu21", "tau (deg)"};
  out << "orthotropic fit, model " << r.model << ", alpha = " << format_double(run.alpha_deg) << " deg"
      << (run.preparation.empty() ? "" : ", preparation " + run.preparation) << "\n";
  for (int a = 0; a < 4; ++a) {
    std::ostringstream line;
    line << "  " << std::left << std::setw(10) << labels[a] << std::right << std::setw(11) << std::setprecision(5)
         << p[a] << "  +- " << std::setprecision(2) << r.uncertainty.error[a];
    out << line.str() << "\n";
  }
  std::ostringstream tail;
  tail << "  chi2/dof = " << std::setprecision(4) << r.chi2_per_dof << " (" << r.n_points << " points), "
       << r.evaluations << " model evaluations";
  if (r.has_surrogate) tail << " (" << r.record_evaluations << " " << r.model << ", the rest " << r.surrogate_model << ")";
  tail << ", " << std::setprecision(3) << r.seconds << " s";
  if (r.has_surrogate)
    tail << "\n  " << r.surrogate_model << " and " << r.model << " optima differ by at most " << std::setprecision(2)
         << optima_distance_in_sigma(r) << " sigma";
  out << tail.str() << "\n";
  if (run.load_depth_over_h != 0)
    out << "  force buried " << format_double(run.load_depth_over_h) << " h below the free surface (" << run.load_depth_source
        << ")\n";
  if (!r.uncertainty.identifiable) out << "  note: some parameters are not identifiable from these data (infinite error)\n";
}

const char* const scan_table_columns =
    "alpha_deg,preparation,G_over_E1,G_over_E1_err,E2_over_E1,E2_over_E1_err,nu21,nu21_err,tau_deg,tau_deg_err,"
    "chi2_per_dof,n_points,model,load_depth_over_h";

void write_scan_table(std::ostream& out, const std::vector<FitRun>& runs, const std::string& command) {
  Header h;
  h.set("kind", "orthotropic-fit-scan");
  if (!runs.empty()) h.set("seed", std::to_string(runs.front().seed));
  h.set("command", command);
  write_header_lines(out, h);
  out << scan_table_columns << '\n';
  for (const auto& run : runs) {
    const Parameters p = parameters_of(run.result.material);
    out << format_double(run.alpha_deg) << ',' << run.preparation;
    for (int a = 0; a < 4; ++a) out << ',' << format_double(p[a]) << ',' << format_double(run.result.uncertainty.error[a]);
    out << ',' << format_double(run.result.chi2_per_dof) << ',' << run.result.n_points << ',' << run.result.model << ','
        << format_double(run.load_depth_over_h) << '\n';
  }
}

Header model_profile_header(const Header& data, const std::string& source) {
  Header h;
  h.set("kind", "stress-response-profile");
  h.set("source", source);
  for (const char* key : {"preparation", "alpha_deg", "theta_deg", "h_over_d", "width_over_h", "load_width_over_h",
                          "cg_kernel", "w_over_d", "F0_over_mg", "load_part"})
    if (data.has(key)) h.set(key, data.get(key));
  return h;
}

std::vector<Profile> fitted_profiles(ProfileMisfit& record, const FitRun& run) {
  auto profiles = record.model_profiles(run.result.material);
  const Parameters p = parameters_of(run.result.material);
  for (std::size_t i = 0; i < profiles.size(); ++i) {
    Header h = model_profile_header(profiles[i].header, run.result.model);
    h.set("load_depth_over_h", run.load_depth_over_h);
    h.set("fit_of", run.inputs.at(i));
    for (int a = 0; a < 4; ++a) h.set(std::string("fit_") + parameter_names[a], p[a]);
    h.set("seed", run.seed);
    h.set("command", run.command);
    profiles[i].header = h;
  }
  return profiles;
}

}  // namespace granular
