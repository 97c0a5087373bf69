#include "dem_core/snapshot.hpp"

#include "granular_io/atomic_file.hpp"
#include "granular_io/header_lines.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace granular::dem {

namespace {

// Model parameters live in the header under these keys and the contact
// law's (write_law); everything else in the header is Packing::meta, kept verbatim.
const char* const model_keys[] = {"kind", "format_version", "gravity", "alpha_deg", "width"};

bool is_model_key(const std::string& key) {
  for (const char* k : model_keys)
    if (key == k) return true;
  return is_law_key(key);
}

// Contact rows carry the rolling resistance's torque and elongation only for laws that have it.
bool rolling_columns(const ContactLaw& law) { return law.kind == LawKind::linear_rolling; }

class LineReader {
public:
  explicit LineReader(const std::string& path) : path_(path), in_(path) {
    if (!in_) throw std::runtime_error("cannot open snapshot '" + path + "': " + std::strerror(errno));
  }
  bool next(std::string& line) {
    while (std::getline(in_, line)) {
      ++number_;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (!line.empty()) return true;
    }
    return false;
  }
  [[noreturn]] void fail(const std::string& what) const { fail_at(number_, what); }
  [[noreturn]] void fail_at(long line, const std::string& what) const {
    throw std::runtime_error("snapshot '" + path_ + "' line " + std::to_string(line) + ": " + what);
  }
  long line_number() const { return number_; }
  std::string require(const std::string& what) {
    std::string line;
    if (!next(line)) fail("unexpected end of file, expected " + what);
    return line;
  }

private:
  std::string path_;
  std::ifstream in_;
  long number_ = 0;
};

// Column names of the grain and contact rows, for the error messages.
const std::vector<std::string> grain_columns{"id", "radius", "mass", "inertia", "x", "y",
                                             "rotation", "vx", "vy", "omega", "fixed"};
const std::vector<std::string> contact_columns{"id_i", "id_j", "fn", "ft", "elongation"};
const std::vector<std::string> rolling_contact_columns{"id_i", "id_j", "fn", "ft", "elongation", "mr", "rolling_elongation"};

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : " ") + n;
  return s;
}

// One row of `row` (grain or contact) with the given columns, every cell a finite number.
std::vector<double> parse_row(LineReader& reader, const std::string& line, const std::string& row,
                              const std::vector<std::string>& columns) {
  std::vector<double> v;
  std::istringstream in(line);
  std::string item;
  while (in >> item) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (end != item.c_str() + item.size() || !std::isfinite(x)) {
      const std::string field = v.size() < columns.size() ? columns[v.size()] : "column " + std::to_string(v.size() + 1);
      reader.fail(row + " field '" + field + "': '" + item + "' is not a finite number");
    }
    v.push_back(x);
  }
  if (v.size() != columns.size())
    reader.fail(row + ": expected " + std::to_string(columns.size()) + " numbers (" + joined(columns) + "), found " +
                std::to_string(v.size()));
  return v;
}

// Header values the programs read as numbers: the model keys and these meta keys.
bool is_unsigned_integer(const std::string& s) {
  return !s.empty() && s.size() <= 20 && s.find_first_not_of("0123456789") == std::string::npos &&
         (s.size() < 20 || s <= "18446744073709551615");
}
const char* const integer_meta_keys[] = {"seed", "grains", "realization"};
const char* const number_meta_keys[] = {"h_over_d", "dt"};

std::size_t parse_count(LineReader& reader, const std::string& line, const std::string& keyword) {
  std::istringstream in(line);
  std::string word;
  long long n = -1;
  if (!(in >> word >> n) || word != keyword || n < 0) reader.fail("expected '" + keyword + " COUNT' (COUNT a non-negative integer)");
  return std::size_t(n);
}

}  // namespace

void write_snapshot(const std::string& path, const Packing& p) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << "# kind: dem-packing-snapshot\n# format_version: 1\n";
    const auto key = [&](const char* k, double v) { out << "# " << k << ": " << format_double(v) << "\n"; };
    Header law;
    write_law(law, p.law);
    for (const auto& [k, v] : law.entries()) out << "# " << k << ": " << v << "\n";
    key("gravity", p.gravity);
    key("alpha_deg", p.alpha_deg);
    key("width", p.width);
    Header meta;
    for (const auto& [k, v] : p.meta.entries())
      if (!is_model_key(k)) meta.set(k, v);
    write_header_lines(out, meta);
    out << "grains " << p.grains.size() << "\n";
    out << "# id radius mass inertia x y rotation vx vy omega fixed\n";
    for (const Grain& g : p.grains)
      out << g.id << ' ' << format_double(g.radius) << ' ' << format_double(g.mass) << ' '
          << format_double(g.inertia) << ' ' << format_double(g.x) << ' ' << format_double(g.y) << ' '
          << format_double(g.rotation) << ' ' << format_double(g.vx) << ' ' << format_double(g.vy) << ' '
          << format_double(g.omega) << ' ' << (g.fixed ? 1 : 0) << "\n";
    out << "contacts " << p.contacts.size() << "\n";
    const bool rolling = rolling_columns(p.law);
    out << "# id_i id_j fn ft elongation" << (rolling ? " mr rolling_elongation" : "") << "\n";
    for (const Contact& c : p.contacts) {
      out << p.grains.at(c.i).id << ' ' << p.grains.at(c.j).id << ' ' << format_double(c.fn) << ' '
          << format_double(c.ft) << ' ' << format_double(c.elongation);
      if (rolling) out << ' ' << format_double(c.mr) << ' ' << format_double(c.rolling);
      out << "\n";
    }
  });
}

Packing read_snapshot(const std::string& path) {
  LineReader reader(path);
  Packing p;
  Header header;
  std::map<std::string, long> line_of;  // header key -> its line
  std::string line = reader.require("the header");
  while (line[0] == '#') {
    const auto colon = line.find(':');
    if (colon == std::string::npos) reader.fail("header line without ':'");
    const auto trim = [](std::string s) {
      const auto a = s.find_first_not_of(" \t"), b = s.find_last_not_of(" \t");
      return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
    };
    const std::string key = trim(line.substr(1, colon - 1));
    header.set(key, trim(line.substr(colon + 1)));
    line_of[key] = reader.line_number();
    line = reader.require("'grains COUNT'");
  }
  const long header_end = reader.line_number();
  if (header.get_or("kind", "") != "dem-packing-snapshot") reader.fail("not a DEM packing snapshot (no 'kind: dem-packing-snapshot')");
  const auto number = [&](const char* k) {
    if (!header.has(k)) reader.fail_at(header_end, "header field '" + std::string(k) + "' is missing");
    double x = 0;
    try {
      x = header.number(k);
    } catch (const std::exception&) {
      reader.fail_at(line_of[k], "header field '" + std::string(k) + "': '" + header.get(k) + "' is not a finite number");
    }
    return x;
  };
  for (const char* k : integer_meta_keys)
    if (header.has(k) && !is_unsigned_integer(header.get(k)))
      reader.fail_at(line_of[k], "header field '" + std::string(k) + "': '" + header.get(k) +
                                     "' is not a non-negative integer");
  for (const char* k : number_meta_keys)
    if (header.has(k)) number(k);
  for (const auto& entry : header.entries())
    if (entry.first != "contact_law" && is_law_key(entry.first)) number(entry.first.c_str());
  try {
    p.law = read_law(header);
  } catch (const std::exception& e) {
    reader.fail_at(header.has("contact_law") ? line_of["contact_law"] : header_end, e.what());
  }
  p.gravity = number("gravity");
  p.alpha_deg = number("alpha_deg");
  p.width = number("width");
  if (!(p.width > 0)) reader.fail_at(line_of["width"], "header field 'width': non-physical width (needs > 0)");
  for (const auto& [k, v] : header.entries())
    if (!is_model_key(k)) p.meta.set(k, v);

  const std::size_t ng = parse_count(reader, line, "grains");
  std::map<std::int64_t, std::int64_t> index_of_id;
  p.grains.resize(ng);
  for (std::size_t k = 0; k < ng; ++k) {
    line = reader.require("grain row " + std::to_string(k + 1) + " of " + std::to_string(ng));
    if (line[0] == '#') {
      --k;
      continue;
    }
    const auto v = parse_row(reader, line, "grain row", grain_columns);
    Grain& g = p.grains[k];
    g.id = std::int64_t(v[0]);
    g.radius = v[1];
    g.mass = v[2];
    g.inertia = v[3];
    g.x = v[4];
    g.y = v[5];
    g.rotation = v[6];
    g.vx = v[7];
    g.vy = v[8];
    g.omega = v[9];
    g.fixed = v[10] != 0;
    if (!(g.radius > 0) || !(g.mass > 0) || !(g.inertia > 0)) reader.fail("grain row: non-positive radius, mass or inertia");
    if (!index_of_id.emplace(g.id, std::int64_t(k)).second) reader.fail("grain row field 'id': duplicate id " + std::to_string(g.id));
  }
  const std::size_t nc = parse_count(reader, reader.require("'contacts COUNT'"), "contacts");
  p.contacts.resize(nc);
  for (std::size_t k = 0; k < nc; ++k) {
    line = reader.require("contact row " + std::to_string(k + 1) + " of " + std::to_string(nc));
    if (line[0] == '#') {
      --k;
      continue;
    }
    const bool rolling = rolling_columns(p.law);
    const auto v = parse_row(reader, line, "contact row", rolling ? rolling_contact_columns : contact_columns);
    const auto a = index_of_id.find(std::int64_t(v[0])), b = index_of_id.find(std::int64_t(v[1]));
    if (a == index_of_id.end() || b == index_of_id.end()) reader.fail("contact row field '" + std::string(a == index_of_id.end() ? "id_i" : "id_j") + "': no grain with this id");
    p.contacts[k] = {a->second, b->second, v[2], v[3], v[4], rolling ? v[5] : 0.0, rolling ? v[6] : 0.0};
  }
  return p;
}

}  // namespace granular::dem
