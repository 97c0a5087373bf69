// dem-layer fields SNAPSHOT --out DIR: the coarse-grained displacement and
// stress-change fields inside the layer under the point overload (linear
// response), on a regular grid, and optionally the lowest vibration modes
// with their coarse-grained displacement fields: what `crosscheck` compares
// with the fitted continuum layer.
#include "dem_app/commands.hpp"
#include "dem_app/options.hpp"

#include "dem_analysis/coarse_fields.hpp"
#include "dem_analysis/linear_response.hpp"
#include "dem_analysis/modes.hpp"
#include "dem_core/preparation.hpp"
#include "dem_response/overload.hpp"
#include "granular_io/atomic_file.hpp"
#include "granular_io/command_line.hpp"
#include "granular_io/grid_vtu.hpp"
#include "granular_io/progress.hpp"
#include "granular_io/table.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

namespace granular::dem {

namespace {

constexpr double pi = 3.14159265358979323846;

struct FieldsSettings {
  std::vector<double> theta_deg{0.0};
  double F0 = 1, w = 6, w_n = 6, step = 1, at = NAN;
  int modes = 0;
  bool prestress = false;  // the geometric stiffness of the contact forces (as respond --method linear --prestress)
};

// What the grid, the kernel and the layer share: every output table's header.
Header fields_header(const Packing& p, const std::string& snapshot, const FieldsSettings& s, double h,
                     const FieldGrid& grid, const std::string& command) {
  Header hd;
  hd.set("kind", "coarse-grained-fields");
  hd.set("source", "dem");
  hd.set("snapshot", snapshot);
  hd.set("preparation", p.meta.get_or("protocol", "unknown"));
  hd.set("alpha_deg", p.alpha_deg);
  hd.set("seed", p.meta.get_or("seed", "unknown"));
  hd.set("h_over_d", h);
  hd.set("width_over_h", p.width / h);
  hd.set("kn", p.law.kn);
  hd.set("kt_over_kn", p.law.kt_over_kn);
  hd.set("cg_kernel", "gaussian");
  hd.set("w_over_d", s.w);
  hd.set("w_n_over_d", s.w_n);
  hd.set("grid_nt", grid.nt);
  hd.set("grid_nn", grid.nn);
  hd.set("command", command);
  return hd;
}

struct Layout {
  std::vector<double> t, n;  // t/h, n/h of every grid point
};

Layout layout(const FieldGrid& grid, double h) {
  Layout l;
  for (std::size_t j = 0; j < grid.nn; ++j)
    for (std::size_t i = 0; i < grid.nt; ++i) {
      l.t.push_back(grid.t(i) / h);
      l.n.push_back(grid.n(j) / h);
    }
  return l;
}

std::string theta_stem(double theta_deg) {
  std::string name = profile_file_name(theta_deg);  // profile_theta+030.csv
  return "fields" + name.substr(std::string("profile").size(), name.size() - std::string("profile").size() - 4);
}

int fields_main(int argc, const char* const* argv) {
  CommandLine cl("dem-layer fields",
                 "Coarse-grained fields inside a static layer under the point overload F0 at theta (linear\n"
                 "response): displacement (mass-weighted, units F0/kn) and stress change (Goldhirsch, contacts\n"
                 "only, granular sign, units F0/h) on a grid over one period, Gaussian kernel of standard\n"
                 "deviations --w along t (that of the base profiles) and --w-n along n.  t is measured from the\n"
                 "loaded grain.  Writes fields_theta+XXX.csv and .vtu per theta; with --modes K also the K lowest\n"
                 "vibration modes (modes.csv, frequencies in omega0 = sqrt(kn/<m>)) and their coarse-grained\n"
                 "displacements (mode_fields.csv, modes.vtu).");
  std::vector<std::string> inputs;
  std::string out;
  FieldsSettings s;
  cl.positional("SNAPSHOT", "packing snapshot written by dem-layer prepare", inputs);
  cl.option("theta", "overload angles from the inward normal, deg, positive downhill", s.theta_deg);
  cl.option("F0", "overload, <m> g (the fields are divided by it)", s.F0);
  cl.option("w", "kernel standard deviation along t, <d>", s.w);
  cl.option("w-n", "kernel standard deviation along n, <d>", s.w_n);
  cl.option("step", "grid spacing, <d>", s.step);
  cl.option("at", "load target along t, <d> (default: width / 2); the loaded grain is chosen as by respond", s.at);
  cl.option("modes", "also the K lowest vibration modes and their fields (0: none)", s.modes);
  cl.flag("prestress", "include the geometric stiffness of the contact forces (as respond --method linear --prestress)",
          s.prestress);
  cl.option("out", "output folder", out);
  ProgressArgs progress;
  progress.declare(cl);
  if (!cl.parse(argc, argv)) return 0;
  if (inputs.size() != 1) throw UsageError("fields takes one snapshot");
  if (out.empty()) throw UsageError("--out DIR is required");
  for (double t : s.theta_deg)
    if (!(std::abs(t) < 90)) throw UsageError("--theta " + format_double(t) + " is out of (-90, 90) deg");
  if (!(s.F0 > 0)) throw UsageError("--F0 must be > 0");
  if (!(s.w > 0)) throw UsageError("--w must be > 0");
  if (!(s.w_n > 0)) throw UsageError("--w-n must be > 0");
  if (!(s.step > 0)) throw UsageError("--step must be > 0");
  if (s.modes < 0) throw UsageError("--modes must be >= 0");

  const Packing p = read_static_snapshot(inputs[0]);
  const double h = p.meta.number_or("h_over_d", layer_thickness(p));
  if (!(p.width >= 4 * s.w)) throw UsageError("--w is more than a quarter of the layer width");
  LoadPoint load;
  const double target = std::isnan(s.at) ? 0.5 * p.width : s.at;
  if (!choose_load_grain(p, target, LoadRule{}, load))
    throw std::runtime_error(inputs[0] + ": no surface grain qualifies for the load near t = " + format_double(target));
  const Grain& loaded = p.grains[load.grain];
  const FieldGrid grid = FieldGrid::covering(p.width, h, s.step);
  const FieldKernel kernel(s.w, s.w_n, p.width);
  const Layout where = layout(grid, h);

  // Grains with degrees of freedom and base grains carry a displacement; the
  // mass per area of the grains that vibrate sets the continuum's density.
  const DofMap dofs(p);
  std::vector<bool> counts(p.grains.size());
  double mass_all = 0, mass_dofs = 0;
  for (std::size_t g = 0; g < p.grains.size(); ++g) {
    counts[g] = p.grains[g].fixed || dofs.first(g) >= 0;
    if (p.grains[g].fixed) continue;
    mass_all += p.grains[g].mass;
    if (dofs.first(g) >= 0) mass_dofs += p.grains[g].mass;
  }

  Header base = fields_header(p, inputs[0], s, h, grid, cl.invocation());
  base.set("method", "linear");
  base.set("prestress", s.prestress ? "true" : "false");
  base.set("F0_over_mg", s.F0);
  base.set("loaded_grain_id", loaded.id);
  base.set("load_t_over_d", loaded.x);
  base.set("load_n_over_h", loaded.y / h);
  base.set("mass_per_area", mass_all / (p.width * h));
  base.set("mass_per_area_with_dofs", mass_dofs / (p.width * h));
  base.set("units", "t, n: h; u: F0/kn; sigma: F0/h; density: <m>/<d>^2");

  make_directories(out);
  ProgressReporter responses("fields", "responses", progress.get());
  for (std::size_t done = 0; done < s.theta_deg.size(); ++done) {
    const double theta = s.theta_deg[done];
    const auto start = std::chrono::steady_clock::now();
    const double th = theta * pi / 180;
    StiffnessOptions stiffness;
    stiffness.prestress = s.prestress;
    const LinearResponse r = linear_response(p, load.grain, s.F0 * std::sin(th), -s.F0 * std::cos(th), stiffness);
    const DisplacementField u = coarse_displacement(p, grid, loaded.x, kernel, r.ux, r.uy, counts);
    const StressField sigma = coarse_stress(p, grid, loaded.x, kernel, r.dfn, r.dft);
    const double u_unit = s.F0 / p.law.kn, s_unit = s.F0 / h;
    Header hd = base;
    hd.set("kind", "coarse-grained-fields");
    hd.set("theta_deg", theta);
    Table table(hd, {"t_over_h", "n_over_h", "u_t", "u_n", "sigma_tt", "sigma_nn", "sigma_tn", "density"});
    GridVtu vtu{grid.nt, grid.nn, where.t, where.n, {}, {}};
    std::vector<double> ut(grid.size()), un(grid.size()), tt(grid.size()), nn(grid.size()), tn(grid.size());
    for (std::size_t k = 0; k < grid.size(); ++k) {
      ut[k] = u.u_t[k] / u_unit;
      un[k] = u.u_n[k] / u_unit;
      tt[k] = sigma.tt[k] / s_unit;
      nn[k] = sigma.nn[k] / s_unit;
      tn[k] = sigma.tn[k] / s_unit;
      table.row().add(where.t[k]).add(where.n[k]).add(ut[k]).add(un[k]).add(tt[k]).add(nn[k]).add(tn[k]);
      table.add(u.density[k]);
    }
    vtu.vectors = {{"displacement", {ut, un}}};
    vtu.scalars = {{"sigma_tt", tt}, {"sigma_nn", nn}, {"sigma_tn", tn}, {"density", u.density}};
    const std::string stem = out + "/" + theta_stem(theta);
    table.write(stem + ".csv");
    vtu.write(stem + ".vtu");
    std::printf("theta %g: loaded grain %lld at t = %.3f d, %.2f s; wrote %s.csv, .vtu\n", theta,
                static_cast<long long>(loaded.id), loaded.x,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), stem.c_str());
    responses.update(long(done + 1), long(s.theta_deg.size()));
  }

  if (s.modes > 0) {
    const auto start = std::chrono::steady_clock::now();
    const ModeProblem problem(p, false);
    const Modes modes = [&] {
      const ProgressHeartbeat beat("fields: lowest " + std::to_string(s.modes) + " modes by shift-invert",
                                   progress.get());
      return lowest_modes(problem, s.modes);
    }();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    Header hd = base;
    hd.set("kind", "vibration-modes");
    hd.set("omega0", problem.omega0());
    hd.set("mean_mass_with_dofs", mass_dofs / double(problem.dofs().grains_with_dofs()));
    hd.set("frequency_unit", "omega0 = sqrt(kn / <m>), <m> the mean mass of the grains with dofs");
    hd.set("method", "shift-invert lowest " + std::to_string(s.modes));
    Table list(hd, {"mode", "omega", "lambda"});
    const Eigen::VectorXd omega = modes.omega();
    for (Eigen::Index k = 0; k < omega.size(); ++k) list.row().add(double(k + 1)).add(omega[k]).add(modes.lambda[k]);
    hd.set("kind", "mode-fields");
    hd.set("units", "t, n: h; u: displacement of the mode v = M^-1/2 e (e unit mass-weighted), coarse-grained");
    std::vector<std::string> columns{"t_over_h", "n_over_h"};
    GridVtu vtu{grid.nt, grid.nn, where.t, where.n, {}, {}};
    std::vector<std::vector<double>> values;
    ProgressReporter mode_fields("fields: mode fields", "modes", progress.get());
    for (Eigen::Index k = 0; k < omega.size(); ++k) {
      std::vector<double> ux(p.grains.size(), 0.0), uy(p.grains.size(), 0.0);
      for (std::size_t g = 0; g < p.grains.size(); ++g)
        if (const long d = problem.dofs().first(g); d >= 0) {
          ux[g] = modes.vectors(d, k) / std::sqrt(problem.mass()[d]);
          uy[g] = modes.vectors(d + 1, k) / std::sqrt(problem.mass()[d + 1]);
        }
      DisplacementField f = coarse_displacement(p, grid, loaded.x, kernel, ux, uy, counts);
      char name[32];
      std::snprintf(name, sizeof name, "%03ld", long(k + 1));
      columns.push_back(std::string("u_t_") + name);
      columns.push_back(std::string("u_n_") + name);
      vtu.vectors.push_back({std::string("mode_") + name, {f.u_t, f.u_n}});
      values.push_back(std::move(f.u_t));
      values.push_back(std::move(f.u_n));
      mode_fields.update(long(k + 1), long(omega.size()));
    }
    Table fields(hd, columns);
    for (std::size_t k = 0; k < grid.size(); ++k) {
      fields.row().add(where.t[k]).add(where.n[k]);
      for (const auto& v : values) fields.add(v[k]);
    }
    list.write(out + "/modes.csv");
    fields.write(out + "/mode_fields.csv");
    vtu.write(out + "/modes.vtu");
    std::printf("%d lowest modes in %.2f s (omega/omega0 from %.5g to %.5g); wrote %s/modes.csv, mode_fields.csv, "
                "modes.vtu\n",
                s.modes, seconds, omega[0], omega[omega.size() - 1], out.c_str());
  }
  return 0;
}

}  // namespace

int run_fields_command(int argc, const char* const* argv) {
  return run_main("dem-layer fields", [&] { return fields_main(argc, argv); });
}

}  // namespace granular::dem
