#include "dem_app/options.hpp"

#include "dem_core/snapshot.hpp"
#include "dem_response/parallel.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <unistd.h>
#include <variant>

namespace granular::dem {

void PrepareArgs::declare(CommandLine& cl, bool with_alpha) {
  std::string names;
  for (const std::string& n : protocol_names()) names += (names.empty() ? "" : ", ") + n;
  cl.option("protocol", "deposition protocol: " + names + " (dem/README.md)", protocol);
  cl.option("flow-rule", "how a deposited layer is judged static or flowing: free-dynamics or fire-quench", flow_rule);
  for (const PreparationParameter& p : preparation_parameters(o))
    std::visit([&](auto* v) { cl.option(p.option, p.help, *v); }, p.value);
  if (with_alpha) cl.option("alpha", "tilt of the base, deg", o.alpha_deg);
  cl.option("grains", "number of mobile grains", o.grains);
  cl.option("contact-law", "linear, linear-rolling or hertz-mindlin (dem/README.md, Contact laws)", contact_law);
  cl.option("mu", "Coulomb friction coefficient", o.law.mu);
  cl.option("kn", "normal contact stiffness, <m> g / <d> (hertz-mindlin: (4/3) E*, fn = kn sqrt(R_eff) delta^1.5)",
            o.law.kn);
  cl.option("kt-over-kn", "tangential / normal (tangent) stiffness", o.law.kt_over_kn);
  cl.option("restitution", "normal restitution (sets the normal damping)", o.law.restitution);
  cl.option("tangential-damping", "tangential damping ratio zeta_t: gamma_t = 2 zeta_t sqrt(m_eff kt)",
            o.law.tangential_damping);
  cl.option("rolling-friction", "linear-rolling: mu_r, |M_r| <= mu_r R_eff fn", o.law.rolling_friction);
  cl.option("rolling-stiffness", "linear-rolling: kr / (kn R_eff^2)", o.law.rolling_stiffness);
  cl.option("rolling-damping", "linear-rolling: rolling damping ratio zeta_r, gamma_r = 2 zeta_r sqrt(I_eff kr)",
            o.law.rolling_damping);
  cl.option("d-min", "size law: smallest diameter (diameters uniform in [d-min, d-max])", o.sizes.d_min);
  cl.option("d-max", "size law: largest diameter", o.sizes.d_max);
  cl.option("width-over-h", "periodic width over the expected thickness", o.width_over_h);
  cl.option("dt-fraction", "time step / contact duration of the lightest pair", o.dt_fraction);
  cl.option("rest-force", "rest criterion: max net force per grain, <m> g", o.relax.rest.force);
  cl.option("rest-torque", "rest criterion: max net torque per grain, <m> g <d>", o.relax.rest.torque);
  cl.option("rest-energy", "rest criterion: kinetic energy per grain, <m> g <d>", o.relax.rest.kinetic_energy);
  cl.option("budget", "relaxation steps after which a layer not at rest is declared flowing", budget);
  cl.option("seed", "random seed", seed);
}

PrepareOptions PrepareArgs::get() {
  try {
    o.protocol = parse_protocol(protocol);
    o.flow_rule = parse_flow_rule(flow_rule);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  for (const PreparationParameter& p : preparation_parameters(o)) {
    const double v = std::visit([](auto* x) { return double(*x); }, p.value);
    if (!(p.may_be_zero ? v >= 0 : v > 0))
      throw UsageError("--" + p.option + " must be " + (p.may_be_zero ? ">= 0" : "> 0"));
  }
  o.seed = seed;
  o.relax.max_steps = long(budget);
  if (o.grains < 1) throw UsageError("--grains must be >= 1");
  if (!(std::abs(o.alpha_deg) < 90)) throw UsageError("--alpha must be in (-90, 90) deg");
  try {
    o.law.kind = parse_law(contact_law);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--contact-law: ") + e.what());
  }
  try {
    validate(o.law);
  } catch (const InvalidLaw& e) {
    std::string option = e.key;
    std::replace(option.begin(), option.end(), '_', '-');
    throw UsageError("--" + option + " " + e.condition);
  }
  if (!(o.sizes.d_min > 0)) throw UsageError("--d-min must be > 0");
  if (!(o.sizes.d_max >= o.sizes.d_min)) throw UsageError("--d-max must be >= --d-min");
  if (!(o.base.gap < o.sizes.d_min))
    throw UsageError("--base-gap must be below --d-min (the smallest grain would fall through the base)");
  if (!(o.width_over_h > 0)) throw UsageError("--width-over-h must be > 0");
  if (!(o.dt_fraction > 0 && o.dt_fraction <= 0.2)) throw UsageError("--dt-fraction must be in (0, 0.2]");
  if (!(o.relax.rest.force > 0 && o.relax.rest.torque > 0 && o.relax.rest.kinetic_energy > 0))
    throw UsageError("rest thresholds must be > 0");
  return o;
}

void ResponseArgs::declare(CommandLine& cl) {
  cl.option("theta", "overload angles from the inward normal, deg, positive downhill", s.theta_deg);
  cl.option("method", "md (relax to the new equilibrium) or linear (stiffness matrix)", method);
  cl.option("positions", "load positions per packing (spaced by >= h)", s.positions);
  cl.option("F0", "overload, <m> g", s.response.F0);
  cl.option("load-depth",
            "load the grain closest to this far below the centre of the chosen surface grain, <d> (0: that grain)",
            s.load_rule.depth);
  cl.option("response-tolerance", "rest criterion (force, torque) of the response relaxations",
            s.response.relax.rest.force);
  cl.option("w", "Gaussian coarse-graining width (standard deviation), <d>", s.w_over_d);
  cl.flag("prestress", "linear method: include the geometric stiffness of the contact forces", s.response.prestress);
}

ResponseSetup ResponseArgs::get() {
  s.response.method = parse_method(method);
  for (double t : s.theta_deg)
    if (!(std::abs(t) < 90)) throw UsageError("--theta " + format_double(t) + " is out of (-90, 90) deg");
  if (s.positions < 1) throw UsageError("--positions must be >= 1");
  if (!(s.response.F0 > 0)) throw UsageError("--F0 must be > 0");
  if (!(s.w_over_d > 0)) throw UsageError("--w must be > 0");
  if (!(s.load_rule.depth >= 0)) throw UsageError("--load-depth must be >= 0");
  if (!(s.response.relax.rest.force > 0)) throw UsageError("--response-tolerance must be > 0");
  s.response.relax.rest.torque = s.response.relax.rest.force;
  return s;
}

std::string option_for_setting(const std::string& key) {
  static const std::map<std::string, std::string> options{
      {"preparation", "--protocol"},           {"alpha_deg", "--alpha"},
      {"grains", "--grains"},                  {"mu", "--mu"},
      {"kn", "--kn"},                          {"kt_over_kn", "--kt-over-kn"},
      {"restitution", "--restitution"},        {"target_width_over_h", "--width-over-h"},
      {"dt_fraction", "--dt-fraction"},        {"rest_force", "--rest-force"},
      {"rest_torque", "--rest-torque"},        {"rest_kinetic_energy", "--rest-energy"},
      {"relax_budget_steps", "--budget"},      {"seed", "--seed"},
      {"thetas_deg", "--theta"},               {"method", "--method"},
      {"positions_per_packing", "--positions"}, {"F0_over_mg", "--F0"},
      {"response_rest_force", "--response-tolerance"}, {"response_rest_torque", "--response-tolerance"},
      {"w_over_d", "--w"},                     {"prestress", "--prestress"},
      {"load_depth", "--load-depth"},          {"d_min", "--d-min"},
      {"d_max", "--d-max"}};
  const auto it = options.find(key);
  if (it != options.end()) return it->second;
  if (key == "flow_rule") return "--flow-rule";
  PrepareOptions o;
  for (const PreparationParameter& p : preparation_parameters(o)) {
    std::string k = p.option;
    std::replace(k.begin(), k.end(), '-', '_');
    if (k == key) return "--" + p.option;
  }
  return key;
}

Packing read_static_snapshot(const std::string& path) {
  Packing p = read_snapshot(path);
  const std::string status = p.meta.get_or("status", "static");
  if (status != "static")
    throw std::runtime_error(path + ": not a static layer (status: " + status + ")");
  return p;
}

void require_writable_output(const std::string& path, const std::string& option, bool is_folder) {
  namespace fs = std::filesystem;
  if (path.empty()) throw UsageError(option + " is required");
  std::error_code ec;
  const fs::path target = fs::absolute(path, ec);
  if (fs::exists(target, ec) && fs::is_directory(target, ec) != is_folder)
    throw UsageError(option + " '" + path + "' exists and is " + (is_folder ? "not a folder" : "a folder"));
  fs::path folder = target.parent_path();
  if (!is_folder && !fs::is_directory(folder, ec))
    throw UsageError(option + " '" + path + "': folder '" + folder.string() + "' does not exist");
  if (is_folder) {
    folder = target;
    while (!fs::exists(folder, ec) && folder.has_parent_path() && folder != folder.parent_path())
      folder = folder.parent_path();
  }
  if (!fs::is_directory(folder, ec))
    throw UsageError(option + " '" + path + "': '" + folder.string() + "' is not a folder");
  if (::access(folder.c_str(), W_OK | X_OK) != 0)
    throw UsageError(option + " '" + path + "': folder '" + folder.string() + "' is not writable");
}

void MicroArgs::declare(CommandLine& cl) {
  cl.option("exclude-base", "band above the base left out of the bulk, in <d>", o.exclude_base);
  cl.option("exclude-surface", "band below the surface left out of the bulk, in <d>", o.exclude_surface);
  cl.option("profile-bin", "height bin of the profiles, in <d>", o.profile_bin);
  cl.option("rattler-load", "a grain pushed down by less than this times its weight carries only its weight",
            o.rattler_load);
  cl.option("angle-bins", "bins of the contact-angle histogram over 360 deg", o.angle_bins);
  cl.option("mobilisation-bins", "bins of the |ft|/(mu fn) histogram on [0, 1]", o.mobilisation_bins);
}

MicroOptions MicroArgs::get() const {
  if (!(o.exclude_base >= 0) || !(o.exclude_surface >= 0) || !(o.profile_bin > 0) || !(o.rattler_load >= 0) ||
      o.angle_bins < 4 || o.mobilisation_bins < 1)
    throw UsageError("exclusion bands and the rattler load must be >= 0, bins positive (angle bins >= 4)");
  return o;
}

MicroOptions parse_micro_options(const std::string& words) {
  std::vector<std::string> argv{"--micro-options"};
  std::istringstream in(words);
  for (std::string w; in >> w;) argv.push_back(w);
  std::vector<const char*> c;
  for (const auto& a : argv) c.push_back(a.c_str());
  CommandLine cl("--micro-options", "the options of dem-layer micro's statistics");
  MicroArgs m;
  m.declare(cl);
  bool no_plot = false;  // dem-layer micro's own flag: accepted, so that its options pass as they are
  cl.flag("no-plot", "no effect here", no_plot);
  try {
    if (!cl.parse(int(c.size()), c.data())) throw UsageError("--help is not one of them");
    return m.get();
  } catch (const UsageError& e) {
    throw UsageError(std::string("--micro-options: ") + e.what());
  }
}

void ProgressArgs::declare(CommandLine& cl) { cl.flag("quiet", "no progress lines on stderr", quiet); }

ProgressOptions ProgressArgs::get() const {
  ProgressOptions o;
  o.quiet = quiet;
  return o;
}

std::string ProgressArgs::label(const std::string& name) {
  return mpi_size() > 1 ? name + " [rank " + std::to_string(mpi_rank()) + "]" : name;
}

std::vector<Profile> read_ensemble_profiles(const std::string& dir) {
  if (!std::filesystem::is_directory(dir)) throw std::runtime_error("'" + dir + "' is not a folder");
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename();
    if (name.rfind("profile_theta", 0) == 0 && entry.path().extension() == ".csv") files.push_back(entry.path());
  }
  if (files.empty()) throw std::runtime_error("'" + dir + "' holds no profile_theta*.csv of an ensemble");
  std::sort(files.begin(), files.end());
  std::vector<Profile> profiles;
  for (const auto& f : files) profiles.push_back(read_profile(f));
  return profiles;
}

ResponseSetup ensemble_setup(const std::vector<Profile>& profiles) {
  ResponseSetup s;
  const Header& h = profiles.front().header;
  s.theta_deg.clear();
  for (const auto& p : profiles) s.theta_deg.push_back(p.header.number("theta_deg"));
  s.kernel = h.get_or("cg_kernel", s.kernel);
  s.w_over_d = h.number_or("w_over_d", s.w_over_d);
  s.grid_spacing = h.number_or("grid_spacing_over_d", s.grid_spacing);
  return s;
}

void EnsembleArgs::declare(CommandLine& cl) {
  cl.positional("ENSEMBLE", "folder of dem-layer ensemble (realizations/ and profile_theta*.csv)", inputs);
  cl.option("out", "output folder", out);
}

const std::string& EnsembleArgs::folder(const std::string& command) const {
  if (inputs.size() != 1) throw UsageError(command + " takes one ensemble folder");
  if (out.empty()) throw UsageError("--out is required");
  require_writable_output(out, "--out", true);
  return inputs[0];
}

}  // namespace granular::dem
