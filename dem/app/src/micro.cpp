// dem-layer micro INPUTS... --out DIR: per-snapshot and ensemble tables of
// the microstructure (micro.hpp), grouped by (preparation, alpha).
#include "dem_app/commands.hpp"
#include "dem_app/options.hpp"
#include "dem_analysis/micro.hpp"
#include "dem_analysis/micro_sample.hpp"
#include "dem_core/snapshot.hpp"
#include "statistics.hpp"

#include "granular_io/atomic_file.hpp"
#include "granular_io/command_line.hpp"
#include "granular_io/plot.hpp"
#include "granular_io/table.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <vector>

namespace granular::dem {

namespace {

// A sample's file is the path it was read from (snapshot or micro sample).
using Sample = MicroSample;

// Angle difference reduced to (-90, 90] (orientations are defined mod 180).
double half_turn_difference(double a, double b) {
  double d = std::fmod(a - b, 180.0);
  if (d <= -90) d += 180;
  if (d > 90) d -= 180;
  return d;
}

struct Group {
  std::vector<const Sample*> samples;
};

Header table_header(const std::string& kind, const MicroOptions& o, const std::vector<Sample>& samples,
                    const std::string& command) {
  Header h;
  h.set("kind", kind);
  h.set("source", "dem");
  h.set("n_snapshots", samples.size());
  const Header options = micro_options_header(o);
  for (const auto& [key, value] : options.entries()) h.set(key, value);
  h.set("contact_rule", "listed with fn > 0");
  h.set("rattler_rule", "pushed down by less than rattler_load m g, then fewer than 2 contacts with non-rattlers, iterated");
  h.set("angle_convention", "contact normal from n, positive toward +t, both orientations counted");
  std::string seeds;
  for (const Sample& s : samples) seeds += (seeds.empty() ? "" : " ") + s.seed;
  h.set("seeds", seeds);
  h.set("command", command);
  return h;
}

void write_snapshot_table(const std::string& path, Header header, const std::vector<Sample>& samples) {
  Table t(std::move(header), {"file", "preparation", "alpha_deg", "h_over_d", "phi", "Z", "Z_star", "rattler_fraction",
                              "bulk_grains", "bulk_contacts", "mobilisation", "above_0.9", "at_threshold", "a2",
                              "theta2_deg", "a4", "theta4_deg", "lobe1_deg", "lobe2_deg", "gap1_deg", "gap2_deg"});
  for (const Sample& s : samples) {
    const SnapshotMicro& m = s.micro;
    t.row().add(s.source).add(s.preparation).add(s.alpha_deg).add(m.h).add(m.phi).add(m.Z).add(m.Z_star);
    t.add(m.rattler_fraction).add(double(m.bulk_grains)).add(double(m.bulk_contacts)).add(m.mobilisation);
    t.add(m.above_09).add(m.at_threshold).add(m.fabric.a2).add(m.fabric.theta2_deg).add(m.fabric.a4);
    t.add(m.fabric.theta4_deg).add(m.fabric.lobes_deg[0]).add(m.fabric.lobes_deg[1]);
    t.add(m.fabric.gaps_deg[0]).add(m.fabric.gaps_deg[1]);
  }
  t.write(path);
}

// The ensemble's fabric: the fit of the mean moments.
FabricFit mean_fabric(const Group& g) {
  MeanError c2, s2, c4, s4;
  for (const Sample* s : g.samples) {
    c2.add(s->micro.fabric.c2);
    s2.add(s->micro.fabric.s2);
    c4.add(s->micro.fabric.c4);
    s4.add(s->micro.fabric.s4);
  }
  return fit_fabric(c2.mean(), s2.mean(), c4.mean(), s4.mean());
}

void write_summary(const std::string& path, Header header, const std::map<std::pair<std::string, double>, Group>& groups) {
  std::vector<std::string> columns{"preparation", "alpha_deg", "n_snapshots"};
  const std::vector<std::string> scalars{"h_over_d", "phi", "Z", "Z_star", "rattler_fraction", "mobilisation",
                                         "above_0.9", "at_threshold", "a2", "a4", "lobe1_deg", "lobe2_deg",
                                         "gap1_deg", "gap2_deg"};
  for (const auto& s : scalars) {
    columns.push_back(s);
    columns.push_back(s + "_err");
  }
  for (const char* moment : {"mean_cos2", "mean_sin2", "mean_cos4", "mean_sin4"}) columns.push_back(moment);
  Table t(std::move(header), columns);
  for (const auto& [key, g] : groups) {
    const FabricFit f = mean_fabric(g);
    const double angles[4] = {f.lobes_deg[0], f.lobes_deg[1], f.gaps_deg[0], f.gaps_deg[1]};
    MeanError e[14];
    for (const Sample* s : g.samples) {
      const SnapshotMicro& m = s->micro;
      const double v[10] = {m.h, m.phi, m.Z, m.Z_star, m.rattler_fraction, m.mobilisation, m.above_09,
                            m.at_threshold, m.fabric.a2, m.fabric.a4};
      for (int k = 0; k < 10; ++k) e[k].add(v[k]);
      // A snapshot's lobe or gap nearest to the ensemble's, as a deviation.
      const std::array<double, 2>* own[4] = {&m.fabric.lobes_deg, &m.fabric.lobes_deg, &m.fabric.gaps_deg, &m.fabric.gaps_deg};
      for (int k = 0; k < 4; ++k) {
        double best = NAN;
        for (double a : *own[k])
          if (!std::isnan(a) && !std::isnan(angles[k]) &&
              (std::isnan(best) || std::abs(half_turn_difference(a, angles[k])) < std::abs(best)))
            best = half_turn_difference(a, angles[k]);
        e[10 + k].add(best);
      }
    }
    t.row().add(key.first).add(key.second).add(double(g.samples.size()));
    for (int k = 0; k < 10; ++k) t.add(e[k].mean()).add(e[k].error());
    for (int k = 0; k < 4; ++k) t.add(angles[k]).add(e[10 + k].error());
    t.add(f.c2).add(f.s2).add(f.c4).add(f.s4);
  }
  t.write(path);
}

// One row per bin of a group: leading cells, mean and error of value(sample,
// bin) over the group (NaN: the sample has no such bin), trailing cells.
using Cells = std::function<void(Table&, std::size_t)>;
void binned_rows(Table& t, const std::pair<std::string, double>& key, const Group& g, std::size_t bins,
                 const std::function<double(const Sample&, std::size_t)>& value, const Cells& leading,
                 const Cells& trailing) {
  for (std::size_t b = 0; b < bins; ++b) {
    MeanError e;
    for (const Sample* s : g.samples) e.add(value(*s, b));
    if (e.count() == 0) continue;
    t.row().add(key.first).add(key.second);
    leading(t, b);
    t.add(e.mean()).add(e.error());
    trailing(t, b);
  }
}

double bin_or_nan(const std::vector<double>& v, std::size_t b) { return b < v.size() ? v[b] : NAN; }

int micro_main(int argc, const char* const* argv) {
  std::vector<std::string> files;
  std::string out;
  bool no_plot = false;
  CommandLine cl("dem-layer micro",
                 "Microstructure of static layers: phi and Z in the bulk and versus height, Z* without rattlers,\n"
                 "friction mobilisation, contact-angle distribution and its 4th-order Fourier fit.  Writes\n"
                 "micro_snapshots.csv, micro_summary.csv (ensemble per preparation and alpha, with standard\n"
                 "errors), micro_profiles.csv, micro_angles.csv, micro_mobilisation.csv and PNG figures.");
  cl.positional("INPUTS", "packing snapshots (dem-layer prepare, ensemble --save-snapshots) or micro samples\n"
                "(ensemble --save-micro; computed with this run's options)", files, 1);
  cl.option("--out", "output folder", out);
  MicroArgs micro;
  micro.declare(cl);
  cl.flag("--no-plot", "do not draw the PNG figures", no_plot);
  ProgressArgs progress;
  progress.declare(cl);
  if (!cl.parse(argc, argv)) return 0;
  if (out.empty()) throw UsageError("--out DIR is required");
  const MicroOptions o = micro.get();
  require_writable_output(out, "--out", true);

  ProgressReporter reporter("micro", "snapshots", progress.get());
  std::vector<Sample> samples;
  for (std::size_t k = 0; k < files.size(); ++k) {
    Sample s;
    if (is_micro_sample(files[k])) {
      s = read_micro_sample(files[k]);
      const std::string differs = micro_options_difference(s.options, o);
      if (!differs.empty())
        throw std::runtime_error(files[k] + ": computed with other options, " + differs +
                                 ": give this run the sample's options, or recompute it");
    } else {
      try {
        s = micro_sample_of(read_static_snapshot(files[k]), files[k], o);
      } catch (const std::exception& e) {
        throw std::runtime_error(files[k] + ": " + e.what());
      }
    }
    s.source = files[k];
    samples.push_back(std::move(s));
    reporter.update(long(k + 1), long(files.size()));
  }
  std::map<std::pair<std::string, double>, Group> groups;
  for (const Sample& s : samples) groups[{s.preparation, s.alpha_deg}].samples.push_back(&s);

  make_directories(out);
  const std::string command = cl.invocation();
  write_snapshot_table(out + "/micro_snapshots.csv", table_header("micro-snapshots", o, samples, command), samples);
  write_summary(out + "/micro_summary.csv", table_header("micro-summary", o, samples, command), groups);

  Table profiles(table_header("micro-profiles", o, samples, command),
                 {"preparation", "alpha_deg", "y_lo_over_d", "y_hi_over_d", "quantity", "mean", "err"});
  Table angles(table_header("micro-contact-angles", o, samples, command),
               {"preparation", "alpha_deg", "angle_deg", "density", "density_err", "fourier_fit"});
  Table mobilisation(table_header("micro-mobilisation", o, samples, command),
                     {"preparation", "alpha_deg", "ratio", "density", "density_err"});
  const double angle_bin = 360.0 / o.angle_bins, ratio_bin = 1.0 / o.mobilisation_bins;
  for (const auto& [key, g] : groups) {
    std::size_t bins = 0;
    for (const Sample* smp : g.samples) bins = std::max(bins, smp->micro.profile.size());
    const Cells none = [](Table&, std::size_t) {};
    // fabric_c2, fabric_s2: <cos 2a>, <sin 2a> of the bin's contacts (the
    // axis of most contacts at atan2(s2, c2) / 2 from n toward +t).
    const std::pair<const char*, double ProfileRow::*> quantities[] = {
        {"phi", &ProfileRow::phi},         {"Z", &ProfileRow::Z}, {"fabric_c2", &ProfileRow::c2},
        {"fabric_s2", &ProfileRow::s2}, {"mobilisation", &ProfileRow::mobilisation},
        {"above_0.9", &ProfileRow::above_09}};
    for (const auto& [name, field] : quantities)
      binned_rows(
          profiles, key, g, bins,
          [&, field = field](const Sample& smp, std::size_t b) {
            return b < smp.micro.profile.size() ? smp.micro.profile[b].*field : double(NAN);
          },
          [&, name = name](Table& t, std::size_t b) { t.add(b * o.profile_bin).add((b + 1) * o.profile_bin).add(name); },
          none);
    const FabricFit fit = mean_fabric(g);
    binned_rows(
        angles, key, g, static_cast<std::size_t>(o.angle_bins),
        [](const Sample& smp, std::size_t b) { return bin_or_nan(smp.micro.angle_density, b); },
        [&](Table& t, std::size_t b) { t.add(-180 + (b + 0.5) * angle_bin); },
        [&](Table& t, std::size_t b) { t.add(fit.density((-180 + (b + 0.5) * angle_bin) * M_PI / 180)); });
    binned_rows(
        mobilisation, key, g, static_cast<std::size_t>(o.mobilisation_bins),
        [](const Sample& smp, std::size_t b) { return bin_or_nan(smp.micro.mobilisation_density, b); },
        [&](Table& t, std::size_t b) { t.add((b + 0.5) * ratio_bin); }, none);
  }
  profiles.write(out + "/micro_profiles.csv");
  angles.write(out + "/micro_angles.csv");
  mobilisation.write(out + "/micro_mobilisation.csv");
  std::cout << "micro: " << samples.size() << " snapshots, " << groups.size() << " (preparation, alpha) groups -> "
            << out << "\n";
  if (!no_plot) run_plot_script("dem/analysis/scripts/plot_micro.py", {out});
  return 0;
}

}  // namespace

int run_micro_command(int argc, const char* const* argv) {
  return run_main("dem-layer micro", [&] { return micro_main(argc, argv); });
}

}  // namespace granular::dem
