// The executables as users run them: orthofit's JSON read back (every
// documented key, numbers equal to the table on stdout), and a good run of
// make-synthetic-profiles (files that parse and obey the sum rules).
#include "fit_test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <regex>
#include <sstream>
#include <sys/wait.h>
#include <unistd.h>

using namespace granular;
namespace fs = std::filesystem;

namespace {

struct CommandResult {
  int exit_code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Cli : public test::FolderTest {
protected:
  CommandResult run(const std::string& command_line) const {
    const std::string cmd =
        command_line + " > " + (dir_ / "stdout").string() + " 2> " + (dir_ / "stderr").string();
    const int status = std::system(cmd.c_str());
    CommandResult r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(dir_ / "stdout");
    r.err = slurp(dir_ / "stderr");
    return r;
  }
};

// What print_table shows: the value with `digits` significant digits.
std::string printed(double x, int digits) {
  std::ostringstream s;
  s << std::setprecision(digits) << x;
  return s.str();
}

}  // namespace

TEST_F(Cli, OrthofitJsonHoldsEveryDocumentedKeyWithTheNumbersOfTheTable) {
  // Closed-grid files (linspace(-L/2, L/2, 163)): the notice reaches the JSON.
  const ProfileSet data = test::synthetic_set({0.3, 0.6, 0.3, 20}, 51);
  const fs::path inputs = dir_ / "profiles";
  fs::create_directories(inputs);
  for (const auto& p : data.profiles())
    write_profile((inputs / profile_file_name(p.header.number("theta_deg"))).string(), test::closed_grid(p));
  const fs::path json_path = dir_ / "out" / "fit.json";
  const CommandResult r = run(std::string(ORTHOFIT_EXE) + " " + inputs.string() + " --model spectral --quiet --seed 4 --json " +
                    json_path.string());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  std::ifstream in(json_path);
  ASSERT_TRUE(in) << "no " << json_path;
  const nlohmann::json j = nlohmann::json::parse(in);

  // FORMATS.md "Fit result" and fit/README.md "Output".
  for (const char* key :
       {"alpha_deg", "preparation", "G_over_E1", "G_over_E1_err", "E2_over_E1", "E2_over_E1_err", "nu21", "nu21_err",
        "tau_deg", "tau_deg_err", "chi2_per_dof", "n_points", "model", "inputs", "command", "chi2", "n_parameters",
        "seed", "weights", "noise_model", "notices", "identifiable", "evaluations", "time_s", "model_time_s",
        "model_time_per_evaluation_s", "parameter_order", "correlations", "covariance", "sum_rules", "start_optima"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_FALSE(j.contains("model_optima_distance"));  // one model: no second optimum
  EXPECT_EQ(j["model"], "spectral");
  EXPECT_EQ(j["preparation"], "GG");
  EXPECT_EQ(j["alpha_deg"], 10.0);
  EXPECT_EQ(j["seed"], 4);
  EXPECT_EQ(j["n_parameters"], 4);
  EXPECT_EQ(j["n_points"], 972);  // 3 files x 2 components x 162 points: each end point once
  EXPECT_EQ(j["inputs"].size(), 3u);
  EXPECT_EQ(j["parameter_order"], nlohmann::json({"G_over_E1", "E2_over_E1", "nu21", "tau_deg"}));
  EXPECT_NE(j["command"].get<std::string>().find("--seed 4"), std::string::npos);
  ASSERT_EQ(j["notices"].size(), 3u);
  EXPECT_NE(j["notices"][0].get<std::string>().find("closed grid"), std::string::npos);
  ASSERT_EQ(j["sum_rules"].size(), 3u);
  for (const auto& rule : j["sum_rules"]) {
    for (const char* key : {"file", "theta_deg", "checked", "sampled_length_over_h", "integral_nn", "expected_nn",
                            "integral_tn", "expected_tn", "ok"})
      EXPECT_TRUE(rule.contains(key)) << key;
    EXPECT_TRUE(rule["ok"].get<bool>());
    EXPECT_NEAR(rule["integral_nn"].get<double>(), std::cos(rule["theta_deg"].get<double>() * M_PI / 180), 1e-6);
  }
  EXPECT_EQ(j["start_optima"].size(), 5u);
  EXPECT_EQ(j["covariance"].size(), 4u);
  EXPECT_EQ(j["correlations"][2][2], 1.0);
  // The covariance diagonal is the squared errors.
  EXPECT_NEAR(std::sqrt(j["covariance"][0][0].get<double>()), j["G_over_E1_err"].get<double>(),
              1e-12 * j["G_over_E1_err"].get<double>());
  EXPECT_NEAR(j["chi2_per_dof"].get<double>(), j["chi2"].get<double>() / (972 - 4), 1e-12);

  // The table on stdout: "  G/E1          0.31456  +- 0.011", "  chi2/dof = 1.234 (972 points)".
  std::map<std::string, std::pair<std::string, std::string>> table;
  const std::regex row(R"(\n  (G/E1|E2/E1|nu21|tau \(deg\)) +(\S+)  \+- (\S+))");
  for (std::sregex_iterator it(r.out.begin(), r.out.end(), row), end; it != end; ++it)
    table[(*it)[1]] = {(*it)[2], (*it)[3]};
  ASSERT_EQ(table.size(), 4u) << r.out;
  const std::pair<const char*, const char*> keys[] = {
      {"G/E1", "G_over_E1"}, {"E2/E1", "E2_over_E1"}, {"nu21", "nu21"}, {"tau (deg)", "tau_deg"}};
  for (const auto& [label, key] : keys) {
    EXPECT_EQ(table[label].first, printed(j[key].get<double>(), 5)) << key;
    EXPECT_EQ(table[label].second, printed(j[std::string(key) + "_err"].get<double>(), 2)) << key;
  }
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex(R"(chi2/dof = (\S+) \((\d+) points\), (\d+) model evaluations)")));
  EXPECT_EQ(m[1].str(), printed(j["chi2_per_dof"].get<double>(), 4));
  EXPECT_EQ(m[2].str(), std::to_string(j["n_points"].get<int>()));
  EXPECT_EQ(m[3].str(), std::to_string(j["evaluations"].get<int>()));
  EXPECT_NE(r.out.find("notice: " + j["notices"][0].get<std::string>()), std::string::npos) << r.out;
}

TEST_F(Cli, MakeSyntheticProfilesWritesProfilesThatObeyTheSumRules) {
  const fs::path out = dir_ / "synthetic";
  const CommandResult r = run(std::string(MAKE_SYNTHETIC_EXE) + " --out " + out.string() +
                    " --theta -60,0,45 --seed 7 --G-over-E1 0.25 --tau -10");
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  for (double theta : {-60.0, 0.0, 45.0}) {
    const fs::path path = out / profile_file_name(theta);
    ASSERT_TRUE(fs::exists(path)) << path;
    const Profile p = read_profile(path.string());
    EXPECT_EQ(p.header.get("synthetic"), "true");
    EXPECT_EQ(p.header.number("theta_deg"), theta);
    EXPECT_EQ(p.header.number("true_G_over_E1"), 0.25);
    EXPECT_EQ(p.header.get("seed"), "7");
    EXPECT_NE(p.header.get("command").find("--theta -60,0,45"), std::string::npos);
    EXPECT_TRUE(p.has_errors);
    EXPECT_EQ(p.size(), 162u);  // one point per grain diameter over L = 7 h, h = 23 d
    // Sum rules (FORMATS.md, sigma in F0/h, t in h): int sigma_nn dt = cos theta,
    // int sigma_tn dt = sin theta; exact for zero-sum noise and a normalised kernel.
    EXPECT_NEAR(p.integral_nn(), std::cos(theta * M_PI / 180), 1e-6) << theta;
    EXPECT_NEAR(p.integral_tn(), std::sin(theta * M_PI / 180), 1e-6) << theta;
  }
  // Nothing else in the folder (no temporaries).
  EXPECT_EQ(std::distance(fs::directory_iterator(out), fs::directory_iterator()), 3);
}

TEST_F(Cli, OrthofitFitsABuriedForceAtTheDepthOfTheHeaders) {
  // make-synthetic-profiles with the force 0.12 h below the surface (GG-like
  // truth, 150-realization noise), fitted back: the depth is read from the
  // headers, recorded in the JSON, on stdout and in the fitted profiles, and
  // the truth is within 3.5 stated sigma (Recovery's bound).  The same data
  // fitted with the force put on the surface (--load-depth-over-h 0) are
  // missed: chi2/dof above 2 (its spread for such data is about 0.18, fit/README).
  const fs::path deep = dir_ / "deep";
  const CommandResult made = run(std::string(MAKE_SYNTHETIC_EXE) + " --out " + deep.string() +
                                 " --seed 9 --load-depth-over-h 0.12 --G-over-E1 0.3 --E2-over-E1 0.6 --nu21 0.3 --tau 20");
  ASSERT_EQ(made.exit_code, 0) << made.out << made.err;
  EXPECT_EQ(read_profile((deep / profile_file_name(0)).string()).header.number("load_depth_over_h"), 0.12);

  const fs::path json_path = dir_ / "fit" / "fit.json", fitted = dir_ / "fit" / "profiles";
  const CommandResult r = run(std::string(ORTHOFIT_EXE) + " " + deep.string() + " --quiet --json " +
                              json_path.string() + " --profiles-out " + fitted.string());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("force buried 0.12 h below the free surface (profile headers)"), std::string::npos) << r.out;
  std::ifstream in(json_path);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["model"], "spectral");
  EXPECT_EQ(j["load_depth_over_h"], 0.12);
  EXPECT_EQ(j["load_depth_source"], "profile headers");
  const std::pair<const char*, double> truth[] = {{"G_over_E1", 0.3}, {"E2_over_E1", 0.6}, {"nu21", 0.3}, {"tau_deg", 20}};
  for (const auto& [key, value] : truth)
    EXPECT_LT(std::abs(j[key].get<double>() - value), 3.5 * j[std::string(key) + "_err"].get<double>()) << key;
  EXPECT_LT(j["chi2_per_dof"].get<double>(), 1.5);
  const Profile back = read_profile((fitted / profile_file_name(60)).string());
  EXPECT_EQ(back.header.number("load_depth_over_h"), 0.12);

  const fs::path surface_json = dir_ / "surface.json";
  const CommandResult s = run(std::string(ORTHOFIT_EXE) + " " + deep.string() +
                              " --quiet --load-depth-over-h 0 --json " + surface_json.string());
  ASSERT_EQ(s.exit_code, 0) << s.out << s.err;
  std::ifstream surface_in(surface_json);
  const nlohmann::json js = nlohmann::json::parse(surface_in);
  EXPECT_EQ(js["load_depth_over_h"], 0.0);
  EXPECT_EQ(js["load_depth_source"], "command line");
  EXPECT_GT(js["chi2_per_dof"].get<double>(), 2.0);
}

TEST_F(Cli, OrthofitRefusesProfilesOfDifferentLoadDepths) {
  // One profile of a surface load beside one of a buried force: one line on
  // stderr naming the file and both depths, exit 1, no output.
  const fs::path surface = dir_ / "surface", deep = dir_ / "deep";
  ASSERT_EQ(run(std::string(MAKE_SYNTHETIC_EXE) + " --out " + surface.string() + " --theta 0").exit_code, 0);
  ASSERT_EQ(run(std::string(MAKE_SYNTHETIC_EXE) + " --out " + deep.string() + " --theta 30 --load-depth-over-h 0.1")
                .exit_code,
            0);
  const fs::path json_path = dir_ / "out" / "fit.json";
  const CommandResult r = run(std::string(ORTHOFIT_EXE) + " " + surface.string() + " " + deep.string() +
                              " --quiet --json " + json_path.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("profile_theta+030.csv: load depth 0.1 h differs from 0 h in"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "out"));
  // A depth outside the layer on the command line: exit 2.
  const CommandResult bad = run(std::string(ORTHOFIT_EXE) + " " + deep.string() + " --load-depth-over-h 1.5");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--load-depth-over-h must be in [0, 1)"), std::string::npos) << bad.err;
}

#ifdef GRANULAR_FIT_WITH_FE
// orthofit --scan --model graded (linear grading) on two homogeneous
// synthetic layers (alpha 0 and 10, 150-realization noise): one table row per
// alpha (one axis start, for time), sorted, with the graded bulk under the homogeneous table's columns,
// the surface ratio and its error and the homogeneous chi2/dof; the JSON
// array holds the same numbers; a row is the single-alpha graded fit of that
// folder (the same code path, bit for bit); and since the layers are
// homogeneous, the bulk is the truth within 3.5 stated sigma (Recovery's
// bound) and r is 1 within 3 sigma, or at 1, the family's limit.  The
// correlations of r with the bulk are the JSON's, and those of a covariance
// (|corr| <= 1, Cauchy-Schwarz).  --profile adds r's profile interval, which
// holds r and stays in (0, 1], to the table and the JSON alike.
// --grading measured on one alpha: the rows of its preparation and alpha
// are read from the micro profiles (the other angle's ignored), each bin at
// its centre over the data's h_over_d (23 here), and the JSON's moduli by
// height are the bulk's times (x(n) / <x>)^k.  The synthetic layer is
// homogeneous: the exponent is 0 within 3.5 of its errors.
TEST_F(Cli, OrthofitFollowsTheMeasuredProfileOfTheDatasAlpha) {
  const fs::path data = dir_ / "a", micro = dir_ / "micro_profiles.csv", json_path = dir_ / "measured.json";
  ASSERT_EQ(run(std::string(MAKE_SYNTHETIC_EXE) + " --out " + data.string() +
                " --alpha 10 --seed 3 --theta -60,60 --G-over-E1 0.3 --E2-over-E1 0.6 --nu21 0.3 --tau 20")
                .exit_code, 0);
  std::ofstream(micro) << "# kind: micro-profiles\npreparation,alpha_deg,y_lo_over_d,y_hi_over_d,quantity,mean,err\n"
                          "GG,0,0,11.5,mobilisation,0.9,0.01\nGG,0,11.5,23,mobilisation,0.1,0.01\n"
                          "GG,10,0,11.5,mobilisation,0.4,0.01\nGG,10,11.5,23,mobilisation,0.2,0.01\n";
  const CommandResult r = run(std::string(ORTHOFIT_EXE) + " " + data.string() +
                              " --model graded --grading measured --height-profile " + micro.string() +
                              " --axis-starts 1 --quiet --json " + json_path.string());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  std::ifstream jin(json_path);
  const nlohmann::json j = nlohmann::json::parse(jin);
  EXPECT_EQ(j["grading_family"], "measured");
  ASSERT_EQ(j["parameter_order"][4], "measured_exponent");
  EXPECT_NE(j["grading"].get<std::string>().find("mobilisation of GG at alpha 10 deg"), std::string::npos) << j["grading"];
  const double k = j["measured_exponent"].get<double>(), k_err = j["measured_exponent_err"].get<double>();
  EXPECT_LT(std::abs(k), 3.5 * k_err) << k << " +- " << k_err;
  // x = 0.4 up to n = 0.25, 0.2 from n = 0.75, linear between: mean 0.3.
  const auto& E1 = j["moduli_profile"]["E1"];
  ASSERT_EQ(E1.size(), 201u);
  EXPECT_NEAR(E1[0].get<double>(), std::pow(0.4 / 0.3, k), 1e-12);
  EXPECT_NEAR(E1[100].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(E1[200].get<double>(), std::pow(0.2 / 0.3, k), 1e-12);
}

TEST_F(Cli, OrthofitScansGradedFitsOneRowPerAlpha) {
  const fs::path scan = dir_ / "scan";
  const std::string truth = " --theta -60,60 --G-over-E1 0.3 --E2-over-E1 0.6 --nu21 0.3 --tau 20";
  ASSERT_EQ(run(std::string(MAKE_SYNTHETIC_EXE) + " --out " + (scan / "b").string() + " --alpha 0 --seed 4" + truth)
                .exit_code, 0);
  ASSERT_EQ(run(std::string(MAKE_SYNTHETIC_EXE) + " --out " + (scan / "a").string() + " --alpha 10 --seed 3" + truth)
                .exit_code, 0);
  const fs::path table = dir_ / "graded.csv", json_path = dir_ / "graded.json";
  const CommandResult r = run(std::string(ORTHOFIT_EXE) + " --scan " + scan.string() +
                              " --model graded --grading linear --axis-starts 1 --profile --quiet --table " + table.string() +
                              " --json " + json_path.string());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;

  std::ifstream in(table);
  std::string line, header;
  std::vector<std::map<std::string, std::string>> rows;
  std::vector<std::string> columns;
  bool grading_named = false;
  while (std::getline(in, line)) {
    if (line.rfind("# ", 0) == 0) {
      grading_named = grading_named || line == "# grading: linear";
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
    if (columns.empty()) {
      columns = cells;
      continue;
    }
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < columns.size(); ++i) row[columns[i]] = cells.at(i);
    rows.push_back(row);
  }
  EXPECT_TRUE(grading_named);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["alpha_deg"], "0");
  EXPECT_EQ(rows[1]["alpha_deg"], "10");
  for (const char* c : {"surface_ratio", "surface_ratio_err", "homogeneous_chi2_per_dof", "G_over_E1_err", "n_points"})
    EXPECT_NE(std::find(columns.begin(), columns.end(), c), columns.end()) << c;

  std::ifstream jin(json_path);
  const nlohmann::json j = nlohmann::json::parse(jin);
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 2u);
  const std::pair<const char*, double> moduli[] = {{"G_over_E1", 0.3}, {"E2_over_E1", 0.6}, {"nu21", 0.3}, {"tau_deg", 20}};
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& row = rows[i];
    EXPECT_EQ(row.at("model"), "fem-graded");
    EXPECT_EQ(j[i]["alpha_deg"].get<double>(), std::stod(row.at("alpha_deg")));
    EXPECT_EQ(j[i]["chi2_per_dof"].get<double>(), std::stod(row.at("chi2_per_dof")));
    EXPECT_EQ(j[i]["homogeneous"]["chi2_per_dof"].get<double>(), std::stod(row.at("homogeneous_chi2_per_dof")));
    for (const auto& [key, value] : moduli) {
      EXPECT_EQ(j[i][key].get<double>(), std::stod(row.at(key))) << key;
      EXPECT_LT(std::abs(std::stod(row.at(key)) - value), 3.5 * std::stod(row.at(std::string(key) + "_err")))
          << key << " at alpha " << row.at("alpha_deg");
    }
    const double ratio = std::stod(row.at("surface_ratio")), ratio_err = std::stod(row.at("surface_ratio_err"));
    EXPECT_TRUE(ratio == 1 || std::abs(ratio - 1) < 3 * ratio_err) << ratio << " +- " << ratio_err;
    ASSERT_EQ(j[i]["parameter_order"][4], "surface_ratio");
    ASSERT_EQ(j[i]["axis_starts"].size(), 1u);  // the homogeneous axis alone
    EXPECT_EQ(j[i]["axis_starts"][0]["tau_deg"].get<double>(), j[i]["homogeneous"]["tau_deg"].get<double>());
    for (std::size_t b = 0; b < 4; ++b) {
      const std::string column = "corr_surface_ratio_" + j[i]["parameter_order"][b].get<std::string>();
      EXPECT_EQ(j[i]["correlations"][4][b].get<double>(), std::stod(row.at(column))) << column;
      EXPECT_LE(std::abs(std::stod(row.at(column))), 1.0) << column;
    }
    // The profile interval holds the optimum; the table's columns are the JSON's numbers.
    const auto& profile = j[i]["profiles"][0];
    ASSERT_EQ(profile["parameter"], "surface_ratio");
    const double low = std::stod(row.at("surface_ratio_profile_low")), high = std::stod(row.at("surface_ratio_profile_high"));
    EXPECT_EQ(profile["low"].get<double>(), low);
    EXPECT_EQ(profile["high"].get<double>(), high);
    EXPECT_EQ(profile["threshold"].get<double>(), std::stod(row.at("surface_ratio_profile_threshold")));
    EXPECT_LE(low, ratio);
    EXPECT_GE(high, ratio);
    EXPECT_LE(high, 1.0);
    const std::string open = row.at("surface_ratio_profile_open");
    EXPECT_EQ(profile["low_open"].get<bool>(), open == "low" || open == "both") << open;
    EXPECT_EQ(profile["high_open"].get<bool>(), open == "high" || open == "both") << open;
    // No profile point lies below the optimum the table reports (the fit is
    // made again from such a point).
    const double chi2 = j[i]["chi2"].get<double>();
    for (const auto& point : profile["points"]) EXPECT_GE(point["chi2"].get<double>(), chi2 * (1 - 1e-5)) << point;
  }

  const fs::path single = dir_ / "single.json";
  ASSERT_EQ(run(std::string(ORTHOFIT_EXE) + " " + (scan / "a").string() +
                " --model graded --grading linear --axis-starts 1 --quiet --json " + single.string())
                .exit_code, 0);
  std::ifstream sin(single);
  const nlohmann::json one = nlohmann::json::parse(sin);
  // Unprofiled, the same optimum (the profile comes after it), and no profile.
  for (const char* key : {"G_over_E1", "E2_over_E1", "nu21", "tau_deg", "surface_ratio", "chi2_per_dof"})
    EXPECT_EQ(one[key], j[1][key]) << key;
  EXPECT_FALSE(one.contains("profiles"));
  const CommandResult misuse = run(std::string(ORTHOFIT_EXE) + " " + (scan / "a").string() + " --profile --quiet");
  EXPECT_EQ(misuse.exit_code, 2);
  EXPECT_NE(misuse.err.find("--profile, --height-profile and --profile-quantity are for --model graded"), std::string::npos)
      << misuse.err;
}
#endif
