// The delete-one jackknife over the packings of an ensemble.  The packings
// are its independent samples (the positions of one packing are nearly
// uncorrelated, but a fit of the profiles is not a mean): set k is the
// ensemble's profiles computed as if static packing k had never been made.
// A quantity f fitted on each of the n sets has the jackknife standard error
// sqrt((n - 1) / n * sum_k (f_k - mean f)^2): the spread of the fitted moduli
// over packings, misfit and fit nonlinearity included, without assuming the
// profile errors that the fit's own covariance propagates.  For the mean
// profile itself it is exactly the standard error over packings.
#pragma once

#include "dem_response/ensemble.hpp"

#include <vector>

namespace granular::dem {

struct JackknifeSet {
  int left_out = 0;               // index of the record left out
  std::vector<Profile> profiles;  // one per theta, as ensemble_profiles(); header key jackknife_left_out
};

// One set per static record (needs at least two).  Throws otherwise.
std::vector<JackknifeSet> jackknife_sets(const std::vector<RealizationRecord>& records, const ResponseSetup& setup,
                                         const Header& header_base);

}  // namespace granular::dem
