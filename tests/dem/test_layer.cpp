// Preparation, snapshots and responses of small layers: equilibrium, the
// weight carried by the base, bit-identical snapshots, sum rules, linear vs MD.
#include "dem_core/contact_forces.hpp"
#include "dem_response/ensemble.hpp"
#include "dem_response/overload.hpp"
#include "dem_core/preparation.hpp"
#include "dem_core/snapshot.hpp"
#include "dem_core/vtu.hpp"
#include "granular_io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>
#include <unistd.h>

using namespace granular;
using namespace granular::dem;

namespace {

std::string temp_path(const std::string& name) {
  return "/tmp/test_dem_" + std::to_string(::getpid()) + "_" + name;
}

const Preparation& small_layer(Protocol protocol) {
  static std::map<Protocol, Preparation> cache;
  auto it = cache.find(protocol);
  if (it == cache.end()) {
    PrepareOptions o;
    o.protocol = protocol;
    o.grains = 250;
    o.alpha_deg = 12;
    o.seed = 5;
    it = cache.emplace(protocol, prepare_layer(o)).first;
  }
  return it->second;
}

}  // namespace

// Static equilibrium: every mobile grain's residual below the thresholds, and, since the
// contact forces cancel in pairs, the base carries the weight: sum of base forces =
// -W (sin alpha, -cos alpha) up to the sum of the residuals (<= N * threshold).
class StaticLayer : public ::testing::TestWithParam<Protocol> {};

TEST_P(StaticLayer, IsInEquilibriumAndTheBaseCarriesTheWeight) {
  const Preparation& prep = small_layer(GetParam());
  ASSERT_EQ(prep.status, RelaxStatus::at_rest);
  const Packing& p = prep.packing;
  const ContactForces f = compute_contact_forces(p);
  const Residual r = residual(p, f);
  const RestCriterion rest;
  EXPECT_LT(r.max_force, rest.force);
  EXPECT_LT(r.max_torque, rest.torque);
  EXPECT_LT(r.kinetic_energy_per_grain, rest.kinetic_energy);
  double W = 0, fx = 0, fy = 0;
  int mobile = 0;
  for (std::size_t k = 0; k < p.grains.size(); ++k) {
    if (p.grains[k].fixed) fx += f.fx[k], fy += f.fy[k];
    else W += p.grains[k].mass, ++mobile;
  }
  const double a = p.alpha_deg * M_PI / 180, bound = mobile * rest.force;
  EXPECT_EQ(mobile, 250);
  EXPECT_NEAR(fx, W * std::sin(a), bound);
  EXPECT_NEAR(-fy, W * std::cos(a), bound);
  for (const Contact& c : f.contacts) {
    EXPECT_GE(c.fn, 0);
    EXPECT_LE(std::abs(c.ft), p.law.mu * c.fn * (1 + 1e-12));
  }
  EXPECT_GT(prep.h, 3.0);
  EXPECT_LT(prep.max_overlap, 0.05);  // deposition overlaps stay small
}

INSTANTIATE_TEST_SUITE_P(Protocols, StaticLayer, ::testing::Values(Protocol::GG, Protocol::RL),
                         [](const auto& info) { return protocol_name(info.param); });

TEST(Snapshot, RoundTripGivesBitIdenticalForces) {
  const Packing& p = small_layer(Protocol::GG).packing;
  const std::string path = temp_path("round.snap");
  write_snapshot(path, p);
  const Packing q = read_snapshot(path);
  std::remove(path.c_str());
  ASSERT_EQ(q.grains.size(), p.grains.size());
  ASSERT_EQ(q.contacts.size(), p.contacts.size());
  EXPECT_EQ(q.meta.get("protocol"), "GG");
  EXPECT_EQ(q.alpha_deg, p.alpha_deg);
  for (bool damping : {false, true}) {
    const ContactForces a = compute_contact_forces(p, {damping}), b = compute_contact_forces(q, {damping});
    for (std::size_t k = 0; k < a.contacts.size(); ++k) {
      EXPECT_EQ(a.contacts[k].fn, b.contacts[k].fn);
      EXPECT_EQ(a.contacts[k].ft, b.contacts[k].ft);
      EXPECT_EQ(a.contacts[k].elongation, b.contacts[k].elongation);
    }
    for (std::size_t k = 0; k < a.fx.size(); ++k) {
      EXPECT_EQ(a.fx[k], b.fx[k]);
      EXPECT_EQ(a.fy[k], b.fy[k]);
      EXPECT_EQ(a.torque[k], b.torque[k]);
    }
  }
  // The stored forces are those the law gives (static evaluation).
  const ContactForces s = compute_contact_forces(q);
  for (std::size_t k = 0; k < s.contacts.size(); ++k) EXPECT_EQ(s.contacts[k].fn, q.contacts[k].fn);
}

TEST(Snapshot, BadFilesAreRefusedWithTheirName) {
  EXPECT_THROW(read_snapshot("/nonexistent/layer.snap"), std::runtime_error);
  const std::string path = temp_path("bad.snap");
  write_file_atomically(path, [](std::ostream& out) { out << "# kind: dem-packing-snapshot\n# kn: 1e4\n"; });
  try {
    read_snapshot(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

// Each malformed value: the message names the file, the line of the value and its field.
TEST(Snapshot, MalformedValuesNameTheFileTheLineAndTheField) {
  const std::string good = temp_path("good.snap"), bad = temp_path("malformed.snap");
  write_snapshot(good, small_layer(Protocol::RL).packing);
  std::vector<std::string> lines;
  {
    std::ifstream in(good);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  const auto line_of = [&](const std::string& start) {
    for (std::size_t k = 0; k < lines.size(); ++k)
      if (lines[k].rfind(start, 0) == 0) return k;
    ADD_FAILURE() << start;
    return std::size_t(0);
  };
  const std::size_t first_grain = line_of("# id radius") + 1, first_contact = line_of("# id_i id_j") + 1;
  struct Case {
    std::size_t line;
    std::string text, field;
  };
  const std::vector<Case> cases{
      {line_of("# seed:"), "# seed: abc", "'seed'"},
      {line_of("# seed:"), "# seed: 12x", "'seed'"},
      {line_of("# kn:"), "# kn: stiff", "'kn'"},
      {line_of("# h_over_d:"), "# h_over_d: nan", "'h_over_d'"},
      {first_grain, "0 0.5 1 0.125 zz 0 0 0 0 0 1", "'x'"},
      {first_grain, "0 0.5 1 0.125", "grain row"},
      {first_contact, "0 1 1e-3 0 fast", "'elongation'"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> edited = lines;
    edited[c.line] = c.text;
    {
      std::ofstream out(bad);
      for (const auto& l : edited) out << l << "\n";
    }
    try {
      read_snapshot(bad);
      ADD_FAILURE() << c.text << " was accepted";
    } catch (const std::runtime_error& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(bad), std::string::npos) << m;
      EXPECT_NE(m.find("line " + std::to_string(c.line + 1) + ":"), std::string::npos) << m;
      EXPECT_NE(m.find(c.field), std::string::npos) << m;
    }
  }
  std::remove(good.c_str());
  std::remove(bad.c_str());
}

TEST(Vtu, WritesOneCellPerGrainAndContact) {
  const Packing& p = small_layer(Protocol::RL).packing;
  const std::string path = temp_path("layer.vtu");
  write_vtu(path, p);
  std::ifstream in(path);
  std::string all((std::istreambuf_iterator<char>(in)), {});
  std::remove(path.c_str());
  EXPECT_NE(all.find("NumberOfCells=\"" + std::to_string(p.grains.size() + p.contacts.size()) + "\""), std::string::npos);
  EXPECT_NE(all.find("Name=\"fn\""), std::string::npos);
}

namespace {
ResponseSetup setup(ResponseMethod method, double F0) {
  ResponseSetup s;
  s.theta_deg = {-50, 0, 40};
  s.positions = 2;
  s.response.method = method;
  s.response.F0 = F0;
  return s;
}
double integral(const std::vector<double>& f, double dt) {
  double s = 0;
  for (double x : f) s += x * dt;
  return s;
}
}  // namespace

// Sum rules (fem/io/FORMATS.md): integral sigma_nn dt = cos(theta), integral sigma_tn dt = sin(theta).  The
// kernel is normalised on the grid, so the profile integrals equal the total base-force change,
// which is F0 up to the residuals of the two relaxed states: <= 2 N tolerance F0.
TEST(Response, MdProfilesSatisfyTheSumRules) {
  const Packing& p = small_layer(Protocol::GG).packing;
  const ResponseSetup s = setup(ResponseMethod::md, 1.0);
  const RealizationRecord rec = respond_packing(p, s, 3.0);
  ASSERT_TRUE(rec.at_rest);
  const auto profiles = ensemble_profiles({rec}, s, Header{});
  ASSERT_EQ(profiles.size(), 3u);
  const double bound = 2 * 250 * s.response.relax.rest.force;
  for (const Profile& pr : profiles) {
    const double th = pr.header.number("theta_deg") * M_PI / 180;
    ASSERT_GE(pr.header.number("n_responses"), 1);
    EXPECT_NEAR(integral(pr.sigma_nn, pr.spacing()), std::cos(th), bound);
    EXPECT_NEAR(integral(pr.sigma_tn, pr.spacing()), std::sin(th), bound);
    EXPECT_NEAR(pr.integral_nn(), std::cos(th), bound);
  }
}

// A discarded response (here every one: no displacement of the loaded grain
// is allowed) keeps the base positions and no force change; the record holds
// it with its reason, and no profile is made of it.  (The rounding of the
// stored forces once wrote through the empty force vectors of such a
// response: a null-pointer crash of dem-layer ensemble at 3600 grains.)
TEST(Response, DiscardedResponsesAreKeptWithTheirReason) {
  const Packing& p = small_layer(Protocol::GG).packing;
  ResponseSetup s = setup(ResponseMethod::md, 1.0);
  s.response.max_load_displacement = 0;
  const RealizationRecord rec = respond_packing(p, s, 3.0);
  ASSERT_TRUE(rec.at_rest);
  ASSERT_FALSE(rec.responses.empty());
  for (const BaseForceChange& b : rec.responses) {
    EXPECT_FALSE(b.ok);
    EXPECT_EQ(b.reason, "loaded grain pushed out of its seat");
    EXPECT_FALSE(b.base_t.empty());
    EXPECT_TRUE(b.dfx.empty() && b.dfy.empty());
  }
  EXPECT_THROW(ensemble_profiles({rec}, s, Header{}), std::runtime_error);
  const std::string path = (std::filesystem::temp_directory_path() / "discarded_responses_record.txt").string();
  write_record(path, rec);
  const RealizationRecord back = read_record(path);
  std::filesystem::remove(path);
  ASSERT_EQ(back.responses.size(), rec.responses.size());
  for (const BaseForceChange& b : back.responses) EXPECT_FALSE(b.ok);
}

// The harmonic response is the F0 -> 0 limit of the MD one: at F0 = 0.01 <m> g the two agree to
// within a few percent of the peak (the difference is second order in F0 plus the relaxation
// tolerance), and the linear profile satisfies the sum rules to solver precision.
TEST(Response, LinearAndMdAgreeForASmallOverload) {
  const Packing& p = small_layer(Protocol::GG).packing;
  const ResponseSetup md = setup(ResponseMethod::md, 0.01), lin = setup(ResponseMethod::linear, 0.01);
  const auto a = ensemble_profiles({respond_packing(p, md, 3.0)}, md, Header{});
  const auto b = ensemble_profiles({respond_packing(p, lin, 3.0)}, lin, Header{});
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double th = b[k].header.number("theta_deg") * M_PI / 180;
    EXPECT_NEAR(b[k].integral_nn(), std::cos(th), 1e-8);
    EXPECT_NEAR(b[k].integral_tn(), std::sin(th), 1e-8);
    double peak = 0, diff = 0;
    for (std::size_t i = 0; i < a[k].size(); ++i) {
      peak = std::max(peak, std::abs(b[k].sigma_nn[i]));
      diff = std::max({diff, std::abs(a[k].sigma_nn[i] - b[k].sigma_nn[i]), std::abs(a[k].sigma_tn[i] - b[k].sigma_tn[i])});
    }
    EXPECT_LT(diff, 0.05 * peak) << "theta " << b[k].header.get("theta_deg");
  }
}

TEST(Response, LoadGrainFollowsTheRule) {
  const Packing& p = small_layer(Protocol::RL).packing;
  LoadRule rule;
  int missing = 0;
  const auto loads = choose_load_points(p, 4, 1.0, rule, missing);
  EXPECT_EQ(int(loads.size()) + missing, 4);
  const ContactForces f = compute_contact_forces(p);
  for (const LoadPoint& lp : loads) {
    int z = 0;
    for (const Contact& c : f.contacts) z += (c.fn > 0) && (std::size_t(c.i) == lp.grain || std::size_t(c.j) == lp.grain);
    EXPECT_GE(z, rule.min_contacts);
    EXPECT_FALSE(p.grains[lp.grain].fixed);
  }
}

TEST(Response, LoadDepthTakesTheGrainAtThatDepthBelowTheSurfaceGrain) {
  const Packing& p = small_layer(Protocol::RL).packing;
  const LoadRule surface;
  LoadRule deep;
  deep.depth = 2.5;
  const ContactForces f = compute_contact_forces(p);
  std::vector<int> z(p.grains.size(), 0);
  for (const Contact& c : f.contacts)
    if (c.fn > 0) ++z[c.i], ++z[c.j];
  int checked = 0;
  for (double t0 : {3.0, 9.0, 15.0}) {
    LoadPoint top, below;
    if (!choose_load_grain(p, t0, surface, top)) continue;
    ASSERT_TRUE(choose_load_grain(p, t0, deep, below));
    const Grain &a = p.grains[top.grain], &b = p.grains[below.grain];
    // A dense packing has no void as large as a grain: some centre with 3
    // contacts lies within 1 d of any point inside it.
    const double dx = periodic_dx(b.x - a.x, p.width), dy = b.y - (a.y - 2.5);
    EXPECT_LT(std::hypot(dx, dy), 1.0) << "t0 = " << t0;
    EXPECT_GT(a.y - b.y, 1.5) << "t0 = " << t0;
    EXPECT_LT(a.y - b.y, 3.5) << "t0 = " << t0;
    EXPECT_FALSE(b.fixed);
    EXPECT_GE(z[below.grain], deep.min_contacts);
    EXPECT_EQ(below.t, b.x);
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

// With no mobile grain within the window of the target, the nearest rule
// moves out by whole windows and takes the grain the plain rule takes there.
TEST(Response, NearestLoadGrainSearchesOutwardWhenTheTargetHasNone) {
  Packing p = small_layer(Protocol::RL).packing;
  const LoadRule rule;
  const double t0 = 0.5 * p.width;
  std::vector<Grain> kept;
  std::vector<int> new_index(p.grains.size(), -1);
  for (std::size_t k = 0; k < p.grains.size(); ++k) {  // a gap of 2 windows + 1 d around t0
    const Grain& g = p.grains[k];
    if (g.fixed || std::abs(periodic_dx(g.x - t0, p.width)) > 2 * rule.window + 1)
      new_index[k] = int(kept.size()), kept.push_back(g);
  }
  std::vector<Contact> contacts;  // the listed contacts refer to grains by index
  for (Contact c : p.contacts)
    if (new_index[c.i] >= 0 && new_index[c.j] >= 0) c.i = new_index[c.i], c.j = new_index[c.j], contacts.push_back(c);
  p.grains = kept;
  p.contacts = contacts;
  LoadPoint plain, nearest, expected;
  EXPECT_FALSE(choose_load_grain(p, t0, rule, plain));
  ASSERT_TRUE(choose_load_grain_nearest(p, t0, rule, nearest));
  const double dx = std::abs(periodic_dx(p.grains[nearest.grain].x - t0, p.width));
  EXPECT_GT(dx, 2 * rule.window + 1);
  EXPECT_LE(dx, 4 * rule.window);  // the targets +-3 windows see grains beyond the gap
  // It is the plain rule's grain at the first target (+, then -) that has one.
  bool found = false;
  for (int k = 1; k <= 3 && !found; ++k)
    for (int sign : {1, -1})
      if (!found && choose_load_grain(p, std::fmod(t0 + sign * k * rule.window + p.width, p.width), rule, expected))
        found = true;
  ASSERT_TRUE(found);
  EXPECT_EQ(nearest.grain, expected.grain);
  // A packing without mobile grains has none anywhere.
  Packing bare = p;
  bare.grains.erase(std::remove_if(bare.grains.begin(), bare.grains.end(), [](const Grain& g) { return !g.fixed; }),
                    bare.grains.end());
  bare.contacts.clear();
  EXPECT_FALSE(choose_load_grain_nearest(bare, t0, rule, nearest));
}

// Far above the angle of repose (about 20 deg for mu = 0.5) no static layer exists: the
// preparation must end, within its budget, with the status "flowing".
TEST(StaticLayerLimit, SteepLayerIsReportedAsFlowing) {
  PrepareOptions o;
  o.protocol = Protocol::RL;
  o.grains = 120;
  o.alpha_deg = 40;
  o.relax.max_steps = 100000;
  const Preparation p = prepare_layer(o);
  EXPECT_EQ(p.status, RelaxStatus::flowing);
  EXPECT_EQ(p.packing.meta.get("status"), "flowing");
  EXPECT_LE(p.relaxation_steps, o.relax.max_steps);
}
