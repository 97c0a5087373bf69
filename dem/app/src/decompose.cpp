// dem-layer decompose ENSEMBLE --out DIR: the normal and tangential parts R_n,
// R_t of an ensemble's responses (dem_response/load_parts.hpp), as two profile
// CSVs (theta 0 and 90, header load_part) that orthofit fits like any other.
#include "dem_app/commands.hpp"
#include "dem_app/options.hpp"
#include "dem_response/load_parts.hpp"

#include "granular_io/command_line.hpp"

#include <iostream>
#include <string>
#include <vector>

namespace granular::dem {

namespace {

int decompose_main(int argc, const char* const* argv) {
  CommandLine cl("dem-layer decompose",
                 "Normal and tangential parts of an ensemble's responses: sigma(theta) = cos(theta) R_n + sin(theta) R_t,\n"
                 "split by least squares at each load point, averaged over load points and realizations\n"
                 "(errors over realizations). Writes DIR/profile_theta+000.csv (R_n) and profile_theta+090.csv (R_t).");
  EnsembleArgs args;
  LoadPartOptions o;
  args.declare(cl);
  cl.option("theta", "the theta to split, deg (default: every theta of the records)", o.theta_deg);
  if (!cl.parse(argc, argv)) return 0;
  const std::string& dir = args.folder("decompose");
  const std::string& out = args.out;
  const std::vector<Profile> profiles = read_ensemble_profiles(dir);
  const ResponseSetup setup = ensemble_setup(profiles);
  Header base = profiles.front().header;
  o.kernel = setup.kernel;
  o.w_over_d = setup.w_over_d;
  o.grid_spacing = setup.grid_spacing;
  base.set("command", cl.invocation());
  base.set("decomposed_from", dir);
  const LoadParts parts = load_part_profiles(read_records(dir), o, base);
  const auto files = write_profiles(out, {parts.normal, parts.tangential});
  std::cout << "load points split: " << parts.load_points << " (" << parts.undetermined
            << " without two accepted theta), theta used:";
  for (double t : parts.theta_deg) std::cout << ' ' << format_double(t);
  std::cout << "\nsuperposition residual (max |mean - cos R_n - sin R_t|, F0/h) per theta:";
  for (double r : parts.superposition_residual) std::cout << ' ' << format_double(r);
  std::cout << "\n";
  for (const auto& f : files) std::cout << "wrote " << f << "\n";
  return 0;
}

}  // namespace

int run_decompose_command(int argc, const char* const* argv) {
  return run_main("dem-layer decompose", [&] { return decompose_main(argc, argv); });
}

}  // namespace granular::dem
