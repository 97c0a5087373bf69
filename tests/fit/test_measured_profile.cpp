// dem-layer micro's profiles by height, read for the graded family that
// follows one: the rows of one preparation, alpha and quantity, each bin at
// its centre over the layer's thickness.
#include "fit_core/measured_profile.hpp"
#include "fit_test_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace granular;

namespace {

class MicroProfileFile : public test::FolderTest {
protected:
  void SetUp() override {
    FolderTest::SetUp();
    // As dem-layer micro writes it: two angles, two quantities, bins of 3 d;
    // the second angle's mobilisation from samples that kept none (NaN).
    std::ofstream(path()) << "# kind: micro-profiles\n# profile_bin_over_d: 3\n"
                             "preparation,alpha_deg,y_lo_over_d,y_hi_over_d,quantity,mean,err\n"
                             "GG,0,0,3,phi,0.82,0.001\nGG,0,3,6,phi,0.83,0.001\n"
                             "GG,0,0,3,mobilisation,0.30,0.01\nGG,0,3,6,mobilisation,0.25,0.01\nGG,0,6,9,mobilisation,0.20,0.01\n"
                             "GG,8,0,3,mobilisation,nan,nan\nGG,8,3,6,mobilisation,nan,nan\n"
                             "GG,0,0,3,fabric_c2,-0.03,0.01\nGG,0,3,6,fabric_c2,-0.02,0.01\n"
                             "GG,0,0,3,fabric_s2,-0.11,0.01\nGG,0,3,6,fabric_s2,-0.12,0.01\n"
                             "RL,0,0,3,mobilisation,0.4,0.01\n";
  }
  std::string path() const { return (dir_ / "micro_profiles.csv").string(); }
};

}  // namespace

TEST_F(MicroProfileFile, PicksTheRowsOfOnePreparationAlphaAndQuantityAtTheBinCentres) {
  const auto x = read_micro_height_profile(path(), {"GG", 0, 9.0}, "mobilisation");
  ASSERT_EQ(x->heights().size(), 3u);
  EXPECT_DOUBLE_EQ(x->heights()[0], 1.5 / 9);
  EXPECT_DOUBLE_EQ(x->heights()[2], 7.5 / 9);
  EXPECT_EQ(x->values(), (std::vector<double>{0.30, 0.25, 0.20}));
  EXPECT_NE(x->name().find("mobilisation of GG at alpha 0 deg"), std::string::npos) << x->name();
  EXPECT_EQ(read_micro_height_profile(path(), {"GG", 0, 9.0}, "phi")->values(), (std::vector<double>{0.82, 0.83}));
}

TEST_F(MicroProfileFile, RefusesWhatItDoesNotHold) {
  auto message = [&](const std::string& prep, double alpha, const std::string& quantity) {
    try {
      read_micro_height_profile(path(), {prep, alpha, 9.0}, quantity);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("GG", 4, "mobilisation").find("holds no mobilisation of GG at alpha 4 deg"), std::string::npos);
  EXPECT_NE(message("GG", 0, "Z").find("holds no Z"), std::string::npos);
  EXPECT_NE(message("GG", 8, "mobilisation").find("is not a number at 0 to 3 d"), std::string::npos);
  // One bin is not a profile.
  EXPECT_NE(message("RL", 0, "mobilisation").find("at least two heights"), std::string::npos);
  EXPECT_THROW(read_micro_height_profile((dir_ / "absent.csv").string(), {"GG", 0, 9.0}, "phi"), std::runtime_error);
  EXPECT_THROW(read_micro_height_profile(path(), {"GG", 0, 0.0}, "phi"), std::runtime_error);
}

TEST_F(MicroProfileFile, NamesTheFileAndTheColumnItLacks) {
  const std::string other = (dir_ / "other.csv").string();
  std::ofstream(other) << "alpha_deg,y_lo_over_d,y_hi_over_d,quantity,mean\n0,0,3,phi,0.82\n0,3,6,phi,0.83\n";
  try {
    read_micro_height_profile(other, {"GG", 0, 9.0}, "phi");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "'" + other + "' has no column 'preparation' (not a micro_profiles.csv of dem-layer micro?)");
  }
}

TEST_F(MicroProfileFile, ReadsWhatEachFamilyFollows) {
  EXPECT_TRUE(read_measured_layer(path(), {"GG", 0, 9.0}, MeasuredInput::nothing, "").empty());
  const MeasuredLayer q = read_measured_layer(path(), {"GG", 0, 9.0}, MeasuredInput::quantity, "mobilisation");
  EXPECT_TRUE(q.holds(MeasuredInput::quantity));
  EXPECT_FALSE(q.holds(MeasuredInput::fabric));
  EXPECT_EQ(q.quantity->values(), (std::vector<double>{0.30, 0.25, 0.20}));
  const MeasuredLayer f = read_measured_layer(path(), {"GG", 0, 9.0}, MeasuredInput::fabric, "mobilisation");
  EXPECT_TRUE(f.holds(MeasuredInput::fabric));
  EXPECT_FALSE(f.quantity);
  EXPECT_EQ(f.fabric_c2->values(), (std::vector<double>{-0.03, -0.02}));
  EXPECT_EQ(f.fabric_s2->values(), (std::vector<double>{-0.11, -0.12}));
  // Where the moments are absent, the first is named.
  try {
    read_measured_layer(path(), {"GG", 8, 9.0}, MeasuredInput::fabric, "mobilisation");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("holds no fabric_c2 of GG at alpha 8 deg"), std::string::npos) << e.what();
  }
}
