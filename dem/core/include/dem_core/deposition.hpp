// A deposition protocol: fills an engine holding the base with the mobile
// grains.  One class per protocol (dem/core/src/protocols/), chosen by name
// through make_deposition(); each reads its own options from PrepareOptions.
#pragma once

#include "dem_core/engine.hpp"
#include "dem_core/preparation.hpp"
#include "dem_core/random.hpp"

#include <memory>
#include <vector>

namespace granular::dem {

// What a deposition reports besides the grains it added.
struct DepositionRecord {
  double max_overlap = 0;    // largest overlap seen at the checks, <d>
  int max_in_flight = 0;     // most grains in flight when a grain was released
  int release_timeouts = 0;  // grains released before their predecessors were at rest
  double mean_active = 0, mean_halo = 0;  // active set: integrated and halo grains per step
  bool stopped_flowing = false;  // the deposition stopped early because the layer flows
};

class Deposition {
public:
  virtual ~Deposition() = default;
  // Adds o.grains mobile grains (fewer if it stops in a flowing layer), ids
  // from e.size() on, and runs the dynamics until the last one has landed.
  virtual DepositionRecord deposit(Engine& e) = 0;
};

// The deposition of o.protocol in a box of the given width; rng draws every
// position and diameter.
std::unique_ptr<Deposition> make_deposition(const PrepareOptions& o, double width, Random& rng);

// Shared by the protocols.
namespace deposition {

// A grain of the size law: mass d^2 / <d^2>, inertia m R^2 / 2, at rest.
Grain make_grain(std::int64_t id, double diameter, const SizeLaw& sizes, double x, double y, bool fixed);

// Height of the surface (top of the highest grain) on bins of about
// bin_width along t; grains with skip[k] != 0 are left out.
class SurfaceProfile {
public:
  SurfaceProfile(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& r,
                 double width, double bin_width, const std::vector<char>& skip = {});
  // Highest top under the footprint [x - d/2, x + d/2].
  double ground(double x, double d) const;
  double highest() const;
  const std::vector<double>& tops() const { return top_; }

private:
  double width_, bin_w_;
  std::vector<double> top_;
};

// Largest overlap among the current contacts (a checkpoint, O(contacts)).
double max_overlap(const Engine& e);
// Largest speed among the mobile grains (with an active set: the active ones;
// the others are at rest).
double max_speed(const Engine& e);
// Number of mobile grains faster than speed.
int count_faster(const Engine& e, double speed);

}  // namespace deposition
}  // namespace granular::dem
