#include "dem_analysis/micro_sample.hpp"

#include "granular_io/atomic_file.hpp"
#include "granular_io/header_lines.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <type_traits>
#include <vector>

namespace granular::dem {

namespace {

constexpr const char* kind = "dem-micro-sample";

// The scalar fields in file order (the fabric by its moments: fit_fabric of
// them is the sample's fit, bit for bit).
struct Scalar {
  const char* name;
  double SnapshotMicro::*field;
};
const Scalar scalars[] = {{"base_level", &SnapshotMicro::base_level},
                          {"surface_level", &SnapshotMicro::surface_level},
                          {"h", &SnapshotMicro::h},
                          {"phi", &SnapshotMicro::phi},
                          {"Z", &SnapshotMicro::Z},
                          {"Z_star", &SnapshotMicro::Z_star},
                          {"rattler_fraction", &SnapshotMicro::rattler_fraction},
                          {"mobilisation", &SnapshotMicro::mobilisation},
                          {"above_0.9", &SnapshotMicro::above_09},
                          {"at_threshold", &SnapshotMicro::at_threshold}};

// strtod, which (unlike istream >> double) reads back "nan" and "inf".
bool parse_number(const std::string& word, double& value) {
  char* end = nullptr;
  value = std::strtod(word.c_str(), &end);
  return !word.empty() && end == word.c_str() + word.size();
}

void write_values(std::ostream& out, const char* name, const std::vector<double>& v) {
  out << name;
  for (double x : v) out << ' ' << format_double(x);
  out << '\n';
}

}  // namespace

MicroSample micro_sample_of(const Packing& p, const std::string& source, const MicroOptions& options) {
  MicroSample s;
  s.source = source;
  s.preparation = p.meta.get_or("protocol", p.meta.get_or("preparation", "unknown"));
  s.seed = p.meta.get_or("seed", "unknown");
  s.alpha_deg = p.alpha_deg;
  s.options = options;
  s.micro = analyse_microstructure(p, options);
  return s;
}

namespace {

// The options of a sample under their header keys: one list for the writer and the reader.
template <class Options, class Visit>
void for_each_option(Options& o, Visit&& visit) {
  visit("exclude_base_over_d", o.exclude_base);
  visit("exclude_surface_over_d", o.exclude_surface);
  visit("profile_bin_over_d", o.profile_bin);
  visit("rattler_load", o.rattler_load);
  visit("sliding_tolerance", o.sliding_tolerance);
  visit("mobilisation_bins", o.mobilisation_bins);
  visit("angle_bins", o.angle_bins);
}

}  // namespace

Header micro_options_header(const MicroOptions& o) {
  Header h;
  for_each_option(o, [&](const char* key, const auto& value) { h.set(key, value); });
  return h;
}

std::string micro_options_difference(const MicroOptions& sample, const MicroOptions& wanted) {
  const Header a = micro_options_header(sample), b = micro_options_header(wanted);
  for (std::size_t k = 0; k < a.entries().size(); ++k)
    if (a.entries()[k].second != b.entries()[k].second)
      return a.entries()[k].first + " " + a.entries()[k].second + " (sample) vs " + b.entries()[k].second;
  return {};
}

void write_micro_sample(const std::string& path, const MicroSample& s, const Header& header_extra) {
  Header h;
  h.set("kind", kind);
  h.set("source", s.source);
  h.set("preparation", s.preparation);
  h.set("seed", s.seed);
  h.set("alpha_deg", s.alpha_deg);
  const Header options = micro_options_header(s.options);
  for (const auto& [key, value] : options.entries()) h.set(key, value);
  for (const auto& [key, value] : header_extra.entries()) h.set(key, value);
  const SnapshotMicro& m = s.micro;
  write_file_atomically(path, [&](std::ostream& out) {
    write_header_lines(out, h);
    for (const Scalar& c : scalars) out << c.name << ' ' << format_double(m.*c.field) << '\n';
    out << "bulk_grains " << m.bulk_grains << "\nbulk_contacts " << m.bulk_contacts << '\n';
    write_values(out, "fabric_moments", {m.fabric.c2, m.fabric.s2, m.fabric.c4, m.fabric.s4});
    write_values(out, "mobilisation_density", m.mobilisation_density);
    write_values(out, "angle_density", m.angle_density);
    for (const ProfileRow& r : m.profile)
      write_values(out, "profile_row", {r.y_lo, r.y_hi, r.phi, r.Z, double(r.grains), double(r.contacts), r.c2, r.s2, r.mobilisation,
                                             r.above_09});
    out << "end\n";
  });
}

bool is_micro_sample(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  return std::getline(in, line) && line == std::string("# kind: ") + kind;
}

MicroSample read_micro_sample(const std::string& path) {
  std::ifstream in(path);
  const auto fail = [&](const std::string& what) { throw std::runtime_error("micro sample '" + path + "': " + what); };
  if (!in) fail("cannot open it");
  Header h;
  MicroSample s;
  SnapshotMicro& m = s.micro;
  std::vector<double> moments;
  bool complete = false, seen[std::size(scalars)] = {};
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("# ", 0) == 0) {
      const auto colon = line.find(": ");
      if (colon == std::string::npos) fail("bad header line '" + line + "'");
      h.set(line.substr(2, colon - 2), line.substr(colon + 2));
      continue;
    }
    if (line == "end") {
      complete = true;
      break;
    }
    std::istringstream row(line);
    std::string name, word;
    row >> name;
    std::vector<double> values;
    while (row >> word) {
      double x;
      if (!parse_number(word, x)) fail("'" + word + "' is not a number in line '" + name + "'");
      values.push_back(x);
    }
    const auto one = [&] {
      if (values.size() != 1) fail("line '" + name + "' needs one value");
      return values[0];
    };
    bool known = false;
    for (std::size_t k = 0; k < std::size(scalars); ++k)
      if (name == scalars[k].name) m.*scalars[k].field = one(), seen[k] = known = true;
    if (known) continue;
    if (name == "bulk_grains") m.bulk_grains = long(one());
    else if (name == "bulk_contacts") m.bulk_contacts = long(one());
    else if (name == "fabric_moments") moments = values;
    else if (name == "mobilisation_density") m.mobilisation_density = values;
    else if (name == "angle_density") m.angle_density = values;
    else if (name == "profile_row") {
      // 5 values in the samples written before the contacts by height were
      // kept, 9 in those written before the fraction beyond 0.9 was.
      if (values.size() != 5 && values.size() != 9 && values.size() != 10) fail("a profile_row needs 5, 9 or 10 values");
      ProfileRow r{values[0], values[1], values[2], values[3], long(values[4])};
      if (values.size() >= 9) r.contacts = long(values[5]), r.c2 = values[6], r.s2 = values[7], r.mobilisation = values[8];
      if (values.size() == 10) r.above_09 = values[9];
      m.profile.push_back(r);
    } else
      fail("unknown line '" + name + "'");
  }
  if (!complete || h.get_or("kind", "") != kind) fail("incomplete or not a dem-micro-sample");
  for (std::size_t k = 0; k < std::size(scalars); ++k)
    if (!seen[k]) fail(std::string("missing line '") + scalars[k].name + "'");
  if (moments.size() != 4) fail("fabric_moments needs 4 values");
  m.fabric = fit_fabric(moments[0], moments[1], moments[2], moments[3]);
  try {
    s.source = h.get("source");
    s.preparation = h.get("preparation");
    s.seed = h.get("seed");
    s.alpha_deg = h.number("alpha_deg");
    for_each_option(s.options, [&](const char* key, auto& value) {
      value = static_cast<std::decay_t<decltype(value)>>(h.number(key));
    });
  } catch (const std::runtime_error& e) {
    fail(e.what());
  }
  return s;
}

}  // namespace granular::dem
