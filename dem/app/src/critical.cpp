// dem-layer critical: the alpha_c scan.
#include "dem_app/commands.hpp"
#include "dem_app/options.hpp"

#include "dem_response/critical.hpp"
#include "dem_response/parallel.hpp"
#include "granular_io/command_line.hpp"
#include "granular_io/profile.hpp"

#include <cmath>
#include <iostream>
#include <stdexcept>
#include <string>

namespace granular::dem {

namespace {

int critical_main(int argc, const char* const* argv) {
  CommandLine cl("dem-layer critical", "alpha_c scan: fraction of preparations that reach static equilibrium per alpha.");
  PrepareArgs pa;
  CriticalOptions co;
  ProgressArgs progress;
  std::string alpha = "18:23:0.5";
  pa.declare(cl, false);
  progress.declare(cl);
  cl.option("alpha", "angles, deg: a single value or a:b:step", alpha);
  cl.option("refine", "then angles by this step (deg, below the --alpha step) inside the bracket where the static "
            "fraction crosses 1/2", co.refine_step_deg);
  std::string search = "grid";
  cl.option("search", "grid: every --alpha angle; bisection: those a bisection of the static fraction visits, "
            "then outward to all static below and all flowing above (about half the preparations of a grid; "
            "assumes the fraction falls with alpha; one angle at a time, so at most --realizations ranks work)",
            search);
  cl.option("realizations", "preparations per angle", co.realizations);
  cl.option("threads", "threads per process", co.threads);
  cl.option("out", "CSV file (PNG beside it; work files in OUT.work/)", co.out_csv);
  if (!cl.parse(argc, argv)) return 0;
  if (co.realizations < 1 || co.threads < 1) throw UsageError("--realizations and --threads must be >= 1");
  co.alpha_deg = parse_range(alpha, "--alpha");
  try {
    co.search = parse_search(search);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--search: ") + e.what());
  }
  if (co.search == CriticalSearch::bisection && co.alpha_deg.size() < 2)
    throw UsageError("--search bisection needs a range a:b:step of at least two angles");
  for (double a : co.alpha_deg)
    if (!(std::abs(a) < 90)) throw UsageError("--alpha " + format_double(a) + " is out of (-90, 90) deg");
  if (cl.given("refine")) {
    const std::string why = refinement_problem(co.alpha_deg, co.refine_step_deg);
    if (!why.empty()) throw UsageError("--refine: " + why);
  }
  co.prepare = pa.get();
  require_writable_output(co.out_csv, "--out", false);
  co.command = cl.invocation();
  const MpiJobSession mpi;  // after the checks: bad input fails fast
  const CriticalScan scan =
      run_resumable("critical", "preparations (angles x realizations)", progress, co, run_critical_scan);
  const auto& pts = scan.points;
  if (mpi_rank() == 0) {
    if (scan.resumed > 0) std::cout << scan.resumed << " preparations resumed\n";
    for (const auto& p : pts)
      std::cout << "alpha " << p.alpha_deg << ": " << p.at_rest << "/" << p.realizations << " static\n";
    if (co.refine_step_deg > 0) {
      std::cout << "refinement: " << scan.refinement;
      if (!scan.bracket_deg.empty()) std::cout << " [" << scan.bracket_deg[0] << ", " << scan.bracket_deg[1] << "]";
      std::cout << "\n";
    }
    std::cout << "alpha_c (static fraction 1/2): " << critical_angle(pts) << " deg\nwrote " << co.out_csv << "\n";
  }
  return 0;
}

}  // namespace

int run_critical_command(int argc, const char* const* argv) {
  return run_main("dem-layer critical", [&] { return critical_main(argc, argv); });
}

}  // namespace granular::dem
