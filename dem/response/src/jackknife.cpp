#include "dem_response/jackknife.hpp"

#include <stdexcept>

namespace granular::dem {

std::vector<JackknifeSet> jackknife_sets(const std::vector<RealizationRecord>& records, const ResponseSetup& setup,
                                         const Header& header_base, int groups) {
  std::vector<const RealizationRecord*> at_rest;
  for (const auto& r : records)
    if (r.at_rest) at_rest.push_back(&r);
  const int n = int(at_rest.size());
  if (n < 2) throw std::runtime_error("a jackknife needs at least two static packings (found " + std::to_string(n) + ")");
  if (groups < 0) throw std::invalid_argument("a jackknife needs a group count >= 0, not " + std::to_string(groups));
  const int g_count = groups == 0 || groups >= n ? n : groups;
  const auto group_of = [&](int i) { return int(static_cast<long>(i) * g_count / n); };
  std::vector<JackknifeSet> sets;
  for (int g = 0; g < g_count; ++g) {
    JackknifeSet set;
    std::vector<RealizationRecord> others;
    for (int i = 0; i < n; ++i)
      if (group_of(i) == g) set.left_out.push_back(at_rest[i]->index);
      else others.push_back(*at_rest[i]);
    std::string indices;
    for (int r : set.left_out) indices += (indices.empty() ? "" : " ") + std::to_string(r);
    Header h = header_base;
    h.set("jackknife_left_out", indices);
    h.set("jackknife_sets", g_count);
    set.profiles = ensemble_profiles(others, setup, h);
    sets.push_back(std::move(set));
  }
  return sets;
}

}  // namespace granular::dem
