// Deposition protocols and flow rules: every protocol gives a static layer on a
// gentle slope (rest criterion, base carrying the weight), GG-strict never has
// two grains in flight, the free-dynamics rule tells a steep layer (flowing)
// from a gentle one (static), every tunable is a header setting, a seed gives a bit-identical snapshot,
// and the base row and the mobile grains follow the base and size-law options.
#include "dem_core/contact_forces.hpp"
#include "dem_core/preparation.hpp"
#include "dem_core/random.hpp"
#include "dem_core/settings.hpp"
#include "dem_core/snapshot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <unistd.h>

using namespace granular;
using namespace granular::dem;

namespace {

PrepareOptions small(Protocol protocol, double alpha) {
  PrepareOptions o;
  o.protocol = protocol;
  o.flow_rule = FlowRule::free_dynamics;
  o.grains = protocol == Protocol::GG_strict ? 50 : 150;  // GG-strict waits for rest after every grain
  o.alpha_deg = alpha;
  o.seed = 7;
  o.free.time = 60;
  return o;
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string snapshot_bytes(const Packing& p, const std::string& name) {
  const std::string path = "/tmp/test_protocols_" + std::to_string(::getpid()) + "_" + name;
  write_snapshot(path, p);
  const std::string bytes = file_bytes(path);
  std::remove(path.c_str());
  return bytes;
}

}  // namespace

// Static equilibrium after free dynamics + FIRE polish: residuals below the rest
// criterion, and since contact forces cancel in pairs the base carries the weight,
// sum of base forces = W (sin alpha, -cos alpha) within N * rest.force.
class EveryProtocol : public ::testing::TestWithParam<Protocol> {};

TEST_P(EveryProtocol, GivesAStaticLayerWhoseBaseCarriesTheWeight) {
  PrepareOptions o = small(GetParam(), 12);
  // Counted progress: deposition counts never decrease and end at o.grains;
  // the free dynamics counts steps of the longest free evolution, FIRE of its budget.
  std::map<std::string, std::vector<std::pair<long, long>>> counts;
  o.counted_progress = [&](const std::string& stage, long done, long total) {
    counts[stage].push_back({done, total});
  };
  const Preparation prep = prepare_layer(o);
  ASSERT_FALSE(counts["deposition"].empty());
  for (std::size_t k = 0; k < counts["deposition"].size(); ++k) {
    EXPECT_EQ(counts["deposition"][k].second, o.grains);
    if (k > 0) {
      EXPECT_GE(counts["deposition"][k].first, counts["deposition"][k - 1].first);
    }
  }
  EXPECT_EQ(counts["deposition"].back().first, o.grains);
  ASSERT_FALSE(counts["free dynamics"].empty());
  EXPECT_EQ(counts["free dynamics"].back().first, prep.free_steps);
  EXPECT_EQ(counts["free dynamics"].back().second, std::lround(o.free.time / prep.packing.meta.number("dt")));
  for (const auto& [done, total] : counts["relaxation"]) EXPECT_EQ(total, o.relax.max_steps);
  ASSERT_EQ(prep.status, RelaxStatus::at_rest) << prep.packing.meta.get("free_time_run");
  const Packing& p = prep.packing;
  EXPECT_EQ(p.meta.get("protocol"), protocol_name(GetParam()));
  EXPECT_EQ(p.meta.get("status"), "static");
  const ContactForces f = compute_contact_forces(p);
  const Residual r = residual(p, f);
  EXPECT_LT(r.max_force, o.relax.rest.force);
  EXPECT_LT(r.max_torque, o.relax.rest.torque);
  EXPECT_LT(r.kinetic_energy_per_grain, o.relax.rest.kinetic_energy);
  double W = 0, fx = 0, fy = 0;
  int mobile = 0;
  for (std::size_t k = 0; k < p.grains.size(); ++k) {
    if (p.grains[k].fixed) fx += f.fx[k], fy += f.fy[k];
    else W += p.grains[k].mass, ++mobile;
  }
  const double a = o.alpha_deg * M_PI / 180, bound = mobile * o.relax.rest.force;
  EXPECT_EQ(mobile, o.grains);
  EXPECT_NEAR(fx, W * std::sin(a), bound);
  EXPECT_NEAR(-fy, W * std::cos(a), bound);
  EXPECT_GT(prep.h, 2.0);
  EXPECT_LT(prep.max_overlap, 0.05);
  // The free evolution came to rest by itself before its time ran out.
  EXPECT_LT(prep.free_time, o.free.time);
}

INSTANTIATE_TEST_SUITE_P(Protocols, EveryProtocol,
                         ::testing::Values(Protocol::GG, Protocol::GG_strict, Protocol::RL, Protocol::RL_rain),
                         [](const auto& info) {
                           std::string n = protocol_name(info.param);
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

// GG-strict releases a grain only when every mobile grain is slower than
// rest_speed, so at most one grain is ever in flight; GG feeds many at once.
// (At 12 deg the first grains roll along the bare base until max_time: the
// timeouts are counted; at 5 deg every grain stops.)
TEST(StrictGrainByGrain, NeverHasTwoGrainsInFlight) {
  PrepareOptions o = small(Protocol::GG_strict, 5);
  o.grains = 50;
  const Preparation strict = prepare_layer(o);
  EXPECT_EQ(strict.max_in_flight, 1);
  EXPECT_EQ(strict.release_timeouts, 0);
  EXPECT_EQ(strict.packing.meta.get("max_in_flight"), "1");
  o.protocol = Protocol::GG;
  EXPECT_GT(prepare_layer(o).max_in_flight, 3);  // width 18 <d> / spacing 2 <d> feeds up to 9
}

// Far above the angle of repose (about 20 deg for mu = 0.5) the deposited layer
// keeps moving under its own dynamics: flowing, with no FIRE polish.  At 5 deg it
// comes to rest by itself.
TEST(FreeDynamics, SteepLayerFlowsAndGentleLayerRests) {
  PrepareOptions o = small(Protocol::RL, 35);
  o.free.time = 20;
  const Preparation steep = prepare_layer(o);
  EXPECT_EQ(steep.status, RelaxStatus::flowing);
  EXPECT_EQ(steep.packing.meta.get("status"), "flowing");
  EXPECT_EQ(steep.relaxation_steps, 0);
  EXPECT_GT(steep.free_displacement, 10.0);  // g sin(35) t^2 / 2 would be 115 <d> without friction
  // The displacement is the time integral of the window-averaged speed: the
  // largest window average bounds the mean, |displacement| / time.
  EXPECT_GE(steep.free_max_speed * (1 + 1e-12), steep.free_displacement / steep.free_time);
  EXPECT_GT(steep.free_max_speed_time, 0.0);
  EXPECT_LE(steep.free_max_speed_time, steep.free_time);
  o.alpha_deg = 5;
  o.free.time = 60;
  const Preparation gentle = prepare_layer(o);
  EXPECT_EQ(gentle.status, RelaxStatus::at_rest);
  EXPECT_EQ(gentle.free_verdict, "rest");
  EXPECT_LT(std::abs(gentle.free_displacement), 0.5);
  EXPECT_GE(gentle.free_max_speed * (1 + 1e-12), std::abs(gentle.free_displacement) / gentle.free_time);
}

// A layer whose vibrations outlast the free time without moving it along the
// slope: flowing without a creep distance (not at rest after T), static with
// one above its displacement, the default 1 <d> (FIRE polishes it to the rest
// criterion), and flowing with one below it.  5 deg, a free time too short to
// come to rest.
TEST(FreeDynamics, ACreepDistanceCallsAStillLayerStatic) {
  PrepareOptions o = small(Protocol::RL, 5);
  o.free.time = 4;
  EXPECT_EQ(o.free.creep_distance, 1);
  o.free.creep_distance = 0;
  const Preparation plain = prepare_layer(o);
  ASSERT_EQ(plain.status, RelaxStatus::flowing);
  ASSERT_GE(plain.free_time, o.free.time);
  const double moved = std::abs(plain.free_displacement);
  ASSERT_LT(moved, 0.5);
  EXPECT_EQ(plain.free_verdict, "flowing");
  o.free.creep_distance = 1;
  const Preparation creep = prepare_layer(o);
  EXPECT_EQ(creep.status, RelaxStatus::at_rest);
  EXPECT_EQ(creep.free_displacement, plain.free_displacement);  // the same free evolution
  EXPECT_GT(creep.relaxation_steps, 0);
  EXPECT_EQ(creep.packing.meta.get("free_creep_distance"), "1");
  EXPECT_EQ(creep.packing.meta.get("free_verdict"), "still");
  o.free.creep_distance = moved / 2;
  EXPECT_EQ(prepare_layer(o).status, RelaxStatus::flowing);
}

// The command-line table and the settings writer name the same tunables: each
// option's key (option with '-' -> '_') is in the header, and setting the option
// changes exactly that key.
TEST(PreparationParameters, EveryOptionIsAHeaderSetting) {
  PrepareOptions base;
  const Header h0 = preparation_settings(base);
  const std::size_t n = preparation_parameters(base).size();
  for (std::size_t k = 0; k < n; ++k) {
    PrepareOptions o;
    const PreparationParameter p = preparation_parameters(o)[k];
    std::string key = p.option;
    std::replace(key.begin(), key.end(), '-', '_');
    ASSERT_TRUE(h0.has(key)) << key;
    std::visit([](auto* v) { *v = *v * 3 + 1; }, p.value);
    const Header h = preparation_settings(o);
    for (const auto& [name, value] : h.entries()) EXPECT_EQ(value == h0.get(name), name != key) << name;
  }
  EXPECT_EQ(h0.get("flow_rule"), "free-dynamics");
  for (const std::string& name : protocol_names()) EXPECT_EQ(protocol_name(parse_protocol(name)), name);
  try {
    parse_protocol("GG1");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("GG-strict"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_flow_rule("fire"), std::invalid_argument);
  PrepareOptions bad;
  bad.grains = 10;
  bad.rain.phi = 0;
  try {
    prepare_layer(bad);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "--rain-phi must be > 0");
  }
}

TEST(PreparationDeterminism, SameSeedGivesABitIdenticalSnapshot) {
  for (Protocol protocol : {Protocol::GG_strict, Protocol::RL_rain}) {
    PrepareOptions o = small(protocol, 12);
    o.grains = 30;
    const std::string a = snapshot_bytes(prepare_layer(o).packing, "a.snap");
    const std::string b = snapshot_bytes(prepare_layer(o).packing, "b.snap");
    EXPECT_EQ(a, b) << protocol_name(protocol);
    o.seed = 8;
    EXPECT_NE(snapshot_bytes(prepare_layer(o).packing, "c.snap"), a) << protocol_name(protocol);
  }
}

// The base row (dem/README.md, Model): centres at n = 0, each neighbouring
// pair (the last and the first across the period included) centre-spaced by
// the mean of their diameters plus the gap, so that the row closes on the
// width; diameters base.size times draws of the size law, rescaled by at most
// the half grain by which the drawn row misses the width.
TEST(Base, RowClosesOnThePeriodWithTheStatedGap) {
  const SizeLaw sizes;
  const double width = 78.196;  // a 900-grain layer's
  for (const BaseOptions b : {BaseOptions{0, 1}, BaseOptions{0.4, 1}, BaseOptions{0, 0.5}, BaseOptions{0.3, 0.5}}) {
    const std::vector<Grain> row = make_base(width, sizes, 11, b);
    const std::size_t n = row.size();
    // n grains of mean length b.size <d> + gap each; the row's spread over n draws is below one grain.
    EXPECT_NEAR(double(n), width / (b.size + b.gap), 2.0) << b.gap << " " << b.size;
    const double slack = (b.size * sizes.d_max + b.gap) / 2 / (width - double(n + 1) * b.gap - b.size * sizes.d_max);
    EXPECT_DOUBLE_EQ(row[0].x, row[0].radius);
    for (std::size_t k = 0; k < n; ++k) {
      const Grain& g = row[k];
      const Grain& next = row[(k + 1) % n];
      EXPECT_TRUE(g.fixed);
      EXPECT_EQ(g.y, 0.0);
      EXPECT_EQ(g.id, std::int64_t(k));
      const double spacing = k + 1 < n ? next.x - g.x : next.x + width - g.x;
      EXPECT_NEAR(spacing, g.radius + next.radius + b.gap, 1e-12) << k;
      EXPECT_GE(2 * g.radius, b.size * sizes.d_min * (1 - slack)) << k;
      EXPECT_LE(2 * g.radius, b.size * sizes.d_max * (1 + slack)) << k;
    }
  }
}

// Gap 0 and size 1 are the touching base of the size law, as it was built
// before it had options: diameters drawn until their sum reaches the width,
// the last dropped if that is closer, all rescaled by width / sum, bit for bit.
TEST(Base, TouchingFullSizeBaseIsTheRowOfTheSizeLaw) {
  const SizeLaw sizes;
  const double width = 78.196;
  const std::uint64_t seed = 11;
  Random rng(derive_seed(seed, 0));
  std::vector<double> d;
  double total = 0;
  while (total < width) d.push_back(rng.uniform(sizes.d_min, sizes.d_max)), total += d.back();
  if (std::abs(total - d.back() - width) < std::abs(total - width)) total -= d.back(), d.pop_back();
  const std::vector<Grain> row = make_base(width, sizes, seed, BaseOptions{0, 1});
  const std::vector<Grain> plain = make_base(width, sizes, seed);
  ASSERT_EQ(row.size(), d.size());
  ASSERT_EQ(plain.size(), d.size());
  double x = 0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    const double dk = d[k] * (width / total);
    EXPECT_EQ(row[k].radius, dk / 2) << k;
    EXPECT_EQ(row[k].x, x + dk / 2) << k;
    EXPECT_EQ(row[k].mass, dk * dk / sizes.mean_d2()) << k;
    EXPECT_EQ(plain[k].radius, row[k].radius) << k;
    EXPECT_EQ(plain[k].x, row[k].x) << k;
    x += dk;
  }
}

// The mobile grains follow the size law: diameters in [d_min, d_max] with the
// uniform law's mean (d_min + d_max) / 2 within 4 standard errors
// ((d_max - d_min) / sqrt(12 N)), masses d^2 / <d^2> with
// <d^2> = (d_max^3 - d_min^3) / (3 (d_max - d_min)).  Only the deposition is
// looked at: a short FIRE budget ends the preparation.
TEST(SizeLawOptions, MobileDiametersAreUniformOnTheGivenRange) {
  PrepareOptions o = small(Protocol::RL, 5);
  o.grains = 300;
  o.flow_rule = FlowRule::fire_quench;
  o.relax.max_steps = 100;
  o.sizes = SizeLaw{0.9, 1.3};
  const double mean_d2 = (1.3 * 1.3 * 1.3 - 0.9 * 0.9 * 0.9) / (3 * 0.4);  // 1.22333
  const Preparation prep = prepare_layer(o);
  double sum = 0;
  int mobile = 0;
  for (const Grain& g : prep.packing.grains) {
    if (g.fixed) continue;
    const double d = 2 * g.radius;
    EXPECT_GE(d, 0.9);
    EXPECT_LE(d, 1.3);
    EXPECT_NEAR(g.mass, d * d / mean_d2, 1e-12);
    sum += d, ++mobile;
  }
  ASSERT_EQ(mobile, 300);
  EXPECT_NEAR(sum / mobile, 1.1, 4 * 0.4 / std::sqrt(12.0 * mobile));
  EXPECT_EQ(prep.packing.meta.get("d_min"), setting_text(0.9));
  // A base gap as wide as the smallest grain would let it through: refused.
  o.base.gap = 0.9;
  try {
    prepare_layer(o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--base-gap must be below d_min", 0), 0u) << e.what();
  }
}
