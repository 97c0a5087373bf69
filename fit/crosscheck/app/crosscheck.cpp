// crosscheck FIELDS_DIR --fit FIT --out DIR: the DEM's coarse-grained fields
// inside the layer (dem-layer fields) against the fitted continuum layer's
// (FE), on the same grid with the same kernel: E1/kn from the displacements,
// stress agreement along depth cuts, and the lowest vibration modes.
#include "crosscheck_core/comparison.hpp"
#include "crosscheck_core/field_table.hpp"
#include "crosscheck_core/fitted_material.hpp"

#include "fem_fe/fe_layer.hpp"
#include "fem_fe/layer_modes.hpp"
#include "granular_io/atomic_file.hpp"
#include "granular_io/command_line.hpp"
#include "granular_io/grid_vtu.hpp"
#include "granular_io/plot.hpp"
#include "granular_io/progress.hpp"
#include "granular_io/table.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <string>
#include <vector>

using namespace granular;
using namespace granular::crosscheck;

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

struct Settings {
  std::string fit, out;
  double exclude_radius = 0.3, n_min = 0.1, n_max = 0.9;
  std::vector<double> cuts{0.25, 0.5, 0.75};
  int modes = 10, refinements = 1, points = 5;
  double window = 0.15;
  bool no_plot = false, quiet = false;
};

int crosscheck_main(int argc, const char* const* argv) {
  CommandLine cl("crosscheck",
                 "The DEM layer against the fitted continuum beyond the base profile.  Reads the fields that\n"
                 "`dem-layer fields` wrote into FIELDS_DIR (fields_theta*.csv, and modes.csv + mode_fields.csv\n"
                 "if there), the fitted material of their alpha (--fit: orthofit's JSON, scan JSON or scan table),\n"
                 "solves the FE layer and smooths its fields with the DEM's kernel on the DEM's grid.  Writes\n"
                 "summary.csv (E1/kn from the displacements, stress L2 differences per depth cut), compare_theta*.csv\n"
                 "and .vtu (both fields side by side), cuts.csv, modes_compare.csv and crosscheck.png.");
  std::vector<std::string> inputs;
  Settings s;
  cl.positional("FIELDS_DIR", "folder written by dem-layer fields", inputs);
  cl.option("fit", "orthofit JSON (single fit or scan) or scan table with this alpha", s.fit);
  cl.option("out", "output folder", s.out);
  cl.option("exclude-radius", "displacements: leave out points closer than this to the load, h", s.exclude_radius);
  cl.option("n-min", "displacements: lowest n/h compared", s.n_min);
  cl.option("n-max", "displacements: highest n/h compared", s.n_max);
  cl.option("cuts", "depth cuts n/h of the stress comparison", s.cuts);
  cl.option("modes", "lowest modes compared (at most those in FIELDS_DIR/modes.csv; 0: none); the FE solves twice as many",
            s.modes);
  cl.option("mode-refinements", "uniform refinements of the FE mode mesh (4 Q2 cells per h before)", s.refinements);
  cl.option("mode-window", "shapes: FE modes within this relative frequency of a DEM mode form its span", s.window);
  cl.option("points", "Gauss points per direction per FE cell for the smoothing", s.points);
  cl.flag("no-plot", "do not draw crosscheck.png", s.no_plot);
  cl.flag("quiet", "no progress lines on stderr", s.quiet);
  if (!cl.parse(argc, argv)) return 0;
  if (inputs.size() != 1) throw UsageError("crosscheck takes one FIELDS_DIR");
  if (s.fit.empty()) throw UsageError("--fit FILE is required");
  if (s.out.empty()) throw UsageError("--out DIR is required");
  if (!(s.exclude_radius >= 0)) throw UsageError("--exclude-radius must be >= 0");
  if (!(s.n_min >= 0 && s.n_min < s.n_max && s.n_max <= 1)) throw UsageError("need 0 <= --n-min < --n-max <= 1");
  for (double c : s.cuts)
    if (!(c > 0 && c < 1)) throw UsageError("--cuts must lie in (0, 1)");
  if (s.modes < 0) throw UsageError("--modes must be >= 0");
  if (s.refinements < 0 || s.refinements > 5) throw UsageError("--mode-refinements must be in 0..5");
  if (!(s.window > 0)) throw UsageError("--mode-window must be > 0");
  if (s.points < 1 || s.points > 10) throw UsageError("--points must be in 1..10");

  // Inputs, all validated before any output.
  std::vector<FieldTable> fields;
  for (const auto& f : field_files(inputs[0])) fields.push_back(read_field_table(f));
  for (const auto& f : fields)
    for (const char* key : {"snapshot", "h_over_d", "width_over_h", "w_over_d", "w_n_over_d", "grid_nt", "alpha_deg",
                            "loaded_grain_id"})
      require_same(fields[0], f, key);
  const Header& hd = fields[0].header;
  const double h = hd.number("h_over_d"), width = hd.number("width_over_h"), alpha = hd.number("alpha_deg");
  const OrthotropicMaterial material = read_fitted_material(s.fit, alpha);
  GridPoints grid{fields[0].column("t_over_h"), fields[0].column("n_over_h"), std::size_t(hd.number("grid_nt"))};
  const FieldKernel kernel(hd.number("w_over_d") / h, hd.number("w_n_over_d") / h, width);
  const bool with_modes = s.modes > 0;
  FieldTable dem_modes, dem_mode_fields;
  if (with_modes) {
    dem_modes = read_field_table(inputs[0] + "/modes.csv");
    dem_mode_fields = read_field_table(inputs[0] + "/mode_fields.csv");
    if (dem_modes.rows() < std::size_t(s.modes))
      throw UsageError("--modes " + std::to_string(s.modes) + ": " + dem_modes.path + " has " +
                       std::to_string(dem_modes.rows()) + " modes");
  }

  // FE responses on the mesh adapted to this material, smoothed on the DEM grid.
  ProgressOptions progress;
  progress.quiet = s.quiet;
  const auto start = std::chrono::steady_clock::now();
  FiniteElementLayer fe(LayerGeometry{width, 0.0});
  {
    const ProgressHeartbeat beat("crosscheck: FE layer, mesh adapted to the fitted material", progress);
    fe.base_response(material, {0.0});
  }
  std::vector<SmoothedFields> continuum;
  ProgressReporter smoothed("crosscheck: FE fields on the DEM grid", "responses", progress);
  for (const auto& f : fields) {
    continuum.push_back(smooth_samples(fe.field_samples(f.header.number("theta_deg"), unsigned(s.points)), grid, kernel));
    smoothed.update(long(continuum.size()), long(fields.size()));
  }
  const double fe_seconds = seconds_since(start);

  // 1. E1/kn from the displacements, all theta together and each alone.
  const auto region = displacement_region(grid, s.exclude_radius, s.n_min, s.n_max, fields[0].column("u_t"));
  std::vector<DisplacementPair> pairs;
  for (std::size_t k = 0; k < fields.size(); ++k)
    pairs.push_back({&fields[k].column("u_t"), &fields[k].column("u_n"), &continuum[k].u_t, &continuum[k].u_n});
  const ModulusFit joint = fit_modulus(pairs, region);
  const double scale = 1 / joint.E1_over_kn;  // FE displacement (F0/E1) -> F0/kn

  Header out_header;
  out_header.set("kind", "dem-continuum-crosscheck");
  out_header.set("fields", inputs[0]);
  out_header.set("snapshot", hd.get_or("snapshot", "?"));
  out_header.set("alpha_deg", alpha);
  out_header.set("seed", hd.get_or("seed", "?"));
  out_header.set("fit", s.fit);
  out_header.set("G_over_E1", material.G_over_E1);
  out_header.set("E2_over_E1", material.E2_over_E1);
  out_header.set("nu21", material.nu21);
  out_header.set("tau_deg", material.tau_deg);
  out_header.set("E1_over_kn", joint.E1_over_kn);
  out_header.set("displacement_relative_residual", joint.relative_residual);
  out_header.set("displacement_points", joint.points);
  out_header.set("displacement_region",
                 "n/h in [" + format_double(s.n_min) + ", " + format_double(s.n_max) + "], distance to the load >= " +
                     format_double(s.exclude_radius) + " h");
  out_header.set("cg_kernel", "gaussian");
  out_header.set("w_over_d", hd.number("w_over_d"));
  out_header.set("w_n_over_d", hd.number("w_n_over_d"));
  out_header.set("fe_dofs", fe.statistics().n_dofs);
  out_header.set("fe_seconds", fe_seconds);
  out_header.set("command", cl.invocation());

  struct Row {
    double theta, e1, residual, cut, l2, l2_tt, l2_nn, l2_tn;
  };
  std::vector<Row> rows;
  std::vector<std::vector<std::string>> cut_rows;
  make_directories(s.out);
  for (std::size_t k = 0; k < fields.size(); ++k) {
    const FieldTable& f = fields[k];
    const SmoothedFields& c = continuum[k];
    const double theta = f.header.number("theta_deg");
    const ModulusFit alone = fit_modulus({pairs[k]}, region);
    std::vector<double> fe_ut(c.u_t), fe_un(c.u_n);
    for (auto& v : fe_ut) v *= scale;
    for (auto& v : fe_un) v *= scale;
    const std::vector<const std::vector<double>*> dem_s{&f.column("sigma_tt"), &f.column("sigma_nn"),
                                                        &f.column("sigma_tn")};
    const std::vector<const std::vector<double>*> fe_s{&c.tt, &c.nn, &c.tn};
    for (double cut : s.cuts) {
      std::vector<std::vector<double>> a, b;
      double l2c[3];
      for (int comp = 0; comp < 3; ++comp) {
        a.push_back(depth_cut(grid, *dem_s[comp], cut));
        b.push_back(depth_cut(grid, *fe_s[comp], cut));
        l2c[comp] = relative_l2({a.back()}, {b.back()});
      }
      rows.push_back({theta, alone.E1_over_kn, alone.relative_residual, cut, relative_l2(a, b), l2c[0], l2c[1], l2c[2]});
      for (std::size_t i = 0; i < grid.nt; ++i)
        cut_rows.push_back({format_double(theta), format_double(cut), format_double(grid.t[i]), format_double(a[0][i]),
                            format_double(a[1][i]), format_double(a[2][i]), format_double(b[0][i]),
                            format_double(b[1][i]), format_double(b[2][i])});
    }
    // Both fields side by side on the grid.
    char stem[64];
    std::snprintf(stem, sizeof stem, "/compare_theta%+04d", int(std::lround(theta)));
    Header ch = out_header;
    ch.set("theta_deg", theta);
    ch.set("units", "t, n: h; u: F0/kn (FE: its F0/E1 field times kn/E1); sigma: F0/h, granular sign");
    Table side_by_side(ch, {"t_over_h", "n_over_h", "in_region", "dem_u_t", "dem_u_n", "fe_u_t", "fe_u_n",
                            "dem_sigma_tt", "dem_sigma_nn", "dem_sigma_tn", "fe_sigma_tt", "fe_sigma_nn", "fe_sigma_tn"});
    for (std::size_t p = 0; p < grid.t.size(); ++p) {
      side_by_side.row().add(grid.t[p]).add(grid.n[p]).add(region[p] ? 1.0 : 0.0);
      for (double v : {f.column("u_t")[p], f.column("u_n")[p], fe_ut[p], fe_un[p], (*dem_s[0])[p], (*dem_s[1])[p],
                       (*dem_s[2])[p], c.tt[p], c.nn[p], c.tn[p]})
        side_by_side.add(v);
    }
    side_by_side.write(s.out + stem + ".csv");
    const std::size_t nn = grid.t.size() / grid.nt;
    GridVtu vtu{grid.nt, nn, grid.t, grid.n, {}, {}};
    vtu.vectors = {{"dem_displacement", {f.column("u_t"), f.column("u_n")}}, {"fe_displacement", {fe_ut, fe_un}}};
    vtu.scalars = {{"dem_sigma_tt", *dem_s[0]}, {"dem_sigma_nn", *dem_s[1]}, {"dem_sigma_tn", *dem_s[2]},
                   {"fe_sigma_tt", c.tt},       {"fe_sigma_nn", c.nn},       {"fe_sigma_tn", c.tn}};
    vtu.write(s.out + stem + ".vtu");
  }

  // 3. Modes: the fitted layer with the DEM's density and E1/kn.
  std::vector<std::vector<std::string>> mode_rows;
  double fe_mode_seconds = 0;
  unsigned long fe_mode_dofs = 0;
  if (with_modes) {
    const Header& mh = dem_modes.header;
    const double rho = mh.number("mass_per_area_with_dofs"), m_mean = mh.number("mean_mass_with_dofs");
    // omega / omega0 of the continuum: omega^ sqrt((E1/kn) <m> / (rho h^2)), omega^ in sqrt(E1 / (rho h^2)).
    const double unit = std::sqrt(joint.E1_over_kn * m_mean / (rho * h * h));
    ModeOptions mo;
    mo.refinements = unsigned(s.refinements);
    LayerModes layer_modes(LayerGeometry{width, 0.0}, mo);
    const auto t0 = std::chrono::steady_clock::now();
    // Twice as many FE modes as compared: a DEM mode's shape may sit in a
    // continuum mode of another rank (the orders differ where modes are close).
    const int fe_count = 2 * s.modes;
    const std::vector<double> omega_hat = [&] {
      const ProgressHeartbeat beat("crosscheck: lowest " + std::to_string(fe_count) + " FE modes", progress);
      return layer_modes.solve(material, unsigned(fe_count));
    }();
    fe_mode_seconds = seconds_since(t0);
    fe_mode_dofs = layer_modes.statistics().n_dofs;
    // Shapes: both on the DEM grid, compared inside the layer where the DEM has grains.
    GridPoints mgrid{dem_mode_fields.column("t_over_h"), dem_mode_fields.column("n_over_h"), grid.nt};
    std::vector<std::vector<double>> fe_t, fe_n;
    ProgressReporter shapes("crosscheck: FE mode shapes on the DEM grid", "modes", progress);
    for (int k = 0; k < fe_count; ++k) {
      const SmoothedFields m = smooth_samples(layer_modes.shape_samples(unsigned(k), unsigned(s.points)), mgrid, kernel);
      fe_t.push_back(m.u_t);
      fe_n.push_back(m.u_n);
      shapes.update(k + 1, fe_count);
    }
    std::vector<bool> inside(mgrid.t.size());
    for (std::size_t p = 0; p < inside.size(); ++p) inside[p] = mgrid.n[p] <= 1.0 && std::isfinite(fe_t[0][p]);
    for (int k = 0; k < s.modes; ++k) {
      char name[16];
      std::snprintf(name, sizeof name, "%03d", k + 1);
      const auto& a_t = dem_mode_fields.column(std::string("u_t_") + name);
      const auto& a_n = dem_mode_fields.column(std::string("u_n_") + name);
      std::vector<bool> ok(inside);
      for (std::size_t p = 0; p < ok.size(); ++p) ok[p] = ok[p] && std::isfinite(a_t[p]);
      int best = 0;
      double best_overlap = -1;
      for (int j = 0; j < fe_count; ++j) {
        const double o = mode_overlap(a_t, a_n, fe_t[std::size_t(j)], fe_n[std::size_t(j)], ok);
        if (o > best_overlap) best_overlap = o, best = j;
      }
      const double dem_omega = dem_modes.column("omega")[std::size_t(k)], fe_omega = unit * omega_hat[std::size_t(k)];
      // Near-degenerate continuum modes mix under any perturbation: the shape
      // test is the DEM mode's share in the span of the FE modes within
      // s.window of its frequency.
      std::vector<std::vector<double>> near_t, near_n;
      for (int j = 0; j < fe_count; ++j)
        if (std::abs(unit * omega_hat[std::size_t(j)] / dem_omega - 1) <= s.window) {
          near_t.push_back(fe_t[std::size_t(j)]);
          near_n.push_back(fe_n[std::size_t(j)]);
        }
      const double near = near_t.empty() ? 0.0 : captured_fraction(a_t, a_n, near_t, near_n, ok);
      mode_rows.push_back({std::to_string(k + 1), format_double(dem_omega), format_double(fe_omega),
                           format_double(dem_omega / fe_omega), std::to_string(best + 1), format_double(best_overlap),
                           std::to_string(near_t.size()), format_double(near)});
    }
    out_header.set("fe_mode_dofs", fe_mode_dofs);
    out_header.set("fe_mode_seconds", fe_mode_seconds);
    out_header.set("fe_modes", 2 * s.modes);
    out_header.set("mode_window", s.window);
    out_header.set("omega_unit", "omega0 = sqrt(kn / <m>)");
    out_header.set("continuum_density", rho);
  }

  Table summary(out_header, {"theta_deg", "E1_over_kn_alone", "displacement_residual_alone", "cut_n_over_h",
                             "stress_l2", "stress_l2_tt", "stress_l2_nn", "stress_l2_tn"});
  for (const Row& r : rows)
    summary.row().add(r.theta).add(r.e1).add(r.residual).add(r.cut).add(r.l2).add(r.l2_tt).add(r.l2_nn).add(r.l2_tn);
  summary.write(s.out + "/summary.csv");
  Table cuts(out_header, {"theta_deg", "cut_n_over_h", "t_over_h", "dem_sigma_tt", "dem_sigma_nn", "dem_sigma_tn",
                          "fe_sigma_tt", "fe_sigma_nn", "fe_sigma_tn"});
  for (const auto& r : cut_rows) cuts.add_row(r);
  cuts.write(s.out + "/cuts.csv");
  if (with_modes) {
    Table modes(out_header, {"mode", "dem_omega", "fe_omega", "ratio", "best_fe_mode", "best_overlap", "fe_modes_near",
                             "captured_by_near_fe_modes"});
    for (const auto& r : mode_rows) modes.add_row(r);
    modes.write(s.out + "/modes_compare.csv");
  }

  std::printf("alpha %g: E1/kn = %.4f from %zu points of %zu responses (relative residual %.3f); FE %lu dofs, %.1f s\n",
              alpha, joint.E1_over_kn, joint.points, fields.size(), joint.relative_residual,
              fe.statistics().n_dofs, fe_seconds);
  for (const Row& r : rows)
    std::printf("  theta %+5.1f  E1/kn alone %.4f  cut n/h %.2f: stress L2 %.3f (tt %.3f, nn %.3f, tn %.3f)\n", r.theta,
                r.e1, r.cut, r.l2, r.l2_tt, r.l2_nn, r.l2_tn);
  if (with_modes) {
    std::printf("  modes: FE %lu dofs, %d modes in %.2f s\n", fe_mode_dofs, 2 * s.modes, fe_mode_seconds);
    for (const auto& r : mode_rows)
      std::printf("  mode %s: DEM %.5f FE %.5f ratio %.3f, best FE mode %s overlap %.3f, %s FE modes near: captured %.3f\n",
                  r[0].c_str(), std::stod(r[1]), std::stod(r[2]), std::stod(r[3]), r[4].c_str(), std::stod(r[5]),
                  r[6].c_str(), std::stod(r[7]));
  }
  if (!s.no_plot) run_plot_script("fit/crosscheck/scripts/plot_crosscheck.py", {s.out + "/crosscheck.png", s.out});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  MpiSession mpi(argc, argv);
  return run_main("crosscheck", [&] { return crosscheck_main(argc, argv); });
}
