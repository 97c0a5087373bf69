// The graded model's families by name, with the number of their extra
// parameters: the one list that orthofit (GradingFamily) and the study (its
// parameter file, its cost model) read.  Plain C++, no library needed.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

namespace granular {

// What a family follows of the DEM layer, measured by height (dem-layer
// micro's micro_profiles.csv): nothing, one quantity the user names
// (orthofit --profile-quantity), or the two moments of the contact fabric.
enum class MeasuredInput { nothing, quantity, fabric };

struct GradingCatalogEntry {
  std::string_view name;
  std::size_t n_extra;  // parameters beside the bulk's four
  MeasuredInput follows = MeasuredInput::nothing;
  bool follows_measurement() const { return follows != MeasuredInput::nothing; }
};

inline constexpr std::array<GradingCatalogEntry, 11> grading_catalog{{
    {"surface", 2},
    {"surface-shear", 3},
    {"power", 2},
    {"linear", 1},
    {"rotation", 1},
    {"linear-rotation", 2},
    {"anisotropy", 1},
    {"linear-anisotropy", 2},
    {"skin", 3},
    {"measured", 1, MeasuredInput::quantity},
    {"fabric", 2, MeasuredInput::fabric},
}};

// The entry of `name`; nullptr for a name not in the catalog.
inline const GradingCatalogEntry* grading_catalog_entry(std::string_view name) {
  for (const GradingCatalogEntry& e : grading_catalog)
    if (e.name == name) return &e;
  return nullptr;
}

// The names of the entries that `keep` accepts, joined by `separator`.
template <class Keep>
std::string grading_names_where(std::string_view separator, Keep keep) {
  std::string text;
  for (const GradingCatalogEntry& e : grading_catalog)
    if (keep(e)) text += (text.empty() ? "" : std::string(separator)) + std::string(e.name);
  return text;
}

// The names joined by `separator` ("|" for a deal.II Patterns::Selection);
// without those that follow a measured profile when `with_followers` is false.
inline std::string grading_names_joined(std::string_view separator, bool with_followers = true) {
  return grading_names_where(separator, [&](const GradingCatalogEntry& e) { return with_followers || !e.follows_measurement(); });
}

}  // namespace granular
