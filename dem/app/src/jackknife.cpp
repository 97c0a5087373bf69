// dem-layer jackknife ENSEMBLE --out DIR: the ensemble's profiles without
// each static packing in turn (dem_response/jackknife.hpp), one folder each,
// for fits whose spread over the sets is the jackknife error of the moduli.
#include "dem_app/commands.hpp"
#include "dem_app/options.hpp"
#include "dem_response/jackknife.hpp"

#include "granular_io/atomic_file.hpp"
#include "granular_io/command_line.hpp"
#include "granular_io/profile.hpp"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace granular::dem {

namespace {

int jackknife_main(int argc, const char* const* argv) {
  CommandLine cl("dem-layer jackknife",
                 "Delete-one jackknife over the packings of an ensemble: for each static packing r, the ensemble's\n"
                 "profiles as if r had never been made, in DIR/without_rNNNNNN/profile_theta*.csv (header\n"
                 "jackknife_left_out). Fit each set like the ensemble; the jackknife error of a fitted number f is\n"
                 "sqrt((n-1)/n sum (f_r - mean f)^2) over the n sets (fit/study/scripts/jackknife_fits.py does both).");
  EnsembleArgs args;
  args.declare(cl);
  if (!cl.parse(argc, argv)) return 0;
  const std::string& dir = args.folder("jackknife");
  const std::string& out = args.out;
  const std::vector<Profile> profiles = read_ensemble_profiles(dir);
  const ResponseSetup setup = ensemble_setup(profiles);
  Header base = profiles.front().header;
  base.set("command", cl.invocation());
  base.set("jackknife_of", dir);
  const auto sets = jackknife_sets(read_records(dir), setup, base);
  // Each set into a folder renamed when whole (no PNG: a set is for fitting), so an interrupted run
  // leaves only whole sets.
  for (const auto& s : sets) {
    char name[32];
    std::snprintf(name, sizeof name, "without_r%06d", s.left_out);
    const std::string final_dir = out + "/" + name, partial = final_dir + ".partial";
    std::filesystem::remove_all(partial);
    make_directories(partial);
    for (const Profile& p : s.profiles) write_profile(partial + "/" + profile_file_name(p.header.number("theta_deg")), p);
    std::filesystem::remove_all(final_dir);
    std::filesystem::rename(partial, final_dir);
  }
  std::cout << sets.size() << " jackknife sets of " << sets.size() - 1 << " packings in " << out << "\n";
  return 0;
}

}  // namespace

int run_jackknife_command(int argc, const char* const* argv) {
  return run_main("dem-layer jackknife", [&] { return jackknife_main(argc, argv); });
}

}  // namespace granular::dem
