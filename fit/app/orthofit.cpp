// orthofit: the orthotropic moduli (G/E1, E2/E1, nu21, tau) that reproduce
// the stress-response profiles of one layer, with uncertainties and a figure;
// --scan does it for every alpha subfolder of a folder.
#include "granular_io/atomic_file.hpp"
#include "granular_io/command_line.hpp"
#include "fit_core/fit_models.hpp"
#include "fit_core/fit_report.hpp"
#include "fit_core/graded_report.hpp"
#include "fit_core/measured_profile.hpp"
#include "granular_io/plot.hpp"
#include "granular_io/progress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>

namespace fs = std::filesystem;
using namespace granular;

namespace {

// Output files may name folders that do not exist yet.  Outputs are written
// only after the fit: no folder is made for rejected inputs or options.
void make_parent_folder(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) make_directories(parent.string());
}

void write_output(const std::string& path, const std::function<void(std::ostream&)>& write) {
  make_parent_folder(path);
  write_file_atomically(path, write);
}

struct Settings {
  std::string model;
  std::string json, plot, profiles_out, table;
  std::string grading = "surface", residuals;  // --model graded
  std::string height_profile, profile_quantity = "mobilisation";  // --grading measured
  bool scan = false, independent_noise = false, quiet = false, model_given = false;
  bool profile = false;  // --model graded: chi2 profiles of the grading's parameters
  std::optional<double> load_depth_over_h;  // --load-depth-over-h: instead of the headers'
  unsigned long seed = 1;
  int starts = 0, screen = 0;
  int axis_starts = 3;  // --model graded
};

// A scratch folder removed when it goes out of scope (figure inputs that the
// user did not ask to keep).
class ScratchFolder {
public:
  ScratchFolder() {
    std::string pattern = (fs::temp_directory_path() / "orthofit-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("cannot create a temporary folder in " + pattern);
    path_ = pattern;
  }
  ~ScratchFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const std::string& path() const { return path_; }

private:
  std::string path_;
};

// The FE layer loads its surface only: a force buried below it (the DEM's
// --load-depth) is solved by the spectral layer, which the default model
// then becomes.  Throws UsageError when an FE model was asked for.
std::string model_for(const ProfileSet& data, const Settings& s) {
  if (data.load_depth_over_h() == 0 || s.model == "spectral") return s.model;
  if (s.model_given)
    throw UsageError("--model " + s.model + " solves the FE layer, which loads its surface only; the force of these " +
                     "profiles is buried " + format_double(data.load_depth_over_h()) + " h deep (" +
                     data.load_depth_source() + "): use --model spectral");
  return "spectral";
}

struct Outcome {
  FitRun run;
  std::vector<Profile> fitted;
};

// The input summary and its sum rules, on stdout; the sum rules go into run.
void report_inputs(const ProfileSet& data, FitRun& run) {
  std::cout << "input: " << data.size() << " profile(s), alpha = " << format_double(data.alpha_deg()) << " deg"
            << (data.preparation().empty() ? "" : ", preparation " + data.preparation()) << "\n";
  if (!data.weighted())
    std::cout << "notice: some input has no (or zero) standard errors: uniform weights, uncertainties from the scatter\n";
  for (const auto& notice : data.notices()) std::cout << "notice: " << notice << "\n";
  run.notices = data.notices();
  run.sum_rules = data.check_sum_rules();
  print_sum_rules(std::cout, run.sum_rules);
  for (const auto& c : run.sum_rules)
    if (!c.ok) std::cerr << "orthofit: warning: " << c.name << " violates the sum rules (see above)\n";
}

FitOptions fit_options(const Settings& s) {
  FitOptions options;
  options.seed = s.seed;
  options.correlated_noise = !s.independent_noise;
  // FE alone is ~1000x dearer per evaluation: Levenberg-Marquardt from fewer starts.
  const bool fe_only = s.model == "fem";
  if (fe_only) options.local_search = FitOptions::LocalSearch::levenberg_marquardt;
  options.n_starts = s.starts > 0 ? s.starts : (fe_only ? 1 : options.n_starts);
  options.n_screen = s.screen > 0 ? s.screen : (fe_only ? 16 : options.n_screen);
  options.n_screen = std::max(options.n_screen, options.n_starts);
  if (!s.quiet) {
    // The search's stage lines, each with the time since this fit began.
    const auto clock = std::make_shared<ProgressReporter>("orthofit");
    options.progress = [clock](const std::string& line) {
      clock->say(line + ", elapsed " + format_duration(clock->elapsed()));
    };
  }
  return options;
}

void describe_run(FitRun& run, const ProfileSet& data, const FitOptions& options, const Settings& s,
                  const std::string& command) {
  run.inputs = data.names();
  run.alpha_deg = data.alpha_deg();
  run.preparation = data.preparation();
  run.weighted = data.weighted();
  run.correlated_noise = options.correlated_noise;
  run.load_depth_over_h = data.load_depth_over_h();
  run.load_depth_source = data.load_depth_source();
  run.seed = s.seed;
  run.command = command;
}

Outcome fit_one(const ProfileSet& data, const Settings& s, const std::string& command) {
  FitRun run;
  report_inputs(data, run);
  const FitOptions options = fit_options(s);
  const OrthotropicFit fitter(options);

  const std::string model = model_for(data, s);
  if (model != s.model)
    std::cout << "notice: the force is buried " << format_double(data.load_depth_over_h())
              << " h below the surface: model spectral (the FE layer loads its surface only)\n";
  std::unique_ptr<ProfileMisfit> record, surrogate;
  if (model == "spectral+fem") {
    record = std::make_unique<ProfileMisfit>(data, layer_model_factory("fem"));
    surrogate = std::make_unique<ProfileMisfit>(data, layer_model_factory("spectral"));
    run.result = fitter.fit(*record, *surrogate);
  } else {
    record = std::make_unique<ProfileMisfit>(data, layer_model_factory(model));
    run.result = fitter.fit(*record);
  }
  describe_run(run, data, options, s, command);
  Outcome out{run, {}};
  out.fitted = fitted_profiles(*record, run);
  return out;
}

void write_fitted(const std::string& folder, const std::vector<Profile>& fitted, std::vector<std::string>* paths) {
  make_directories(folder);
  for (const auto& p : fitted) {
    const std::string path = (fs::path(folder) / profile_file_name(p.header.number("theta_deg"))).string();
    write_profile(path, p);
    if (paths) paths->push_back(path);
  }
}

std::string title_of(const FitRun& run) {
  const Parameters p = parameters_of(run.result.material);
  const auto& e = run.result.uncertainty.error;
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "orthofit (%s), alpha = %g deg: G/E1 = %.3f(%.3f), E2/E1 = %.3f(%.3f), nu21 = %.3f(%.3f), "
                "tau = %.1f(%.1f) deg, chi2/dof = %.2f",
                run.result.model.c_str(), run.alpha_deg, p[0], e[0], p[1], e[1], p[2], e[2], p[3], e[3],
                run.result.chi2_per_dof);
  return buf;
}

void plot_fit(const std::string& png, const FitRun& run, const std::vector<std::string>& fitted_paths, const std::string& title) {
  std::vector<std::string> args{png};
  args.insert(args.end(), run.inputs.begin(), run.inputs.end());
  args.push_back("--model");
  args.insert(args.end(), fitted_paths.begin(), fitted_paths.end());
  args.insert(args.end(), {"--title", title});
  make_parent_folder(png);
  run_plot_script("fem/io/scripts/plot_profiles.py", args);
}

// --grading measured or fabric: what it follows, by height, of the data's preparation and alpha.
MeasuredLayer measured_layer_of(const ProfileSet& data, const Settings& s) {
  if (s.height_profile.empty()) return {};
  return read_measured_layer(s.height_profile,
                             {data.preparation(), data.alpha_deg(), data.profiles().front().header.number("h_over_d")},
                             grading_catalog_entry(s.grading)->follows, s.profile_quantity);
}

// The homogeneous fit, then the grading's fit from its optimum, both printed.
GradedRun graded_run(const ProfileSet& data, MeasuredLayer measured, const Settings& s, const std::string& command) {
  FitRun inputs;
  report_inputs(data, inputs);
  const FitOptions options = fit_options(s);
  GradedRun run = fit_graded_layer(data, GradingFamily::named(s.grading, std::move(measured)), options,
                                   {s.axis_starts, s.profile});
  run.homogeneous.sum_rules = inputs.sum_rules;
  describe_run(run.homogeneous, data, options, s, command);
  print_table(std::cout, run.homogeneous);
  print_graded_table(std::cout, data, run);
  return run;
}

// --model graded on one alpha.
int fit_graded(const ProfileSet& data, const Settings& s, const std::string& command) {
  const GradedRun run = graded_run(data, measured_layer_of(data, s), s, command);
  if (!s.json.empty()) write_output(s.json, [&](std::ostream& out) { write_graded_json(out, data, run); });
  if (!s.residuals.empty()) write_output(s.residuals, [&](std::ostream& out) { write_residual_table(out, data, run); });
  std::vector<std::string> fitted_paths;
  std::unique_ptr<ScratchFolder> scratch;
  if (!s.profiles_out.empty()) write_fitted(s.profiles_out, run.fitted, &fitted_paths);
  if (!s.plot.empty()) {
    if (fitted_paths.empty()) {
      scratch = std::make_unique<ScratchFolder>();
      write_fitted(scratch->path(), run.fitted, &fitted_paths);
    }
    char title[200];
    std::snprintf(title, sizeof title, "orthofit (fem, graded '%s'), alpha = %g deg: chi2/dof = %.2f (homogeneous %.2f)",
                  s.grading.c_str(), data.alpha_deg(), run.graded.chi2_per_dof, run.homogeneous.result.chi2_per_dof);
    plot_fit(s.plot, run.homogeneous, fitted_paths, title);
  }
  return 0;
}

int fit_single(const std::vector<std::string>& arguments, const Settings& s, const std::string& command) {
  const ProfileSet data = ProfileSet::load(arguments, s.load_depth_over_h);
  if (s.model == "graded" && data.load_depth_over_h() != 0)
    throw UsageError("--model graded solves the FE layer, which loads its surface only; the force of these profiles is "
                     "buried " + format_double(data.load_depth_over_h()) + " h deep (" + data.load_depth_source() + ")");
  if (s.model == "graded") return fit_graded(data, s, command);
  const Outcome o = fit_one(data, s, command);
  print_table(std::cout, o.run);
  if (!s.json.empty())
    write_output(s.json, [&](std::ostream& out) {
      write_json(out, o.run);
      out << "\n";
    });
  std::vector<std::string> fitted_paths;
  std::unique_ptr<ScratchFolder> scratch;
  if (!s.profiles_out.empty()) write_fitted(s.profiles_out, o.fitted, &fitted_paths);
  if (!s.plot.empty()) {
    if (fitted_paths.empty()) {
      scratch = std::make_unique<ScratchFolder>();
      write_fitted(scratch->path(), o.fitted, &fitted_paths);
    }
    plot_fit(s.plot, o.run, fitted_paths, title_of(o.run));
  }
  return 0;
}

// The scan table drawn by fit/scripts/plot_scan.py.
void plot_scan_table(const Settings& s, const std::function<void(std::ostream&)>& write_table) {
  std::unique_ptr<ScratchFolder> scratch;
  std::string table = s.table;
  if (table.empty()) {
    scratch = std::make_unique<ScratchFolder>();
    table = scratch->path() + "/scan.csv";
    write_file_atomically(table, write_table);
  }
  make_parent_folder(s.plot);
  run_plot_script("fit/scripts/plot_scan.py", {s.plot, table});
}

// --scan --model graded: the graded fit of every subfolder, a row each in the
// table (the graded bulk under the homogeneous table's columns, then the
// grading's parameters and the homogeneous chi2/dof); --json: an array of
// the single fits' JSON.
int fit_graded_scan(const std::vector<fs::path>& folders, const std::vector<ProfileSet>& sets,
                    const std::vector<MeasuredLayer>& measured, const Settings& s,
                    const std::string& command, ProgressReporter& scanned) {
  std::vector<GradedRun> runs;
  for (std::size_t i = 0; i < folders.size(); ++i) {
    std::cout << "== " << folders[i].string() << "\n";
    runs.push_back(graded_run(sets[i], measured[i], s, command));
    if (!s.profiles_out.empty())
      write_fitted((fs::path(s.profiles_out) / folders[i].filename()).string(), runs.back().fitted, nullptr);
    scanned.update(long(i + 1), long(folders.size()));
  }
  std::vector<std::size_t> order(runs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return runs[a].homogeneous.alpha_deg < runs[b].homogeneous.alpha_deg;
  });
  std::vector<GradedRun> sorted;
  std::vector<ProfileSet> sorted_sets;
  for (std::size_t i : order) sorted.push_back(runs[i]), sorted_sets.push_back(sets[i]);
  const auto table = [&](std::ostream& out) { write_graded_scan_table(out, sorted, command); };
  std::cout << "\n";
  table(std::cout);
  if (!s.table.empty()) write_output(s.table, table);
  if (!s.json.empty()) write_output(s.json, [&](std::ostream& out) { write_graded_scan_json(out, sorted_sets, sorted); });
  if (!s.plot.empty()) plot_scan_table(s, table);
  return 0;
}

int fit_scan(const std::vector<std::string>& arguments, const Settings& s, const std::string& command) {
  if (arguments.size() != 1 || !fs::is_directory(arguments[0]))
    throw UsageError("--scan takes one folder whose subfolders hold the profiles of one alpha each");
  std::vector<fs::path> folders;
  for (const auto& entry : fs::directory_iterator(arguments[0]))
    if (entry.is_directory()) folders.push_back(entry.path());
  std::sort(folders.begin(), folders.end());
  if (folders.empty()) throw std::runtime_error(arguments[0] + ": no subfolders to scan");

  std::vector<ProfileSet> sets;  // every subfolder is checked before the first fit
  std::vector<MeasuredLayer> measured;
  for (const auto& folder : folders) {
    sets.push_back(ProfileSet::load({folder.string()}, s.load_depth_over_h));
    model_for(sets.back(), s);
    measured.push_back(measured_layer_of(sets.back(), s));
  }
  ProgressOptions quiet;
  quiet.quiet = s.quiet;
  ProgressReporter scanned("orthofit --scan", "folders", quiet);
  if (s.model == "graded") return fit_graded_scan(folders, sets, measured, s, command, scanned);
  std::vector<Outcome> outcomes;
  for (std::size_t i = 0; i < folders.size(); ++i) {
    std::cout << "== " << folders[i].string() << "\n";
    outcomes.push_back(fit_one(sets[i], s, command));
    print_table(std::cout, outcomes.back().run);
    scanned.update(long(i + 1), long(folders.size()));
  }
  std::vector<FitRun> runs;
  for (std::size_t i = 0; i < folders.size(); ++i) {
    if (!s.profiles_out.empty())
      write_fitted((fs::path(s.profiles_out) / folders[i].filename()).string(), outcomes[i].fitted, nullptr);
    runs.push_back(outcomes[i].run);
  }
  std::stable_sort(runs.begin(), runs.end(), [](const FitRun& a, const FitRun& b) { return a.alpha_deg < b.alpha_deg; });
  for (std::size_t i = 1; i < runs.size(); ++i)
    if (runs[i].alpha_deg == runs[i - 1].alpha_deg && runs[i].preparation == runs[i - 1].preparation)
      std::cerr << "orthofit: warning: two subfolders have alpha = " << format_double(runs[i].alpha_deg) << " deg\n";

  std::cout << "\n";
  write_scan_table(std::cout, runs, command);
  if (!s.table.empty()) write_output(s.table, [&](std::ostream& out) { write_scan_table(out, runs, command); });
  if (!s.json.empty()) write_output(s.json, [&](std::ostream& out) { write_scan_json(out, runs, command); });
  if (!s.plot.empty()) plot_scan_table(s, [&](std::ostream& out) { write_scan_table(out, runs, command); });
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return run_fit_program("orthofit", argc, argv, [&] {
    Settings s;
    s.model = fe_model_available() ? "spectral+fem" : "spectral";
    std::vector<std::string> inputs;
    CommandLine cli("orthofit",
                    "Fits the orthotropic moduli G/E1, E2/E1, nu21 and tau (canonical: E2 <= E1, tau in (-90, 90])\n"
                    "to stress-response profiles of one alpha (all theta at once): chi-square of sigma_nn and\n"
                    "sigma_tn against the continuum model smoothed by the data's coarse-graining kernel.\n"
                    "Global stage (seeded screening + NLopt BOBYQA multistart) with the spectral model, then the\n"
                    "FE model of record; Gauss-Newton uncertainties.");
    cli.positional("DIR_OR_FILES", "profile CSVs, or folders of profile_theta*.csv (--scan: one folder of alpha subfolders)",
                   inputs);
    cli.option("model",
               "forward model: spectral, fem (FE alone), spectral+fem (search with spectral, polish and report "
               "with FE), or graded (spectral+fem, then moduli graded in depth, FE, from that optimum)",
               s.model);
    cli.option("grading", "--model graded: surface (delta, stiffness), surface-shear (delta, stiffness, shear), "
               "power (exponent, d0), linear (surface_ratio), rotation (surface_rotation_deg: the axis turning "
               "linearly with height), linear-rotation (surface_ratio, surface_rotation_deg), anisotropy "
               "(surface_anisotropy_ratio: ln(E1/E2) scaling linearly with height), linear-anisotropy "
               "(surface_ratio, surface_anisotropy_ratio) or skin (delta, skin_anisotropy_ratio, skin_rotation_deg: "
               "a top layer of its own anisotropy and axis), measured (measured_exponent: the moduli as a power "
               "of a quantity measured by height, --height-profile) or fabric (fabric_anisotropy_exponent, "
               "fabric_axis_weight: the anisotropy and the axis following the contact fabric by height)", s.grading);
    cli.option("height-profile",
               "--grading measured or fabric: dem-layer micro's micro_profiles.csv holding the quantity (or "
               "fabric_c2 and fabric_s2) by height of each input's preparation and alpha", s.height_profile);
    cli.option("profile-quantity", "--grading measured: the quantity of --height-profile the moduli follow "
               "(mobilisation, Z, phi, ...)", s.profile_quantity);
    cli.flag("profile",
             "--model graded: also profile chi2 along each grading parameter (the others refitted at each value) for "
             "its interval, where chi2 rises by one stated error's worth; about as many FE solves again",
             s.profile);
    cli.option("axis-starts",
               "--model graded: searches from the homogeneous optimum with its axis turned by k 180/N deg, "
               "k = 0 .. N-1, keeping the lowest (a graded optimum may lie in another valley of tau); N times the cost",
               s.axis_starts);
    cli.option("residuals", "--model graded: write the residuals of both fits per theta and t to this CSV", s.residuals);
    cli.option("json", "write the fit result as JSON to this file", s.json);
    cli.option("plot", "write a PNG figure (data with error bars and the fit; --scan: parameters vs alpha)", s.plot);
    cli.option("profiles-out", "write the fitted profiles (CSV, one per theta) into this folder", s.profiles_out);
    cli.flag("scan", "fit every subfolder (one alpha each) of the folder given", s.scan);
    cli.option("table", "--scan: also write the table of parameters vs alpha to this CSV", s.table);
    cli.option("seed", "seed of the global stage's start points", s.seed);
    cli.option("starts", "local searches of the global stage (0: 5, or 1 with --model fem)", s.starts);
    cli.option("screen", "random materials screened for the starts (0: 48, or 16 with --model fem)", s.screen);
    cli.flag("independent-noise", "treat data points as independent (default: noise correlated by the cg kernel)",
             s.independent_noise);
    cli.flag("quiet", "no progress lines on stderr", s.quiet);
    double load_depth = 0;
    cli.option("load-depth-over-h",
               "depth of the force below the free surface, in h, for every input (default: the header's "
               "load_depth_over_h, or the DEM's load_depth in <d> over h_over_d, or 0)", load_depth);
    if (!cli.parse(argc, argv)) return 0;
    s.model_given = cli.given("model");
    if (cli.given("load-depth-over-h")) {
      if (!(load_depth >= 0 && load_depth < 1)) throw UsageError("--load-depth-over-h must be in [0, 1)");
      s.load_depth_over_h = load_depth;
    }
    if (s.model != "spectral" && s.model != "fem" && s.model != "spectral+fem" && s.model != "graded")
      throw UsageError("--model must be spectral, fem, spectral+fem or graded, got '" + s.model + "'");
    if (s.model != "graded" && (cli.given("grading") || cli.given("residuals") || cli.given("axis-starts") || s.profile ||
                                cli.given("height-profile") || cli.given("profile-quantity")))
      throw UsageError("--grading, --residuals, --axis-starts, --profile, --height-profile and --profile-quantity are for "
                       "--model graded");
    if (s.axis_starts < 1) throw UsageError("--axis-starts must be >= 1, got " + std::to_string(s.axis_starts));
    if (s.model == "graded") {
      const auto names = GradingFamily::names();
      if (std::find(names.begin(), names.end(), s.grading) == names.end())
        throw UsageError("--grading must be " + GradingFamily::names_text() + ", got '" + s.grading + "'");
      if (s.scan && !s.residuals.empty()) throw UsageError("--residuals is for one alpha (no --scan)");
      const MeasuredInput follows = grading_catalog_entry(s.grading)->follows;
      if (follows != MeasuredInput::nothing && s.height_profile.empty())
        throw UsageError("--grading " + s.grading + " follows a measured profile: give --height-profile");
      if (follows == MeasuredInput::nothing && cli.given("height-profile"))
        throw UsageError("--height-profile is for --grading " +
                         grading_names_where(" or ", [](const GradingCatalogEntry& e) { return e.follows_measurement(); }));
      if (follows != MeasuredInput::quantity && cli.given("profile-quantity"))
        throw UsageError("--profile-quantity is for --grading " +
                         grading_names_where(" or ", [](const GradingCatalogEntry& e) { return e.follows == MeasuredInput::quantity; }));
    }
    if ((s.model == "fem" || s.model == "spectral+fem" || s.model == "graded") && !fe_model_available())
      throw UsageError("--model " + s.model + " needs the deal.II build (this orthofit has the spectral model only)");
    if (s.starts < 0 || s.screen < 0) throw UsageError("--starts and --screen must be >= 0");
    if (!s.table.empty() && !s.scan) throw UsageError("--table is for --scan");
    return s.scan ? fit_scan(inputs, s, cli.invocation()) : fit_single(inputs, s, cli.invocation());
  });
}
