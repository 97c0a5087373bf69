// Fits of the parts of a response (profile header load_part, written by
// dem-layer decompose): R_n is the model's theta = 0 response, R_t its
// theta = 90 one; each alone is fitted like a profile at any theta.
#include "fit_test_support.hpp"

#include "fit_core/fit_report.hpp"
#include "fit_core/orthotropic_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace granular;

namespace {

// R_n and R_t of a known layer from its noise-free profiles at -30, 0, 30:
// R_n = sigma(0), R_t = (sigma(30) - sigma(-30)) / (2 sin 30) (linearity).
struct Parts {
  Profile normal, tangential;
};
Parts parts_of(const OrthotropicMaterial& truth) {
  const ProfileSet set = test::synthetic_set(truth, 5, 0.0, {-30, 0, 30});
  const Profile &minus = set.profiles()[0], &zero = set.profiles()[1], &plus = set.profiles()[2];
  Parts p{zero, plus};
  p.normal.header.set("load_part", "normal");
  p.tangential.header.set("load_part", "tangential");
  p.tangential.header.set("theta_deg", 90);
  for (std::size_t k = 0; k < plus.size(); ++k) {
    p.tangential.sigma_nn[k] = (plus.sigma_nn[k] - minus.sigma_nn[k]) / (2 * std::sin(M_PI / 6));
    p.tangential.sigma_tn[k] = (plus.sigma_tn[k] - minus.sigma_tn[k]) / (2 * std::sin(M_PI / 6));
  }
  return p;
}

FitResult fit_spectral(const ProfileSet& data) {
  FitOptions options;
  options.seed = 3;
  ProfileMisfit misfit(data, layer_model_factory("spectral"));
  return OrthotropicFit(options).fit(misfit);
}

}  // namespace

TEST(LoadPartFit, EachPartOfAKnownLayerGivesItsParameters) {
  const OrthotropicMaterial truth{0.3, 0.6, 0.3, 20};
  const Parts p = parts_of(truth);
  for (const Profile& part : {p.normal, p.tangential}) {
    const ProfileSet data({part}, {part.header.get("load_part")});
    // The sum rules of a part: (1, 0) for R_n, (0, 1) for R_t.
    const SumRuleCheck c = data.check_sum_rules().front();
    EXPECT_TRUE(c.ok);
    EXPECT_NEAR(c.integral_nn, c.expected_nn, 1e-6);
    EXPECT_NEAR(c.integral_tn, c.expected_tn, 1e-6);
    EXPECT_EQ(c.expected_tn, part.header.get("load_part") == "tangential" ? 1.0 : 0.0);
    // At the truth the model is the part itself.
    ProfileMisfit misfit(data, layer_model_factory("spectral"));
    EXPECT_LT(misfit.chi2(truth), 1e-20) << part.header.get("load_part");
    const FitResult r = fit_spectral(data);
    EXPECT_NEAR(r.material.G_over_E1, truth.G_over_E1, 1e-4) << part.header.get("load_part");
    EXPECT_NEAR(r.material.E2_over_E1, truth.E2_over_E1, 1e-4) << part.header.get("load_part");
    EXPECT_NEAR(r.material.nu21, truth.nu21, 1e-4) << part.header.get("load_part");
    EXPECT_NEAR(r.material.tau_deg, truth.tau_deg, 1e-2) << part.header.get("load_part");
  }
}

TEST(LoadPartFit, ThetaMustMatchThePart) {
  const Parts p = parts_of({0.3, 0.6, 0.3, 20});
  Profile no_part = p.tangential;
  no_part.header = p.normal.header;
  no_part.header.set("theta_deg", 90);
  no_part.header.set("load_part", "");
  Profile normal_at_30 = p.normal;
  normal_at_30.header.set("theta_deg", 30);
  Profile unknown = p.normal;
  unknown.header.set("load_part", "sideways");
  for (const Profile& bad : {no_part, normal_at_30, unknown}) {
    try {
      ProfileSet({bad}, {"bad.csv"});
      FAIL() << "accepted load_part '" << bad.header.get("load_part") << "' at theta " << bad.header.get("theta_deg");
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("bad.csv: ", 0), 0u) << e.what();
    }
  }
}

// orthofit --profiles-out: the fitted part keeps its load_part, so the fitted
// R_t (theta 90) reads back as a profile set like the data it was fitted to.
TEST(LoadPartFit, FittedPartsKeepTheirLoadPart) {
  const OrthotropicMaterial truth{0.3, 0.6, 0.3, 20};
  const Parts p = parts_of(truth);
  for (const Profile& part : {p.normal, p.tangential}) {
    const ProfileSet data({part}, {part.header.get("load_part")});
    ProfileMisfit misfit(data, layer_model_factory("spectral"));
    FitRun run;
    run.result = fit_spectral(data);
    run.inputs = {"part.csv"};
    const std::vector<Profile> fitted = fitted_profiles(misfit, run);
    ASSERT_EQ(fitted.size(), 1u);
    EXPECT_EQ(fitted[0].header.get("load_part"), part.header.get("load_part"));
    const ProfileSet again(fitted, {"fitted.csv"});
    const SumRuleCheck c = again.check_sum_rules().front();
    EXPECT_EQ(c.expected_tn, part.header.get("load_part") == "tangential" ? 1.0 : 0.0);
  }
}
