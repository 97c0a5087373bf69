// dem-layer ensemble: independent layers and their averaged responses.
#include "dem_app/commands.hpp"
#include "dem_app/options.hpp"

#include "dem_response/ensemble.hpp"
#include "dem_response/parallel.hpp"
#include "granular_io/command_line.hpp"

#include <iostream>

namespace granular::dem {

namespace {

int ensemble_main(int argc, const char* const* argv) {
  CommandLine cl("dem-layer ensemble",
                 "Prepare independent layers and average their responses (threads and MPI; resumable).");
  PrepareArgs pa;
  ResponseArgs ra;
  EnsembleOptions eo;
  ProgressArgs progress;
  pa.declare(cl, true);
  ra.declare(cl);
  progress.declare(cl);
  cl.option("realizations", "number of independent packings", eo.realizations);
  cl.option("threads", "threads per process", eo.threads);
  std::string micro_options;
  cl.flag("save-snapshots", "keep the packings in OUT/snapshots/ (r000123.snap)", eo.save_snapshots);
  cl.option("snapshot-count", "with --save-snapshots, keep only those of realizations r < N (0: all)",
            eo.snapshot_count);
  cl.flag("save-micro", "write the microstructure of each static packing to OUT/micro/ (a few kB each; dem-layer micro\n"
          "aggregates them without the snapshots)", eo.save_micro);
  cl.option("micro-options", "dem-layer micro's options for those samples, in one word:\n"
            "--micro-options=\"--exclude-base 2 --exclude-surface 2\"",
            micro_options);
  cl.option("out", "output folder (restart with the same command to resume)", eo.out_dir);
  if (!cl.parse(argc, argv)) return 0;
  if (eo.realizations < 1) throw UsageError("--realizations must be >= 1");
  if (eo.threads < 1) throw UsageError("--threads must be >= 1");
  if (eo.snapshot_count < 0) throw UsageError("--snapshot-count must be >= 0");
  eo.micro = parse_micro_options(micro_options);
  eo.prepare = pa.get();
  eo.setup = ra.get();
  require_writable_output(eo.out_dir, "--out", true);
  eo.command = cl.invocation();
  const MpiJobSession mpi;  // after the checks: bad input fails fast
  const EnsembleSummary s = run_resumable("ensemble", "realizations", progress, eo, run_ensemble);
  if (mpi_rank() == 0) {
    std::cout << "realizations: " << s.realizations << " (" << s.at_rest << " static, " << s.realizations - s.at_rest
              << " flowing, " << s.resumed << " resumed";
    if (s.prepared_again > 0) std::cout << ", " << s.prepared_again << " of them prepared again for their snapshot or micro sample";
    std::cout << ")\nresponses: " << s.responses << " accepted, " << s.discarded
              << " discarded\n";
    for (const auto& f : s.profile_files) std::cout << "wrote " << f << "\n";
  }
  return 0;
}

}  // namespace

int run_ensemble_command(int argc, const char* const* argv) {
  return run_main("dem-layer ensemble", [&] { return ensemble_main(argc, argv); });
}

}  // namespace granular::dem
