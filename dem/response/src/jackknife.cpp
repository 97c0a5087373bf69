#include "dem_response/jackknife.hpp"

#include <stdexcept>

namespace granular::dem {

std::vector<JackknifeSet> jackknife_sets(const std::vector<RealizationRecord>& records, const ResponseSetup& setup,
                                         const Header& header_base) {
  std::vector<const RealizationRecord*> at_rest;
  for (const auto& r : records)
    if (r.at_rest) at_rest.push_back(&r);
  if (at_rest.size() < 2)
    throw std::runtime_error("a jackknife needs at least two static packings (found " +
                             std::to_string(at_rest.size()) + ")");
  std::vector<JackknifeSet> sets;
  for (const RealizationRecord* out : at_rest) {
    std::vector<RealizationRecord> others;
    for (const RealizationRecord* r : at_rest)
      if (r != out) others.push_back(*r);
    Header h = header_base;
    h.set("jackknife_left_out", out->index);
    sets.push_back({out->index, ensemble_profiles(others, setup, h)});
  }
  return sets;
}

}  // namespace granular::dem
