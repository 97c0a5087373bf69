// local-stiffness FIELDS_DIR... --out DIR: the stiffness inside the layer by
// band of height, read from the coarse-grained fields of each packing
// (dem-layer fields at several theta) without fitting the responses.  Per
// packing and band, C with sigma = C eps; over the packings, the mean C and
// the orthotropic material nearest to it, with jackknife errors.  With --fit,
// the fitted homogeneous layer (FE) seen through the same kernel, grid and
// bands: what the kernel cut by the base and the surface does on its own, the
// baseline any variation with height is read against.  With --profiles, the
// DEM's base profiles against the layer stacked from the bands' materials,
// with no parameter fitted: does the stiffness inside predict the responses?
#include "crosscheck_core/comparison.hpp"
#include "crosscheck_core/field_table.hpp"
#include "crosscheck_core/fitted_material.hpp"
#include "crosscheck_core/local_stiffness.hpp"

#include "fem_fe/fe_layer.hpp"
#include "fit_core/fit_models.hpp"
#include "fit_core/fit_report.hpp"
#include "fit_core/misfit.hpp"
#include "fit_core/profile_set.hpp"
#include "granular_io/atomic_file.hpp"
#include "granular_io/command_line.hpp"
#include "granular_io/plot.hpp"
#include "granular_io/progress.hpp"
#include "granular_io/table.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

using namespace granular;
using namespace granular::crosscheck;

namespace {

struct Settings {
  std::string fit, out, profiles;
  std::vector<double> bands{0.1, 0.3, 0.5, 0.7, 0.9};
  double t_max = 1.5, exclude_radius = 0.3;
  int points = 5;
  bool no_plot = false, quiet = false;
};

// One packing's responses: every theta on one grid.
struct PackingFields {
  std::string folder;
  std::vector<FieldTable> thetas;
  GridPoints grid;
};

PackingFields read_packing(const std::string& folder) {
  PackingFields p{folder, {}, {}};
  for (const auto& f : field_files(folder)) p.thetas.push_back(read_field_table(f));
  for (const auto& t : p.thetas)
    for (const char* key : {"snapshot", "h_over_d", "width_over_h", "w_over_d", "w_n_over_d", "grid_nt", "alpha_deg"})
      require_same(p.thetas[0], t, key);
  p.grid = {p.thetas[0].column("t_over_h"), p.thetas[0].column("n_over_h"),
            std::size_t(p.thetas[0].header.number("grid_nt"))};
  return p;
}

std::vector<double> thetas_of(const PackingFields& p) {
  std::vector<double> out;
  for (const auto& t : p.thetas) out.push_back(t.header.number("theta_deg"));
  return out;
}

// C per band of one set of responses on one grid.
std::vector<LocalStiffness> band_stiffness(const GridPoints& grid, const std::vector<ResponseFields>& responses,
                                           const Settings& s) {
  std::vector<LocalStiffness> out;
  for (std::size_t b = 0; b + 1 < s.bands.size(); ++b)
    out.push_back(fit_local_stiffness(
        responses, band_points(grid, BandRegion{s.bands[b], s.bands[b + 1], s.t_max, s.exclude_radius})));
  return out;
}

const char* const C_names[6] = {"C_tt_tt", "C_tt_nn", "C_tt_tn", "C_nn_nn", "C_nn_tn", "C_tn_tn"};
const int C_index[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};

std::vector<std::string> ensemble_columns() {
  std::vector<std::string> c{"n_min", "n_max", "n_mid", "packings", "points", "relative_residual"};
  for (const char* name : C_names) {
    c.push_back(name);
    c.push_back(std::string(name) + "_err");
  }
  for (const char* name : {"E1", "G_over_E1", "E2_over_E1", "nu21", "tau_deg"}) {
    c.push_back(name);
    c.push_back(std::string(name) + "_err");
  }
  c.push_back("non_orthotropy");
  return c;
}

void add_ensemble_row(Table& t, double n_min, double n_max, const EnsembleStiffness& e, double points,
                      double residual) {
  t.row().add(n_min).add(n_max).add(0.5 * (n_min + n_max)).add(double(e.packings)).add(points).add(residual);
  for (const auto& ij : C_index) t.add(e.C_mean[ij[0]][ij[1]]).add(e.C_error[ij[0]][ij[1]]);
  const OrthotropicMaterial& m = e.reading.material;
  t.add(e.reading.E1).add(e.E1_error).add(m.G_over_E1).add(e.G_over_E1_error).add(m.E2_over_E1);
  t.add(e.E2_over_E1_error).add(m.nu21).add(e.nu21_error).add(m.tau_deg).add(e.tau_deg_error);
  t.add(e.reading.non_orthotropy);
}

int local_stiffness_main(int argc, const char* const* argv) {
  CommandLine cl("local-stiffness",
                 "The stiffness inside the layer by band of height, read from the coarse-grained fields of\n"
                 "`dem-layer fields` (one FIELDS_DIR per packing, two or more theta each) without fitting the\n"
                 "responses: per band, the Voigt C with sigma = C eps (strain of the coarse-grained displacement,\n"
                 "granular sign) by least squares over |t| <= --t-max; the mean C over the packings and the\n"
                 "nearest orthotropic material (E1 in kn, G/E1, E2/E1, nu21, tau), jackknife errors.  With --fit,\n"
                 "the fitted homogeneous layer (FE) through the same kernel, grid and bands: the kernel's own bias\n"
                 "near the base and the surface.  Writes local_stiffness.csv, per_packing.csv, continuum_control.csv\n"
                 "(with --fit) and local_stiffness.png.");
  std::vector<std::string> inputs;
  Settings s;
  cl.positional("FIELDS_DIR", "folders written by dem-layer fields, one per packing", inputs);
  cl.option("out", "output folder", s.out);
  cl.option("bands", "band edges n/h, increasing, in [0, 1]", s.bands);
  cl.option("t-max", "points with |t/h| up to this", s.t_max);
  cl.option("exclude-radius", "leave out points closer than this to the load, h", s.exclude_radius);
  cl.option("fit", "orthofit JSON (single fit or scan) or scan table: the homogeneous layer of the control", s.fit);
  cl.option("points", "Gauss points per direction per FE cell for the control's smoothing", s.points);
  cl.option("profiles",
            "the DEM's base profiles of this alpha (folder of profile_theta*.csv): chi2 of the layer stacked from the "
            "bands (no parameter fitted), of the band nearest mid-height alone, and of the --fit layer",
            s.profiles);
  cl.flag("no-plot", "do not draw local_stiffness.png", s.no_plot);
  cl.flag("quiet", "no progress lines on stderr", s.quiet);
  if (!cl.parse(argc, argv)) return 0;
  if (inputs.empty()) throw UsageError("local-stiffness takes one or more FIELDS_DIR");
  if (s.out.empty()) throw UsageError("--out DIR is required");
  if (s.bands.size() < 2) throw UsageError("--bands needs two or more edges");
  for (std::size_t b = 0; b < s.bands.size(); ++b)
    if (!(s.bands[b] >= 0 && s.bands[b] <= 1) || (b > 0 && !(s.bands[b] > s.bands[b - 1])))
      throw UsageError("--bands must increase within [0, 1]");
  if (!(s.t_max > 0)) throw UsageError("--t-max must be > 0");
  if (!(s.exclude_radius >= 0)) throw UsageError("--exclude-radius must be >= 0");
  if (s.points < 1 || s.points > 10) throw UsageError("--points must be in 1..10");

  // Every input is read and checked before any output.
  ProgressOptions progress;
  progress.quiet = s.quiet;
  std::vector<PackingFields> packings;
  ProgressReporter reading("local-stiffness: reading fields", "packings", progress);
  for (const auto& folder : inputs) {
    packings.push_back(read_packing(folder));
    const PackingFields& p = packings.back();
    for (const char* key : {"alpha_deg", "w_over_d", "w_n_over_d", "preparation"})
      require_same(packings[0].thetas[0], p.thetas[0], key);
    if (thetas_of(p) != thetas_of(packings[0]))
      throw std::runtime_error(folder + ": its theta differ from those of " + packings[0].folder);
    reading.update(long(packings.size()), long(inputs.size()));
  }
  const Header& hd = packings[0].thetas[0].header;
  const double alpha = hd.number("alpha_deg");
  OrthotropicMaterial material;
  if (!s.fit.empty()) material = read_fitted_material(s.fit, alpha);
  std::optional<ProfileSet> profiles;
  if (!s.profiles.empty()) {
    profiles.emplace(ProfileSet::load({s.profiles}));
    if (std::abs(profiles->alpha_deg() - alpha) > 1e-9 || profiles->preparation() != hd.get_or("preparation", "?"))
      throw std::runtime_error(s.profiles + ": its profiles are of " + profiles->preparation() + " alpha " +
                               format_double(profiles->alpha_deg()) + ", the fields of " +
                               hd.get_or("preparation", "?") + " alpha " + format_double(alpha));
    if (profiles->load_depth_over_h() != 0)
      throw std::runtime_error(s.profiles + ": a load below the surface (the layered FE model loads the surface)");
  }

  // Per packing and band.
  const std::size_t nb = s.bands.size() - 1;
  std::vector<std::vector<Matrix3>> C_by_band(nb);
  std::vector<double> points(nb, 0), residual(nb, 0);
  std::vector<std::vector<std::string>> packing_rows;
  ProgressReporter fitting("local-stiffness: C per band", "packings", progress);
  for (std::size_t k = 0; k < packings.size(); ++k) {
    const PackingFields& p = packings[k];
    std::vector<ResponseFields> responses;
    for (const auto& t : p.thetas)
      responses.push_back({granular_strain(p.grid, t.column("u_t"), t.column("u_n")), &t.column("sigma_tt"),
                           &t.column("sigma_nn"), &t.column("sigma_tn")});
    const auto bands = band_stiffness(p.grid, responses, s);
    for (std::size_t b = 0; b < nb; ++b) {
      const LocalStiffness& c = bands[b];
      C_by_band[b].push_back(c.C);
      points[b] += double(c.points) / double(packings.size());
      residual[b] += c.relative_residual / double(packings.size());
      const OrthotropicReading r = nearest_orthotropic(c.C);
      std::vector<std::string> row{p.folder, format_double(s.bands[b]), format_double(s.bands[b + 1]),
                                   std::to_string(c.points), format_double(c.relative_residual)};
      for (const auto& ij : C_index) row.push_back(format_double(c.C[ij[0]][ij[1]]));
      for (double v : {r.E1, r.material.G_over_E1, r.material.E2_over_E1, r.material.nu21, r.material.tau_deg,
                       r.non_orthotropy})
        row.push_back(format_double(v));
      packing_rows.push_back(row);
    }
    fitting.update(long(k + 1), long(packings.size()));
  }
  std::vector<EnsembleStiffness> ensemble;
  for (const auto& c : C_by_band) ensemble.push_back(ensemble_stiffness(c));

  // The control: the fitted homogeneous layer on the first packing's grid and kernel.
  std::vector<EnsembleStiffness> control;
  std::vector<LocalStiffness> control_bands;
  if (!s.fit.empty()) {
    const PackingFields& p = packings[0];
    const double h = hd.number("h_over_d"), width = hd.number("width_over_h");
    const FieldKernel kernel(hd.number("w_over_d") / h, hd.number("w_n_over_d") / h, width);
    FiniteElementLayer fe(LayerGeometry{width, 0.0});
    {
      const ProgressHeartbeat beat("local-stiffness: FE layer of the fitted material", progress);
      fe.base_response(material, {0.0});
    }
    std::vector<SmoothedFields> smoothed;
    ProgressReporter fe_fields("local-stiffness: FE fields through the DEM kernel", "responses", progress);
    for (double theta : thetas_of(p)) {
      smoothed.push_back(smooth_samples(fe.field_samples(theta, unsigned(s.points)), p.grid, kernel));
      fe_fields.update(long(smoothed.size()), long(p.thetas.size()));
    }
    std::vector<ResponseFields> responses;
    for (const auto& f : smoothed) responses.push_back({granular_strain(p.grid, f.u_t, f.u_n), &f.tt, &f.nn, &f.tn});
    control_bands = band_stiffness(p.grid, responses, s);
    for (const auto& c : control_bands) control.push_back(ensemble_stiffness({c.C}));
  }

  // The base profiles predicted by the layer of the bands' materials: each
  // band's from its lower edge to the next band's (the first from the base,
  // the last to the surface), E1 as measured (in kn).
  struct Prediction {
    std::string model, description;
    double chi2 = 0;
  };
  std::vector<Prediction> predictions;
  std::vector<Profile> predicted;
  if (profiles) {
    std::vector<OrthotropicReading> bands;
    for (const auto& e : ensemble) bands.push_back(e.reading);
    const GradedMaterial stacked = stacked_layers(s.bands, bands);
    std::size_t mid = 0;
    for (std::size_t b = 0; b < nb; ++b)
      if (std::abs(0.5 * (s.bands[b] + s.bands[b + 1]) - 0.5) < std::abs(0.5 * (s.bands[mid] + s.bands[mid + 1]) - 0.5))
        mid = b;
    ProfileMisfit misfit(*profiles, layer_model_factory("fem"));
    const ProgressHeartbeat beat("local-stiffness: FE base profiles of the layered and homogeneous layers", progress);
    predictions.push_back({"layered", stacked.describe(), misfit.chi2(stacked)});
    predicted = misfit.model_profiles(stacked);
    const OrthotropicMaterial middle = ensemble[mid].reading.material;
    predictions.push_back({"mid-band homogeneous", middle.describe(), misfit.chi2(middle)});
    if (!s.fit.empty()) {
      std::vector<OrthotropicReading> unbiased;
      for (std::size_t b = 0; b < nb; ++b) unbiased.push_back(less_kernel_bias(bands[b], control[b].reading, material));
      const GradedMaterial corrected = stacked_layers(s.bands, unbiased);
      predictions.push_back({"layered less kernel bias", corrected.describe(), misfit.chi2(corrected)});
      predictions.push_back({"fitted homogeneous", material.describe(), misfit.chi2(material)});
    }
  }

  Header out;
  out.set("kind", "local-stiffness-by-height");
  out.set("preparation", hd.get_or("preparation", "?"));
  out.set("alpha_deg", alpha);
  out.set("packings", packings.size());
  out.set("fields", inputs[0] + (inputs.size() > 1 ? " and " + std::to_string(inputs.size() - 1) + " more" : ""));
  out.set("theta_deg", [&] {
    std::string t;
    for (double v : thetas_of(packings[0])) t += (t.empty() ? "" : ",") + format_double(v);
    return t;
  }());
  out.set("w_over_d", hd.number("w_over_d"));
  out.set("w_n_over_d", hd.number("w_n_over_d"));
  out.set("t_max_over_h", s.t_max);
  out.set("exclude_radius_over_h", s.exclude_radius);
  out.set("method", "per band: least squares sigma = C eps, eps = -sym grad u (granular sign), Voigt [tt, nn, tn] "
                    "with engineering shear; nearest orthotropic material: the axes where S13, S23 are least");
  out.set("command", cl.invocation());
  make_directories(s.out);
  {
    Header h = out;
    h.set("units", "C and E1: kn (u in F0/kn, sigma in F0/h, lengths in h); tau: deg from n toward +t");
    h.set("errors", "C: standard error of the mean over packings; material: jackknife over packings");
    Table t(h, ensemble_columns());
    for (std::size_t b = 0; b < nb; ++b) add_ensemble_row(t, s.bands[b], s.bands[b + 1], ensemble[b], points[b], residual[b]);
    t.write(s.out + "/local_stiffness.csv");
  }
  {
    Header h = out;
    h.set("units", "C and E1: kn; tau: deg from n toward +t");
    std::vector<std::string> columns{"folder", "n_min", "n_max", "points", "relative_residual"};
    for (const char* name : C_names) columns.push_back(name);
    for (const char* name : {"E1", "G_over_E1", "E2_over_E1", "nu21", "tau_deg", "non_orthotropy"}) columns.push_back(name);
    Table t(h, columns);
    for (const auto& r : packing_rows) t.add_row(r);
    t.write(s.out + "/per_packing.csv");
  }
  if (!s.fit.empty()) {
    Header h = out;
    h.set("fit", s.fit);
    h.set("G_over_E1", material.G_over_E1);
    h.set("E2_over_E1", material.E2_over_E1);
    h.set("nu21", material.nu21);
    h.set("tau_deg", material.tau_deg);
    h.set("control", "the fitted homogeneous layer (FE), smoothed with the kernel on the grid of " + packings[0].folder);
    h.set("units", "C and E1: E1 of the fitted material; tau: deg from n toward +t");
    Table t(h, ensemble_columns());
    for (std::size_t b = 0; b < nb; ++b)
      add_ensemble_row(t, s.bands[b], s.bands[b + 1], control[b], double(control_bands[b].points),
                       control_bands[b].relative_residual);
    t.write(s.out + "/continuum_control.csv");
  }

  if (profiles) {
    const double n_points = double(profiles->n_points());
    Header h = out;
    h.set("profiles", s.profiles);
    h.set("n_points", n_points);
    h.set("layers", "each band's material from its lower edge to the next band's; the first from the base, the last "
                    "to the surface; E1 as measured");
    h.set("chi2_per_point", "chi2 / n_points: no parameter is fitted (orthofit's chi2_per_dof divides by n_points - 4)");
    Table t(h, {"model", "chi2", "chi2_per_point", "material"});
    for (const Prediction& p : predictions)
      t.row().add(p.model).add(p.chi2).add(p.chi2 / n_points).add(p.description);
    t.write(s.out + "/prediction.csv");
    make_directories(s.out + "/predicted");
    for (auto& p : predicted) {
      Header ph = model_profile_header(p.header, "fem, layered from local-stiffness bands (no fit)");
      ph.set("material", predictions[0].description);
      ph.set("command", cl.invocation());
      p.header = ph;
      write_profile(s.out + "/predicted/" + profile_file_name(p.header.number("theta_deg")), p);
    }
  }

  std::printf("%s alpha %g, %zu packings, w = %g <d>: by band of n/h, the nearest orthotropic material%s\n",
              hd.get_or("preparation", "?").c_str(), alpha, packings.size(), hd.number("w_over_d"),
              s.fit.empty() ? "" : " [control: the fitted homogeneous layer through the same kernel]");
  for (std::size_t b = 0; b < nb; ++b) {
    const EnsembleStiffness& e = ensemble[b];
    const OrthotropicMaterial& m = e.reading.material;
    std::printf("  %.2f-%.2f: tau %7.2f(%.2f)  E2/E1 %.4f(%.4f)  G/E1 %.4f(%.4f)  nu21 %.4f(%.4f)  E1/kn %.4f(%.4f)",
                s.bands[b], s.bands[b + 1], m.tau_deg, e.tau_deg_error, m.E2_over_E1, e.E2_over_E1_error, m.G_over_E1,
                e.G_over_E1_error, m.nu21, e.nu21_error, e.reading.E1, e.E1_error);
    if (!control.empty()) {
      const OrthotropicMaterial& c = control[b].reading.material;
      std::printf("  [tau %7.2f  E2/E1 %.4f  G/E1 %.4f  nu21 %.4f]", c.tau_deg, c.E2_over_E1, c.G_over_E1, c.nu21);
    }
    std::printf("\n");
  }
  for (const Prediction& p : predictions)
    std::printf("  base profiles, %s: chi2 / point %.2f (%s)\n", p.model.c_str(), p.chi2 / double(profiles->n_points()),
                p.description.c_str());
  if (!s.no_plot)
    run_plot_script("fit/crosscheck/scripts/plot_local_stiffness.py", {s.out + "/local_stiffness.png", s.out});
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  MpiSession mpi(argc, argv);
  return run_main("local-stiffness", [&] { return local_stiffness_main(argc, argv); });
}
