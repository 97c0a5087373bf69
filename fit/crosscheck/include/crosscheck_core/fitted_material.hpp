// The fitted orthotropic material of one alpha, read from what orthofit
// writes: a fit JSON (`--json`, one fit), a scan JSON ({"fits": [...]}), or a
// scan table (`--table`, one row per alpha).
#pragma once

#include "fem_models/orthotropic.hpp"

#include <string>

namespace granular::crosscheck {

// The fit at alpha_deg (within 1e-9); a single-fit JSON must have that alpha.
// Throws std::runtime_error naming the file and what is missing or wrong.
OrthotropicMaterial read_fitted_material(const std::string& path, double alpha_deg);

}  // namespace granular::crosscheck
