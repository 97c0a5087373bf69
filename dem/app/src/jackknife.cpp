// dem-layer jackknife ENSEMBLE --out DIR [--groups G]: the ensemble's
// profiles without each static packing (or each group of them) in turn
// (dem_response/jackknife.hpp), one folder each, for fits whose spread over
// the sets is the jackknife error of the moduli.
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
                 "jackknife_left_out). With --groups G (below the number n of static packings) the packings in\n"
                 "realization order form G contiguous groups, each left out in turn (DIR/without_gNNN/): G sets\n"
                 "instead of n, for large ensembles. Fit each set like the ensemble; the jackknife error of a fitted\n"
                 "number f is sqrt((G-1)/G sum (f_g - mean f)^2) over the G sets (G = n for delete-one;\n"
                 "fit/study/scripts/jackknife_fits.py does both).");
  EnsembleArgs args;
  args.declare(cl);
  int groups = 0;
  cl.option("groups", "groups of packings left out in turn; 0: one packing at a time (default 0)", groups);
  if (!cl.parse(argc, argv)) return 0;
  if (groups < 0) throw UsageError("--groups must be >= 0, not " + std::to_string(groups));
  const std::string& dir = args.folder("jackknife");
  const std::string& out = args.out;
  const std::vector<Profile> profiles = read_ensemble_profiles(dir);
  const ResponseSetup setup = ensemble_setup(profiles);
  Header base = profiles.front().header;
  base.set("command", cl.invocation());
  base.set("jackknife_of", dir);
  const auto sets = jackknife_sets(read_records(dir), setup, base, groups);
  // Each set into a folder renamed when whole (no PNG: a set is for fitting), so an interrupted run
  // leaves only whole sets.
  const bool grouped = sets.front().left_out.size() > 1;
  for (std::size_t g = 0; g < sets.size(); ++g) {
    const auto& s = sets[g];
    char name[32];
    if (grouped) std::snprintf(name, sizeof name, "without_g%03zu", g);
    else std::snprintf(name, sizeof name, "without_r%06d", s.left_out.front());
    const std::string final_dir = out + "/" + name, partial = final_dir + ".partial";
    std::filesystem::remove_all(partial);
    make_directories(partial);
    for (const Profile& p : s.profiles) write_profile(partial + "/" + profile_file_name(p.header.number("theta_deg")), p);
    std::filesystem::remove_all(final_dir);
    std::filesystem::rename(partial, final_dir);
  }
  std::size_t packings = 0;
  for (const auto& s : sets) packings += s.left_out.size();
  std::cout << sets.size() << " jackknife sets of " << packings << " static packings, each leaving out "
            << (grouped ? "a group of " + format_double(double(packings) / double(sets.size())) + " on average" : "one")
            << ", in " << out << "\n";
  return 0;
}

}  // namespace

int run_jackknife_command(int argc, const char* const* argv) {
  return run_main("dem-layer jackknife", [&] { return jackknife_main(argc, argv); });
}

}  // namespace granular::dem
