// The alpha_c scan resumes honestly: the seed of a preparation depends only on
// (seed, alpha, realization), so a rerun with more angles or realizations
// reuses the finished preparations untouched and writes the scan of a fresh
// run; a rerun with another result-changing setting (the budget that defines
// alpha_c) is refused.
#include "dem_response/critical.hpp"
#include "dem_response/resume.hpp"
#include "dem_test_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>

using namespace granular;
using namespace granular::dem;
using namespace granular::dem::test_support;

namespace {

CriticalOptions small_scan(const std::string& dir, std::vector<double> alphas, int realizations) {
  CriticalOptions o;
  o.prepare.protocol = Protocol::RL;
  o.prepare.grains = 60;
  o.prepare.seed = 5;
  o.alpha_deg = std::move(alphas);
  o.realizations = realizations;
  o.threads = 2;
  o.out_csv = dir + "/scan.csv";
  o.command = "test critical";
  return o;
}

std::string fresh_dir(const std::string& name) { return test_support::fresh_dir("test_dem_critical", name, true); }

}  // namespace

TEST(Critical, SeedsDependOnlyOnSeedAngleAndRealization) {
  EXPECT_EQ(critical_seed(5, 18.25, 3), critical_seed(5, 18.25, 3));
  EXPECT_EQ(critical_seed(5, 18.1, 0), critical_seed(5, 18.0 + 1 * 0.1, 0));  // a:b:step rounding
  EXPECT_NE(critical_seed(5, 18.25, 3), critical_seed(5, 18.5, 3));
  EXPECT_NE(critical_seed(5, 18.25, 3), critical_seed(5, 18.25, 4));
  EXPECT_NE(critical_seed(5, 18.25, 3), critical_seed(6, 18.25, 3));
}

TEST(Critical, MoreAnglesAndRealizationsReuseTheFinishedOnesAndOtherSettingsAreRefused) {
  const std::string cut = fresh_dir("cut"), fresh = fresh_dir("fresh");
  const CriticalScan first = run_critical_scan(small_scan(cut, {5}, 1));
  ASSERT_EQ(first.points.size(), 1u);
  EXPECT_EQ(first.resumed, 0);
  const std::string status = cut + "/scan.csv.work/alpha+5.000000_r00000.txt";
  const std::string text = slurp(status);
  const auto time = std::filesystem::last_write_time(status);

  CriticalOptions budget = small_scan(cut, {5}, 2);
  budget.prepare.relax.max_steps = 1000;
  const auto refused = refusal([&] { run_critical_scan(budget); }, "a rerun with another --budget");
  ASSERT_TRUE(refused);
  EXPECT_EQ(difference_lines(*refused), std::vector<std::string>{"relax_budget_steps: 1000, 400000"});
  EXPECT_FALSE(std::filesystem::exists(cut + "/scan.csv.work/alpha+5.000000_r00001.txt"));

  // A new angle before the old one, and a realization more: only the new ones run.
  const CriticalScan more = run_critical_scan(small_scan(cut, {2.5, 5}, 2));
  EXPECT_EQ(more.resumed, 1);
  EXPECT_EQ(slurp(status), text);
  EXPECT_EQ(std::filesystem::last_write_time(status), time);
  const CriticalScan all = run_critical_scan(small_scan(fresh, {2.5, 5}, 2));
  EXPECT_EQ(all.resumed, 0);
  ASSERT_EQ(all.points.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(more.points[k].alpha_deg, all.points[k].alpha_deg);
    EXPECT_EQ(more.points[k].at_rest, all.points[k].at_rest);
    EXPECT_EQ(more.points[k].realizations, 2);
  }
  EXPECT_EQ(slurp(cut + "/scan.csv"), slurp(fresh + "/scan.csv"));
  for (const char* name : {"alpha+2.500000_r00000.txt", "alpha+2.500000_r00001.txt", "alpha+5.000000_r00000.txt",
                           "alpha+5.000000_r00001.txt"})
    EXPECT_EQ(slurp(cut + "/scan.csv.work/" + name), slurp(fresh + "/scan.csv.work/" + name)) << name;
  std::filesystem::remove_all(cut);
  std::filesystem::remove_all(fresh);
}
