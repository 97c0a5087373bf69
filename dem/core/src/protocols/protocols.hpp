// The deposition protocols, one file each; make_deposition() picks one.
#pragma once

#include "dem_core/deposition.hpp"

namespace granular::dem {

// What every protocol holds: its options, the box width, the random stream.
class DepositionProtocol : public Deposition {
protected:
  DepositionProtocol(const PrepareOptions& o, double width, Random& rng) : o_(o), width_(width), rng_(rng) {}
  // Counted progress: deposited of o.grains.
  void report(long deposited) const {
    if (o_.counted_progress) o_.counted_progress("deposition", deposited, o_.grains);
  }
  const PrepareOptions& o_;
  double width_;
  Random& rng_;
};

std::unique_ptr<Deposition> make_grain_by_grain(const PrepareOptions& o, double width, Random& rng);
std::unique_ptr<Deposition> make_strict_grain_by_grain(const PrepareOptions& o, double width, Random& rng);
std::unique_ptr<Deposition> make_showers(const PrepareOptions& o, double width, Random& rng);
std::unique_ptr<Deposition> make_rain(const PrepareOptions& o, double width, Random& rng);

}  // namespace granular::dem
