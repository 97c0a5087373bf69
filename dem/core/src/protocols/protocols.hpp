// The deposition protocols, one file each; make_deposition() picks one.
#pragma once

#include "dem_core/deposition.hpp"

namespace granular::dem {

std::unique_ptr<Deposition> make_grain_by_grain(const PrepareOptions& o, double width, Random& rng);
std::unique_ptr<Deposition> make_strict_grain_by_grain(const PrepareOptions& o, double width, Random& rng);
std::unique_ptr<Deposition> make_showers(const PrepareOptions& o, double width, Random& rng);
std::unique_ptr<Deposition> make_rain(const PrepareOptions& o, double width, Random& rng);

}  // namespace granular::dem
