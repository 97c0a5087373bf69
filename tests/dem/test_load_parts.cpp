// The split of responses into normal and tangential parts
// (dem_response/load_parts.hpp) on synthetic linear ensembles whose parts are
// known: sigma(theta) = cos(theta) N + sin(theta) T at every load point.
#include "dem_response/load_parts.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace granular;
using namespace granular::dem;

namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double width = 60, h = 10;
constexpr int n_base = 40;

// Base-force changes of a unit normal (normal = true) or tangential load with
// the DEM's sums: -sum dF_n = 1, sum dF_t = 0 (normal); 0, 1 (tangential).
struct Forces {
  std::vector<double> dfx, dfy;
};
Forces random_part(std::mt19937& rng, bool normal, double spread) {
  std::normal_distribution<double> g(0, spread);
  Forces f{std::vector<double>(n_base), std::vector<double>(n_base)};
  double sx = 0, sy = 0;
  for (int k = 0; k < n_base; ++k) f.dfx[k] = g(rng), f.dfy[k] = g(rng), sx += f.dfx[k], sy += f.dfy[k];
  for (int k = 0; k < n_base; ++k) {
    f.dfx[k] += ((normal ? 0.0 : 1.0) - sx) / n_base;
    f.dfy[k] += ((normal ? -1.0 : 0.0) - sy) / n_base;
  }
  return f;
}

std::vector<double> base_positions() {
  std::vector<double> t(n_base);
  for (int k = 0; k < n_base; ++k) t[k] = (k + 0.5) * width / n_base;
  return t;
}

BaseForceChange response(const Forces& n, const Forces& t, double theta_deg, double load_t, int id) {
  BaseForceChange b;
  b.ok = true;
  b.theta_deg = theta_deg;
  b.load_t = load_t;
  b.load_id = id;
  b.base_t = base_positions();
  const double c = std::cos(theta_deg * pi / 180), s = std::sin(theta_deg * pi / 180);
  for (int k = 0; k < n_base; ++k) {
    b.dfx.push_back(c * n.dfx[k] + s * t.dfx[k]);
    b.dfy.push_back(c * n.dfy[k] + s * t.dfy[k]);
  }
  return b;
}

struct Ensemble {
  std::vector<RealizationRecord> records;
  // The parts, coarse-grained and averaged over load points, per realization.
  std::vector<ResponseProfile> normal, tangential;
};

// realizations x 3 load points, theta -60..60; tangential_spread 0: the same
// T, at the same load position, at every load point of every realization.
Ensemble make_ensemble(int realizations, double tangential_spread, unsigned seed) {
  std::mt19937 rng(seed);
  Ensemble e;
  dem::ProfileGrid grid{width, h, 0.5};
  const CoarseGrainingKernel kernel(CoarseGrainingKernel::Type::gaussian, 6 / h);
  const Forces fixed_t = random_part(rng, false, 0.05);
  for (int r = 0; r < realizations; ++r) {
    RealizationRecord rec;
    rec.index = r, rec.at_rest = true, rec.h = h, rec.width = width, rec.positions = 3;
    std::vector<ResponseProfile> mine_n, mine_t;
    for (int p = 0; p < 3; ++p) {
      const Forces n = random_part(rng, true, 0.05);
      const Forces t = tangential_spread > 0 ? random_part(rng, false, tangential_spread) : fixed_t;
      const double load_t = tangential_spread > 0 ? 5 + 20 * p + 0.3 * r : 5;
      for (double theta : {-60.0, -30.0, 0.0, 30.0, 60.0})
        rec.responses.push_back(response(n, t, theta, load_t, 100 + p));
      BaseForceChange bn = response(n, t, 0, load_t, 0), bt = response(n, t, 90, load_t, 0);
      mine_n.push_back(coarse_grain(bn, grid, kernel));
      mine_t.push_back(coarse_grain(bt, grid, kernel));
    }
    const Profile mn = average_profiles(mine_n, grid), mt = average_profiles(mine_t, grid);
    e.normal.push_back({mn.sigma_nn, mn.sigma_tn});
    e.tangential.push_back({mt.sigma_nn, mt.sigma_tn});
    e.records.push_back(std::move(rec));
  }
  return e;
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

void expect_same(const Profile& got, const Profile& want, double tol) {
  ASSERT_EQ(got.size(), want.size());
  EXPECT_LT(max_difference(got.sigma_nn, want.sigma_nn), tol);
  EXPECT_LT(max_difference(got.sigma_tn, want.sigma_tn), tol);
  EXPECT_LT(max_difference(got.sigma_nn_err, want.sigma_nn_err), tol);
  EXPECT_LT(max_difference(got.sigma_tn_err, want.sigma_tn_err), tol);
}

}  // namespace

TEST(LoadParts, LinearEnsembleGivesItsPartsWithTheirErrorsAndSumRules) {
  const Ensemble e = make_ensemble(6, 0.05, 7);
  const dem::ProfileGrid grid{width, h, 0.5};
  const LoadParts parts = load_part_profiles(e.records, LoadPartOptions{}, Header{});
  EXPECT_EQ(parts.load_points, 18);
  EXPECT_EQ(parts.undetermined, 0);
  // The parts are the known N and T, averaged like ensemble_profiles() (to round-off).
  expect_same(parts.normal, average_profiles(e.normal, grid), 1e-12);
  expect_same(parts.tangential, average_profiles(e.tangential, grid), 1e-12);
  // Sum rules: R_n integrates to (1, 0), R_t to (0, 1).
  EXPECT_NEAR(parts.normal.integral_nn(), 1, 1e-12);
  EXPECT_NEAR(parts.normal.integral_tn(), 0, 1e-12);
  EXPECT_NEAR(parts.tangential.integral_nn(), 0, 1e-12);
  EXPECT_NEAR(parts.tangential.integral_tn(), 1, 1e-12);
  // A linear ensemble is its own superposition.
  ASSERT_EQ(parts.superposition_residual.size(), 5u);
  for (double r : parts.superposition_residual) EXPECT_LT(r, 1e-12);
  EXPECT_EQ(parts.normal.header.get("load_part"), "normal");
  EXPECT_EQ(parts.normal.header.number("theta_deg"), 0);
  EXPECT_EQ(parts.tangential.header.get("load_part"), "tangential");
  EXPECT_EQ(parts.tangential.header.number("theta_deg"), 90);
  EXPECT_EQ(parts.tangential.header.number("n_realizations"), 6);
}

TEST(LoadParts, AnyTwoAnglesAndMissingResponsesGiveTheSameParts) {
  Ensemble e = make_ensemble(5, 0.05, 8);
  const LoadParts all = load_part_profiles(e.records, LoadPartOptions{}, Header{});
  LoadPartOptions pair;
  pair.theta_deg = {-30, 30};
  const LoadParts two = load_part_profiles(e.records, pair, Header{});
  EXPECT_EQ(two.theta_deg, (std::vector<double>{-30, 30}));
  expect_same(two.normal, all.normal, 1e-12);
  expect_same(two.tangential, all.tangential, 1e-12);
  // A discarded response (theta 60 of the first load point) leaves four
  // angles there: the same parts.
  e.records[0].responses[4].ok = false;
  const LoadParts fewer = load_part_profiles(e.records, LoadPartOptions{}, Header{});
  expect_same(fewer.normal, all.normal, 1e-12);
  expect_same(fewer.tangential, all.tangential, 1e-12);
  EXPECT_EQ(fewer.normal.header.number("discarded_responses"), 1);
  EXPECT_EQ(fewer.normal.header.number("n_responses"), 5 * 3 * 5 - 1);
}

TEST(LoadParts, ErrorsCarryTheCorrelationOfTheThetaProfiles) {
  // Only N varies between load points: sigma(30) and sigma(-30) scatter
  // together, and R_t = (sigma(30) - sigma(-30)) / (2 sin 30) has no error at
  // all, though each theta profile has one (independent errors would give
  // sqrt(e(30)^2 + e(-30)^2) / (2 sin 30)).
  const Ensemble e = make_ensemble(6, 0.0, 9);
  LoadPartOptions pair;
  pair.theta_deg = {-30, 30};
  const LoadParts parts = load_part_profiles(e.records, pair, Header{});
  double theta_error = 0, part_error = 0;
  for (std::size_t i = 0; i < parts.tangential.size(); ++i) {
    part_error = std::max({part_error, parts.tangential.sigma_nn_err[i], parts.tangential.sigma_tn_err[i]});
    theta_error = std::max(theta_error, parts.normal.sigma_nn_err[i]);
  }
  EXPECT_GT(theta_error, 1e-4);
  EXPECT_LT(part_error, 1e-13);
}

TEST(LoadParts, NonlinearResponsesShowInTheSuperpositionResidual) {
  // 20 % more sigma_nn at theta = 60 is no cos N + sin T: the residual there
  // is of the order of that extra (about 0.2 cos 60 times the R_n peak of
  // about 1 / (width / h) = 0.17, i.e. 0.017), where a linear ensemble has
  // round-off (< 1e-12, above).
  Ensemble e = make_ensemble(4, 0.05, 10);
  for (auto& r : e.records)
    for (auto& b : r.responses)
      if (b.theta_deg == 60)
        for (double& f : b.dfy) f *= 1.2;
  const LoadParts parts = load_part_profiles(e.records, LoadPartOptions{}, Header{});
  EXPECT_GT(parts.superposition_residual.back(), 1e-3);
}

TEST(LoadParts, OneAngleFixesNoPartAndUnknownAnglesAreRefused) {
  const Ensemble e = make_ensemble(2, 0.05, 11);
  LoadPartOptions one;
  one.theta_deg = {0};
  try {
    load_part_profiles(e.records, one, Header{});
    FAIL() << "one angle accepted";
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find("two different theta"), std::string::npos) << err.what();
  }
  LoadPartOptions unknown;
  unknown.theta_deg = {0, 45};
  EXPECT_THROW(load_part_profiles(e.records, unknown, Header{}), std::runtime_error);
}
