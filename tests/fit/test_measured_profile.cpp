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
                             "RL,0,0,3,mobilisation,0.4,0.01\n";
  }
  std::string path() const { return (dir_ / "micro_profiles.csv").string(); }
};

}  // namespace

TEST_F(MicroProfileFile, PicksTheRowsOfOnePreparationAlphaAndQuantityAtTheBinCentres) {
  const auto x = read_micro_height_profile(path(), "GG", 0, "mobilisation", 9.0);
  ASSERT_EQ(x->heights().size(), 3u);
  EXPECT_DOUBLE_EQ(x->heights()[0], 1.5 / 9);
  EXPECT_DOUBLE_EQ(x->heights()[2], 7.5 / 9);
  EXPECT_EQ(x->values(), (std::vector<double>{0.30, 0.25, 0.20}));
  EXPECT_NE(x->name().find("mobilisation of GG at alpha 0 deg"), std::string::npos) << x->name();
  EXPECT_EQ(read_micro_height_profile(path(), "GG", 0, "phi", 9.0)->values(), (std::vector<double>{0.82, 0.83}));
}

TEST_F(MicroProfileFile, RefusesWhatItDoesNotHold) {
  auto message = [&](const std::string& prep, double alpha, const std::string& quantity) {
    try {
      read_micro_height_profile(path(), prep, alpha, quantity, 9.0);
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
  EXPECT_THROW(read_micro_height_profile((dir_ / "absent.csv").string(), "GG", 0, "phi", 9.0), std::runtime_error);
  EXPECT_THROW(read_micro_height_profile(path(), "GG", 0, "phi", 0.0), std::runtime_error);
}
