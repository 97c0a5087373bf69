// The jackknife over the packings of an ensemble.  The packings are its
// independent samples (the positions of one packing are nearly uncorrelated,
// but a fit of the profiles is not a mean): a set is the ensemble's profiles
// computed as if some static packings had never been made.  Delete-one: set k
// leaves out packing k.  Grouped (delete-a-group, for large ensembles, whose
// n sets of n - 1 packings cost n^2): the n static packings in realization
// order form G contiguous groups of n / G (sizes differing by at most one),
// and set g leaves out group g.  A quantity f fitted on each of the G sets
// (G = n for delete-one) has the jackknife standard error
// sqrt((G - 1) / G * sum_g (f_g - mean f)^2): the spread of the fitted moduli
// over packings, misfit and fit nonlinearity included, without assuming the
// profile errors that the fit's own covariance propagates.  For the mean
// profile it is exactly the standard error over packings (delete-one) or over
// the group means (equal groups).
#pragma once

#include "dem_response/ensemble.hpp"

#include <vector>

namespace granular::dem {

struct JackknifeSet {
  std::vector<int> left_out;      // indices of the records left out (one for delete-one)
  std::vector<Profile> profiles;  // one per theta, as ensemble_profiles(); header keys jackknife_left_out
                                  // (the indices, blank-separated) and jackknife_sets
};

// Delete-one when groups is 0 or at least the number of static records,
// else `groups` groups.  Needs at least two static records; throws otherwise.
std::vector<JackknifeSet> jackknife_sets(const std::vector<RealizationRecord>& records, const ResponseSetup& setup,
                                         const Header& header_base, int groups = 0);

}  // namespace granular::dem
