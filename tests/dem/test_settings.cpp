// The settings descriptions (dem_core/settings.hpp, dem_response/
// response_settings.hpp) are complete: every data member of every settings
// struct is named, and changing any one setting changes the headers and the
// resume fingerprints.  A field added to PrepareOptions, ResponseSetup or
// their parts without a name in visit_fields() fails here.
#include "dem_response/critical.hpp"
#include "dem_response/ensemble.hpp"
#include "dem_response/response_settings.hpp"
#include "dem_response/resume.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <functional>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

using namespace granular;
using namespace granular::dem;

namespace {

// Number of data members of an aggregate: the largest n for which S{x1..xn}
// compiles, each x converting to any member type.
struct AnyMember {
  template <class T>
  operator T() const;  // unevaluated only
};
template <class S, class... A>
constexpr auto brace_initializable(int) -> decltype(S{std::declval<A>()...}, true) {
  return true;
}
template <class S, class... A>
constexpr bool brace_initializable(long) {
  return false;
}
template <class S, class... A>
constexpr std::size_t member_count() {
  if constexpr (brace_initializable<S, A..., AnyMember>(0)) return member_count<S, A..., AnyMember>();
  else return sizeof...(A);
}

// Counts the names visit_fields gives at one level and checks every nested
// settings struct the same way.
struct NameCounter {
  std::size_t names = 0;
  template <class T>
  void value(const char*, T&) {
    ++names;
  }
  template <class S>
  void nested(const char*, S& s) {
    ++names;
    expect_complete(s);
  }
  template <class F>
  void callback(F&) {
    ++names;
  }
  template <class S>
  static void expect_complete(S& s) {
    static_assert(std::is_aggregate_v<S>, "settings structs are aggregates (member count)");
    NameCounter c;
    visit_fields(s, c);
    EXPECT_EQ(c.names, member_count<S>()) << typeid(S).name()
                                          << ": a data member has no name in its visit_fields()";
  }
};

// A different value of every type a setting has.
void change(double& x) { x = x * 1.5 + 0.25; }
void change(int& x) { x += 1; }
void change(long& x) { x += 1; }
void change(unsigned long& x) { x += 1; }
void change(bool& x) { x = !x; }
void change(std::string& x) { x += "x"; }
void change(std::vector<double>& x) { x.push_back(7); }
void change(Protocol& p) { p = p == Protocol::GG ? Protocol::RL : Protocol::GG; }
void change(LawKind& k) { k = k == LawKind::linear ? LawKind::hertz_mindlin : LawKind::linear; }
void change(FlowRule& r) { r = r == FlowRule::fire_quench ? FlowRule::free_dynamics : FlowRule::fire_quench; }
void change(ResponseMethod& m) { m = m == ResponseMethod::md ? ResponseMethod::linear : ResponseMethod::md; }

// Changes the target-th setting (in visit order) and records its key.
struct ChangeOne {
  int target, seen = 0;
  std::string prefix = {}, key = {};
  template <class T>
  void value(const char* name, T& x) {
    if (seen++ == target) change(x), key = prefix + name;
  }
  template <class S>
  void nested(const char* p, S& s) {
    const std::string outer = prefix;
    prefix += p;
    visit_fields(s, *this);
    prefix = outer;
  }
  template <class F>
  void callback(F&) {}
};

std::vector<std::string> changed_keys(const Header& a, const Header& b) {
  std::vector<std::string> keys;
  for (const auto& d : differing_settings(a, b)) keys.push_back(d.key);
  return keys;
}

}  // namespace

TEST(Settings, EveryMemberOfEverySettingsStructIsNamed) {
  PrepareOptions prepare;
  ResponseSetup setup;
  NameCounter::expect_complete(prepare);
  NameCounter::expect_complete(setup);
  // The member count itself, on a struct of known size.
  struct Three {
    double a;
    std::vector<double> b;
    ContactLaw c;
  };
  EXPECT_EQ(member_count<Three>(), 3u);
}

TEST(Settings, EveryPreparationSettingChangesHeaderAndFingerprints) {
  const PrepareOptions base;
  const ResponseSetup setup;
  CriticalOptions scan;
  const Header header0 = profile_header(base, setup, base.seed, "c"), ensemble0 = ensemble_fingerprint(base, setup);
  scan.prepare = base;
  const Header critical0 = critical_fingerprint(scan);
  int settings = 0;
  for (int k = 0;; ++k) {
    PrepareOptions p = base;
    ChangeOne c{k};
    visit_fields(p, c);
    if (c.key.empty()) break;
    ++settings;
    const std::vector<std::string> one{c.key};
    EXPECT_EQ(changed_keys(profile_header(p, setup, p.seed, "c"), header0), one);
    EXPECT_EQ(changed_keys(ensemble_fingerprint(p, setup), ensemble0), one);
    scan.prepare = p;
    // The scan's alpha_deg is set per angle: the scan's settings are all the others.
    EXPECT_EQ(changed_keys(critical_fingerprint(scan), critical0),
              c.key == "alpha_deg" ? std::vector<std::string>{} : one);
    EXPECT_EQ(changed_keys(preparation_settings(p), preparation_settings(base)), one);
  }
  EXPECT_EQ(settings, int(preparation_settings(base).entries().size()));  // no two settings share a key
}

TEST(Settings, EveryResponseSettingChangesHeaderAndRecordsOnlyWhenItChangesThem) {
  const PrepareOptions prepare;
  const ResponseSetup base;
  const Header header0 = profile_header(prepare, base, prepare.seed, "c"),
               ensemble0 = ensemble_fingerprint(prepare, base);
  // How the profiles are computed from the records: the records stay valid.
  const std::vector<std::string> profile_only{"cg_kernel", "w_over_d", "grid_spacing_over_d"};
  int settings = 0;
  for (int k = 0;; ++k) {
    ResponseSetup s = base;
    ChangeOne c{k};
    visit_fields(s, c);
    if (c.key.empty()) break;
    ++settings;
    const std::vector<std::string> header_keys = changed_keys(profile_header(prepare, s, prepare.seed, "c"), header0);
    // The load_* settings also change load_rule, the sentence made of them.
    EXPECT_EQ(header_keys.size(), c.key.rfind("load_", 0) == 0 ? 2u : 1u) << c.key;
    EXPECT_NE(std::find(header_keys.begin(), header_keys.end(), c.key), header_keys.end()) << c.key;
    const bool only_profiles = std::find(profile_only.begin(), profile_only.end(), c.key) != profile_only.end();
    EXPECT_EQ(changed_keys(ensemble_fingerprint(prepare, s), ensemble0),
              only_profiles ? std::vector<std::string>{} : std::vector<std::string>{c.key});
  }
  Header keys;
  write_settings(base, keys);
  EXPECT_EQ(settings, int(keys.entries().size()));  // no two settings share a key
}

TEST(Settings, ConflictMessageNamesEverySettingAndBothValues) {
  Header wanted, found;
  wanted.set("relax_budget_steps", 400000L);
  wanted.set("mu", 0.5);
  found.set("relax_budget_steps", 200000L);
  found.set("mu", 0.5);
  try {
    require_same_settings(wanted, found, "the finished realizations in OUT");
    FAIL() << "no conflict";
  } catch (const SettingsConflict& e) {
    EXPECT_EQ(e.message([](const std::string& k) { return k == "relax_budget_steps" ? "--budget" : k; }),
              "--budget differs from the finished realizations in OUT (this run 400000, finished 200000); "
              "use another --out");
  }
  // Two settings of one option, and a key only one side has.
  wanted.set("rest_force", 1e-4), wanted.set("rest_torque", 1e-4);
  found.set("rest_force", 1e-3), found.set("rest_torque", 1e-3);
  found.set("prestress", "true");
  EXPECT_EQ(changed_keys(wanted, found),
            (std::vector<std::string>{"relax_budget_steps", "rest_force", "rest_torque", "prestress"}));
  try {
    require_same_settings(wanted, found, "X");
    FAIL() << "no conflict";
  } catch (const SettingsConflict& e) {
    EXPECT_EQ(e.message([](const std::string& k) { return k.rfind("rest_", 0) == 0 ? "--rest" : k; }),
              "relax_budget_steps (this run 400000, finished 200000), --rest (this run 0.0001, finished 0.001), "
              "prestress (this run (none), finished true) differ from X; use another --out");
  }
  EXPECT_NO_THROW(require_same_settings(wanted, wanted, "X"));
}

// Settings that only another protocol or flow rule reads do not block a
// resume: a GG scan resumes after an option of GG-strict was added (its
// records then lack the key) or changed, and not after a GG option changed.
TEST(Settings, ResumeComparesOnlyTheSettingsInUse) {
  const auto fingerprint = [](const PrepareOptions& p) {
    CriticalOptions scan;
    scan.prepare = p;
    return critical_fingerprint(scan);
  };
  const auto resumes = [&](const PrepareOptions& run, const Header& finished) {
    try {
      require_same_settings(fingerprint(run), finished, "X");
      return true;
    } catch (const SettingsConflict&) {
      return false;
    }
  };
  PrepareOptions gg;
  gg.protocol = Protocol::GG;
  gg.flow_rule = FlowRule::free_dynamics;
  const Header finished = fingerprint(gg);
  EXPECT_TRUE(resumes(gg, without_keys(finished, {"strict_active_speed", "strict_active_force"})));
  PrepareOptions quench = gg, strict = gg;
  quench.flow_rule = FlowRule::fire_quench;
  strict.protocol = Protocol::GG_strict;
  struct Case {
    const char* change;
    const PrepareOptions& finished;
    std::function<void(PrepareOptions&)> apply;
    bool resumes;
  };
  const Case cases[] = {
      {"GG: other protocols' options", gg, [](PrepareOptions& p) {
         p.gg_strict.active_speed *= 2, p.rl.showers += 1, p.rain.phi /= 2;
       }, true},
      {"GG: its own spacing", gg, [](PrepareOptions& p) { p.gg.spacing *= 2; }, false},
      {"GG: the free time in use", gg, [](PrepareOptions& p) { p.free.time *= 2; }, false},
      {"GG: the protocol", gg, [](PrepareOptions& p) { p.protocol = Protocol::GG_strict; }, false},
      {"FIRE quench: the unread free time", quench, [](PrepareOptions& p) { p.free.time *= 2; }, true},
      {"FIRE quench: its flow distance", quench, [](PrepareOptions& p) { p.relax.flow_distance *= 2; }, false},
      {"GG-strict: GG's spacing", strict, [](PrepareOptions& p) { p.gg.spacing *= 2; }, true},
      {"GG-strict: its own threshold", strict, [](PrepareOptions& p) { p.gg_strict.active_speed *= 2; }, false},
  };
  for (const Case& c : cases) {
    PrepareOptions run = c.finished;
    c.apply(run);
    EXPECT_EQ(resumes(run, fingerprint(c.finished)), c.resumes) << c.change;
  }
}

// Pieces made before the base had options (no base_* keys) were made on the
// default base: a run on it resumes them, a run on another base does not.
TEST(Settings, PiecesWithoutTheBaseSettingsAreOnTheDefaultBase) {
  CriticalOptions scan;
  const Header finished = without_keys(critical_fingerprint(scan), {"base_gap", "base_size"});
  ASSERT_FALSE(finished.has("base_gap"));
  EXPECT_NO_THROW(require_same_settings(critical_fingerprint(scan), finished, "X"));
  scan.prepare.base.gap = 0.4;
  try {
    require_same_settings(critical_fingerprint(scan), finished, "X");
    FAIL() << "no conflict";
  } catch (const SettingsConflict& e) {
    ASSERT_EQ(e.differences().size(), 1u);
    EXPECT_EQ(e.differences()[0].key, "base_gap");
    EXPECT_EQ(e.differences()[0].found, "0");
  }
  scan.prepare.base = BaseOptions{0, 0.5};
  EXPECT_THROW(require_same_settings(critical_fingerprint(scan), finished, "X"), SettingsConflict);
}

// Pieces of free-dynamics made before free_creep_distance existed were made
// without one: a run with --free-creep-distance 0 resumes them, one with the
// default (1 <d>) does not.
TEST(Settings, FreeDynamicsPiecesWithoutTheCreepDistanceHadNone) {
  CriticalOptions scan;
  ASSERT_EQ(scan.prepare.flow_rule, FlowRule::free_dynamics);
  scan.prepare.free.creep_distance = 0;
  const Header finished = without_keys(critical_fingerprint(scan), {"free_creep_distance"});
  EXPECT_NO_THROW(require_same_settings(critical_fingerprint(scan), finished, "X"));
  scan.prepare.free.creep_distance = 1;
  try {
    require_same_settings(critical_fingerprint(scan), finished, "X");
    FAIL() << "no conflict";
  } catch (const SettingsConflict& e) {
    ASSERT_EQ(e.differences().size(), 1u);
    EXPECT_EQ(e.differences()[0].key, "free_creep_distance");
  }
}
