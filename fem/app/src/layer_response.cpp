// layer-response: the continuum base profiles (or half-space stresses at a
// depth) of an orthotropic layer, homogeneous or graded in depth (fem), under
// a unit surface force, as the profile CSV of fem/io/FORMATS.md.  `fem` (deal.II, the model of record) is the default;
// `spectral` is the exact periodic layer, `halfspace` the Lekhnitskii solution.
#include "granular_io/command_line.hpp"
#include "fem_fe/fe_layer.hpp"
#include "fem_models/halfspace.hpp"
#include "granular_io/plot.hpp"
#include "granular_io/profile.hpp"
#include "fem_models/spectral_layer.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <unistd.h>

using namespace granular;

namespace {

struct Arguments {
  OrthotropicMaterial material;
  double theta_deg = 0;
  LayerGeometry geometry;
  int points = 281;
  int degree = 2;
  std::string model = "fem";
  double depth = 1.0;
  std::string solver = "auto";
  bool free_sides = false, quiet = false;
  double tolerance = FiniteElementOptions{}.profile_tolerance;
  std::string vtu, output, plot;
  std::string grading;  // fem: "E1; E2; G; nu21; tau" expressions of n
  std::vector<double> interfaces;
};

// --grading: five expressions separated by ';'.
GradedMaterial parse_grading(const Arguments& a) {
  std::array<std::string, 5> parts;
  std::size_t k = 0, begin = 0;
  for (std::size_t i = 0; i <= a.grading.size(); ++i)
    if (i == a.grading.size() || a.grading[i] == ';') {
      if (k == parts.size()) throw UsageError("--grading takes five expressions 'E1; E2; G; nu21; tau', got more");
      parts[k++] = a.grading.substr(begin, i - begin);
      begin = i + 1;
    }
  if (k != parts.size()) throw UsageError("--grading takes five expressions 'E1; E2; G; nu21; tau', got " + std::to_string(k));
  try {
    GradedMaterial g = graded_material_from_expressions(parts, a.interfaces);
    g.validate();
    return g;
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--grading: ") + e.what());
  }
}

void check(const Arguments& a, const CommandLine& cli) {
  a.material.validate();
  if (!a.grading.empty()) {
    if (a.model != "fem") throw UsageError("--grading needs --model fem");
    for (const char* homogeneous : {"G-over-E1", "E2-over-E1", "nu21", "tau"})
      if (cli.given(homogeneous)) throw UsageError(std::string("--") + homogeneous + " and --grading exclude each other");
    parse_grading(a);
  } else if (cli.given("interfaces")) {
    throw UsageError("--interfaces needs --grading");
  }
  if (!(std::abs(a.theta_deg) < 90)) throw UsageError("--theta must be in (-90, 90) deg");
  if (!(a.geometry.width_over_h > 0)) throw UsageError("--width must be > 0");
  if (!(a.geometry.load_width_over_h >= 0 && a.geometry.load_width_over_h < a.geometry.width_over_h))
    throw UsageError("--load-width must be in [0, width)");
  if (a.points < 2) throw UsageError("--points must be >= 2");
  if (a.degree < 1 || a.degree > 6) throw UsageError("--degree must be in 1..6");
  if (!(a.depth > 0)) throw UsageError("--depth must be > 0");
  if (!(a.tolerance > 0)) throw UsageError("--tolerance must be > 0");
  if (a.model != "fem" && a.model != "spectral" && a.model != "halfspace")
    throw UsageError("--model must be fem, spectral or halfspace, not '" + a.model + "'");
  if (a.solver != "auto" && a.solver != "direct" && a.solver != "amg")
    throw UsageError("--solver must be auto, direct or amg, not '" + a.solver + "'");
  if (!a.vtu.empty() && a.model != "fem") throw UsageError("--vtu needs --model fem");
  if (a.model != "fem") {
    for (const char* fem_only : {"degree", "solver", "free-sides", "tolerance"})
      if (cli.given(fem_only)) throw UsageError(std::string("--") + fem_only + " needs --model fem");
  }
  if (a.model != "halfspace" && cli.given("depth")) throw UsageError("--depth needs --model halfspace");
  if (a.model == "halfspace" && a.geometry.load_width_over_h > 0)
    throw UsageError("--model halfspace takes a point force (--load-width 0)");
}

// Bin-centred, evenly spaced points covering the period, symmetric about t = 0.
std::vector<double> profile_points(int n, double width) {
  std::vector<double> t(n);
  for (int i = 0; i < n; ++i) t[i] = (i - 0.5 * (n - 1)) * width / n;
  return t;
}

int run(int argc, char** argv, std::unique_ptr<MpiSession>& mpi) {
  Arguments a;
  CommandLine cli("layer-response",
                  "Base profiles sigma_nn(t), sigma_tn(t) (sigma h / F0) of an orthotropic layer of thickness h on a "
                  "clamped base, under a unit force at the surface point t = 0 at angle theta from -n; profile CSV "
                  "(fem/io/FORMATS.md) on stdout or --output.");
  cli.option("G-over-E1", "shear modulus G / E1 (> 0)", a.material.G_over_E1);
  cli.option("E2-over-E1", "modulus ratio E2 / E1 (> 0)", a.material.E2_over_E1);
  cli.option("nu21", "Poisson ratio nu21 (1 - nu12 nu21 > 0, nu12 = nu21 E1/E2)", a.material.nu21);
  cli.option("tau", "angle of the stiff axis 1 from n, toward +t, deg", a.material.tau_deg);
  cli.option("theta", "force angle from -n toward +t (downhill), deg, |theta| < 90", a.theta_deg);
  cli.option("width", "periodic width L / h (fem: domain width; --free-sides: free lateral sides)",
             a.geometry.width_over_h);
  cli.option("load-width", "load spread uniformly over this width / h (0: point force)", a.geometry.load_width_over_h);
  cli.option("points", "number of profile points, evenly spaced over the period", a.points);
  cli.option("degree", "fem: polynomial degree of the Lagrange elements", a.degree);
  cli.option("model", "fem | spectral | halfspace (stresses at --depth below the surface)", a.model);
  cli.option("depth", "halfspace: depth of the profile / h", a.depth);
  cli.option("solver", "fem: auto | direct (UMFPACK) | amg (Trilinos CG + ML AMG); auto = direct in serial",
             a.solver);
  cli.flag("free-sides", "fem: free lateral sides instead of periodic ones (wide-domain mode)", a.free_sides);
  cli.option("tolerance", "fem: adapt until the base profile changes less than this fraction of the peak",
             a.tolerance);
  cli.option("grading",
             "fem: moduli graded in n/h (0 at the base, 1 at the surface): five expressions 'E1; E2; G; nu21; tau' "
             "of n (deal.II FunctionParser), E in units of a reference modulus, tau in deg; replaces the four "
             "material options",
             a.grading);
  cli.option("interfaces", "fem, --grading: heights n/h where the expressions jump (integrated exactly)", a.interfaces);
  cli.option("vtu", "fem: write the displacement and stress field at theta to this VTU file", a.vtu);
  cli.option("output", "profile CSV file (default: stdout)", a.output);
  cli.option("plot", "also draw the profile to this PNG", a.plot);
  cli.flag("quiet", "no progress lines on stderr", a.quiet);
  if (!cli.parse(argc, argv)) return 0;
  check(a, cli);
  mpi = std::make_unique<MpiSession>(argc, argv);  // after the checks: bad input fails fast

  const bool root = MpiSession::rank() == 0;
  const std::vector<double> t = profile_points(a.points, a.geometry.width_over_h);
  Profile profile;
  Header& h = profile.header;
  h.set("kind", "stress-response-profile");
  h.set("source", a.model);
  h.set("theta_deg", a.theta_deg);
  h.set("width_over_h", a.geometry.width_over_h);
  h.set("cg_kernel", "none");
  if (a.grading.empty()) {
    h.set("G_over_E1", a.material.G_over_E1);
    h.set("E2_over_E1", a.material.E2_over_E1);
    h.set("nu21", a.material.nu21);
    h.set("tau_deg", a.material.tau_deg);
  } else {
    h.set("grading", parse_grading(a).describe());
  }
  h.set("load_width_over_h", a.geometry.load_width_over_h);

  BaseResponse response;
  if (a.model == "fem") {
    FiniteElementOptions o;
    o.degree = unsigned(a.degree);
    o.periodic = !a.free_sides;
    o.profile_tolerance = a.tolerance;
    o.verbose = !a.quiet;
    o.distributed = MpiSession::size() > 1;
    o.solver = a.solver == "direct" ? FiniteElementOptions::Solver::direct
               : a.solver == "amg"  ? FiniteElementOptions::Solver::cg_amg
                                    : FiniteElementOptions::Solver::automatic;
    FiniteElementLayer fem(a.geometry, o);
    response = a.grading.empty() ? fem.base_response(a.material, t) : fem.base_response(parse_grading(a), t);
    const auto& s = fem.statistics();
    h.set("boundary_sides", a.free_sides ? "free" : "periodic");
    h.set("fe_degree", a.degree);
    h.set("fe_dofs", s.n_dofs);
    h.set("fe_cells", s.n_cells);
    h.set("fe_adaptive_cycles", s.cycles);
    h.set("fe_profile_tolerance", a.tolerance);
    h.set("fe_solver", s.solver);
    if (!a.vtu.empty()) fem.write_vtu(a.vtu, a.theta_deg);
  } else if (a.model == "spectral") {
    SpectralLayer spectral(a.geometry);
    response = spectral.base_response(a.material, t);
    h.set("spectral_modes", spectral.modes_used());
  } else {
    HalfSpaceModel halfspace(a.depth);
    response = halfspace.base_response(a.material, t);
    h.set("depth_over_h", a.depth);
  }
  h.set("command", cli.invocation());
  if (!root) return 0;

  profile.t_over_h = t;
  response.at_theta(a.theta_deg, profile.sigma_nn, profile.sigma_tn);
  if (a.output.empty()) write_profile(std::cout, profile);
  else write_profile(a.output, profile);
  if (!a.plot.empty()) {
    const std::string csv = a.output.empty() ? a.plot + ".tmp." + std::to_string(getpid()) + ".csv" : a.output;
    if (a.output.empty()) write_profile(csv, profile);
    run_plot_script("fem/io/scripts/plot_profiles.py", {a.plot, "--model", csv});
    if (a.output.empty()) std::remove(csv.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::unique_ptr<MpiSession> mpi;
  return run_main("layer-response", [&] { return run(argc, argv, mpi); });
}
