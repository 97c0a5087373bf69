// Microstructure statistics on hand-built packings whose phi, Z, angles,
// mobilisation and rattlers are known by construction.
#include "dem_analysis/micro.hpp"
#include "dem_analysis/synthetic_packing.hpp"
#include "test_analysis_fixtures.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace granular::dem {
namespace {

using testing::contact;
using testing::disc;

constexpr double R = 0.5005;  // lattice spacing 1: overlaps of 1e-3

// Square lattice, columns x rows mobile grains on a fixed row; the friction
// mobilisation of every contact is set by the column of grain i (period 4):
// 0.2, 0.5, 0.95, 1.0 (mean 0.6625, 1/2 above 0.9, 1/4 at the threshold).
Packing square_lattice(int columns, int rows) {
  Packing p;
  p.width = columns;
  const double ratio[4] = {0.2, 0.5, 0.95, 1.0};
  auto index = [&](int i, int j) { return static_cast<long>(j * columns + (i + columns) % columns); };
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i < columns; ++i) {
      p.grains.push_back(disc(i + 0.5, 0.5 + j, R, j == 0, 1.0));
      p.grains.back().id = index(i, j);
    }
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i < columns; ++i) {
      const double fn = 1.0, ft = ratio[i % 4] * p.law.mu * fn * (j % 2 ? 1 : -1);
      if (j > 0) p.contacts.push_back(contact(index(i, j), index(i + 1, j), fn, ft));
      if (j < rows) p.contacts.push_back(contact(index(i, j), index(i, j + 1), fn, ft));
    }
  return p;
}

TEST(Micro, SquareLatticeHasKnownPhiZAnglesAndMobilisation) {
  const Packing p = square_lattice(8, 12);
  // Rows at y = 0.5 + j; horizontal contact points at y_j, vertical ones at
  // y_j + 0.5.  A band [3.25, 10.25) holds rows 3..9 of grains and of both
  // contact kinds, 7 whole periods: phi = pi R^2, Z = 4, equal numbers of
  // contacts at 0 and 90 deg.
  MicroOptions o;
  const double base_level = 0.5 + R, surface_level = 12.5 + R;
  o.exclude_base = 3.25 - base_level;
  o.exclude_surface = surface_level - 10.25;
  const SnapshotMicro m = analyse_microstructure(p, o);
  EXPECT_NEAR(m.base_level, base_level, 1e-14);
  EXPECT_NEAR(m.surface_level, surface_level, 1e-14);
  EXPECT_NEAR(m.phi, M_PI * R * R, 1e-12);
  EXPECT_EQ(m.bulk_grains, 7 * 8);
  EXPECT_DOUBLE_EQ(m.Z, 4.0);
  EXPECT_EQ(m.bulk_contacts, 2 * 7 * 8);
  EXPECT_NEAR(m.mobilisation, 0.6625, 1e-12);
  EXPECT_NEAR(m.above_09, 0.5, 1e-15);
  EXPECT_NEAR(m.at_threshold, 0.25, 1e-15);
  // <cos 4a> = 1, <cos 2a> = (1 - 1)/2 = 0: P = (1 + 2 cos 4a) / 2pi,
  // lobes along n and t, gaps at +-45 deg.
  EXPECT_NEAR(m.fabric.a2, 0, 1e-12);
  EXPECT_NEAR(m.fabric.a4, 2, 1e-12);
  EXPECT_NEAR(m.fabric.lobes_deg[0], 0, 0.011);
  EXPECT_NEAR(m.fabric.lobes_deg[1], 90, 0.011);
  EXPECT_NEAR(m.fabric.gaps_deg[0], -45, 0.011);
  EXPECT_NEAR(m.fabric.gaps_deg[1], 45, 0.011);
  // Histogram: half of the weight in the bins at 0 and 180 deg, half at +-90.
  const double bin = 2 * M_PI / o.angle_bins;
  double total = 0;
  for (double d : m.angle_density) total += d * bin;
  EXPECT_NEAR(total, 1.0, 1e-12);
  EXPECT_NEAR(m.angle_density[18] * bin, 0.25, 1e-12);  // [0, 10) deg
  // Mobilisation histogram: a quarter in each of the bins of 0.2, 0.5, 0.95, 1.
  EXPECT_NEAR(m.mobilisation_density[4] / o.mobilisation_bins, 0.25, 1e-12);
  EXPECT_NEAR(m.mobilisation_density[19] / o.mobilisation_bins, 0.5, 1e-12);
  // Profile: one row per unit height; interior rows have phi = pi R^2 (the
  // bins [k, k+1) above the base level cut each disc the same way) and Z = 4.
  ASSERT_EQ(m.profile.size(), 12u);
  EXPECT_NEAR(m.profile[5].phi, M_PI * R * R, 1e-9);
  EXPECT_EQ(m.profile[5].grains, 8);
  EXPECT_DOUBLE_EQ(m.profile[5].Z, 4.0);
  EXPECT_DOUBLE_EQ(m.profile[11].Z, 3.0);  // top row
}

// The fabric by height: in the square lattice each unit bin above the base
// holds the horizontal contacts of one row (a = 90 deg, cos 2a = -1) and the
// vertical ones above it (a = 0, +1), 8 each: <cos 2a> = 0.  Without the
// horizontal contacts of rows 7 and up, the bins from 6 on hold vertical
// contacts alone: <cos 2a> = 1; the top bin (row 12, nothing above) none.
// The mobilisation of each contact is set by its column: every bin holds
// whole periods of the four columns.
TEST(Micro, FabricByHeightCountsTheContactsWhosePointIsInTheBin) {
  Packing p = square_lattice(8, 12);
  const auto upper_horizontal = [&](const Contact& c) {
    const double yi = p.grains[static_cast<std::size_t>(c.i)].y, yj = p.grains[static_cast<std::size_t>(c.j)].y;
    return yi == yj && yi > 7;
  };
  p.contacts.erase(std::remove_if(p.contacts.begin(), p.contacts.end(), upper_horizontal), p.contacts.end());
  const SnapshotMicro m = analyse_microstructure(p, MicroOptions{});
  ASSERT_EQ(m.profile.size(), 12u);
  for (std::size_t b = 0; b < 11; ++b) {
    EXPECT_EQ(m.profile[b].contacts, b < 6 ? 16 : 8) << b;
    EXPECT_NEAR(m.profile[b].c2, b < 6 ? 0.0 : 1.0, 1e-12) << b;
    EXPECT_NEAR(m.profile[b].s2, 0.0, 1e-12) << b;
    // Mobilisation by the column of grain i, the same in every row: 0.6625,
    // half of the contacts beyond 0.9 (columns of 0.95 and 1.0).
    EXPECT_NEAR(m.profile[b].mobilisation, 0.6625, 1e-12) << b;
    EXPECT_DOUBLE_EQ(m.profile[b].above_09, 0.5) << b;
  }
  EXPECT_EQ(m.profile[11].contacts, 0);
  EXPECT_TRUE(std::isnan(m.profile[11].c2));
  EXPECT_TRUE(std::isnan(m.profile[11].above_09));
}

TEST(Micro, TriangularLatticeIsIsotropicToFourthOrderWithZSix) {
  LatticePackingOptions lo;
  lo.columns = 10;
  lo.rows = 14;
  lo.jitter = 0;
  lo.radius_min = lo.radius_max = R;
  const Packing p = triangular_lattice_packing(lo);
  // Rows at y_j = 0.5 + j sqrt(3)/2; horizontal contact points at y_j, the
  // two diagonal families at y_j + sqrt(3)/4.  Band [y_3 - 0.2, y_10 - 0.2):
  // 7 whole rows of each; phi = pi R^2 / (sqrt(3)/2).
  const double rh = std::sqrt(3.0) / 2, base_level = 0.5 + R, surface_level = 0.5 + 14 * rh + R;
  MicroOptions o;
  o.exclude_base = 0.5 + 3 * rh - 0.2 - base_level;
  o.exclude_surface = surface_level - (0.5 + 10 * rh - 0.2);
  const SnapshotMicro m = analyse_microstructure(p, o);
  EXPECT_NEAR(m.phi, M_PI * R * R / rh, 1e-12);
  EXPECT_EQ(m.bulk_grains, 70);
  EXPECT_DOUBLE_EQ(m.Z, 6.0);
  EXPECT_EQ(m.bulk_contacts, 3 * 70);
  // Contacts at 90 and +-30 deg from n: every moment of order 2 and 4 vanishes.
  EXPECT_NEAR(m.fabric.a2, 0, 1e-12);
  EXPECT_NEAR(m.fabric.a4, 0, 1e-12);
}

TEST(Micro, RattlerRuleOnAHandBuiltHeap) {
  //             F   I
  //         C  E   H
  //       A  B   G
  //     b0  b1  b2  b3       (fixed; alpha = 0, m g = 1, every fn = 0.5)
  // (a) nothing pushes C (supported by A, B; E leans on it sideways), F or I
  //     down: they carry only their own weight.
  // (b) E is held by B alone once C and F are out; H by G alone once I is
  //     out; then G by b3 alone.  A and B keep two base contacts each.
  Packing p;
  p.width = 20;
  const double h = std::sqrt(3.0) / 2;
  p.grains = {disc(0, 0.5, 0.5, true),  disc(1, 0.5, 0.5, true),  disc(2, 0.5, 0.5, true),
              disc(3, 0.5, 0.5, true),                                                     // b0..b3: 0-3
              disc(0.5, 0.5 + h), disc(1.5, 0.5 + h),                                      // A 4, B 5
              disc(1.0, 0.5 + 2 * h), disc(2.0, 0.5 + 2 * h), disc(2.5, 0.5 + 3 * h),      // C 6, E 7, F 8
              disc(3.5, 0.5 + h), disc(3.0, 0.5 + 2 * h), disc(3.5, 0.5 + 3 * h)};         // G 9, H 10, I 11
  for (std::size_t k = 0; k < p.grains.size(); ++k) p.grains[k].id = static_cast<long>(k);
  const std::vector<std::pair<long, long>> pairs{{0, 4}, {1, 4}, {1, 5}, {2, 5}, {4, 6},  {5, 6},
                                                 {5, 7}, {6, 7}, {7, 8}, {3, 9}, {9, 10}, {10, 11}};
  for (auto [i, j] : pairs) p.contacts.push_back(contact(i, j, 0.5, 0.0));
  const std::vector<char> rattler = find_rattlers(p);
  const std::vector<char> expected{0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1};
  EXPECT_EQ(rattler, expected);
  // A contact that carries nothing (fn = 0) does not count: B then holds on b1 only.
  p.contacts[3].fn = 0;
  EXPECT_TRUE(find_rattlers(p)[5]);
}

TEST(Micro, SurfaceGrainsAndTheDefaultLoadedGrain) {
  const Packing p = square_lattice(8, 6);
  std::vector<std::size_t> top = surface_grains(p);
  std::sort(top.begin(), top.end());
  ASSERT_EQ(top.size(), 8u);
  for (std::size_t k = 0; k < 8; ++k) EXPECT_EQ(top[k], 6 * 8 + k);  // the top row
  EXPECT_EQ(surface_grain_near(p, 3.4), 6u * 8 + 3);                 // x = 3.5
  EXPECT_EQ(surface_grain_near(p, 7.9), 6u * 8 + 7);
  EXPECT_THROW(surface_grain_near(p, 3.4, 4), std::runtime_error);  // top grains have 3 contacts
}

TEST(Micro, FabricFitExtrema) {
  // P ~ 1 + 0.4 cos 2(a - 20 deg): one lobe at 20 deg, one gap at -70 deg.
  const double t = 20 * M_PI / 180;
  const FabricFit f = fit_fabric(0.2 * std::cos(2 * t), 0.2 * std::sin(2 * t), 0, 0);
  EXPECT_NEAR(f.a2, 0.4, 1e-14);
  EXPECT_NEAR(f.theta2_deg, 20, 1e-12);
  EXPECT_NEAR(f.lobes_deg[0], 20, 0.011);
  EXPECT_TRUE(std::isnan(f.lobes_deg[1]));
  EXPECT_NEAR(f.gaps_deg[0], -70, 0.011);
}

TEST(Micro, RejectsAThinLayer) {
  EXPECT_THROW(analyse_microstructure(square_lattice(8, 4)), std::runtime_error);  // h = 4 < 3 + 3
}

}  // namespace
}  // namespace granular::dem
