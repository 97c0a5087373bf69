// Inputs of a fit: folder expansion, consistency checks with one clear line,
// weights, and the sum rules that flag a broken profile.
#include "fit_test_support.hpp"

#include "granular_io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

using namespace granular;
namespace fs = std::filesystem;

namespace {

class ProfileSetFiles : public test::FolderTest {
protected:
  void SetUp() override {
    FolderTest::SetUp();
    const ProfileSet set = test::synthetic_set({0.3, 0.6, 0.3, 20}, 3, 0.15, {-30, 0, 30});
    profiles_ = set.profiles();
  }
  std::string write(const Profile& p, const std::string& name) {
    const std::string path = (dir_ / name).string();
    write_profile(path, p);
    return path;
  }
  std::string write_text(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  // The one-line message of the exception that loading these paths throws.
  static std::string failure(const std::vector<std::string>& paths) {
    try {
      ProfileSet::load(paths);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  }
  std::vector<Profile> profiles_;
};

}  // namespace

TEST_F(ProfileSetFiles, FolderMeansEveryThetaProfile) {
  for (const auto& p : profiles_) write(p, profile_file_name(p.header.number("theta_deg")));
  write_text("notes.txt", "not a profile\n");
  const ProfileSet set = ProfileSet::load({dir_.string()});
  ASSERT_EQ(set.size(), 3u);
  // Sorted by name: '+' sorts before '-'.
  EXPECT_DOUBLE_EQ(set.theta_deg(0), 0);
  EXPECT_DOUBLE_EQ(set.theta_deg(1), 30);
  EXPECT_DOUBLE_EQ(set.theta_deg(2), -30);
  EXPECT_TRUE(set.weighted());
  EXPECT_EQ(set.n_points(), 3 * 2 * profiles_[0].size());
  EXPECT_DOUBLE_EQ(set.alpha_deg(), 10);
  EXPECT_EQ(set.preparation(), "GG");
}

TEST_F(ProfileSetFiles, MixedAlphaIsRefused) {
  Profile other = profiles_[1];
  other.header.set("alpha_deg", 12.0);
  const std::string msg = failure({write(profiles_[0], "a.csv"), write(other, "b.csv")});
  EXPECT_NE(msg.find("alpha_deg = 12 differs"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos);
}

TEST_F(ProfileSetFiles, MixedPreparationIsRefused) {
  Profile other = profiles_[1];
  other.header.set("preparation", "RL");
  const std::string msg = failure({write(profiles_[0], "a.csv"), write(other, "b.csv")});
  EXPECT_NE(msg.find("preparation 'RL' differs"), std::string::npos) << msg;
}

TEST_F(ProfileSetFiles, BadFilesAreRefusedWithOneLine) {
  const std::string head = "# kind: stress-response-profile\n# alpha_deg: 10\n# theta_deg: 0\n# width_over_h: 2\n";
  const std::pair<std::string, std::string> cases[] = {
      {head + "t_over_h,sigma_nn\n-1,0\n0,1\n", "missing column 'sigma_tn'"},
      {head + "t_over_h,sigma_nn,sigma_tn\n-1,0,0\n0,nan,0\n", "non-finite value"},
      {"hello, world\n1,2\n", "missing column"},
      {"# kind: packing\nx,y\n", "not stress-response-profile"},
      {"# alpha_deg: 10\n# theta_deg: 95\n# width_over_h: 2\nt_over_h,sigma_nn,sigma_tn\n-1,0,0\n0,1,0\n",
       "outside (-90, 90)"},
      {"# alpha_deg: 10\n# width_over_h: 2\nt_over_h,sigma_nn,sigma_tn\n-1,0,0\n0,1,0\n", "'theta_deg' is missing"},
      {"# alpha_deg: 10\n# theta_deg: 0\n# width_over_h: 2\nt_over_h,sigma_nn,sigma_tn\n-1,0,0\n0,1,0\n1.5,1,0\n",
       "t_over_h = 1.5 (data row 3) lies outside the period [-1, 1]"},
      {head + "# cg_kernel: box\nt_over_h,sigma_nn,sigma_tn\n-1,0,0\n0,1,0\n", "unknown coarse-graining kernel"},
  };
  int i = 0;
  for (const auto& [text, expected] : cases) {
    const std::string path = write_text("bad" + std::to_string(i++) + ".csv", text);
    const std::string msg = failure({path});
    EXPECT_NE(msg.find(expected), std::string::npos) << "got: " << msg;
    EXPECT_NE(msg.find(path), std::string::npos) << "message must name the file: " << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos);
  }
  EXPECT_NE(failure({(dir_ / "nothing.csv").string()}).find("no such file"), std::string::npos);
  EXPECT_NE(failure({dir_.string()}).find("holds no profile_theta"), std::string::npos);
}

TEST_F(ProfileSetFiles, FilesWithoutErrorsGiveUniformWeights) {
  Profile plain = profiles_[0];
  plain.has_errors = false;
  const ProfileSet set({plain, profiles_[1]}, {"plain", "errors"});
  EXPECT_FALSE(set.weighted());
  EXPECT_DOUBLE_EQ(set.sigma_nn(1, 0), 1.0);
  const ProfileSet weighted({profiles_[1]}, {"errors"});
  EXPECT_DOUBLE_EQ(weighted.sigma_nn(0, 5), profiles_[1].sigma_nn_err[5]);
}

TEST_F(ProfileSetFiles, SumRulesPassForDataAndFlagBrokenProfiles) {
  // The synthetic data obey the sum rules exactly (zero-sum noise, normalised
  // kernel), up to the series truncation of the model.
  for (const auto& c : ProfileSet(profiles_, {"a", "b", "c"}).check_sum_rules()) {
    EXPECT_TRUE(c.ok);
    EXPECT_NEAR(c.integral_nn, std::cos(c.theta_deg * M_PI / 180), 1e-6);
    EXPECT_NEAR(c.integral_tn, std::sin(c.theta_deg * M_PI / 180), 1e-6);
  }
  Profile lost = profiles_[2];  // a DEM run that missed 5 % of the force on the base
  for (double& s : lost.sigma_nn) s *= 0.95;
  Profile sign = profiles_[2];  // sigma_tn with the wrong sign convention
  for (double& s : sign.sigma_tn) s = -s;
  const auto checks = ProfileSet({profiles_[0], lost, sign}, {"ok", "lost", "sign"}).check_sum_rules();
  EXPECT_TRUE(checks[0].ok);
  EXPECT_FALSE(checks[1].ok);
  EXPECT_FALSE(checks[2].ok);
  EXPECT_NEAR(checks[2].integral_tn, -0.5, 1e-6);  // -sin 30 deg
}
