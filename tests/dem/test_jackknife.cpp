// The jackknife over packings (dem_response/jackknife.hpp): for the mean
// profile the delete-one jackknife standard error is the standard error over
// packings exactly (s / sqrt(n): a textbook identity of the sample mean), so
// the sets must reproduce the ensemble's own error bars at every grid point;
// with G equal groups of m packings it is the standard error of the G group
// means (set g's mean is (n xbar - m ybar_g) / (n - m), so
// (G - 1) / G sum (theta_g - mean)^2 = sum (ybar_g - xbar)^2 / (G (G - 1))).
#include "dem_response/jackknife.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

using namespace granular;
using namespace granular::dem;

namespace {

constexpr int n_base = 40;
constexpr double width = 60, h = 10;

// Random base-force changes of one response (unit load at theta).
BaseForceChange random_response(std::mt19937& rng, double theta_deg, double load_t) {
  std::normal_distribution<double> g(0, 0.05);
  BaseForceChange b;
  b.ok = true, b.theta_deg = theta_deg, b.load_t = load_t;
  for (int k = 0; k < n_base; ++k) {
    b.base_t.push_back((k + 0.5) * width / n_base);
    b.dfx.push_back(g(rng));
    b.dfy.push_back(g(rng) - 1.0 / n_base);
  }
  return b;
}

// realizations x 3 positions at theta 0 and 30; record `flowing` (if >= 0) flowed.
std::vector<RealizationRecord> records(int realizations, int flowing) {
  std::mt19937 rng(11);
  std::vector<RealizationRecord> out;
  for (int r = 0; r < realizations; ++r) {
    RealizationRecord rec;
    rec.index = r, rec.at_rest = r != flowing, rec.h = h, rec.width = width, rec.positions = 3;
    if (rec.at_rest)
      for (int p = 0; p < 3; ++p)
        for (double theta : {0.0, 30.0}) rec.responses.push_back(random_response(rng, theta, 10 + 20 * p));
    out.push_back(std::move(rec));
  }
  return out;
}

// sqrt((n - 1) / n * sum (f_k - mean)^2) of the n >= 2 estimates f_k (jackknife_fits.py applies it to fits).
double jackknife_error(const std::vector<double>& f) {
  if (f.size() < 2) throw std::invalid_argument("a jackknife error needs at least two estimates");
  double mean = 0, ss = 0;
  for (double x : f) mean += x / double(f.size());
  for (double x : f) ss += (x - mean) * (x - mean);
  return std::sqrt(double(f.size() - 1) / double(f.size()) * ss);
}

ResponseSetup setup() {
  ResponseSetup s;
  s.theta_deg = {0, 30};
  return s;
}

}  // namespace

TEST(Jackknife, ErrorOfTheMeanProfileIsItsStandardErrorOverPackings) {
  const auto recs = records(7, 3);  // 6 static packings
  const std::vector<Profile> full = ensemble_profiles(recs, setup(), Header{});
  const auto sets = jackknife_sets(recs, setup(), Header{});
  ASSERT_EQ(sets.size(), 6u);
  EXPECT_EQ(sets[3].left_out, std::vector<int>{4});  // record 3 flowed: no set leaves it out
  EXPECT_EQ(sets[3].profiles.at(0).header.get("jackknife_left_out"), "4");
  EXPECT_EQ(sets[0].profiles.at(1).header.number("n_realizations"), 5);
  double largest = 0;
  for (std::size_t theta = 0; theta < 2; ++theta)
    for (std::size_t i = 0; i < full[theta].size(); ++i) {
      std::vector<double> nn, tn;
      for (const auto& s : sets) nn.push_back(s.profiles[theta].sigma_nn[i]), tn.push_back(s.profiles[theta].sigma_tn[i]);
      EXPECT_NEAR(jackknife_error(nn), full[theta].sigma_nn_err[i], 1e-12);
      EXPECT_NEAR(jackknife_error(tn), full[theta].sigma_tn_err[i], 1e-12);
      largest = std::max(largest, full[theta].sigma_nn_err[i]);
    }
  EXPECT_GT(largest, 1e-3);  // the identity is not 0 = 0
}

TEST(Jackknife, GroupedErrorOfTheMeanProfileIsTheStandardErrorOfTheGroupMeans) {
  const auto recs = records(7, 3);  // static 0, 1, 2, 4, 5, 6: groups {0, 1}, {2, 4}, {5, 6}
  const std::vector<Profile> full = ensemble_profiles(recs, setup(), Header{});
  const auto sets = jackknife_sets(recs, setup(), Header{}, 3);
  ASSERT_EQ(sets.size(), 3u);
  EXPECT_EQ(sets[1].left_out, (std::vector<int>{2, 4}));
  EXPECT_EQ(sets[1].profiles.at(0).header.get("jackknife_left_out"), "2 4");
  EXPECT_EQ(sets[1].profiles.at(0).header.number("jackknife_sets"), 3);
  EXPECT_EQ(sets[1].profiles.at(0).header.number("n_realizations"), 4);
  const auto group = [&](std::initializer_list<int> members) {
    std::vector<RealizationRecord> g;
    for (int r : members) g.push_back(recs[std::size_t(r)]);
    return ensemble_profiles(g, setup(), Header{});
  };
  const std::vector<std::vector<Profile>> means{group({0, 1}), group({2, 4}), group({5, 6})};
  double largest = 0;
  for (std::size_t theta = 0; theta < 2; ++theta)
    for (std::size_t i = 0; i < full[theta].size(); ++i) {
      std::vector<double> nn;
      double ss = 0;
      for (std::size_t g = 0; g < 3; ++g) {
        nn.push_back(sets[g].profiles[theta].sigma_nn[i]);
        const double d = means[g][theta].sigma_nn[i] - full[theta].sigma_nn[i];
        ss += d * d;
      }
      const double expected = std::sqrt(ss / (3 * 2));
      EXPECT_NEAR(jackknife_error(nn), expected, 1e-12);
      largest = std::max(largest, expected);
    }
  EXPECT_GT(largest, 1e-3);
  // As many groups as static packings, or more: delete-one.
  const auto many = jackknife_sets(recs, setup(), Header{}, 6);
  const auto one = jackknife_sets(recs, setup(), Header{});
  ASSERT_EQ(many.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(many[k].left_out, one[k].left_out);
    EXPECT_EQ(many[k].profiles[0].sigma_nn, one[k].profiles[0].sigma_nn);
  }
  EXPECT_EQ(jackknife_sets(recs, setup(), Header{}, 50).size(), 6u);
  EXPECT_THROW(jackknife_sets(recs, setup(), Header{}, -1), std::invalid_argument);
}

TEST(Jackknife, ErrorFormulaAndTooFewPackings) {
  // mean 2, sum of squares 2: sqrt(2/3 * 2).
  EXPECT_DOUBLE_EQ(jackknife_error({1, 2, 3}), std::sqrt(4.0 / 3.0));
  EXPECT_THROW(jackknife_error({1}), std::invalid_argument);
  EXPECT_THROW(jackknife_sets(records(2, 0), setup(), Header{}), std::runtime_error);
}
