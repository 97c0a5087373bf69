#include "granular_study/study_report.hpp"

#include "granular_io/atomic_file.hpp"
#include "granular_io/plot.hpp"
#include "granular_io/profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

namespace granular::study {

namespace {

constexpr double nan_value = std::numeric_limits<double>::quiet_NaN();

std::string fixed(double x, int digits) {
  if (!std::isfinite(x)) return "n/a";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, x);
  const std::string text = buf;
  // A small negative number rounded to zero reads "0.0", not "-0.0".
  return text[0] == '-' && text.find_first_not_of("-0.") == std::string::npos ? text.substr(1) : text;
}

// "0.338 ± 0.003": the value to the error's first significant digits.
std::string with_error(double x, double err) {
  if (!std::isfinite(x)) return "n/a";
  if (!std::isfinite(err) || err <= 0) {  // one packing: four significant digits
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.4g", x);
    return buf;
  }
  const int digits = std::clamp(int(std::ceil(-std::log10(err))) + 1, 0, 6);
  return fixed(x, digits) + " ± " + fixed(err, digits);
}

struct MeanError {
  double mean = nan_value, error = nan_value;
  int n = 0;
};

MeanError mean_error(const std::vector<double>& v) {
  MeanError m;
  m.n = int(v.size());
  if (v.empty()) return m;
  double s = 0;
  for (double x : v) s += x;
  m.mean = s / m.n;
  if (m.n > 1) {
    double q = 0;
    for (double x : v) q += (x - m.mean) * (x - m.mean);
    m.error = std::sqrt(q / (m.n - 1) / m.n);
  }
  return m;
}

// The done stages' tables.
struct Results {
  std::map<std::string, CsvTable> critical;                         // preparation
  std::map<std::pair<std::string, std::string>, CsvTable> fits;     // (preparation, Stage::fit_name)
  std::map<std::pair<std::string, double>, CsvTable> micro;         // (preparation, alpha)
  std::map<std::pair<std::string, double>, MeanError> fabric_axis;  // (preparation, alpha), deg from n
  std::map<std::pair<std::string, double>, CsvTable> modes;         // (preparation, alpha)
  std::map<std::pair<std::string, double>, std::string> modes_dir;
  std::map<std::pair<std::string, std::string>, std::string> fit_dir;  // (preparation, Stage::fit_name)
  std::map<std::pair<std::string, std::string>, CsvTable> jackknife;      // (preparation, model)
  std::map<std::pair<std::string, std::string>, std::string> jackknife_dir;
  // The jackknife table of a fit, or nullptr.
  const CsvTable* jackknife_of(const std::pair<std::string, std::string>& fit) const {
    const auto it = jackknife.find(fit);
    return it == jackknife.end() ? nullptr : &it->second;
  }
};

// The axis of most contact normals, deg from n toward +t, the convention of
// tau (dem-layer micro: P(a) = [1 + a2 cos 2(a - theta2) + ...] / 2 pi):
// theta2 of each packing (micro_snapshots.csv) as a deviation, modulo 180
// deg, from the axis of the ensemble's mean moments; mean and standard error.
MeanError fabric_axis(const CsvTable& summary, const CsvTable& snapshots) {
  const double axis = 0.5 * std::atan2(summary.number(0, "mean_sin2"), summary.number(0, "mean_cos2")) * 180 / std::acos(-1.0);
  std::vector<double> deviation;
  for (std::size_t i = 0; i < snapshots.rows.size(); ++i) {
    const double d = snapshots.number(i, "theta2_deg") - axis;
    if (std::isfinite(d)) deviation.push_back(d - 180 * std::round(d / 180));
  }
  MeanError m = mean_error(deviation);
  m.mean += axis;
  return m;
}

Results collect(const StudyPlan& plan, const StudyFolder& f) {
  Results r;
  for (const Stage& s : plan.stages) {
    if (!f.done(s) || file_exists(f.path(s) + "/" + StudyFolder::no_input_file)) continue;
    const std::string dir = f.path(s);
    switch (s.kind) {
      case StageKind::critical: r.critical[s.preparation] = read_csv_table(dir + "/scan.csv"); break;
      case StageKind::fit:
        r.fits[{s.preparation, s.fit_name()}] = read_csv_table(dir + "/scan.csv");
        r.fit_dir[{s.preparation, s.fit_name()}] = dir;
        break;
      case StageKind::micro: {
        const CsvTable& summary = r.micro[{s.preparation, s.alpha_deg}] = read_csv_table(dir + "/micro_summary.csv");
        if (file_exists(dir + "/micro_snapshots.csv"))
          r.fabric_axis[{s.preparation, s.alpha_deg}] = fabric_axis(summary, read_csv_table(dir + "/micro_snapshots.csv"));
        break;
      }
      case StageKind::modes:
        r.modes[{s.preparation, s.alpha_deg}] = read_csv_table(dir + "/modes_summary.csv");
        r.modes_dir[{s.preparation, s.alpha_deg}] = dir;
        break;
      case StageKind::jackknife:
        r.jackknife[{s.preparation, s.model}] = read_csv_table(dir + "/jackknife.csv");
        r.jackknife_dir[{s.preparation, s.model}] = dir;
        break;
      case StageKind::ensemble: break;
    }
  }
  return r;
}

// alpha_c of a critical scan's table, NaN when it has none.
double alpha_c_of(const CsvTable& scan) { return number_in(scan.header, "alpha_c_deg"); }

// The angle between two directions, deg, in [0, 90]: an axis is a direction modulo 180 deg.
double axis_distance_deg(double a, double b) { return std::abs(a - b - 180 * std::round((a - b) / 180)); }

MeanError modes_column(const CsvTable& t, const std::string& column) {
  std::vector<double> v;
  for (std::size_t i = 0; i < t.rows.size(); ++i)
    if (std::isfinite(t.number(i, column)) && t.number(i, "n70") > 0) v.push_back(t.number(i, column));
  return mean_error(v);
}

std::string verdict(bool measured, bool agrees) { return !measured ? "not measured" : agrees ? "agrees" : "differs"; }

// The four moduli of every fit table: column and label.
struct BulkParameter {
  const char* column;
  const char* label;
};
constexpr BulkParameter bulk_parameters[] = {
    {"G_over_E1", "G/E1"}, {"E2_over_E1", "E2/E1"}, {"nu21", "nu21"}, {"tau_deg", "tau"}};

bool ends_with(const std::string& s, const std::string& end) {
  return s.size() > end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

// The extra parameters of a graded fit's table (orthofit --scan --model
// graded): its columns beyond the homogeneous table's, errors, correlations
// and profiles aside.
// What a graded table's family does to the layer (orthofit --grading).
std::string grading_description(const std::string& grading) {
  const std::string linear = "E1, E2, G scale with the height as r + (1 - r) depth, r the surface's over the base's "
                             "(r = 1 is the homogeneous layer, the family's limit)";
  const std::string rotation = "the orthotropic axis turns linearly with the height, from tau at the base to tau + "
                               "surface_rotation_deg at the surface (0: the homogeneous layer)";
  if (grading == "linear") return "The layer's " + linear + "; nu21 and tau are the same at every height.";
  if (grading == "rotation") return "The layer's moduli are the bulk's at every height, and " + rotation + ".";
  if (grading == "linear-rotation")
    return "The layer's " + linear + ", and " + rotation + ": the softening and the turning of the axis, which the "
           "linear grading alone may confuse through its correlation with tau, are fitted together.";
  const std::string anisotropy = "anisotropy ln(E1/E2) scales linearly with the height, from the bulk's at the base "
                                 "to surface_anisotropy_ratio times it at the surface (1: the homogeneous layer; 0: an "
                                 "isotropic surface)";
  if (grading == "anisotropy")
    return "The layer's " + anisotropy + ", with sqrt(E1 E2), G, tau and sqrt(nu12 nu21) the same at every height.";
  if (grading == "linear-anisotropy")
    return "The layer's " + linear + ", and its " + anisotropy + ", with G/sqrt(E1 E2), tau and sqrt(nu12 nu21) the "
           "same at every height: the softening and the anisotropy's grading, which differ at low tilt, are fitted "
           "together.";
  if (grading == "skin")
    return "The layer is the bulk below the height 1 - delta and a skin above it whose anisotropy ln(E1/E2) is "
           "skin_anisotropy_ratio times the bulk's and whose axis is turned by skin_rotation_deg (sqrt(E1 E2), G and "
           "sqrt(nu12 nu21) the bulk's): the top row of a DEM layer has a contact fabric of its own.";
  return "The layer's moduli vary with the height by the grading '" + grading + "' (fit/README.md, \"Graded fit\").";
}

std::vector<std::string> grading_columns(const CsvTable& t) {
  static const std::set<std::string> standard{"alpha_deg",  "preparation", "G_over_E1", "E2_over_E1", "nu21",
                                              "tau_deg",    "chi2_per_dof", "n_points", "model", "load_depth_over_h",
                                              "homogeneous_chi2_per_dof"};
  std::vector<std::string> out;
  if (t.rows.empty()) return out;
  for (const auto& [column, value] : t.rows.front())
    if (!standard.count(column) && !ends_with(column, "_err") && column.rfind("corr_", 0) != 0 &&
        column.find("_profile_") == std::string::npos)
      out.push_back(column);
  return out;
}

// "0.97 (tau)": the bulk parameter most correlated with a grading parameter
// in row i, and the correlation (columns corr_<extra>_<bulk>).
std::string strongest_bulk_correlation(const CsvTable& t, std::size_t i, const std::string& extra) {
  double strongest = nan_value;
  const char* name = "";
  for (const auto& [column, label] : bulk_parameters) {
    const double c = t.number(i, "corr_" + extra + "_" + column);
    if (std::isfinite(c) && (!std::isfinite(strongest) || std::abs(c) > std::abs(strongest))) {
      strongest = c;
      name = label;
    }
  }
  return std::isfinite(strongest) ? fixed(strongest, 2) + " (" + name + ")" : "n/a";
}

// "[0.470, 0.481]" (orthofit --profile), "open above" where chi2 did not rise
// by one error's worth before the range's end or the profile's last point.
std::string profile_interval(const CsvTable& t, std::size_t i, const std::string& extra) {
  const double low = t.number(i, extra + "_profile_low"), high = t.number(i, extra + "_profile_high");
  if (!std::isfinite(low) || !std::isfinite(high)) return "n/a";
  const auto cell = t.rows[i].find(extra + "_profile_open");
  const std::string open = cell == t.rows[i].end() ? "" : cell->second;
  return "[" + fixed(low, 3) + ", " + fixed(high, 3) + "]" +
         (open == "both" ? " open" : open == "low" ? " open below" : open == "high" ? " open above" : "");
}

// How far the homogeneous layer lies from a one-parameter grading's optimum,
// in errors: sqrt(chi2 rise / the profile's threshold), the rise from the
// two chi2/dof of row i (the profile of r ends at the homogeneous fit).
std::string homogeneous_distance(const CsvTable& t, std::size_t i, const std::string& extra) {
  const double n = t.number(i, "n_points"), threshold = t.number(i, extra + "_profile_threshold");
  const double rise = t.number(i, "homogeneous_chi2_per_dof") * (n - 4) - t.number(i, "chi2_per_dof") * (n - 5);
  if (!std::isfinite(rise) || !(threshold > 0)) return "n/a";
  return fixed(std::sqrt(std::max(0.0, rise) / threshold), 1);
}

// A statement that one measured number exceeds another ("a weaker drop than
// GG") is decided only by a difference of more than two combined errors;
// closer than that the data neither support nor contradict it.
constexpr double decisive_sigmas = 2;
std::string ordering_verdict(double excess, double error) {
  if (!std::isfinite(excess)) return "not measured";
  const double bound = decisive_sigmas * (std::isfinite(error) ? error : 0);
  return excess > bound ? "agrees" : excess < -bound ? "differs" : "within errors";
}

// Rows of one preparation's fit table sorted by alpha.
std::vector<std::size_t> by_alpha(const CsvTable& t) {
  std::vector<std::size_t> idx(t.rows.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    return t.number(a, "alpha_deg") < t.number(b, "alpha_deg");
  });
  return idx;
}

// The error of a fitted number at row i of a fit table: its jackknife error
// over packings when the fit's jackknife table has that alpha, else the
// error the fit states.
struct FitError {
  double value = nan_value;
  bool jackknife = false;
};
FitError error_of(const CsvTable& fit, std::size_t i, const std::string& column, const CsvTable* jackknife) {
  if (jackknife)
    for (std::size_t k = 0; k < jackknife->rows.size(); ++k)
      if (jackknife->number(k, "alpha_deg") == fit.number(i, "alpha_deg")) {
        const double e = jackknife->number(k, column + "_jackknife_err");
        if (std::isfinite(e)) return {e, true};
      }
  return {fit.number(i, column + "_err"), false};
}

// value(first alpha) / value(last alpha) with its propagated error, from the
// jackknife errors when both ends have one.
struct Drop {
  MeanError ratio;
  bool jackknife = false;
};
Drop drop_ratio(const CsvTable& t, const std::string& column, const CsvTable* jackknife) {
  Drop d;
  const auto idx = by_alpha(t);
  if (idx.size() < 2) return d;
  FitError ea = error_of(t, idx.front(), column, jackknife), eb = error_of(t, idx.back(), column, jackknife);
  d.jackknife = ea.jackknife && eb.jackknife;
  if (!d.jackknife) ea = error_of(t, idx.front(), column, nullptr), eb = error_of(t, idx.back(), column, nullptr);
  const double a = t.number(idx.front(), column), b = t.number(idx.back(), column);
  d.ratio.mean = a / b;
  d.ratio.error = d.ratio.mean * std::hypot(ea.value / a, eb.value / b);
  d.ratio.n = 2;
  return d;
}

// A study named in 'report/compare with', read from its folder: what sets it
// apart (its label) and its done stages.
struct OtherStudy {
  std::string folder, label;
  std::string unreadable;  // why nothing of it is shown; empty when read
  StudyParameters parameters;
  Results results;
};

std::string study_label(const StudyParameters& q) {
  std::string s = std::to_string(q.grains) + " grains, mu " + format_double(q.mu);
  if (!q.dem_options.empty()) s += ", " + q.dem_options;
  if (!q.ensemble_options.empty()) s += ", " + q.ensemble_options;
  return s;
}

// A study still to be run, or moved, leaves a line in the report instead of failing it.
OtherStudy read_other_study(const std::string& folder) {
  OtherStudy o;
  o.folder = folder;
  try {
    o.parameters = read_parameters(folder + "/study.prm");
    o.parameters.output_folder = folder;
    o.label = study_label(o.parameters);
    o.results = collect(plan_study(o.parameters), StudyFolder(folder));
  } catch (const std::exception& e) {
    o.unreadable = e.what();
  }
  return o;
}

// The sources.csv column 'label' cannot hold the table's separator.
std::string csv_safe(std::string text) {
  for (char& c : text)
    if (c == ',') c = ';';
  return text;
}

}  // namespace

std::vector<Comparison> compare_with_paper(const StudyParameters& p, const StudyPlan& plan, const StudyFolder& f) {
  const Results r = collect(plan, f);
  std::vector<Comparison> out;
  const std::string model = p.fit_models.empty() ? "" : p.fit_models.front();

  for (const auto& [prep, paper] : std::map<std::string, double>{{"GG", 20.75}, {"RL", 20.0}}) {
    Comparison c{"alpha_c (" + prep + "), static fraction 1/2", fixed(paper, 2) + " deg (transition width 0.5 deg)"};
    const auto it = r.critical.find(prep);
    const double ac = it == r.critical.end() ? nan_value : alpha_c_of(it->second);
    c.measured = std::isfinite(ac) ? fixed(ac, 2) + " deg" : "n/a";
    c.verdict = verdict(std::isfinite(ac), std::abs(ac - paper) <= 0.5);
    out.push_back(c);
  }

  // Volume fraction of GG layers at the smallest and largest static alpha.
  std::vector<std::pair<double, const CsvTable*>> gg;
  for (const auto& [key, t] : r.micro)
    if (key.first == "GG") gg.push_back({key.second, &t});
  {
    Comparison c{"phi in the bulk at alpha = 0 (GG)", "0.823"};
    const bool have = !gg.empty() && std::abs(gg.front().first) < 0.5;
    double phi = nan_value, err = nan_value;
    if (have) phi = gg.front().second->number(0, "phi"), err = gg.front().second->number(0, "phi_err");
    c.measured = have ? with_error(phi, err) : "n/a";
    c.verdict = verdict(have, std::abs(phi - 0.823) <= std::max(2 * (std::isfinite(err) ? err : 0), 0.003));
    out.push_back(c);
  }
  {
    Comparison c{"phi near alpha_c (GG)", "0.816 at alpha_c"};
    const bool have = gg.size() >= 2;
    double phi = nan_value, err = nan_value;
    if (have) phi = gg.back().second->number(0, "phi"), err = gg.back().second->number(0, "phi_err");
    c.measured = have ? with_error(phi, err) + " at alpha = " + format_double(gg.back().first) + " deg (largest static)" : "n/a";
    c.verdict = verdict(have, std::abs(phi - 0.816) <= std::max(2 * (std::isfinite(err) ? err : 0), 0.003));
    out.push_back(c);
  }
  {
    Comparison c{"Z in the bulk stays above Z_iso = 3", "Z > 3 at every alpha"};
    double lowest = std::numeric_limits<double>::infinity();
    std::string where;
    for (const auto& [key, t] : r.micro) {
      const double z = t.number(0, "Z"), e = t.number(0, "Z_err");
      const double bound = z - 2 * (std::isfinite(e) ? e : 0);
      if (bound < lowest) lowest = bound, where = key.first + " " + format_double(key.second) + " deg: Z = " + with_error(z, e);
    }
    const bool have = !r.micro.empty();
    c.measured = have ? "lowest " + where : "n/a";
    c.verdict = verdict(have, lowest > 3);
    out.push_back(c);
  }

  for (const BulkParameter& drops : {bulk_parameters[0], bulk_parameters[1]}) {
    const char* column = drops.column;
    const std::string name = drops.label;
    for (const char* prep : {"GG", "RL"}) {
      const auto it = r.fits.find({prep, model});
      Comparison c{name + " drops from small alpha to near alpha_c and stays finite (" + prep + ")",
                   std::string(prep) == "GG" ? "by about 2 (1.5 to 2.5 here), finite at alpha_c"
                                              : "a weaker drop than GG, finite at alpha_c"};
      if (it == r.fits.end() || it->second.rows.size() < 2) {
        c.measured = "n/a", c.verdict = verdict(false, false);
        out.push_back(c);
        continue;
      }
      const CsvTable& t = it->second;
      const auto idx = by_alpha(t);
      const Drop drop = drop_ratio(t, column, r.jackknife_of(it->first));
      const MeanError& ratio = drop.ratio;
      const double last = t.number(idx.back(), column);
      const double last_err = error_of(t, idx.back(), column, drop.jackknife ? r.jackknife_of(it->first) : nullptr).value;
      const bool finite = last > 3 * (std::isfinite(last_err) ? last_err : 0) && last > 0;
      c.measured = "ratio " + with_error(ratio.mean, ratio.error) + " between alpha = " +
                   format_double(t.number(idx.front(), "alpha_deg")) + " and " +
                   format_double(t.number(idx.back(), "alpha_deg")) + " deg; last " + with_error(last, last_err) +
                   (drop.jackknife ? " (jackknife errors)" : "");
      if (std::string(prep) == "GG") {
        c.verdict = verdict(true, finite && ratio.mean >= 1.5 && ratio.mean <= 2.5);
      } else if (!finite || !(ratio.mean > 1)) {
        c.verdict = verdict(true, false);
      } else {
        // RL against GG, both with the errors of the same kind (jackknife when each has them).
        const auto gg_fit = r.fits.find({"GG", model});
        const Drop gg = gg_fit == r.fits.end() ? Drop{} : drop_ratio(gg_fit->second, column, r.jackknife_of(gg_fit->first));
        const bool same_kind = gg.jackknife == drop.jackknife;
        const MeanError rl = same_kind ? ratio : drop_ratio(t, column, nullptr).ratio;
        const MeanError gg_ratio = same_kind ? gg.ratio : drop_ratio(gg_fit->second, column, nullptr).ratio;
        if (!std::isfinite(gg_ratio.mean)) {
          c.verdict = verdict(true, true);  // no GG to compare with: a finite drop is all there is to check
        } else {
          const double excess = gg_ratio.mean - rl.mean, error = std::hypot(gg_ratio.error, rl.error);
          c.measured += "; GG " + with_error(gg_ratio.mean, gg_ratio.error) + ", GG - RL " + with_error(excess, error) +
                        (same_kind ? "" : " (stated errors)");
          c.verdict = ordering_verdict(excess, error);
        }
      }
      out.push_back(c);
    }
  }

  {
    // With E2 <= E1 (orthofit's canonical form) axis 1 is the stiff one, and
    // an axis is a direction: tau is compared modulo 180 deg.
    Comparison c{"tau at alpha = 0 (GG): the stiff axis 1 (E1 >= E2) along t, the soft one along n",
                 "93 deg (90 expected by symmetry; a few degrees of precision)"};
    const auto it = r.fits.find({"GG", model});
    bool have = false;
    if (it != r.fits.end() && !it->second.rows.empty()) {
      const CsvTable& t = it->second;
      const std::size_t i = by_alpha(t).front();
      if (std::abs(t.number(i, "alpha_deg")) < 0.5) {
        have = true;
        const FitError err = error_of(t, i, "tau_deg", r.jackknife_of(it->first));
        const double tau = t.number(i, "tau_deg");
        const double off = axis_distance_deg(tau, 93);
        c.measured = with_error(tau, err.value) + " deg" + (err.jackknife ? " (jackknife error)" : "") +
                     ": the stiff axis " + (axis_distance_deg(tau, 0) < 45 ? "along n" : "along t") + ", " +
                     fixed(off, 1) + " deg from the paper's";
        // Why, where the micro stage is done: the stiff axis and the axis of most contacts.
        const auto axis = r.fabric_axis.find({"GG", t.number(i, "alpha_deg")});
        if (axis != r.fabric_axis.end())
          c.measured += "; the axis of most contacts (micro) is at " +
                        with_error(axis->second.mean, axis->second.error) + " deg, " +
                        fixed(axis_distance_deg(tau, axis->second.mean), 1) + " deg from the stiff one";
        c.verdict = verdict(true, off <= 3 + 2 * (std::isfinite(err.value) ? err.value : 0));
        // The verdict is the homogeneous fit's, the paper's model; a graded
        // fit's tau is its axis at the base, which a grading may move.
        std::string graded;
        for (const auto& [key, g] : r.fits) {
          if (key.first != "GG" || key.second == model || key.second.rfind("graded ", 0) != 0 || g.rows.empty()) continue;
          const std::size_t j = by_alpha(g).front();
          if (std::abs(g.number(j, "alpha_deg")) >= 0.5) continue;
          graded += std::string(graded.empty() ? "" : ", ") + key.second.substr(7) + " " +
                    with_error(g.number(j, "tau_deg"), g.number(j, "tau_deg_err"));
        }
        if (!graded.empty()) c.measured += "; the graded fits' axis at the base: " + graded + " deg";
      }
    }
    if (!have) c.measured = "n/a", c.verdict = verdict(false, false);
    out.push_back(c);
  }

  std::vector<std::pair<double, MeanError>> n70, w70;
  for (const auto& [key, t] : r.modes)
    if (key.first == "GG") n70.push_back({key.second, modes_column(t, "n70")}), w70.push_back({key.second, modes_column(t, "omega70")});
  {
    Comparison c{"n70 (GG), modes holding 70 % of the response", "about 20, nearly constant in alpha"};
    std::vector<double> means;
    std::string text;
    for (const auto& [a, m] : n70)
      if (std::isfinite(m.mean)) means.push_back(m.mean), text += (text.empty() ? "" : ", ") + fixed(m.mean, 1) + " (" + format_double(a) + " deg)";
    const bool have = !means.empty();
    const MeanError all = mean_error(means);
    c.measured = have ? text + "; mean " + fixed(all.mean, 1) : "n/a";
    c.verdict = verdict(have, all.mean >= 14 && all.mean <= 26);
    out.push_back(c);
  }
  {
    Comparison c{"omega70 (GG) at small alpha", "about 0.3 omega0 (0.21 to 0.39 here)"};
    const bool have = !w70.empty() && std::isfinite(w70.front().second.mean);
    c.measured = have ? with_error(w70.front().second.mean, w70.front().second.error) + " at alpha = " +
                            format_double(w70.front().first) + " deg"
                      : "n/a";
    c.verdict = verdict(have, have && w70.front().second.mean >= 0.21 && w70.front().second.mean <= 0.39);
    out.push_back(c);
  }
  {
    Comparison c{"omega70 (GG) falls toward alpha_c", "by a factor about 2 (1.5 to 2.5 here)"};
    const bool have = w70.size() >= 2 && std::isfinite(w70.front().second.mean) && std::isfinite(w70.back().second.mean);
    double ratio = nan_value, err = nan_value;
    if (have) {
      const MeanError &a = w70.front().second, &b = w70.back().second;
      ratio = a.mean / b.mean;
      err = ratio * std::hypot(std::isfinite(a.error) ? a.error / a.mean : 0, std::isfinite(b.error) ? b.error / b.mean : 0);
      c.measured = "ratio " + with_error(ratio, err) + " between alpha = " + format_double(w70.front().first) + " and " +
                   format_double(w70.back().first) + " deg";
    } else {
      c.measured = "n/a";
    }
    c.verdict = verdict(have, ratio >= 1.5 && ratio <= 2.5);
    out.push_back(c);
  }
  return out;
}

namespace {

// The jackknife errors of the fits (the jackknife stages, one per fit),
// beside the errors the fit states; how to make them when absent.
void write_jackknife_section(std::ostream& o, const Results& r, const std::string& root) {
  o << "## Jackknife errors of the fits\n\n";
  if (r.jackknife.empty()) {
    o << "Not computed: `fits/jackknife = true` fits each ensemble again without each packing in turn "
         "(fit/study/scripts/jackknife_fits.py).\n\n";
    return;
  }
  o << "The fit of each ensemble without each packing in turn: the value and its jackknife error over packings, "
       "and in parentheses the ratio of that error to the one the fit states (in the tables above: the five theta "
       "profiles, made by the same packings and positions, taken as independent). The drops in 'Against the "
       "paper' use these errors.\n\n"
    << "| preparation | model | alpha (deg) | sets | G/E1 | E2/E1 | nu21 | tau (deg) |\n|---|---|---|---|---|---|---|---|\n";
  const auto relative = [&](const std::string& dir) { return dir.substr(root.size() + 1); };
  for (const auto& [key, t] : r.jackknife)
    for (std::size_t i = 0; i < t.rows.size(); ++i) {
      o << "| " << key.first << " | " << key.second << " | " << format_double(t.number(i, "alpha_deg")) << " | "
        << format_double(t.number(i, "sets"));
      for (const auto& [name, label] : bulk_parameters) {
        const std::string column = name;
        o << " | " << with_error(t.number(i, column), t.number(i, column + "_jackknife_err")) << " ("
          << fixed(t.number(i, column + "_ratio"), 1) << ")";
      }
      o << " |\n";
    }
  o << "\nTables: ";
  for (const auto& [key, dir] : r.jackknife_dir)
    o << (key == r.jackknife_dir.begin()->first ? "" : ", ") << "[" << relative(dir) << "/jackknife.csv](" << relative(dir)
      << "/jackknife.csv)";
  o << ".\n\n";
  for (const auto& [key, dir] : r.jackknife_dir)
    if (file_exists(dir + "/jackknife.png"))
      o << "![Jackknife error over stated error of each fitted number versus alpha, " << key.first << ", "
        << key.second << ".](" << relative(dir) << "/jackknife.png)\n\n";
}

}  // namespace

std::string write_report(const StudyParameters& p, const StudyPlan& plan, const StudyFolder& f,
                         const std::string& command) {
  const Results r = collect(plan, f);
  const std::string root = f.root();
  const std::string model = p.fit_models.empty() ? "" : p.fit_models.front();
  const std::string own_label = "this study: " + study_label(p);
  std::vector<OtherStudy> others;
  for (const std::string& folder : p.compare_with) others.push_back(read_other_study(folder));
  make_directories(root + "/figures");

  // The figure script's inputs: one row per done stage output.
  write_file_atomically(root + "/figures/sources.csv", [&](std::ostream& o) {
    o << "# kind: granular-study-figure-sources\n# figure1_alpha: " << format_double(p.figure1_alpha)
      << "\n# figure1_theta: ";
    for (std::size_t k = 0; k < p.figure1_theta.size(); ++k) o << (k ? " " : "") << format_double(p.figure1_theta[k]);
    o << "\n# command: " << command << "\nkind,preparation,alpha_deg,model,path,label\n";
    for (const Stage& s : plan.stages) {
      if (!f.done(s) || file_exists(f.path(s) + "/" + StudyFolder::no_input_file)) continue;
      const std::string dir = f.path(s);
      if (s.kind == StageKind::critical) o << "critical," << s.preparation << ",,," << dir << "/scan.csv,\n";
      if (s.kind == StageKind::fit && s.model == model) {
        o << "scan," << s.preparation << ",," << s.model << "," << dir << "/scan.csv,\n";
        if (!others.empty())
          o << "compare," << s.preparation << ",," << s.model << "," << dir << "/scan.csv," << csv_safe(own_label) << "\n";
        for (std::size_t e : s.inputs)
          if (f.has_profiles(plan.stages[e]))
            o << "fitted," << s.preparation << "," << format_double(plan.stages[e].alpha_deg) << "," << s.model << ","
              << dir << "/fitted/" << plan.stages[e].folder.substr(plan.stages[e].folder.find('/') + 1) << ",\n";
      }
      if (s.kind == StageKind::fit && s.model == "graded")
        o << "graded," << s.preparation << ",," << s.model << "," << dir << "/scan.csv,\n";
      if (s.kind == StageKind::jackknife && s.model == model) {
        o << "jackknife," << s.preparation << ",," << s.model << "," << dir << "/jackknife.csv,\n";
        if (!others.empty())
          o << "jackknife," << s.preparation << ",," << s.model << "," << dir << "/jackknife.csv,"
            << csv_safe(own_label) << "\n";
      }
      if (s.kind == StageKind::ensemble && f.has_profiles(s))
        o << "ensemble," << s.preparation << "," << format_double(s.alpha_deg) << ",," << dir << ",\n";
      if (s.kind == StageKind::micro) o << "micro," << s.preparation << "," << format_double(s.alpha_deg) << ",," << dir << ",\n";
      if (s.kind == StageKind::modes) o << "modes," << s.preparation << "," << format_double(s.alpha_deg) << ",," << dir << ",\n";
    }
    for (const OtherStudy& other : others)
      for (const auto& [key, dir] : other.results.fit_dir)
        if (key.second == other.parameters.fit_models.front())
          o << "compare," << key.first << ",," << key.second << "," << dir << "/scan.csv," << csv_safe(other.label) << "\n";
    for (const OtherStudy& other : others)
      for (const auto& [key, dir] : other.results.jackknife_dir)
        if (key.second == other.parameters.fit_models.front())
          o << "jackknife," << key.first << ",," << key.second << "," << dir << "/jackknife.csv,"
            << csv_safe(other.label) << "\n";
  });
  run_plot_script("fit/study/scripts/study_figures.py", {root + "/figures/sources.csv", root + "/figures"});

  int done = 0;
  for (const Stage& s : plan.stages) done += f.done(s);
  const std::string path = root + "/report.md";
  write_file_atomically(path, [&](std::ostream& o) {
    o << "# Elastic moduli of an inclined frictional layer approaching alpha_c\n\n"
      << "Generated by `" << command << "` from the stages done in this folder (" << done << " of "
      << plan.stages.size() << "; `granular-study run` with the same parameters completes the rest). DEM: "
      << p.grains << " grains, mu = " << format_double(p.mu) << ", seed " << p.seed << ", " << p.realizations
      << " realizations per alpha, " << p.positions << " load positions, theta = ";
    for (std::size_t k = 0; k < p.theta.size(); ++k) o << (k ? ", " : "") << format_double(p.theta[k]);
    o << " deg" << (p.dem_options.empty() ? "" : ", DEM options `" + p.dem_options + "`")
      << (p.ensemble_options.empty() ? "" : ", ensemble options `" + p.ensemble_options + "`")
      << ". Fits: " << model << ". Parameters: [study.prm](study.prm).\n\n";

    // The figures of fitted numbers draw the jackknife errors where a study has them (plot_scan.py --errors).
    const auto fit_errors = [](bool any_jackknife) {
      return std::string(any_jackknife ? "one-sigma errors: the jackknife over packings for filled points, the "
                                         "fit's stated errors for open ones"
                                       : "one-sigma errors, as the fit states them");
    };
    bool any_compared_jackknife = !r.jackknife.empty();
    for (const OtherStudy& other : others) any_compared_jackknife |= !other.results.jackknife.empty();
    const auto figure = [&](const std::string& file, const std::string& caption) {
      if (file_exists(root + "/figures/" + file)) o << "![" << caption << "](figures/" << file << ")\n\n*" << caption << "*\n\n";
    };

    o << "## Critical angle\n\n";
    if (r.critical.empty()) o << "No critical-angle scan done.\n\n";
    for (const auto& [prep, t] : r.critical) {
      o << "- " << prep << ": alpha_c = " << (t.header.count("alpha_c_deg") ? t.header.at("alpha_c_deg") : "n/a")
        << " deg (static fraction 1/2, linear interpolation); static fractions:";
      for (std::size_t i = 0; i < t.rows.size(); ++i)
        o << (i ? "," : "") << " " << format_double(t.number(i, "alpha_deg")) << " deg: "
          << format_double(t.number(i, "static")) << "/" << format_double(t.number(i, "realizations"));
      if (t.header.count("search"))
        o << "; coarse angles searched by " << t.header.at("search") << " over " << t.header.at("coarse_alpha_deg")
          << " deg";
      if (t.header.count("refinement"))
        o << (t.header.count("search") ? "" : "; coarse scan " + t.header.at("coarse_alpha_deg") + " deg")
          << ", refinement: " << t.header.at("refinement")
          << (t.header.count("bracket_deg") ? " [" + t.header.at("bracket_deg") + "] deg" : "");
      o << "\n";
    }
    o << "\n";
    figure("critical.png", "Fraction of static layers versus alpha, with alpha_c (static fraction 1/2).");

    o << "## Figures\n\n";
    figure("fig1_profiles.png", "Fig. 1: ensemble response profiles (points, one-sigma error bars) and the fitted "
                                "orthotropic layer (lines) at two theta.");
    figure("fig3_moduli.png",
           "Fig. 3: fitted G/E1, E2/E1, nu21 and tau versus alpha (" + fit_errors(!r.jackknife.empty()) + ").");
    figure("fig3_graded.png", "chi2/dof of the homogeneous FE fit and of the graded one (moduli graded in depth), "
                              "and the grading's parameters with their stated errors, versus alpha.");
    figure("fig4_micro.png", "Fig. 4a: bulk coordination Z, Z* (rattlers removed), friction mobilisation and volume "
                             "fraction versus alpha (standard errors over packings).");
    for (const char* prep : {"GG", "RL"})
      figure(std::string("fig4_fabric_") + prep + ".png",
             std::string("Fig. 4b (") + prep + "): contact-angle distributions (histogram) with their 4th-order "
                 "Fourier fit (line), lobes (red, orange) and gaps (blue, cyan), at three alpha.");
    figure("fig4_fabric_axis.png", "The fitted stiff axis tau (points, " + fit_errors(!r.jackknife.empty()) +
                                       ") and the axis of most contact normals theta2 (open squares, standard errors "
                                       "over packings) versus alpha, both in degrees from n toward +t.");
    figure("fig5_modes.png", "Fig. 5: cumulative density of states Q(omega), D(omega) and the cumulated c_i^2 of the "
                             "response, for several alpha.");
    figure("fig5_n70.png", "Fig. 5 (inset): n70 and omega70 versus alpha (standard errors over packings).");

    o << "## Fitted moduli\n\n";
    if (r.fits.empty()) o << "No fit done.\n\n";
    for (const auto& [key, t] : r.fits) {
      const std::vector<std::string> extras = grading_columns(t);
      const bool graded = t.header.count("grading") > 0;
      o << "### " << key.first << ", model ";
      if (graded) o << "graded (grading " << t.header.at("grading") << "; the bulk's moduli)";
      else o << key.second;
      o << "\n\n| alpha (deg) | G/E1 | E2/E1 | nu21 | tau (deg) |";
      // Only a graded table has extras; a one-parameter grading also its distance to the homogeneous layer.
      const bool one_extra = extras.size() == 1;
      for (const auto& e : extras) o << " " << e << " | its strongest correlation | its profile interval |";
      if (one_extra) o << " homogeneous layer at (errors) |";
      o << " chi2/dof |" << (graded ? " chi2/dof homogeneous |" : "") << " points |\n|---|---|---|---|---|";
      for (std::size_t k = 0; k < extras.size() * 3 + one_extra + (graded ? 3 : 2); ++k) o << "---|";
      o << "\n";
      for (std::size_t i : by_alpha(t)) {
        o << "| " << format_double(t.number(i, "alpha_deg")) << " | "
          << with_error(t.number(i, "G_over_E1"), t.number(i, "G_over_E1_err")) << " | "
          << with_error(t.number(i, "E2_over_E1"), t.number(i, "E2_over_E1_err")) << " | "
          << with_error(t.number(i, "nu21"), t.number(i, "nu21_err")) << " | "
          << with_error(t.number(i, "tau_deg"), t.number(i, "tau_deg_err")) << " | ";
        for (const auto& e : extras)
          o << with_error(t.number(i, e), t.number(i, e + "_err")) << " | " << strongest_bulk_correlation(t, i, e)
            << " | " << profile_interval(t, i, e) << " | ";
        if (one_extra) o << homogeneous_distance(t, i, extras.front()) << " | ";
        o << fixed(t.number(i, "chi2_per_dof"), 2) << " | ";
        if (graded) o << fixed(t.number(i, "homogeneous_chi2_per_dof"), 2) << " | ";
        o << format_double(t.number(i, "n_points")) << " |\n";
      }
      if (graded) o << "\n" << grading_description(t.header.at("grading")) << "\n";
      o << "\n";
    }
    if (std::any_of(r.fits.begin(), r.fits.end(), [](const auto& f) { return f.second.header.count("grading") > 0; }))
      o << "In the graded tables, 'its strongest correlation' is the bulk parameter most "
             "correlated with the grading's in the fit's covariance: near +-1 the data fix only a combination of "
             "the two, and neither alone. 'its profile interval' is where chi2, the other parameters refitted at each "
             "value, rises by less than one stated error's worth above its minimum (orthofit --profile): it is exact "
             "where the Gauss-Newton error is only local, and 'open' where chi2 did not rise that far before the "
             "range's end (r = 1) or the profile's last point. 'homogeneous layer at' (a one-parameter grading) is the square root of the "
             "rise of chi2 from the graded fit to the homogeneous one in those units: how many errors the data put "
             "between the grading and none. Both count only the noise of the profiles; the jackknife below finds "
             "the homogeneous fits' errors larger than stated, and would widen these too. 'chi2/dof homogeneous' "
             "is the homogeneous FE fit's on the same mesh.\n\n";
    if (!r.fits.empty()) write_jackknife_section(o, r, root);
    if (!r.micro.empty()) {
      o << "## Microstructure (bulk, mean ± standard error over packings)\n\n"
        << "| preparation | alpha (deg) | packings | phi | Z | Z* | rattlers | mobilisation | lobes (deg) | a2 | "
           "fabric axis theta2 (deg) |\n"
        << "|---|---|---|---|---|---|---|---|---|---|---|\n";
      for (const auto& [key, t] : r.micro) {
        const auto axis = r.fabric_axis.find(key);
        o << "| " << key.first << " | " << format_double(key.second) << " | " << format_double(t.number(0, "n_snapshots"))
          << " | " << with_error(t.number(0, "phi"), t.number(0, "phi_err")) << " | "
          << with_error(t.number(0, "Z"), t.number(0, "Z_err")) << " | " << with_error(t.number(0, "Z_star"), t.number(0, "Z_star_err"))
          << " | " << with_error(t.number(0, "rattler_fraction"), t.number(0, "rattler_fraction_err")) << " | "
          << with_error(t.number(0, "mobilisation"), t.number(0, "mobilisation_err")) << " | "
          << fixed(t.number(0, "lobe1_deg"), 0) << ", " << fixed(t.number(0, "lobe2_deg"), 0) << " | "
          << with_error(t.number(0, "a2"), t.number(0, "a2_err")) << " | "
          << (axis == r.fabric_axis.end() ? "n/a" : with_error(axis->second.mean, axis->second.error)) << " |\n";
      }
      o << "\nThe fabric axis theta2 is the direction of most contact normals (P(a) = [1 + a2 cos 2(a - theta2) + "
           "a4 cos 4(a - theta4)] / 2 pi), in degrees from n toward +t like tau: the fitted stiff axis can be set "
           "beside it (figures/fig4_fabric_axis.png).\n\n";
    }
    if (!r.modes.empty()) {
      o << "## Vibration modes (response to theta = " << format_double(p.modes_theta) << " deg)\n\n"
        << "| preparation | alpha (deg) | packings | n70 | omega70 / omega0 | lowest omega / omega0 |\n|---|---|---|---|---|---|\n";
      for (const auto& [key, t] : r.modes) {
        const MeanError n = modes_column(t, "n70"), w = modes_column(t, "omega70"), lo = modes_column(t, "omega_min");
        o << "| " << key.first << " | " << format_double(key.second) << " | " << n.n << " | " << with_error(n.mean, n.error)
          << " | " << with_error(w.mean, w.error) << " | " << with_error(lo.mean, lo.error) << " |\n";
      }
      o << "\n";
    }
    if (!others.empty()) {
      o << "## Beyond the paper: other frictions, contact laws and sizes\n\n"
        << "The fitted moduli of the studies named in `report/compare with` (each with its own first fit model), "
           "beside this study's. The drop is the value at the smallest alpha over the value at the largest, "
           "with its propagated standard error. Errors are the jackknife ones where a study has them (for a drop: at "
           "both ends), else the fit's stated ones.\n\n"
        << "| study | preparation | alpha_c (deg) | alpha (deg) | G/E1 at the smallest alpha | G/E1 drop | "
           "E2/E1 at the smallest alpha | E2/E1 drop | tau at the smallest alpha (deg) |\n"
        << "|---|---|---|---|---|---|---|---|---|\n";
      const auto value_at = [](const CsvTable& t, std::size_t i, const std::string& column, const CsvTable* jackknife) {
        return with_error(t.number(i, column), error_of(t, i, column, jackknife).value);
      };
      const auto rows = [&](const std::string& label, const std::string& fit_model, const Results& res) {
        for (const auto& [key, t] : res.fits) {
          if (key.second != fit_model || t.rows.empty()) continue;
          const auto idx = by_alpha(t);
          const std::size_t a = idx.front();
          const auto crit = res.critical.find(key.first);
          const MeanError g = drop_ratio(t, "G_over_E1", res.jackknife_of(key)).ratio;
          const MeanError e2 = drop_ratio(t, "E2_over_E1", res.jackknife_of(key)).ratio;
          o << "| " << label << " | " << key.first << " | "
            << fixed(crit == res.critical.end() ? nan_value : alpha_c_of(crit->second), 2) << " | "
            << format_double(t.number(a, "alpha_deg")) << " to " << format_double(t.number(idx.back(), "alpha_deg"))
            << " | " << value_at(t, a, "G_over_E1", res.jackknife_of(key)) << " | " << with_error(g.mean, g.error)
            << " | " << value_at(t, a, "E2_over_E1", res.jackknife_of(key)) << " | " << with_error(e2.mean, e2.error)
            << " | " << value_at(t, a, "tau_deg", res.jackknife_of(key)) << " |\n";
        }
      };
      rows(own_label, model, r);
      for (const OtherStudy& other : others)
        if (other.unreadable.empty()) rows(other.label, other.parameters.fit_models.front(), other.results);
      o << "\n";
      for (const OtherStudy& other : others) {
        if (!other.unreadable.empty())
          o << "- `" << other.folder << "`: not shown (" << other.unreadable << ").\n";
        else if (other.results.fits.empty())
          o << "- `" << other.folder << "` (" << other.label << "): no fit done yet.\n";
      }
      o << "\n";
      figure("compare_moduli.png", "G/E1, E2/E1, nu21 and tau versus alpha for this study and the ones it is "
                                   "compared with (" + fit_errors(any_compared_jackknife) + ").");
    }
    o << "## Against the paper (Atman et al., EPL)\n\n| statement | paper | here | verdict |\n|---|---|---|---|\n";
    for (const auto& c : compare_with_paper(p, plan, f))
      o << "| " << c.statement << " | " << c.paper << " | " << c.measured << " | **" << c.verdict << "** |\n";
    o << "\nA verdict needs the stages behind it: alpha_c the critical scan, phi and Z the micro stage (GG at "
         "alpha = 0), the drops the fits of at least two angles, n70 and omega70 the modes stage. Tolerances: "
         "alpha_c within the paper's transition width (0.5 deg); phi within 2 standard errors or 0.003; a factor "
         "'about 2' between 1.5 and 2.5; RL's drop weaker than GG's by more than 2 combined errors (within 2: "
         "'within errors'); tau within 3 deg plus 2 sigma of the paper's 93 deg, modulo 180 (axis 1 is the stiff "
         "one); n70 between 14 and 26; omega70 within 30 % of 0.3.\n";
  });
  return path;
}

}  // namespace granular::study
