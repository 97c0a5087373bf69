// dem-layer as a user runs it (the executable, in a scratch folder): every
// subcommand on a tiny layer, its outputs read back and checked against their
// own invariants; bad input ends with one line on stderr naming the problem,
// a non-zero exit and no output at all.
#include "dem_core/preparation.hpp"
#include "dem_core/snapshot.hpp"
#include "dem_response/ensemble.hpp"
#include "granular_io/atomic_file.hpp"
#include "granular_io/profile.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#ifndef DEM_LAYER_EXECUTABLE
#error "DEM_LAYER_EXECUTABLE must be defined by the build"
#endif

using namespace granular;
using namespace granular::dem;
namespace fs = std::filesystem;

namespace {

struct Outcome {
  int status = -1;
  std::string out, err;
  std::vector<std::string> err_lines() const {
    std::vector<std::string> lines;
    std::istringstream in(err);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    return lines;
  }
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The first data row of a CSV table with '#' header lines, by column name.
std::map<std::string, std::string> first_row(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::vector<std::string> names, cells;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string>& into = names.empty() ? names : cells;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) into.push_back(c);
    if (!cells.empty()) break;
  }
  std::map<std::string, std::string> row;
  for (std::size_t k = 0; k < names.size() && k < cells.size(); ++k) row[names[k]] = cells[k];
  return row;
}

// Files and folders below dir (relative), to compare before and after a failed run.
std::vector<std::string> listing(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(dir)) names.push_back(fs::relative(e.path(), dir).string());
  std::sort(names.begin(), names.end());
  return names;
}

class DemLayerCli : public ::testing::Test {
protected:
  // One small static layer shared by the tests: RL, 100 grains, alpha 5 deg.
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("test_dem_layer_cli_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    prepare_ = dem_layer("prepare --protocol RL --grains 100 --alpha 5 --seed 3 --out layer.snap --vtu layer.vtu");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static Outcome dem_layer(const std::string& args) {
    const std::string out = dir_ + "/.stdout", err = dir_ + "/.stderr";
    const std::string cmd = "cd '" + dir_ + "' && '" DEM_LAYER_EXECUTABLE "' " + args + " >'" + out + "' 2>'" + err + "'";
    const int raw = std::system(cmd.c_str());
    Outcome r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    fs::remove(out);
    fs::remove(err);
    return r;
  }
  static std::string path(const std::string& name) { return dir_ + "/" + name; }
  // A copy of the shared snapshot with one header line replaced.
  static std::string edited_snapshot(const std::string& name, const std::string& key, const std::string& value) {
    std::istringstream in(slurp(path("layer.snap")));
    std::ofstream out(path(name));
    for (std::string line; std::getline(in, line);)
      out << (line.rfind("# " + key + ":", 0) == 0 ? "# " + key + ": " + value : line) << "\n";
    return name;
  }

  void SetUp() override { ASSERT_EQ(prepare_.status, 0) << prepare_.err; }

  // A failed run: exit code, exactly one stderr line "dem-layer CMD: error: ..."
  // holding every fragment, and the scratch folder as it was.
  void expect_refused(const std::string& args, int status, const std::vector<std::string>& fragments) {
    const auto before = listing(dir_);
    const Outcome r = dem_layer(args);
    EXPECT_EQ(r.status, status) << args << "\n" << r.err;
    const auto lines = r.err_lines();
    ASSERT_EQ(lines.size(), 1u) << args << "\n" << r.err;
    const std::string command = args.substr(0, args.find(' '));
    EXPECT_EQ(lines[0].rfind("dem-layer " + command + ": error: ", 0), 0u) << lines[0];
    for (const auto& f : fragments) EXPECT_NE(lines[0].find(f), std::string::npos) << "'" << f << "' in: " << lines[0];
    EXPECT_EQ(listing(dir_), before) << args << " left output behind";
  }

  static inline std::string dir_;
  static inline Outcome prepare_;
};

// Sum rules (FORMATS.md): integral sigma_nn dt = cos(theta), integral sigma_tn dt = sin(theta), in
// units of F0 / h; bound: the residuals of the two relaxed states of an MD response, <= 2 N
// tolerance (N mobile grains, tolerance 1e-7 F0), and solver precision for the linear method.
void expect_sum_rules(const std::vector<std::string>& files, double bound, double responses) {
  for (const auto& f : files) {
    const Profile p = read_profile(f);
    const double th = p.header.number("theta_deg") * M_PI / 180;
    EXPECT_EQ(p.header.number("n_responses"), responses) << f;
    EXPECT_NEAR(p.integral_nn(), std::cos(th), bound) << f;
    EXPECT_NEAR(p.integral_tn(), std::sin(th), bound) << f;
    EXPECT_NE(p.header.get("command").find("dem-layer "), std::string::npos) << f;
    EXPECT_TRUE(p.header.has("seed")) << f;
  }
}

std::vector<std::string> profile_files(const std::string& dir, const std::vector<double>& theta) {
  std::vector<std::string> files;
  for (double t : theta) files.push_back(dir + "/" + profile_file_name(t));
  return files;
}

TEST_F(DemLayerCli, PrepareWritesAStaticSnapshotWithItsCommandSeedAndThickness) {
  EXPECT_NE(prepare_.out.find("status: static"), std::string::npos) << prepare_.out;
  // The counted progress of the deposition, its last line at 100 of 100 grains.
  EXPECT_NE(prepare_.err.find("prepare: deposition: 100/100 grains"), std::string::npos) << prepare_.err;
  const Packing p = read_snapshot(path("layer.snap"));
  long mobile = 0;
  for (const Grain& g : p.grains) mobile += !g.fixed;
  EXPECT_EQ(mobile, 100);
  EXPECT_EQ(p.meta.get("status"), "static");
  EXPECT_EQ(p.meta.get("seed"), "3");
  EXPECT_EQ(p.meta.get("command").rfind("dem-layer prepare --protocol RL", 0), 0u);
  // The recorded h is the one definition of the thickness, of this very packing.
  EXPECT_EQ(p.meta.number("h_over_d"), layer_thickness(p));
  // The VTU has one cell per grain and per contact.
  const std::string vtu = slurp(path("layer.vtu"));
  EXPECT_NE(vtu.find("NumberOfCells=\"" + std::to_string(p.grains.size() + p.contacts.size()) + "\""),
            std::string::npos);
}

TEST_F(DemLayerCli, RespondMdProfilesSatisfyTheSumRules) {
  // F0 = 0.1 <m> g: at <m> g the grain loaded at t = 0 by theta = 30 leaves its
  // seat in this small layer (a discarded response); the residual bound, an
  // absolute force, is 1 / F0 larger in units of F0.
  const Outcome md = dem_layer("respond layer.snap --theta -40,0,30 --positions 2 --offset 0 --F0 0.1 --out md");
  ASSERT_EQ(md.status, 0) << md.err;
  EXPECT_TRUE(md.err.empty()) << md.err;
  expect_sum_rules(profile_files(path("md"), {-40, 0, 30}), 2 * 100 * 1e-7 / 0.1, 2);
  EXPECT_EQ(read_record(path("md/responses.txt")).responses.size(), 6u);
}

TEST_F(DemLayerCli, RespondLinearProfilesSatisfyTheSumRules) {
  const Outcome lin = dem_layer("respond layer.snap --theta -40,0,30 --positions 2 --offset 0 --method linear --out lin");
  ASSERT_EQ(lin.status, 0) << lin.err;
  expect_sum_rules(profile_files(path("lin"), {-40, 0, 30}), 1e-8, 2);
}

TEST_F(DemLayerCli, VtuWritesOneCellPerGrainAndContact) {
  const Outcome r = dem_layer("vtu layer.snap --out again.vtu");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(slurp(path("again.vtu")), slurp(path("layer.vtu")));
}

TEST_F(DemLayerCli, EnsembleAveragesItsRealizationsWithTheSumRules) {
  const Outcome r = dem_layer("ensemble --protocol RL --grains 60 --alpha 5 --theta -30,30 --positions 2 "
                          "--realizations 2 --seed 7 --out ens");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("realizations: 2 (2 static"), std::string::npos) << r.out;
  expect_sum_rules(profile_files(path("ens"), {-30, 30}), 2 * 60 * 1e-7, 4);
  const Profile p = read_profile(path("ens/") + profile_file_name(30));
  EXPECT_EQ(p.header.number("n_realizations"), 2);
  EXPECT_EQ(p.header.get("seed"), "7");
}

// A linear ensemble is its parts recombined: cos(theta) R_n + sin(theta) R_t is
// each theta profile (to round-off), and the parts obey their sum rules.
TEST_F(DemLayerCli, DecomposeGivesPartsThatRebuildEveryThetaProfile) {
  const Outcome e = dem_layer("ensemble --protocol RL --grains 60 --alpha 5 --theta -30,0,40 --positions 2 "
                              "--realizations 2 --seed 7 --method linear --out lin_ens");
  ASSERT_EQ(e.status, 0) << e.err;
  const Outcome r = dem_layer("decompose lin_ens --out parts");
  ASSERT_EQ(r.status, 0) << r.err;
  const Profile n = read_profile(path("parts/profile_theta+000.csv")), t = read_profile(path("parts/profile_theta+090.csv"));
  EXPECT_EQ(n.header.get("load_part"), "normal");
  EXPECT_EQ(t.header.get("load_part"), "tangential");
  EXPECT_EQ(t.header.get("command"), "dem-layer decompose lin_ens --out parts");
  EXPECT_EQ(t.header.get("seed"), "7");
  EXPECT_NEAR(n.integral_nn(), 1, 1e-8);
  EXPECT_NEAR(n.integral_tn(), 0, 1e-8);
  EXPECT_NEAR(t.integral_nn(), 0, 1e-8);
  EXPECT_NEAR(t.integral_tn(), 1, 1e-8);
  for (double theta : {-30.0, 0.0, 40.0}) {
    const Profile p = read_profile(path("lin_ens/") + profile_file_name(theta));
    ASSERT_EQ(p.size(), n.size());
    const double c = std::cos(theta * M_PI / 180), s = std::sin(theta * M_PI / 180);
    for (std::size_t k = 0; k < p.size(); ++k) {
      EXPECT_NEAR(c * n.sigma_nn[k] + s * t.sigma_nn[k], p.sigma_nn[k], 1e-10) << theta;
      EXPECT_NEAR(c * n.sigma_tn[k] + s * t.sigma_tn[k], p.sigma_tn[k], 1e-10) << theta;
    }
  }
  expect_refused("decompose nowhere --out p2", 1, {"nowhere"});
  expect_refused("decompose lin_ens --theta 0 --out p2", 1, {"two different theta"});
  expect_refused("decompose lin_ens --theta 0,45 --out p2", 1, {"theta = 45"});
}

// The jackknife sets of a 3-packing ensemble: each the ensemble without one
// packing; the set without the last one is, number for number, the ensemble
// of the first two (same seed: the same packings).  (The jackknife identity
// with the standard error holds only for packings of equal h: test_jackknife.)
TEST_F(DemLayerCli, JackknifeSetsLeaveOnePackingOutEach) {
  const std::string ensemble = "ensemble --protocol RL --grains 60 --alpha 5 --theta 0,30 --positions 2 --seed 7 "
                               "--method linear";
  ASSERT_EQ(dem_layer(ensemble + " --realizations 3 --out jk_ens").status, 0);
  ASSERT_EQ(dem_layer(ensemble + " --realizations 2 --out jk_two").status, 0);
  const Outcome r = dem_layer("jackknife jk_ens --out jk");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("3 jackknife sets of 3 static packings, each leaving out one"), std::string::npos) << r.out;
  for (int k = 0; k < 3; ++k) {
    const Profile set = read_profile(path("jk/without_r00000" + std::to_string(k) + "/") + profile_file_name(30));
    EXPECT_EQ(set.header.number("n_realizations"), 2);
    EXPECT_EQ(set.header.number("jackknife_left_out"), k);
    EXPECT_EQ(set.header.number("jackknife_sets"), 3);
    EXPECT_EQ(set.header.get("seed"), "7");
  }
  // Groups: 3 packings in 2 groups, {0, 1} and {2} (group of i: floor(i G / n)); the set without
  // the second is the 2-packing ensemble.  As many groups as packings: delete-one.
  const Outcome grouped = dem_layer("jackknife jk_ens --groups 2 --out jkg");
  ASSERT_EQ(grouped.status, 0) << grouped.err;
  EXPECT_NE(grouped.out.find("2 jackknife sets of 3 static packings, each leaving out a group of 1.5 on average"),
            std::string::npos)
      << grouped.out;
  const Profile without_first = read_profile(path("jkg/without_g000/") + profile_file_name(0));
  EXPECT_EQ(without_first.header.get("jackknife_left_out"), "0 1");
  EXPECT_EQ(without_first.header.number("n_realizations"), 1);
  const Profile without_second = read_profile(path("jkg/without_g001/") + profile_file_name(0));
  EXPECT_EQ(without_second.header.get("jackknife_left_out"), "2");
  EXPECT_EQ(without_second.sigma_nn, read_profile(path("jk_two/") + profile_file_name(0)).sigma_nn);
  ASSERT_EQ(dem_layer("jackknife jk_ens --groups 3 --out jk3").status, 0);
  EXPECT_EQ(read_profile(path("jk3/without_r000001/") + profile_file_name(30)).sigma_nn,
            read_profile(path("jk/without_r000001/") + profile_file_name(30)).sigma_nn);
  expect_refused("jackknife jk_ens --groups -1 --out jk4", 2, {"--groups"});
  for (double theta : {0.0, 30.0}) {
    const Profile set = read_profile(path("jk/without_r000002/") + profile_file_name(theta));
    const Profile two = read_profile(path("jk_two/") + profile_file_name(theta));
    EXPECT_EQ(set.header.get("h_over_d"), two.header.get("h_over_d"));
    EXPECT_EQ(set.t_over_h, two.t_over_h);
    EXPECT_EQ(set.sigma_nn, two.sigma_nn);
    EXPECT_EQ(set.sigma_tn_err, two.sigma_tn_err);
  }
  expect_refused("jackknife nowhere --out jk2", 1, {"nowhere"});
}

// Below the angle of repose every layer comes to rest, far above it none does: the static
// fractions are 1 and 0, and alpha_c, where the interpolated fraction is 1/2, is their midpoint.
TEST_F(DemLayerCli, CriticalScanFindsStaticAndFlowingAngles) {
  const Outcome r = dem_layer("critical --protocol RL --grains 60 --alpha 5:45:40 --realizations 2 --budget 30000 "
                          "--seed 2 --out scan.csv");
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(path("scan.csv"));
  std::vector<std::string> rows;
  std::string alpha_c;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("# alpha_c_deg: ", 0) == 0) alpha_c = line.substr(15);
    if (!line.empty() && line[0] != '#') rows.push_back(line);
  }
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0], "alpha_deg,realizations,static,fraction_static");
  EXPECT_EQ(rows[1], "5,2,2,1");
  EXPECT_EQ(rows[2], "45,2,0,0");
  EXPECT_EQ(alpha_c, "25");
}

// micro reports the same h as the snapshot and the profiles (layer_thickness()).
TEST_F(DemLayerCli, MicroReportsTheThicknessOfTheProfiles) {
  const Outcome r = dem_layer("micro layer.snap --exclude-base 1 --exclude-surface 1 --out micro --no-plot");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto row = first_row(path("micro/micro_snapshots.csv"));
  const Packing p = read_snapshot(path("layer.snap"));
  ASSERT_TRUE(row.count("h_over_d"));
  EXPECT_EQ(std::stod(row.at("h_over_d")), p.meta.number("h_over_d"));
}

// respond --method linear and modes --response apply the load to the same grain: one rule,
// choose_load_grain(), at every target.
TEST_F(DemLayerCli, ModesAndLinearRespondLoadTheSameGrain) {
  const Packing p = read_snapshot(path("layer.snap"));
  const int positions = 6;
  const Outcome r = dem_layer("respond layer.snap --theta 30 --method linear --positions 6 --offset 0 --out targets");
  ASSERT_EQ(r.status, 0) << r.err;
  const RealizationRecord rec = read_record(path("targets/responses.txt"));
  ASSERT_EQ(rec.positions, positions);  // width / h allows 6
  ASSERT_EQ(rec.missing_positions, 0);
  ASSERT_EQ(rec.responses.size(), std::size_t(positions));
  for (int k = 0; k < positions; ++k) {
    const std::string at = format_double(k * p.width / positions), out = "modes" + std::to_string(k);
    const Outcome m = dem_layer("modes layer.snap --response 30 --response-modes 10 --at " + at + " --out " + out +
                            " --no-plot");
    ASSERT_EQ(m.status, 0) << m.err;
    const auto row = first_row(path(out + "/modes_summary.csv"));
    EXPECT_EQ(std::stol(row.at("loaded_grain_id")), rec.responses[k].load_id) << "target t = " << at;
  }
}

TEST_F(DemLayerCli, QuietRunsPrintNothingOnStderr) {
  const Outcome r = dem_layer("prepare --protocol RL --grains 60 --alpha 5 --seed 4 --quiet --out quiet.snap");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
}

TEST_F(DemLayerCli, BadNumbersAreRefusedWithoutOutput) {
  expect_refused("prepare --grains -5 --out p.snap", 2, {"--grains"});
  expect_refused("ensemble --grains 60 --realizations -1 --out e", 2, {"--realizations"});
  expect_refused("ensemble --grains 60 --positions 0 --out e", 2, {"--positions"});
  expect_refused("respond layer.snap --positions 0 --out r", 2, {"--positions"});
  expect_refused("critical --grains 60 --alpha 5 --realizations 0 --out c.csv", 2, {"--realizations"});
  expect_refused("respond layer.snap --theta 0,90 --out r", 2, {"--theta 90"});
  expect_refused("respond layer.snap --theta -95 --out r", 2, {"--theta -95"});
  expect_refused("ensemble --grains 60 --theta 90 --out e", 2, {"--theta 90"});
  expect_refused("prepare --alpha 90 --out p.snap", 2, {"--alpha"});
  expect_refused("critical --grains 60 --alpha 85:95:10 --out c.csv", 2, {"--alpha 95"});
  expect_refused("modes layer.snap --response 90 --out m", 2, {"--response"});
  expect_refused("respond layer.snap --theta abc --out r", 2, {"--theta"});
  expect_refused("respond layer.snap --load-depth -1 --out r", 2, {"--load-depth"});
}

// The size law and the base as given on the command line: recorded in the
// header, mobile diameters in [d-min, d-max], base grains (size 0.5 of the
// law) spaced by the mean of neighbouring diameters plus the gap, across the
// period too.
TEST_F(DemLayerCli, PrepareBuildsTheBaseAndSizeLawItIsGiven) {
  const Outcome r = dem_layer("prepare --protocol RL --grains 60 --alpha 5 --seed 4 --d-min 0.9 --d-max 1.1 "
                              "--base-gap 0.3 --base-size 0.5 --quiet --out base.snap");
  ASSERT_EQ(r.status, 0) << r.err;
  const Packing p = read_snapshot(path("base.snap"));
  EXPECT_EQ(p.meta.number("d_min"), 0.9);
  EXPECT_EQ(p.meta.number("d_max"), 1.1);
  EXPECT_EQ(p.meta.number("base_gap"), 0.3);
  EXPECT_EQ(p.meta.number("base_size"), 0.5);
  std::vector<Grain> base;
  for (const Grain& g : p.grains) {
    if (g.fixed) base.push_back(g);
    else EXPECT_TRUE(2 * g.radius >= 0.9 && 2 * g.radius <= 1.1) << g.id << " " << 2 * g.radius;
  }
  ASSERT_GT(base.size(), 3u);
  std::sort(base.begin(), base.end(), [](const Grain& a, const Grain& b) { return a.x < b.x; });
  for (std::size_t k = 0; k < base.size(); ++k) {
    const Grain& g = base[k];
    const Grain& next = base[(k + 1) % base.size()];
    const double spacing = k + 1 < base.size() ? next.x - g.x : next.x + p.width - g.x;
    EXPECT_NEAR(spacing, g.radius + next.radius + 0.3, 1e-12) << k;
    EXPECT_NEAR(2 * g.radius, 0.5, 0.05 + 0.01) << k;  // 0.5 [0.9, 1.1], rescaled by < 2 %
  }
  fs::remove(path("base.snap"));
}

TEST_F(DemLayerCli, BadSizeLawAndBaseAreRefusedWithoutOutput) {
  expect_refused("prepare --grains 60 --d-min 0 --out p.snap", 2, {"--d-min", "> 0"});
  expect_refused("prepare --grains 60 --d-min 1.1 --d-max 1.0 --out p.snap", 2, {"--d-max", "--d-min"});
  expect_refused("prepare --grains 60 --base-gap 0.8 --out p.snap", 2, {"--base-gap", "--d-min"});
  expect_refused("critical --grains 60 --alpha 5 --base-gap -0.1 --out c.csv", 2, {"--base-gap", ">= 0"});
  expect_refused("ensemble --grains 60 --base-size 0 --out e", 2, {"--base-size", "> 0"});
}

TEST_F(DemLayerCli, UnusableSnapshotsAreRefusedWithoutOutput) {
  expect_refused("respond missing.snap --out r", 1, {"missing.snap", "No such file"});
  // Truncated inside the grain rows.
  const std::string text = slurp(path("layer.snap"));
  std::ofstream(path("cut.snap")) << text.substr(0, text.find("\ncontacts") / 2);
  for (const char* cmd : {"respond", "modes", "micro", "vtu"}) {
    const std::string out = std::string(cmd) == "vtu" ? "o.vtu" : "o";
    expect_refused(std::string(cmd) + " cut.snap --out " + out, 1, {"cut.snap", "line ", "grain row"});
  }
  // A header value that is not a number: the file, its line and the field.
  edited_snapshot("seed.snap", "seed", "abc");
  const Packing good = read_snapshot(path("layer.snap"));
  std::istringstream lines(text);
  int seed_line = 0;
  for (std::string l; std::getline(lines, l) && l.rfind("# seed:", 0) != 0;) ++seed_line;
  for (const char* cmd : {"respond", "modes"})
    expect_refused(std::string(cmd) + " seed.snap --out o", 1,
                   {"seed.snap", "line " + std::to_string(seed_line + 1), "'seed'", "abc"});
  // A layer that did not come to rest.
  edited_snapshot("flowing.snap", "status", "flowing");
  for (const char* cmd : {"respond", "modes", "micro"})
    expect_refused(std::string(cmd) + " flowing.snap --out o", 1, {"flowing.snap", "not a static layer"});
  // Declared static but tilted past the angle of repose: the responses' reference relaxation
  // does not come to rest, and nothing is written.
  edited_snapshot("tilted.snap", "alpha_deg", "40");
  expect_refused("respond tilted.snap --theta 0 --positions 1 --out o", 1, {"tilted.snap", "no response"});
}

TEST_F(DemLayerCli, UnwritableOutputsAreRefusedBeforeAnyWork) {
  std::ofstream(path("blocker")) << "a file, not a folder\n";
  expect_refused("prepare --grains 60 --out blocker/p.snap", 2, {"--out", "blocker"});
  expect_refused("prepare --grains 60 --out p.snap --vtu blocker/p.vtu", 2, {"--vtu", "blocker"});
  expect_refused("respond layer.snap --out blocker/r", 2, {"--out", "blocker", "not a folder"});
  expect_refused("ensemble --grains 60 --out blocker/e", 2, {"--out", "blocker"});
  expect_refused("critical --grains 60 --alpha 5 --out blocker/c.csv", 2, {"--out", "blocker"});
  expect_refused("vtu layer.snap --out blocker/v.vtu", 2, {"--out", "blocker"});
  expect_refused("micro layer.snap --out blocker/m", 2, {"--out", "blocker"});
  expect_refused("modes layer.snap --out blocker/m", 2, {"--out", "blocker"});
  expect_refused("decompose . --out blocker/d", 2, {"--out", "blocker"});
  expect_refused("respond layer.snap --out blocker", 2, {"--out", "blocker", "not a folder"});
  fs::remove(path("blocker"));
}

TEST_F(DemLayerCli, UnknownCommandIsAUsageError) {
  const Outcome r = dem_layer("prepair");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err, "dem-layer: error: unknown command 'prepair' (see --help)\n");
}

}  // namespace
