// Ensembles of independent realizations: preparation, responses at several
// positions and every theta, one record file per finished realization
// (written atomically, so a restarted run skips what is done), then the
// ensemble-mean profiles.  Per-realization seeds are derive_seed(seed, r):
// the result depends neither on the number of threads or MPI ranks nor on
// --realizations, so a rerun with more realizations reuses the finished ones.
// Each record carries the result-changing settings (ensemble_fingerprint());
// a rerun whose settings differ is refused (SettingsConflict).
#pragma once

#include "dem_analysis/micro.hpp"
#include "dem_response/overload.hpp"
#include "dem_core/preparation.hpp"
#include "dem_response/profile_builder.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace granular::dem {

struct ResponseSetup {
  std::vector<double> theta_deg{0};
  int positions = 4;  // per packing, evenly spaced (reduced so that spacing >= h)
  ResponseOptions response;
  LoadRule load_rule;
  std::string kernel = "gaussian";
  double w_over_d = 6;
  double grid_spacing = 0.5;  // profile grid step, <d>
};

// One realization's results: status and the base-force responses.
struct RealizationRecord {
  int index = 0;
  std::uint64_t seed = 0;
  bool at_rest = false;
  double h = 0, width = 0;
  double F0 = 1;  // overload, <m> g (base-force changes are in units of F0)
  int positions = 0, missing_positions = 0;
  std::vector<BaseForceChange> responses;  // ok and discarded
  Header settings;                      // the settings that made it (ensemble_fingerprint())
  std::string command;
  double wall_seconds = 0;
  // CPU seconds of the thread that made it: its cost without the machine's
  // load (wall_seconds carries it).  Absent in records of earlier builds.
  std::optional<double> cpu_seconds;
};
// The base grains once (one line), then each response's force changes at 9
// decimals (5e-10 F0, below the 1e-7 F0 the responses relax to): a 3600-grain
// record of 30 responses is 0.1 MB instead of 0.3 (%.17g, base_t in every row).
// Records of earlier builds (base_t in every row, %.17g) read as they are.
void write_record(const std::string& path, const RealizationRecord& r);
// dF/F0 as a record stores it: respond_packing() rounds its responses so, so
// that a record in memory and the same record read back are the same numbers.
std::string stored_force_text(double dF_over_F0);
double stored_force(double dF_over_F0);
// What a record is read for: resuming needs the settings it was made with;
// an analysis of the responses also takes records written before they carried
// them (header `config`; the settings are then that line and `seed`).
enum class RecordUse { resume, analysis };
RealizationRecord read_record(const std::string& path, RecordUse use = RecordUse::resume);  // throws naming the file
// Every record dir/realizations/r000123.txt, by index, for an analysis.
std::vector<RealizationRecord> read_records(const std::string& dir);

// All responses of one static packing (positions x theta).  offset: position of
// the first load target along t (negative: half the spacing of the targets).
// The record's h is layer_thickness(packing).
RealizationRecord respond_packing(const Packing& packing, const ResponseSetup& setup, double offset);

// The grid of an ensemble's profiles: the common width, h the mean thickness
// of the static records (throws if there is none or the widths differ).
ProfileGrid ensemble_grid(const std::vector<RealizationRecord>& records, double spacing);

// The fem/io/FORMATS.md profiles, one per theta, from records (static ones only).
// header_base supplies the keys common to all files (preparation, alpha, ...).
std::vector<Profile> ensemble_profiles(const std::vector<RealizationRecord>& records, const ResponseSetup& setup,
                                       const Header& header_base);

struct EnsembleOptions {
  PrepareOptions prepare;  // prepare.seed: the ensemble seed
  ResponseSetup setup;
  int realizations = 1;
  int threads = 1;
  std::string out_dir;
  // Files derived from the packings, beside the records; a finished static
  // realization that lacks one is prepared again (same seed, checked against
  // its record) to write it, so they can be left out of what is kept.
  bool save_snapshots = false;  // OUT/snapshots/r000123.snap
  int snapshot_count = 0;       // with save_snapshots: only realizations r < snapshot_count (0: all)
  bool save_micro = false;      // OUT/micro/r000123.txt, micro sample (micro_sample.hpp) of each static one
  MicroOptions micro;           // its options
  std::string command;
  // After each realization this rank finishes: (done, of them resumed, this rank's total).
  std::function<void(int, int, int)> progress;
};

struct EnsembleSummary {
  int realizations = 0, at_rest = 0, resumed = 0, responses = 0, discarded = 0;  // resumed: on this rank
  int prepared_again = 0;  // finished ones prepared again for a missing snapshot or micro sample (this rank)
  std::vector<std::string> profile_files;
};
// Profiles written by rank 0 into out_dir; every rank returns the summary.
// Throws SettingsConflict (before computing anything) if out_dir holds
// records made with other settings.
EnsembleSummary run_ensemble(const EnsembleOptions& options);

// Header keys every DEM profile carries: the keys of fem/io/FORMATS.md, then every
// preparation and response setting.  `preparation` as preparation_settings()
// writes it (or as a snapshot records it); seed overrides its seed.
Header profile_header(const Header& preparation, const ResponseSetup& setup, std::uint64_t seed,
                      const std::string& command);
Header profile_header(const PrepareOptions& prepare, const ResponseSetup& setup, std::uint64_t seed,
                      const std::string& command);
// A profile header without the keys that do not change the realization
// records (per-profile values, how profiles are computed from the records,
// the command): what a record carries.
Header record_settings(const Header& profile_header);
// record_settings() of this ensemble's profile header: what a resumed run must match.
Header ensemble_fingerprint(const PrepareOptions& prepare, const ResponseSetup& setup);
// Writes the profiles as DIR/profile_theta+XXX.csv and a PNG of them; returns the paths.
std::vector<std::string> write_profiles(const std::string& dir, const std::vector<Profile>& profiles);

}  // namespace granular::dem
