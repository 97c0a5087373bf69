// The dem-layer micro and modes subcommands end to end on a small synthetic
// snapshot: outputs written, numbers consistent, bad input refused with a
// non-zero exit and no output file.
#include "dem_app/commands.hpp"
#include "dem_core/snapshot.hpp"
#include "dem_analysis/micro_sample.hpp"
#include "dem_analysis/synthetic_packing.hpp"
#include "dem_app/options.hpp"

#include "granular_io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace granular::dem {
namespace {

class AnalysisCommands : public ::testing::Test {
protected:
  void SetUp() override {
    char pattern[] = "/tmp/test_analysis_commands_XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    dir_ = pattern;
    LatticePackingOptions o;
    o.columns = 12;
    o.rows = 10;
    Packing p = triangular_lattice_packing(o);
    p.alpha_deg = 5;
    p.meta.set("protocol", "GG");
    write_snapshot(snapshot(), p);
  }
  void TearDown() override { std::system(("rm -rf '" + dir_ + "'").c_str()); }
  std::string snapshot() const { return dir_ + "/layer.snap"; }
  int run(int (*command)(int, const char* const*), std::vector<std::string> args) {
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    return command(static_cast<int>(argv.size()), argv.data());
  }
  static std::string read(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::string dir_;
};

TEST_F(AnalysisCommands, MicroWritesItsTables) {
  const std::string out = dir_ + "/micro";
  ASSERT_EQ(run(run_micro_command, {"micro", snapshot(), snapshot(), "--out", out, "--no-plot"}), 0);
  for (const char* f : {"micro_snapshots.csv", "micro_summary.csv", "micro_profiles.csv", "micro_angles.csv",
                        "micro_mobilisation.csv"})
    EXPECT_TRUE(file_exists(out + "/" + f)) << f;
  const std::string summary = read(out + "/micro_summary.csv");
  EXPECT_NE(summary.find("# command: dem-layer micro"), std::string::npos);
  EXPECT_NE(summary.find("\nGG,5,2,"), std::string::npos);  // one group of two snapshots
}

// A table without its command line (the inputs' names differ).
std::string without_command(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line))
    if (line.rfind("# command:", 0) != 0) out += line + "\n";
  return out;
}

// Micro samples (what ensemble --save-micro keeps instead of snapshots) give
// the tables of the snapshots they were made from, number for number; samples
// made with other options are refused, not mixed.
TEST_F(AnalysisCommands, MicroFromSamplesEqualsMicroFromSnapshots) {
  const MicroSample made = micro_sample_of(read_snapshot(snapshot()), snapshot(), MicroOptions{});
  const std::string sample = dir_ + "/layer.micro";
  write_micro_sample(sample, made);
  const MicroSample back = read_micro_sample(sample);
  EXPECT_TRUE(is_micro_sample(sample));
  EXPECT_FALSE(is_micro_sample(snapshot()));
  EXPECT_EQ(back.micro.phi, made.micro.phi);
  EXPECT_EQ(back.micro.fabric.lobes_deg, made.micro.fabric.lobes_deg);
  EXPECT_EQ(back.micro.angle_density, made.micro.angle_density);
  ASSERT_EQ(back.micro.profile.size(), made.micro.profile.size());
  EXPECT_EQ(back.micro.profile[5].contacts, made.micro.profile[5].contacts);
  EXPECT_EQ(back.micro.profile[5].c2, made.micro.profile[5].c2);
  EXPECT_EQ(back.micro.profile[5].mobilisation, made.micro.profile[5].mobilisation);
  EXPECT_EQ(back.micro.profile[5].above_09, made.micro.profile[5].above_09);
  // Samples of older programs still read, with what they did not keep
  // unknown: before the contacts by height (5 values a row) and before the
  // fraction beyond 0.9 (9 values).
  for (const int kept : {5, 9}) {
    std::ifstream in(sample);
    std::string text, line;
    while (std::getline(in, line)) {
      if (line.rfind("profile_row ", 0) == 0) {
        std::istringstream words(line);
        std::string word;
        line.clear();
        for (int k = 0; k <= kept && words >> word; ++k) line += (k ? " " : "") + word;
      }
      text += line + "\n";
    }
    const std::string old_sample = dir_ + "/old.micro";
    std::ofstream(old_sample) << text;
    const MicroSample old = read_micro_sample(old_sample);
    ASSERT_EQ(old.micro.profile.size(), made.micro.profile.size());
    EXPECT_EQ(old.micro.profile[5].phi, made.micro.profile[5].phi);
    EXPECT_EQ(std::isnan(old.micro.profile[5].c2), kept == 5) << kept;
    EXPECT_TRUE(std::isnan(old.micro.profile[5].above_09)) << kept;
  }
  ASSERT_EQ(run(run_micro_command, {"micro", snapshot(), snapshot(), "--out", dir_ + "/from_snap", "--no-plot"}), 0);
  ASSERT_EQ(run(run_micro_command, {"micro", sample, sample, "--out", dir_ + "/from_sample", "--no-plot"}), 0);
  for (const char* f : {"micro_summary.csv", "micro_profiles.csv", "micro_angles.csv", "micro_mobilisation.csv"}) {
    const std::string a = without_command(read(dir_ + "/from_snap/" + f)), b = without_command(read(dir_ + "/from_sample/" + f));
    EXPECT_GT(a.size(), 200u) << f;
    EXPECT_EQ(a, b) << f;
  }
  const std::string refused = dir_ + "/refused";
  EXPECT_NE(run(run_micro_command, {"micro", sample, "--exclude-base", "2", "--out", refused, "--no-plot"}), 0);
  EXPECT_FALSE(file_exists(refused + "/micro_summary.csv"));
  // The same options in one string, as ensemble --micro-options takes them.
  EXPECT_EQ(parse_micro_options("--exclude-base 2  --angle-bins 72").exclude_base, 2);
  EXPECT_EQ(parse_micro_options("").angle_bins, MicroOptions{}.angle_bins);
  for (const char* bad : {"--exclude-base -1", "--angle-bins", "--no-such 1", "--angle-bins 2"}) {
    try {
      parse_micro_options(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const UsageError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("--micro-options: ", 0), 0u) << e.what();
    }
  }
}

TEST_F(AnalysisCommands, ModesWritesSpectrumAndResponseShare) {
  const std::string out = dir_ + "/modes";
  ASSERT_EQ(run(run_modes_command, {"modes", snapshot(), "--response", "30", "--response-modes", "10", "--out", out,
                                    "--no-plot"}),
            0);
  const std::string modes = read(out + "/modes.csv");
  EXPECT_NE(modes.find("# n_modes: 360"), std::string::npos);  // 120 mobile grains
  EXPECT_NE(modes.find("mode,omega,lambda,Q,c,c2_cumulative"), std::string::npos);
  EXPECT_TRUE(file_exists(out + "/dos.csv"));
  EXPECT_TRUE(file_exists(out + "/modes_summary.csv"));
}

TEST_F(AnalysisCommands, ModesScanResumesFinishedSnapshots) {
  std::system(("cp '" + snapshot() + "' '" + dir_ + "/second.snap'").c_str());
  const std::string out = dir_ + "/scan";
  const std::vector<std::string> args{"modes", snapshot(), dir_ + "/second.snap", "--out", out, "--no-plot"};
  ASSERT_EQ(run(run_modes_command, args), 0);
  const std::string summary = read(out + "/modes_summary.csv");
  std::remove((out + "/layer/modes.csv").c_str());
  std::remove((out + "/second/summary.csv").c_str());  // as if interrupted during the second
  ASSERT_EQ(run(run_modes_command, args), 0);
  EXPECT_FALSE(file_exists(out + "/layer/modes.csv"));  // the first was kept, not recomputed
  EXPECT_TRUE(file_exists(out + "/second/summary.csv"));
  std::string again = read(out + "/modes_summary.csv");
  // Same table except the timings of the recomputed snapshot.
  EXPECT_EQ(summary.substr(0, summary.find("second.snap")), again.substr(0, again.find("second.snap")));
}

TEST_F(AnalysisCommands, BadInputFailsWithoutOutput) {
  const std::string out = dir_ + "/bad";
  EXPECT_NE(run(run_micro_command, {"micro", dir_ + "/missing.snap", "--out", out, "--no-plot"}), 0);
  EXPECT_FALSE(file_exists(out + "/micro_summary.csv"));
  EXPECT_EQ(run(run_modes_command, {"modes", snapshot(), "--response", "95", "--out", out}), 2);  // |theta| >= 90
  EXPECT_EQ(run(run_modes_command, {"modes", snapshot()}), 2);                                      // no --out
  EXPECT_EQ(run(run_micro_command, {"micro", "--help"}), 0);
  std::ofstream(dir_ + "/garbage.snap") << "not a snapshot\n";
  EXPECT_EQ(run(run_modes_command, {"modes", dir_ + "/garbage.snap", "--out", out}), 1);
  EXPECT_FALSE(file_exists(out + "/modes.csv"));
  // A layer that did not come to rest has no harmonic analysis.
  Packing flowing = read_snapshot(snapshot());
  flowing.meta.set("status", "flowing");
  write_snapshot(dir_ + "/flowing.snap", flowing);
  EXPECT_EQ(run(run_micro_command, {"micro", dir_ + "/flowing.snap", "--out", out, "--no-plot"}), 1);
  EXPECT_EQ(run(run_modes_command, {"modes", dir_ + "/flowing.snap", "--out", out, "--no-plot"}), 1);
  EXPECT_FALSE(file_exists(out + "/micro_summary.csv"));
}

}  // namespace
}  // namespace granular::dem

namespace granular::dem {
namespace {

TEST_F(AnalysisCommands, FieldsWritesItsTablesAndRefusesBadInput) {
  const std::string out = dir_ + "/fields";
  ASSERT_EQ(run(run_fields_command, {"fields", snapshot(), "--theta", "0,30", "--w", "2", "--w-n", "2", "--modes", "3",
                                     "--out", out}),
            0);
  for (const char* f : {"fields_theta+000.csv", "fields_theta+000.vtu", "fields_theta+030.csv", "modes.csv",
                        "mode_fields.csv", "modes.vtu"})
    EXPECT_TRUE(file_exists(out + "/" + f)) << f;
  const std::string table = read(out + "/fields_theta+030.csv");
  EXPECT_EQ(table.rfind("# kind: coarse-grained-fields", 0), 0u);
  EXPECT_NE(table.find("# command: dem-layer fields"), std::string::npos);
  EXPECT_NE(table.find("t_over_h,n_over_h,u_t,u_n,sigma_tt,sigma_nn,sigma_tn,density"), std::string::npos);
  EXPECT_NE(table.find("# prestress: false"), std::string::npos);
  // With the geometric stiffness: said in the header, and the response
  // differs (the lattice's contacts overlap and carry forces, so the
  // geometric terms -(fn/r) t t^T do not vanish; the flag is wired through).
  ASSERT_EQ(run(run_fields_command, {"fields", snapshot(), "--theta", "0,30", "--w", "2", "--w-n", "2", "--prestress",
                                     "--out", out + "_prestress"}),
            0);
  const std::string with = read(out + "_prestress/fields_theta+030.csv");
  EXPECT_NE(with.find("# prestress: true"), std::string::npos);
  const auto rows = [](const std::string& t) { return t.substr(t.find("t_over_h,n_over_h")); };
  EXPECT_NE(rows(with), rows(table));
  // Bad input: non-zero exit, no output folder.
  const std::string bad = dir_ + "/bad";
  EXPECT_EQ(run(run_fields_command, {"fields", snapshot(), "--theta", "90", "--out", bad}), 2);
  EXPECT_NE(run(run_fields_command, {"fields", snapshot(), "--w", "6", "--out", bad}), 0);  // wider than width / 4
  EXPECT_NE(run(run_fields_command, {"fields", dir_ + "/missing.snap", "--out", bad}), 0);
  EXPECT_FALSE(file_exists(bad));
}

}  // namespace
}  // namespace granular::dem
