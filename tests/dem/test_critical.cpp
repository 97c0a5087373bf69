// The alpha_c scan resumes honestly: the seed of a preparation depends only on
// (seed, alpha, realization), so a rerun with more angles or realizations
// reuses the finished preparations untouched and writes the scan of a fresh
// run; a rerun with another result-changing setting (the budget that defines
// alpha_c) is refused.
#include "dem_response/critical.hpp"
#include "dem_response/resume.hpp"
#include "dem_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <mutex>
#include <sstream>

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

// The adaptive scan, on a synthetic layer that is static iff alpha < 17.3 deg
// (the preparation injected through CriticalOptions::make_layer), so every static fraction
// is 0 or 1 and the refined angles, the bracket and alpha_c are known exactly.
namespace {

constexpr double synthetic_alpha_c = 17.3;

// Counts the preparations it makes and checks each seed against the scan's rule.
struct SyntheticLayer {
  std::mutex m;
  int calls = 0;
  std::vector<double> angles;  // of the preparations made, in any order
  int realizations = 0;
  bool seeds_follow_the_rule = true;
  // Whether realization r comes to rest at alpha.
  std::function<bool(double, int)> at_rest = [](double alpha, int) { return alpha < synthetic_alpha_c; };
  std::function<Preparation(const PrepareOptions&)> function() {
    return [this](const PrepareOptions& po) {
      std::lock_guard<std::mutex> lock(m);
      ++calls;
      angles.push_back(po.alpha_deg);
      int known = -1;
      for (int r = 0; r < realizations; ++r)
        if (po.seed == critical_seed(5, po.alpha_deg, r)) known = r;
      seeds_follow_the_rule = seeds_follow_the_rule && known >= 0;
      Preparation prep;
      prep.status = at_rest(po.alpha_deg, known) ? RelaxStatus::at_rest : RelaxStatus::flowing;
      return prep;
    };
  }
};

CriticalOptions refined_scan(const std::string& dir, std::vector<double> coarse, int realizations, SyntheticLayer& layer) {
  CriticalOptions o = small_scan(dir, std::move(coarse), realizations);
  o.refine_step_deg = 0.25;
  layer.realizations = realizations;
  o.make_layer = layer.function();
  return o;
}

// The "# key: value" lines of a scan CSV.
Header csv_header(const std::string& path) {
  std::istringstream in(slurp(path));
  Header h;
  std::string line;
  while (std::getline(in, line) && line.rfind("# ", 0) == 0) {
    const auto colon = line.find(": ");
    h.set(line.substr(2, colon - 2), line.substr(colon + 2));
  }
  return h;
}

std::vector<double> degrees(double a, double b, double step) {
  std::vector<double> v;
  for (int k = 0; a + k * step <= b + 1e-9; ++k) v.push_back(a + k * step);
  return v;
}

}  // namespace

TEST(Critical, InterpolatedAngleAndBracketIndex) {
  // Fractions 1, 0.8, 0.3, 0 at 10, 11, 12, 13: the fall to 1/2 is at 11 + (0.8 - 0.5) / (0.8 - 0.3) = 11.6.
  const std::vector<CriticalPoint> pts{{10, 10, 10}, {11, 10, 8}, {12, 10, 3}, {13, 10, 0}};
  EXPECT_EQ(first_fall(pts), 2u);
  EXPECT_NEAR(critical_angle(pts), 11.6, 1e-12);
  EXPECT_EQ(first_fall({{10, 10, 5}}), 0u);  // exactly 1/2 counts as fallen
  EXPECT_EQ(first_fall({{10, 10, 6}}), 1u);
  EXPECT_EQ(refined_angles(17, 18, 0.25), (std::vector<double>{17.25, 17.5, 17.75}));
  EXPECT_EQ(refined_angles(17, 18, 0.3), (std::vector<double>{17.3, 17.6, 17.9}));
  EXPECT_EQ(refined_angles(16.5, 17, 0.25), (std::vector<double>{16.75}));
}

TEST(Critical, BadRefineStepsAreRefusedBeforeAnyWork) {
  const auto coarse = degrees(12, 22, 1);
  EXPECT_EQ(refinement_problem(coarse, 0.25), "");
  EXPECT_EQ(refinement_problem(coarse, 0), "the refine step 0 deg must be > 0");
  EXPECT_EQ(refinement_problem(coarse, -0.25), "the refine step -0.25 deg must be > 0");
  EXPECT_EQ(refinement_problem(coarse, 1), "the refine step 1 deg must be below the coarse step 1 deg");
  EXPECT_NE(refinement_problem({17}, 0.25), "");
  const std::string dir = fresh_dir("refuse");
  SyntheticLayer layer;
  CriticalOptions o = refined_scan(dir, coarse, 2, layer);
  o.refine_step_deg = 2;
  EXPECT_THROW(run_critical_scan(o), std::invalid_argument);
  EXPECT_EQ(layer.calls, 0);
  EXPECT_FALSE(std::filesystem::exists(o.out_csv + ".work"));
  EXPECT_FALSE(std::filesystem::exists(o.out_csv));
  std::filesystem::remove_all(dir);
}

TEST(Critical, RefinedScanAddsTheBracketsAnglesAndResumesLikeAPlainOne) {
  const std::string dir = fresh_dir("refined"), more_dir = fresh_dir("refined_more");
  SyntheticLayer layer;
  const CriticalScan scan = run_critical_scan(refined_scan(dir, degrees(12, 22, 1), 3, layer));
  // Coarse 12..22: static up to 17, flowing from 18: bracket [17, 18], then
  // 17.25 (static), 17.5, 17.75 (flowing); alpha_c halfway between 17.25 and 17.5.
  EXPECT_EQ(scan.bracket_deg, (std::vector<double>{17, 18}));
  std::vector<double> expected = degrees(12, 22, 1);
  expected.insert(expected.begin() + 6, {17.25, 17.5, 17.75});
  ASSERT_EQ(scan.points.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(scan.points[k].alpha_deg, expected[k]);
    EXPECT_EQ(scan.points[k].realizations, 3);
    EXPECT_EQ(scan.points[k].at_rest, expected[k] < synthetic_alpha_c ? 3 : 0) << expected[k];
  }
  EXPECT_DOUBLE_EQ(critical_angle(scan.points), 17.375);
  EXPECT_EQ(layer.calls, 14 * 3);
  EXPECT_TRUE(layer.seeds_follow_the_rule);
  EXPECT_EQ(scan.resumed, 0);
  const Header h = csv_header(dir + "/scan.csv");
  EXPECT_EQ(h.get("coarse_alpha_deg"), "12:22:1");
  EXPECT_EQ(h.get("refine_step_deg"), "0.25");
  EXPECT_EQ(h.get("bracket_deg"), "17, 18");
  EXPECT_EQ(h.get("refinement"), "3 angles added by 0.25 deg inside the coarse bracket");
  EXPECT_DOUBLE_EQ(h.number("alpha_c_deg"), 17.375);
  const std::string csv = slurp(dir + "/scan.csv");
  EXPECT_NE(csv.find("\n17,3,3,1\n17.25,3,3,1\n17.5,3,0,0\n17.75,3,0,0\n18,3,0,0\n"), std::string::npos) << csv;

  // The same command again: nothing recomputed, the same CSV.
  const std::string status = dir + "/scan.csv.work/alpha+17.250000_r00002.txt";
  const auto time = std::filesystem::last_write_time(status);
  SyntheticLayer again;
  const CriticalScan rerun = run_critical_scan(refined_scan(dir, degrees(12, 22, 1), 3, again));
  EXPECT_EQ(again.calls, 0);
  EXPECT_EQ(rerun.resumed, 14 * 3);
  EXPECT_EQ(slurp(dir + "/scan.csv"), csv);
  EXPECT_EQ(std::filesystem::last_write_time(status), time);

  // A refined angle is an ordinary angle: a plain scan of it in the same folder resumes it.
  SyntheticLayer plain_layer;
  CriticalOptions plain = small_scan(dir, {17.25, 17.5}, 3);
  plain.make_layer = plain_layer.function();
  EXPECT_EQ(run_critical_scan(plain).resumed, 2 * 3);
  EXPECT_EQ(plain_layer.calls, 0);

  // One realization more: only realization 3 of each angle runs, and the CSV
  // is that of a fresh 4-realization scan.
  SyntheticLayer grow;
  const CriticalScan grown = run_critical_scan(refined_scan(dir, degrees(12, 22, 1), 4, grow));
  EXPECT_EQ(grow.calls, 14);
  EXPECT_TRUE(grow.seeds_follow_the_rule);
  EXPECT_EQ(grown.resumed, 14 * 3);
  SyntheticLayer fresh_layer;
  run_critical_scan(refined_scan(more_dir, degrees(12, 22, 1), 4, fresh_layer));
  EXPECT_EQ(fresh_layer.calls, 14 * 4);
  EXPECT_EQ(slurp(dir + "/scan.csv"), slurp(more_dir + "/scan.csv"));
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(more_dir);
}

TEST(Critical, ACrossingAtAnEndOfTheRangeIsNotRefined) {
  const std::string dir = fresh_dir("ends");
  SyntheticLayer flowing;  // 18..22: flowing from the first angle
  const CriticalScan low = run_critical_scan(refined_scan(dir + "/low", degrees(18, 22, 1), 2, flowing));
  EXPECT_EQ(flowing.calls, 5 * 2);
  EXPECT_TRUE(low.bracket_deg.empty());
  EXPECT_EQ(low.points.size(), 5u);
  Header h = csv_header(dir + "/low/scan.csv");
  EXPECT_EQ(h.get("refinement"),
            "none: the static fraction is 1/2 or below already at the first angle (alpha_c at or below the range)");
  EXPECT_FALSE(h.has("bracket_deg"));
  SyntheticLayer at_rest;  // 12..16: static everywhere
  const CriticalScan high = run_critical_scan(refined_scan(dir + "/high", degrees(12, 16, 1), 2, at_rest));
  EXPECT_EQ(at_rest.calls, 5 * 2);
  EXPECT_TRUE(high.bracket_deg.empty());
  h = csv_header(dir + "/high/scan.csv");
  EXPECT_EQ(h.get("refinement"), "none: the static fraction stays above 1/2 at every angle (alpha_c above the range)");
  EXPECT_EQ(h.get("alpha_c_deg"), "nan");
  std::filesystem::remove_all(dir);
}

// Bisection on the same synthetic layers: the grid scan's bracket, points and
// alpha_c from the few angles a bisection of 11 visits, then outward to the
// nearest all-static and all-flowing angles.
namespace {

std::vector<double> angles_of(const CriticalScan& scan) {
  std::vector<double> v;
  for (const auto& p : scan.points) v.push_back(p.alpha_deg);
  return v;
}

}  // namespace

TEST(Critical, BisectionFindsTheGridsBracketFromFewerAngles) {
  const std::string dir = fresh_dir("bisection");
  SyntheticLayer step;  // static iff alpha < 17.3
  CriticalOptions o = refined_scan(dir + "/step", degrees(12, 22, 1), 3, step);
  o.search = CriticalSearch::bisection;
  const CriticalScan scan = run_critical_scan(o);
  // Indices 0..10 (12..22 deg): mid 5 (17, static), 8 (20, flowing), 6 (18,
  // flowing): bracket [17, 18], already all static and all flowing; then the
  // refined 17.25, 17.5, 17.75 as in the grid scan above.
  EXPECT_EQ(angles_of(scan), (std::vector<double>{17, 17.25, 17.5, 17.75, 18, 20}));
  EXPECT_EQ(scan.bracket_deg, (std::vector<double>{17, 18}));
  EXPECT_DOUBLE_EQ(critical_angle(scan.points), 17.375);
  EXPECT_EQ(step.calls, 6 * 3);
  EXPECT_TRUE(step.seeds_follow_the_rule);
  const Header h = csv_header(dir + "/step/scan.csv");
  EXPECT_EQ(h.get("search"), "bisection");
  EXPECT_EQ(h.get("coarse_alpha_deg"), "12:22:1");
  EXPECT_EQ(h.get("bracket_deg"), "17, 18");

  // A graded transition: realization r is static iff alpha < 16 + r / 2, so
  // the static fractions of 4 are 1 at 15, 3/4 at 16, 1/4 at 17, 0 at 18 and
  // alpha_c = 16 + (3/4 - 1/2) / (3/4 - 1/4) = 16.5.  Bisection: 17 (1/4), 14
  // (1), 15 (1), 16 (3/4), bracket [16, 17]; outward: 15 (all static) below,
  // 18 (all flowing) above.  A grid scan gives the same counts at these angles.
  const auto graded = [](double alpha, int r) { return alpha < 16 + 0.5 * r; };
  SyntheticLayer bisected, gridded;
  bisected.at_rest = gridded.at_rest = graded;
  CriticalOptions b = small_scan(dir + "/graded_b", degrees(12, 22, 1), 4);
  b.search = CriticalSearch::bisection;
  b.make_layer = bisected.function();
  bisected.realizations = 4;
  CriticalOptions g = small_scan(dir + "/graded_g", degrees(12, 22, 1), 4);
  g.make_layer = gridded.function();
  gridded.realizations = 4;
  const CriticalScan sb = run_critical_scan(b), sg = run_critical_scan(g);
  EXPECT_EQ(angles_of(sb), (std::vector<double>{14, 15, 16, 17, 18}));
  EXPECT_EQ(bisected.calls, 5 * 4);
  EXPECT_EQ(gridded.calls, 11 * 4);
  for (const auto& p : sb.points) {
    const auto& q = sg.points[std::size_t(std::lround(p.alpha_deg - 12))];
    EXPECT_EQ(q.alpha_deg, p.alpha_deg);
    EXPECT_EQ(q.at_rest, p.at_rest) << p.alpha_deg;
  }
  EXPECT_DOUBLE_EQ(critical_angle(sb.points), 16.5);
  EXPECT_DOUBLE_EQ(critical_angle(sg.points), 16.5);

  // A bisection in a grid scan's work folder resumes every angle it visits.
  SyntheticLayer resumed;
  resumed.at_rest = graded;
  CriticalOptions again = small_scan(dir + "/graded_g", degrees(12, 22, 1), 4);
  again.search = CriticalSearch::bisection;
  again.make_layer = resumed.function();
  resumed.realizations = 4;
  EXPECT_EQ(run_critical_scan(again).resumed, 5 * 4);
  EXPECT_EQ(resumed.calls, 0);

  // Everything flows: the halving runs down to the first angle and nothing
  // is added around it (no crossing inside the range).
  SyntheticLayer flowing;
  flowing.at_rest = [](double, int) { return false; };
  CriticalOptions f = refined_scan(dir + "/flowing", degrees(12, 22, 1), 2, flowing);
  f.search = CriticalSearch::bisection;
  const CriticalScan sf = run_critical_scan(f);
  EXPECT_EQ(angles_of(sf), (std::vector<double>{12, 14, 17}));  // mids 5, 2, 0
  EXPECT_TRUE(sf.bracket_deg.empty());

  CriticalOptions one = small_scan(dir + "/one", {17}, 2);
  one.search = CriticalSearch::bisection;
  EXPECT_THROW(run_critical_scan(one), std::invalid_argument);
  EXPECT_EQ(parse_search("bisection"), CriticalSearch::bisection);
  EXPECT_THROW(parse_search("binary"), std::invalid_argument);
  std::filesystem::remove_all(dir);
}
