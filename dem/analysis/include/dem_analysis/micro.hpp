// Microscopic statistics of a static layer: volume fraction and
// coordination in the bulk and versus height, rattlers under gravity, friction
// mobilisation, and the contact-angle distribution with its Fourier fit.
// Rules (also in dem/analysis/README.md):
//  - a contact counts when it is listed with fn > 0;
//  - base level: mean top (y + R) of the fixed grains; surface level: mean
//    top of the surface grains (nothing above them, surface_grains());
//    the bulk is the band [base + exclude_base, surface - exclude_surface];
//  - phi: disc area inside a band (exact disc-strip intersections) over its
//    area; Z: contacts per mobile grain whose centre is in the band; bulk
//    contacts (mobilisation, angles) are those whose contact point is in it,
//    and so are a height bin's (its fabric);
//  - angles: of the contact normal from n, positive toward +t, each contact
//    counted as both n and -n, so the distribution is pi-periodic.
#pragma once

#include "dem_core/packing.hpp"

#include <array>
#include <cstddef>
#include <limits>
#include <vector>

namespace granular::dem {

struct MicroOptions {
  double exclude_base = 3;     // <d> above the base level left out of the bulk
  double exclude_surface = 3;  // <d> below the surface level left out
  double profile_bin = 1;      // <d>, height bins of the profiles
  double rattler_load = 0.01;  // see find_rattlers
  double sliding_tolerance = 1e-6;  // |ft| >= (1 - tol) mu fn: at the threshold
  int mobilisation_bins = 20;  // histogram of |ft| / (mu fn) on [0, 1]
  int angle_bins = 36;         // histogram of contact angles on [-180, 180)
};

// Grains with no other mobile grain above them that overlaps them in t
// (|dx| < R_g + R_k and y_k > y_g): the top layer.
std::vector<std::size_t> surface_grains(const Packing& packing);

// The top-layer grain held by at least min_contacts contacts whose x is
// nearest to x_target (periodic): the default loaded grain of a response.
// Throws std::runtime_error if there is none.
std::size_t surface_grain_near(const Packing& packing, double x_target, int min_contacts = 3);

// Rattlers under gravity, by two rules iterated to convergence:
//  (a) a grain that carries only its own weight: the contacts that push it
//      along gravity (from above) total less than rattler_load m g;
//  (b) then, repeatedly, a grain left with fewer than 2 contacts with
//      non-rattlers (fixed grains count as non-rattlers), the usual rule of
//      gravity-free packings (Radjai and Dubois, ch. 6).
// Rule (a) uses the actual forces once; iterating it would peel the layer
// from the top, since every grain below a removed one would qualify next.
std::vector<char> find_rattlers(const Packing& packing, double rattler_load = 0.01);

// Fourier fit of the pi-periodic contact-angle density to 4th order:
// P(a) = (1/2pi) [1 + a2 cos 2(a - theta2) + a4 cos 4(a - theta4)], from the
// exact angular moments of the contacts.  Lobes: the maxima of P in one
// period, gaps: the minima (NaN when P has only one of each), in (-90, 90].
struct FabricFit {
  double c2 = 0, s2 = 0, c4 = 0, s4 = 0;  // <cos 2a>, <sin 2a>, <cos 4a>, <sin 4a>
  double a2 = 0, theta2_deg = 0, a4 = 0, theta4_deg = 0;
  std::array<double, 2> lobes_deg{}, gaps_deg{};
  double density(double angle_rad) const;
};
FabricFit fit_fabric(double c2, double s2, double c4, double s4);

// One height bin.  Its contacts are those whose contact point lies in the
// bin (the bulk's rule): their fabric <cos 2a>, <sin 2a>, their mean
// mobilisation |ft| / (mu fn) and the fraction of them mobilised beyond 0.9,
// NaN without contacts (or in a sample written before they were kept).
struct ProfileRow {
  double y_lo = 0, y_hi = 0;  // above the base level
  double phi = 0, Z = 0;
  long grains = 0;
  long contacts = 0;
  double c2 = std::numeric_limits<double>::quiet_NaN(), s2 = std::numeric_limits<double>::quiet_NaN();
  double mobilisation = std::numeric_limits<double>::quiet_NaN();
  double above_09 = std::numeric_limits<double>::quiet_NaN();
};

struct SnapshotMicro {
  // The bulk band lies between the mean top of the base grains and the mean
  // top of the surface grains; h is layer_thickness(), the h of the profiles.
  double base_level = 0, surface_level = 0, h = 0;
  double phi = 0, Z = 0, Z_star = 0, rattler_fraction = 0;
  long bulk_grains = 0, bulk_contacts = 0;
  double mobilisation = 0, above_09 = 0, at_threshold = 0;
  std::vector<double> mobilisation_density;  // per unit ratio, bins on [0, 1]
  std::vector<double> angle_density;         // per radian, bins on [-pi, pi)
  FabricFit fabric;
  std::vector<ProfileRow> profile;
};

SnapshotMicro analyse_microstructure(const Packing& packing, const MicroOptions& options = {});

}  // namespace granular::dem
