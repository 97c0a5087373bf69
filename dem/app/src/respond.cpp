// dem-layer respond: base-force profiles of one static snapshot under a point overload.
#include "dem_app/commands.hpp"
#include "dem_app/options.hpp"

#include "dem_core/preparation.hpp"
#include "dem_core/settings.hpp"
#include "dem_response/ensemble.hpp"
#include "granular_io/atomic_file.hpp"
#include "granular_io/command_line.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>
#include <vector>

namespace granular::dem {

namespace {

int respond_main(int argc, const char* const* argv) {
  CommandLine cl("dem-layer respond", "Response of a static layer (snapshot) to a point overload: base-force profiles.");
  std::vector<std::string> inputs;
  std::string out = "response";
  double offset = -1;
  ResponseArgs ra;
  cl.positional("SNAPSHOT", "packing snapshot written by dem-layer prepare", inputs);
  ra.declare(cl);
  cl.option("offset", "position of the first load target along t, <d> (default: half the spacing of the targets)", offset);
  cl.option("out", "output folder", out);
  if (!cl.parse(argc, argv)) return 0;
  if (inputs.size() != 1) throw UsageError("respond takes one snapshot");
  const ResponseSetup s = ra.get();
  require_writable_output(out, "--out", true);
  const Packing p = read_static_snapshot(inputs[0]);
  const std::uint64_t seed = std::stoull(p.meta.get_or("seed", "0"));  // checked by read_snapshot
  Header base = profile_header(preparation_settings(p), s, seed, cl.invocation());
  base.set("snapshot", inputs[0]);
  RealizationRecord rec = respond_packing(p, s, offset);
  rec.settings = record_settings(base);
  rec.command = cl.invocation();
  if (!rec.at_rest)
    throw std::runtime_error("snapshot '" + inputs[0] + "' does not relax to the responses' tight equilibrium: no response");
  const std::vector<Profile> profiles = ensemble_profiles({rec}, s, base);
  // Everything is computed: only now the output folder appears.
  make_directories(out);
  write_record(out + "/responses.txt", rec);
  const auto files = write_profiles(out, profiles);
  int ok = 0, bad = 0;
  for (const auto& b : rec.responses) (b.ok ? ok : bad)++;
  std::cout << "responses: " << ok << " accepted, " << bad << " discarded, " << rec.missing_positions
            << " positions without a qualifying grain\n";
  for (const auto& f : files) std::cout << "wrote " << f << "\n";
  return 0;
}

}  // namespace

int run_respond_command(int argc, const char* const* argv) {
  return run_main("dem-layer respond", [&] { return respond_main(argc, argv); });
}

}  // namespace granular::dem
