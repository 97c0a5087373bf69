// Profiles as users have them: a closed grid (linspace(-L/2, L/2, n)), a
// window of the period, uneven points, no error columns.  Written to files
// and read back like orthofit does; the fit recovers the known parameters
// within the stated errors, and the stated errors match the scatter over
// noise realizations (the noise correlation holds at any points).
#include "fit_test_support.hpp"

#include "fit_core/orthotropic_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <unistd.h>

using namespace granular;
namespace fs = std::filesystem;

namespace {

const OrthotropicMaterial gg_like{0.3, 0.6, 0.3, 20};
// One point per grain diameter (h = 23 d, L = 7 h): the synthetic default grid.
constexpr int default_points = 162;

using Transform = std::function<Profile(const Profile&)>;

// The profiles after `transform`, written into a fresh folder and loaded from it.
ProfileSet as_user_files(const ProfileSet& synthetic, const Transform& transform, const std::string& tag) {
  const fs::path dir = fs::temp_directory_path() / ("fit_user_grids_" + std::to_string(::getpid()) + "_" + tag);
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& p : synthetic.profiles())
    write_profile((dir / profile_file_name(p.header.number("theta_deg"))).string(), transform(p));
  ProfileSet set = ProfileSet::load({dir.string()});
  fs::remove_all(dir);
  return set;
}

double difference(const Parameters& a, const Parameters& b, int i) {
  return i == 3 ? reduce_axis_angle_deg(a[i] - b[i]) : a[i] - b[i];
}

struct GridCase {
  const char* name;
  Transform transform;
  int n_points;  // of the synthetic grid the files are made from
};

void PrintTo(const GridCase& c, std::ostream* out) { *out << c.name; }

const GridCase grid_cases[] = {
    {"closed", [](const Profile& p) { return test::closed_grid(p); }, default_points},
    {"window", [](const Profile& p) { return test::window(p, 2.5); }, default_points},
    // Gaps of 1 and 1.5 grain diameters on a 2x finer grid: the model grid
    // (the closest points' spacing) has every other point between two nodes.
    {"uneven", [](const Profile& p) { return test::uneven(p, {2, 3}); }, 2 * default_points},
    {"no_errors", [](const Profile& p) { return test::without_errors(p); }, default_points},
};

class UserGrids : public ::testing::TestWithParam<GridCase> {};

}  // namespace

TEST(UserGrids, ClosedGridIsTheOpenGridWithItsEndPointOnce) {
  const ProfileSet synthetic = test::synthetic_set(gg_like, 41);
  const ProfileSet open = as_user_files(synthetic, [](const Profile& p) { return p; }, "open");
  const ProfileSet closed = as_user_files(synthetic, test::closed_grid, "closed_once");
  ASSERT_EQ(closed.n_points(), open.n_points());
  ASSERT_EQ(closed.notices().size(), 3u);
  EXPECT_NE(closed.notices()[0].find("closed grid): dropped, 162 points kept"), std::string::npos)
      << closed.notices()[0];
  EXPECT_TRUE(closed.sampling(0).on_model_grid());
  // Same points, same values (written with %.17g): the same fit to the last bit.
  ProfileMisfit a(open, layer_model_factory("spectral")), b(closed, layer_model_factory("spectral"));
  const OrthotropicFit fit;
  const OrthotropicMaterial ma = fit.polish(a, gg_like), mb = fit.polish(b, gg_like);
  EXPECT_EQ(parameters_of(ma), parameters_of(mb));
  EXPECT_EQ(a.chi2(ma), b.chi2(mb));
}

TEST(UserGrids, PointsOutsideThePeriodAreRefused) {
  const ProfileSet set = test::synthetic_set(gg_like, 42, 0.15, {0});
  Profile shifted = set.profiles()[0];
  for (double& t : shifted.t_over_h) t += 0.5;  // the grid of [-3, 4): beyond +L/2
  try {
    ProfileSet({shifted}, {"shifted.csv"});
    FAIL() << "accepted points beyond +L/2";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("shifted.csv: t_over_h = 3.5"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("outside the period [-3.5, 3.5]"), std::string::npos) << e.what();
  }
}

TEST_P(UserGrids, RecoverKnownParametersWithinStatedErrors) {
  const GridCase& c = GetParam();
  const ProfileSet synthetic = test::synthetic_set(gg_like, 43, 0.15, {-60, 0, 60}, "spectral", c.n_points);
  const ProfileSet data = as_user_files(synthetic, c.transform, c.name);
  ProfileMisfit misfit(data, layer_model_factory("spectral"));
  const FitResult r = OrthotropicFit().fit(misfit);
  const Parameters p = parameters_of(r.material), truth = parameters_of(gg_like);
  for (int i = 0; i < 4; ++i) {
    // 3.5 sigma: a 5e-4 two-sided chance per parameter for a correct error.
    EXPECT_LT(std::abs(difference(p, truth, i)), 3.5 * r.uncertainty.error[i])
        << c.name << " " << parameter_names[i] << " fit " << p[i] << " +- " << r.uncertainty.error[i];
    // Still a few percent (tau a few degrees): the window keeps the peaks.
    EXPECT_LT(r.uncertainty.error[i], i == 3 ? 5.0 : 0.15 * truth[i]) << c.name << " " << parameter_names[i];
  }
  // With standard errors: chi2/N of correlated noise has a spread ~0.2 (README).
  if (data.weighted()) {
    EXPECT_GT(r.chi2_per_dof, 0.4) << c.name;
    EXPECT_LT(r.chi2_per_dof, 1.6) << c.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, UserGrids, ::testing::ValuesIn(grid_cases),
                         [](const auto& info) { return std::string(info.param.name); });

class OffGridCalibration : public ::testing::TestWithParam<GridCase> {};

TEST_P(OffGridCalibration, StatedErrorsMatchTheScatterOverNoiseRealizations) {
  // Monte Carlo as in test_uncertainty.cpp, on the samplings whose noise
  // correlation is evaluated off the data's own periodic grid.
  const GridCase& c = GetParam();
  const int samples = 16;
  Parameters sum{}, sum2{}, stated{};
  for (int s = 0; s < samples; ++s) {
    const ProfileSet synthetic = test::synthetic_set(gg_like, 2000 + s, 0.15, {-60, 0, 60}, "spectral", c.n_points);
    std::vector<Profile> profiles;
    for (const auto& p : synthetic.profiles()) profiles.push_back(c.transform(p));
    const ProfileSet data(profiles, synthetic.names());
    ProfileMisfit misfit(data, layer_model_factory("spectral"));
    const OrthotropicFit fit;
    const OrthotropicMaterial m = fit.polish(misfit, gg_like);  // the global stage is tested above
    const Uncertainty u = fit.uncertainty(misfit, m, misfit.chi2(m));
    const Parameters p = parameters_of(m);
    for (int i = 0; i < 4; ++i) {
      sum[i] += p[i];
      sum2[i] += p[i] * p[i];
      stated[i] += u.error[i] / samples;
    }
  }
  for (int i = 0; i < 4; ++i) {
    const double mean = sum[i] / samples;
    const double scatter = std::sqrt((sum2[i] - samples * mean * mean) / (samples - 1));
    std::cout << c.name << " " << parameter_names[i] << ": scatter " << scatter << ", stated " << stated[i] << "\n";
    // 16 samples: the sample standard deviation is known to ~18 %; [0.6, 1.6] is a 2.5 sigma band.
    EXPECT_GT(scatter / stated[i], 0.6) << parameter_names[i];
    EXPECT_LT(scatter / stated[i], 1.6) << parameter_names[i];
    EXPECT_LT(std::abs(mean - parameters_of(gg_like)[i]), 3.5 * scatter / std::sqrt(samples)) << parameter_names[i];
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, OffGridCalibration, ::testing::Values(grid_cases[1], grid_cases[2]),
                         [](const auto& info) { return std::string(info.param.name); });
