// The microstructure of one packing as a small file (dem-micro-sample), so
// that an ensemble's microstructure can be aggregated, and the ensemble grown,
// without keeping its snapshots (1.2 MB each at 3600 grains; a sample is
// about 5 kB).  dem-layer ensemble --save-micro writes one per static
// realization; dem-layer micro reads samples and snapshots alike.  A sample
// records the MicroOptions it was computed with: aggregating samples made with
// other options is refused rather than mixed.
#pragma once

#include "dem_analysis/micro.hpp"
#include "granular_io/profile.hpp"

#include <string>

namespace granular::dem {

struct MicroSample {
  std::string source;       // the snapshot or realization it describes
  std::string preparation;  // GG, RL, ...
  std::string seed;         // of the packing, as its snapshot records it
  double alpha_deg = 0;
  MicroOptions options;
  SnapshotMicro micro;
};

// analyse_microstructure of a static packing, with its preparation (meta
// protocol), seed and alpha; source names it in the sample.
MicroSample micro_sample_of(const Packing& packing, const std::string& source, const MicroOptions& options);

// The options as header keys (also the keys of dem-layer micro's tables).
Header micro_options_header(const MicroOptions& options);
// "" when equal, else the first differing option: "exclude_base_over_d 3 (sample) vs 2".
std::string micro_options_difference(const MicroOptions& sample, const MicroOptions& wanted);

// Written atomically; every number reads back bit-identical.  header_extra
// (command, realization, ...) is written after the sample's own keys.
void write_micro_sample(const std::string& path, const MicroSample& sample, const Header& header_extra = {});
// Throws std::runtime_error naming the file and the problem.
MicroSample read_micro_sample(const std::string& path);
// True when path is a dem-micro-sample (its first line says so).
bool is_micro_sample(const std::string& path);

}  // namespace granular::dem
