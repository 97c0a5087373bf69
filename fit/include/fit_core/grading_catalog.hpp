// The graded model's families by name, with the number of their extra
// parameters: the one list that orthofit (GradingFamily) and the study (its
// parameter file, its cost model) read.  Plain C++, no library needed.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>

namespace granular {

struct GradingCatalogEntry {
  std::string_view name;
  std::size_t n_extra;  // parameters beside the bulk's four
  bool follows_profile = false;  // needs a measured height profile (GradingFamily::named)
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
    {"measured", 1, true},
    {"fabric", 2, true},
}};

// The entry of `name`; nullptr for a name not in the catalog.
inline const GradingCatalogEntry* grading_catalog_entry(std::string_view name) {
  for (const GradingCatalogEntry& e : grading_catalog)
    if (e.name == name) return &e;
  return nullptr;
}

// The names joined by `separator` ("|" for a deal.II Patterns::Selection);
// without those that follow a measured profile when `with_followers` is false.
inline std::string grading_names_joined(std::string_view separator, bool with_followers = true) {
  std::string text;
  for (const GradingCatalogEntry& e : grading_catalog)
    if (with_followers || !e.follows_profile) text += (text.empty() ? "" : std::string(separator)) + std::string(e.name);
  return text;
}

}  // namespace granular
