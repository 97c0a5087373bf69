// The study's .prm format: deal.II's ParameterHandler (declarations with
// patterns and documentation, parsing, printing).  The only deal.II TU of the
// study: the rest of granular-study uses StudyParameters.
#include "granular_study/study_parameters.hpp"

#include "fit_core/grading_catalog.hpp"
#include "granular_io/command_line.hpp"
#include "granular_io/profile.hpp"

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/patterns.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace granular::study {

namespace {

using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

const std::vector<double>& no_alpha() {
  static const std::vector<double> none;
  return none;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

std::string join(const std::vector<double>& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : ", ") + format_double(x);
  return s;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  for (const auto& item : Patterns::Tools::Convert<std::vector<std::string>>::to_value(
           text, Patterns::List(Patterns::Anything(), 0, Patterns::List::max_int_value, ",")))
    if (!item.empty()) out.push_back(item);
  return out;
}

// Every entry, declared with its pattern and documentation; the current values
// of p become the defaults, so printing gives p's parameter file.
void declare(ParameterHandler& prm, const StudyParameters& p) {
  const auto numbers = Patterns::List(Patterns::Double(), 0);
  prm.declare_entry("output folder", p.output_folder, Patterns::Anything(),
                    "Folder of the study: one sub-folder per stage, logs/, figures/ and report.md. Relative to the "
                    "working directory.");

  prm.enter_subsection("DEM");
  prm.declare_entry("preparations", join(p.preparations), Patterns::List(Patterns::Selection("GG|RL"), 1),
                    "Preparation protocols: GG (grain by grain) and/or RL (rain-like).");
  prm.declare_entry("grains", std::to_string(p.grains), Patterns::Integer(1), "Mobile grains per layer.");
  prm.declare_entry("mu", format_double(p.mu), Patterns::Double(0), "Coulomb friction coefficient.");
  prm.declare_entry("seed", std::to_string(p.seed), Patterns::Integer(0),
                    "Seed of every DEM run (realization r uses a seed derived from it).");
  prm.declare_entry("extra options", p.dem_options, Patterns::Anything(),
                    "Options passed verbatim to every dem-layer run that prepares layers (critical and ensemble), "
                    "e.g. '--kn 1e3 --budget 600000'. Part of the result keys.");
  prm.leave_subsection();

  prm.enter_subsection("critical angle");
  prm.declare_entry("enabled", p.critical ? "true" : "false", Patterns::Bool(), "Run the alpha_c scan.");
  prm.declare_entry("alpha", p.critical_alpha, Patterns::Anything(),
                    "Angles of the scan, deg: a:b:step (or one angle).");
  prm.declare_entry("realizations per angle", std::to_string(p.critical_realizations), Patterns::Integer(1),
                    "Preparations per angle; alpha_c is where the static fraction falls to 1/2.");
  prm.declare_entry("refine step", format_double(p.critical_refine), Patterns::Double(0),
                    "After the scan of 'alpha', angles by this step (deg, below the step of 'alpha') inside the "
                    "bracket where the static fraction crosses 1/2: the last angle above 1/2 and the next one. 0: "
                    "no refinement.");
  prm.declare_entry("search", p.critical_search, Patterns::Selection("grid|bisection"),
                    "grid: every angle of 'alpha'. bisection: the angles of 'alpha' that a bisection of the static "
                    "fraction visits, then outward to the nearest all-static and all-flowing ones (the grid's "
                    "bracket and alpha_c from about half the preparations, when the fraction falls with alpha).");
  prm.leave_subsection();

  prm.enter_subsection("ensembles");
  prm.declare_entry("enabled", p.ensembles ? "true" : "false", Patterns::Bool(),
                    "Run the DEM ensembles (response profiles, and the snapshots that micro and modes analyse).");
  for (const char* prep : {"GG", "RL"})
    prm.declare_entry(std::string("alpha ") + prep, join(p.alphas_of(prep)), numbers,
                      std::string("Tilts of the ") + prep +
                          " ensembles, deg; dense where the moduli soften and near alpha_c.");
  prm.declare_entry("theta", join(p.theta), Patterns::List(Patterns::Double(), 1),
                    "Overload angles from the inward normal, deg, |theta| < 90; fitted together.");
  prm.declare_entry("realizations", std::to_string(p.realizations), Patterns::Integer(1),
                    "Independent packings per alpha.");
  prm.declare_entry("positions", std::to_string(p.positions), Patterns::Integer(1),
                    "Load positions per packing.");
  prm.declare_entry("extra options", p.ensemble_options, Patterns::Anything(),
                    "Options passed verbatim to dem-layer ensemble only, e.g. '--method linear --F0 0.1'. Part of "
                    "the result keys.");
  prm.leave_subsection();

  prm.enter_subsection("fits");
  prm.declare_entry("enabled", p.fits ? "true" : "false", Patterns::Bool(), "Fit the moduli of every alpha.");
  prm.declare_entry("models", join(p.fit_models),
                    Patterns::List(Patterns::Selection("spectral+fem|spectral|fem|graded"), 1),
                    "orthofit models, each a scan of its own: spectral+fem (spectral search, FE polish: the model "
                    "of record), spectral, fem, graded (spectral+fem, then the moduli graded in depth by 'grading', "
                    "FE). The first one is the report's, and the only one with a jackknife.");
  prm.declare_entry("grading", join(p.fit_gradings),
                    Patterns::List(Patterns::Selection(grading_names_joined("|", false)), 1),
                    "The graded model's families (orthofit --grading), a graded fit each: linear (moduli r + (1 - r) "
                    "depth, r at the surface), power, surface, surface-shear, rotation (the axis tau turning "
                    "linearly with height), linear-rotation (both), anisotropy (ln(E1/E2) scaling linearly with height), "
                    "linear-anisotropy, skin (fit/README.md). Part of the graded fits' keys only. 'measured' follows "
                    "a micro profile by height and is orthofit's alone (--height-profile).");
  prm.declare_entry("axis starts", std::to_string(p.fit_axis_starts), Patterns::Integer(1),
                    "Searches of each graded fit, from the homogeneous optimum with its axis turned by k 180/N deg "
                    "(orthofit --axis-starts): one start stopped in another valley of tau on paper_mu0.5 GG at 9 deg "
                    "(chi2 166100 against 115747). Part of the graded fits' keys only.");
  prm.declare_entry("seed", std::to_string(p.fit_seed), Patterns::Integer(0), "Seed of the fits' global stage.");
  prm.declare_entry("extra options", p.fit_options, Patterns::Anything(),
                    "Options passed verbatim to orthofit, e.g. '--starts 8'.");
  prm.declare_entry("jackknife", p.fit_jackknife ? "true" : "false", Patterns::Bool(),
                    "Jackknife errors of the model of record's fits: each ensemble fitted again without each static packing in turn "
                    "(fit/study/scripts/jackknife_fits.py; about 'realizations' times the fit's cost). The fit's "
                    "stated errors take its theta profiles as independent; these do not.");
  prm.declare_entry("jackknife groups", std::to_string(p.fit_jackknife_groups), Patterns::Integer(0),
                    "Groups of packings left out in turn (dem-layer jackknife --groups): that many fits per angle "
                    "instead of one per static packing, and the same as one per packing when there are no more "
                    "packings than groups. 0: each packing. Part of the jackknife's key when above 0.");
  prm.leave_subsection();

  prm.enter_subsection("micro");
  prm.declare_entry("enabled", p.micro ? "true" : "false", Patterns::Bool(),
                    "Microstructure (phi, Z, Z*, mobilisation, contact angles) of every static packing.");
  prm.declare_entry("extra options", p.micro_options, Patterns::Anything(),
                    "Options passed verbatim to dem-layer micro, e.g. '--exclude-base 1 --exclude-surface 1' for "
                    "thin layers.");
  prm.leave_subsection();

  prm.enter_subsection("modes");
  prm.declare_entry("enabled", p.modes ? "true" : "false", Patterns::Bool(),
                    "Vibration modes and the modal decomposition of the response (n70, omega70).");
  prm.declare_entry("preparations", join(p.modes_preparations), Patterns::List(Patterns::Selection("GG|RL"), 0),
                    "Preparations whose packings are analysed (the paper: GG).");
  prm.declare_entry("snapshots per alpha", std::to_string(p.modes_snapshots), Patterns::Integer(1),
                    "Static packings analysed per alpha (the first ones of the ensemble).");
  prm.declare_entry("response theta", format_double(p.modes_theta), Patterns::Double(-89.999, 89.999),
                    "Angle of the overload decomposed on the modes, deg.");
  prm.declare_entry("extra options", p.modes_options, Patterns::Anything(),
                    "Options passed verbatim to dem-layer modes, e.g. '--lowest 300'.");
  prm.leave_subsection();

  prm.enter_subsection("execution");
  prm.declare_entry("threads", std::to_string(p.threads), Patterns::Integer(1),
                    "Threads per process of the DEM runs. Never changes a result.");
  prm.declare_entry("launcher", p.launcher, Patterns::Anything(),
                    "Prefix of the critical and ensemble runs, e.g. 'mpirun -np 8 --hostfile hosts' (ranks run "
                    "realizations; same results as without). Never changes a result.");
  prm.declare_entry("bin dir", p.bin_dir, Patterns::Anything(),
                    "Folder holding dem-layer and orthofit; empty: beside granular-study, then the build tree.");
  prm.leave_subsection();

  prm.enter_subsection("report");
  prm.declare_entry("figure 1 alpha", format_double(p.figure1_alpha), Patterns::Double(-89.999, 89.999),
                    "Fig. 1 shows the profiles and the fit at the fitted alpha nearest to this one, deg.");
  prm.declare_entry("figure 1 theta", join(p.figure1_theta), Patterns::List(Patterns::Double(), 1),
                    "Fig. 1 shows the ensemble theta nearest to these, deg.");
  prm.declare_entry("compare with", join(p.compare_with), Patterns::List(Patterns::Anything(), 0),
                    "Output folders of other studies (another mu, contact law, size; relative to the working "
                    "directory) whose fitted moduli the report shows beside this study's, in 'Beyond the paper'.");
  prm.leave_subsection();
}

// deal.II's messages span many lines: keep the "additional information" on one.
std::string one_line(const dealii::ExceptionBase& e) {
  std::string text = e.what();
  const auto at = text.find("Additional information:");
  if (at != std::string::npos) text = text.substr(at + 23);
  const auto tail = text.find("Stacktrace:");
  if (tail != std::string::npos) text = text.substr(0, tail);
  std::string out;
  for (char c : text) {
    const bool space = c == '\n' || c == ' ' || c == '\t';
    if (space && (out.empty() || out.back() == ' ')) continue;
    out += space ? ' ' : c;
  }
  while (!out.empty() && (out.back() == ' ' || out.back() == '-')) out.pop_back();
  return out;
}

}  // namespace

const std::vector<double>& StudyParameters::alphas_of(const std::string& preparation) const {
  const auto it = alpha.find(preparation);
  return it == alpha.end() ? no_alpha() : it->second;
}

namespace {

// Each "a/b/entry = value" of overrides (';'-separated) set in prm.
void apply_overrides(ParameterHandler& prm, const std::string& overrides) {
  std::istringstream items(overrides);
  for (std::string item; std::getline(items, item, ';');) {
    const auto trim = [](std::string t) {
      t.erase(0, t.find_first_not_of(" \t"));
      t.erase(t.find_last_not_of(" \t") + 1);
      return t;
    };
    if (trim(item).empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos) throw ParameterError("--set '" + trim(item) + "': not 'subsection/entry = value'");
    const std::string path = trim(item.substr(0, eq)), value = trim(item.substr(eq + 1));
    std::vector<std::string> parts;
    std::istringstream names(path);
    for (std::string part; std::getline(names, part, '/');) parts.push_back(trim(part));
    int entered = 0;
    try {
      for (std::size_t k = 0; k + 1 < parts.size(); ++k, ++entered) prm.enter_subsection(parts[k]);
      prm.set(parts.back(), value);
    } catch (const dealii::ExceptionBase& e) {
      throw ParameterError("--set '" + path + " = " + value + "': " + one_line(e));
    }
    for (; entered > 0; --entered) prm.leave_subsection();
  }
}

}  // namespace

StudyParameters read_parameters(const std::string& path, const std::string& overrides) {
  if (!std::ifstream(path)) throw ParameterError(path + ": cannot open the parameter file");
  ParameterHandler prm;
  StudyParameters p;
  declare(prm, p);
  try {
    prm.parse_input(path);
  } catch (const dealii::ExceptionBase& e) {
    throw ParameterError(one_line(e));  // names the file, the line and the entry
  }
  apply_overrides(prm, overrides);
  const auto bad = [&](const std::string& entry, const std::string& what) {
    throw ParameterError(path + ": parameter '" + entry + "': " + what);
  };
  const auto number_list = [&](const std::string& entry, const std::string& text) {
    std::vector<double> v;
    for (const auto& item : split_list(text)) v.push_back(std::stod(item));
    for (double x : v)
      if (!(std::abs(x) < 90)) bad(entry, format_double(x) + " is out of (-90, 90) deg");
    return v;
  };
  p.output_folder = prm.get("output folder");
  if (p.output_folder.empty()) bad("output folder", "must not be empty");

  prm.enter_subsection("DEM");
  p.preparations = split_list(prm.get("preparations"));
  p.grains = int(prm.get_integer("grains"));
  p.mu = prm.get_double("mu");
  p.seed = static_cast<unsigned long>(prm.get_integer("seed"));
  p.dem_options = prm.get("extra options");
  prm.leave_subsection();

  prm.enter_subsection("critical angle");
  p.critical = prm.get_bool("enabled");
  p.critical_alpha = prm.get("alpha");
  std::vector<double> critical_alphas;
  try {
    critical_alphas = parse_range(p.critical_alpha, "alpha");
  } catch (const UsageError& e) {
    bad("critical angle/alpha", "'" + p.critical_alpha + "' is not a:b:step or one angle");
  }
  for (double a : critical_alphas)
    if (!(std::abs(a) < 90)) bad("critical angle/alpha", format_double(a) + " is out of (-90, 90) deg");
  p.critical_realizations = int(prm.get_integer("realizations per angle"));
  p.critical_refine = prm.get_double("refine step");
  if (p.critical_refine > 0) {
    if (critical_alphas.size() < 2) bad("critical angle/refine step", "needs a range a:b:step in 'alpha'");
    const double coarse = critical_alphas[1] - critical_alphas[0];
    if (!(p.critical_refine < coarse - 1e-6))
      bad("critical angle/refine step",
          format_double(p.critical_refine) + " must be below the step of 'alpha' (" + format_double(coarse) + " deg)");
  }
  p.critical_search = prm.get("search");
  if (p.critical_search == "bisection" && critical_alphas.size() < 2)
    bad("critical angle/search", "bisection needs a range a:b:step in 'alpha'");
  prm.leave_subsection();

  prm.enter_subsection("ensembles");
  p.ensembles = prm.get_bool("enabled");
  p.alpha.clear();
  for (const char* prep : {"GG", "RL"})
    p.alpha[prep] = number_list(std::string("ensembles/alpha ") + prep, prm.get(std::string("alpha ") + prep));
  p.theta = number_list("ensembles/theta", prm.get("theta"));
  p.realizations = int(prm.get_integer("realizations"));
  p.positions = int(prm.get_integer("positions"));
  p.ensemble_options = prm.get("extra options");
  prm.leave_subsection();
  for (const auto& prep : p.preparations)
    if (p.ensembles && p.alphas_of(prep).empty()) bad("ensembles/alpha " + prep, "no angle for a preparation to run");

  prm.enter_subsection("fits");
  p.fits = prm.get_bool("enabled");
  p.fit_models = split_list(prm.get("models"));
  p.fit_gradings = split_list(prm.get("grading"));
  for (auto g = p.fit_gradings.begin(); g != p.fit_gradings.end(); ++g)
    if (std::find(g + 1, p.fit_gradings.end(), *g) != p.fit_gradings.end())
      bad("fits/grading", "names the family '" + *g + "' twice");
  p.fit_axis_starts = int(prm.get_integer("axis starts"));
  p.fit_seed = static_cast<unsigned long>(prm.get_integer("seed"));
  p.fit_options = prm.get("extra options");
  p.fit_jackknife = prm.get_bool("jackknife");
  p.fit_jackknife_groups = int(prm.get_integer("jackknife groups"));
  prm.leave_subsection();

  prm.enter_subsection("micro");
  p.micro = prm.get_bool("enabled");
  p.micro_options = prm.get("extra options");
  prm.leave_subsection();

  prm.enter_subsection("modes");
  p.modes = prm.get_bool("enabled");
  p.modes_preparations = split_list(prm.get("preparations"));
  p.modes_snapshots = int(prm.get_integer("snapshots per alpha"));
  p.modes_theta = prm.get_double("response theta");
  p.modes_options = prm.get("extra options");
  prm.leave_subsection();

  prm.enter_subsection("execution");
  p.threads = int(prm.get_integer("threads"));
  p.launcher = prm.get("launcher");
  p.bin_dir = prm.get("bin dir");
  prm.leave_subsection();

  prm.enter_subsection("report");
  p.figure1_alpha = prm.get_double("figure 1 alpha");
  p.figure1_theta = number_list("report/figure 1 theta", prm.get("figure 1 theta"));
  p.compare_with = split_list(prm.get("compare with"));
  prm.leave_subsection();
  return p;
}

void write_parameters(std::ostream& out, const StudyParameters& p) {
  ParameterHandler prm;
  declare(prm, p);
  out << "# granular-study parameters (deal.II ParameterHandler format).\n"
      << "# Stage folders are named after the parameters that change their results, so a changed\n"
      << "# parameter makes new results beside the old ones; 'execution' never changes a result.\n";
  prm.print_parameters(out, ParameterHandler::OutputStyle(ParameterHandler::PRM | ParameterHandler::KeepDeclarationOrder));
}

}  // namespace granular::study
