// layer-response as a user runs it: good runs write a fem/io/FORMATS.md profile that
// satisfies the sum rules; bad values exit non-zero with one line on stderr
// and leave no output file.
#include "granular_io/profile.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>

using namespace granular;

namespace {

constexpr double pi = 3.14159265358979323846;

struct Outcome {
  int status;
  std::string err;
};

Outcome run(const std::string& args) {
  const std::string err_path = ::testing::TempDir() + "layer_response_stderr.txt";
  const std::string cmd = std::string(LAYER_RESPONSE) + " " + args + " > /dev/null 2> " + err_path;
  const int raw = std::system(cmd.c_str());
  std::ifstream in(err_path);
  std::stringstream text;
  text << in.rdbuf();
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, text.str()};
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

}  // namespace

TEST(LayerResponse, HelpExitsZero) { EXPECT_EQ(run("--help").status, 0); }

TEST(LayerResponse, SpectralProfileHasTheFormatAndSumRules) {
  const std::string out = ::testing::TempDir() + "lr_spectral.csv";
  std::remove(out.c_str());
  const Outcome r = run("--G-over-E1 0.3 --E2-over-E1 0.6 --nu21 0.3 --tau 20 --theta 30 --model spectral --output " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const Profile p = read_profile(out);
  EXPECT_EQ(p.header.get("source"), "spectral");
  EXPECT_EQ(p.header.get("cg_kernel"), "none");
  EXPECT_EQ(p.header.number("theta_deg"), 30);
  EXPECT_EQ(p.header.number("width_over_h"), 7);
  EXPECT_EQ(p.header.number("tau_deg"), 20);
  EXPECT_NE(p.header.get("command").find("--theta 30"), std::string::npos);
  EXPECT_EQ(p.size(), 281u);
  EXPECT_NEAR(p.spacing() * 281, 7.0, 1e-12);  // covers the period
  EXPECT_NEAR(p.integral_nn(), std::cos(30 * pi / 180), 1e-4);
  EXPECT_NEAR(p.integral_tn(), std::sin(30 * pi / 180), 1e-4);
  std::remove(out.c_str());
}

TEST(LayerResponse, FemProfileAndFieldAreWritten) {
  const std::string out = ::testing::TempDir() + "lr_fem.csv", vtu = ::testing::TempDir() + "lr_fem.vtu";
  std::remove(out.c_str());
  std::remove(vtu.c_str());
  const Outcome r = run("--theta -20 --tau 10 --E2-over-E1 0.7 --G-over-E1 0.35 --points 141 --quiet --vtu " + vtu +
                    " --output " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const Profile p = read_profile(out);
  EXPECT_EQ(p.header.get("source"), "fem");
  EXPECT_GT(p.header.number("fe_dofs"), 1000);
  EXPECT_NEAR(p.integral_nn(), std::cos(20 * pi / 180), 1e-4);
  EXPECT_NEAR(p.integral_tn(), -std::sin(20 * pi / 180), 1e-4);
  EXPECT_TRUE(exists(vtu));
  std::remove(out.c_str());
  std::remove(vtu.c_str());
}

// A layer graded in depth (a soft surface sheet above n = 0.9, integrated
// exactly at its interface): the profile is written with its grading and obeys
// the sum rules (equilibrium holds whatever the moduli).
TEST(LayerResponse, GradedFemProfile) {
  const std::string out = ::testing::TempDir() + "lr_graded.csv";
  std::remove(out.c_str());
  const Outcome r = run("--theta 40 --points 141 --quiet --grading 'if(n>0.9, 0.3, 1); if(n>0.9, 0.18, 0.6); "
                        "if(n>0.9, 0.09, 0.3); 0.3; 20' --interfaces 0.9 --output " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const Profile p = read_profile(out);
  EXPECT_NE(p.header.get("grading").find("interface n=0.9"), std::string::npos);
  EXPECT_FALSE(p.header.has("G_over_E1"));
  EXPECT_NEAR(p.integral_nn(), std::cos(40 * pi / 180), 1e-4);
  EXPECT_NEAR(p.integral_tn(), std::sin(40 * pi / 180), 1e-4);
  std::remove(out.c_str());
}

TEST(LayerResponse, BadInputExitsNonZeroWithOneLineAndNoFile) {
  const std::string out = ::testing::TempDir() + "lr_bad.csv";
  for (const std::string args :
       {"--G-over-E1 -0.1", "--E2-over-E1 0", "--nu21 0.9 --E2-over-E1 0.5", "--nu21 nan", "--theta 90",
        "--theta -95", "--width 0", "--load-width 8", "--points 1", "--degree 0", "--model foo",
        "--depth 1", "--model halfspace --depth -1", "--E2-over-E1 abc", "--no-such-flag 1", "--solver gmres",
        "--model spectral --vtu x.vtu", "--grading '1;0.6;0.3'", "--grading '1;0.6;0.3*;0.2;0'",
        "--grading '1;0.6;0.3;0.2;0' --tau 3", "--grading '1;0.6;0.3;0.2;0' --model spectral", "--interfaces 0.5",
        "--grading '1;0.5-n;0.3;0.2;0'", "--grading '1;0.6;0.3;0.2;0' --interfaces 1.5"}) {
    std::remove(out.c_str());
    const Outcome r = run(args + " --output " + out);
    EXPECT_NE(r.status, 0) << args;
    EXPECT_FALSE(exists(out)) << args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << args << ": " << r.err;
  }
}
