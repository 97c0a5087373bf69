// Fields on a regular (t, n) grid as a VTU file for ParaView: the points, one
// quad per grid cell, and named point data (scalars, or 2-vectors written as
// 3-vectors).  Used by dem-layer fields and crosscheck, which write DEM and
// continuum fields on the same grid.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace granular {

struct GridVtu {
  std::size_t nt = 0, nn = 0;   // row-major in t: index j * nt + i
  std::vector<double> t, n;     // coordinates of every point
  std::vector<std::pair<std::string, std::vector<double>>> scalars;
  std::vector<std::pair<std::string, std::pair<std::vector<double>, std::vector<double>>>> vectors;
  // Writes atomically; throws std::invalid_argument if an array has the wrong size.
  void write(const std::string& path) const;
};

}  // namespace granular
