#include "granular_io/profile.hpp"

#include "granular_io/header_lines.hpp"

#include "granular_io/atomic_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace granular {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

bool parse_double(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size();
}

}  // namespace

std::string format_double(double value) {
  char buf[32];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  return buf;
}

void Header::set(const std::string& key, const std::string& value) {
  for (auto& [k, v] : entries_)
    if (k == key) {
      v = value;
      return;
    }
  entries_.emplace_back(key, value);
}

void Header::set(const std::string& key, double value) { set(key, format_double(value)); }

bool Header::has(const std::string& key) const {
  return std::any_of(entries_.begin(), entries_.end(), [&](const auto& e) { return e.first == key; });
}

const std::string& Header::get(const std::string& key) const {
  for (const auto& [k, v] : entries_)
    if (k == key) return v;
  throw std::runtime_error("header key '" + key + "' is missing");
}

std::string Header::get_or(const std::string& key, const std::string& fallback) const {
  return has(key) ? get(key) : fallback;
}

double Header::number(const std::string& key) const {
  double value = 0;
  if (!parse_double(get(key), value) || !std::isfinite(value))
    throw std::runtime_error("header key '" + key + "' is not a finite number: '" + get(key) + "'");
  return value;
}

double Header::number_or(const std::string& key, double fallback) const {
  return has(key) ? number(key) : fallback;
}

double Profile::spacing() const {
  return size() > 1 ? (t_over_h.back() - t_over_h.front()) / double(size() - 1) : 0.0;
}

namespace {
double sum_times_spacing(const std::vector<double>& v, double dt) {
  double s = 0;
  for (double x : v) s += x;
  return s * dt;
}
}  // namespace

double Profile::integral_nn() const { return sum_times_spacing(sigma_nn, spacing()); }
double Profile::integral_tn() const { return sum_times_spacing(sigma_tn, spacing()); }

Profile read_profile(const std::string& path, ProfileGrid grid) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open file");
  auto fail = [&](std::size_t line_no, const std::string& what) {
    throw std::runtime_error(path + ":" + std::to_string(line_no) + ": " + what);
  };

  Profile p;
  std::string line;
  std::size_t line_no = 0;
  std::vector<std::string> columns;
  while (std::getline(in, line)) {
    ++line_no;
    if (line_no == 1 && line.size() >= 3 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
    const std::string t = trim(line);
    if (t.empty()) continue;
    if (t[0] == '#') {
      const auto colon = t.find(':');
      if (colon == std::string::npos) continue;  // a plain comment line
      p.header.set(trim(t.substr(1, colon - 1)), trim(t.substr(colon + 1)));
      continue;
    }
    columns = split_commas(t);
    break;
  }
  if (columns.empty()) fail(line_no, "no column header row: not a profile CSV");
  if (p.header.has("kind") && p.header.get("kind") != "stress-response-profile")
    fail(line_no, "kind is '" + p.header.get("kind") + "', not stress-response-profile");

  auto column = [&](const std::string& name) -> int {
    const auto it = std::find(columns.begin(), columns.end(), name);
    return it == columns.end() ? -1 : int(it - columns.begin());
  };
  const int c_t = column("t_over_h"), c_nn = column("sigma_nn"), c_tn = column("sigma_tn");
  const int c_nne = column("sigma_nn_err"), c_tne = column("sigma_tn_err");
  for (const char* required : {"t_over_h", "sigma_nn", "sigma_tn"})
    if (column(required) < 0) fail(line_no, std::string("missing column '") + required + "'");
  if ((c_nne < 0) != (c_tne < 0)) fail(line_no, "only one of sigma_nn_err and sigma_tn_err is present");
  p.has_errors = c_nne >= 0;

  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty()) continue;
    if (t[0] == '#') fail(line_no, "header line after the data started");
    const auto cells = split_commas(t);
    if (cells.size() != columns.size())
      fail(line_no, "row has " + std::to_string(cells.size()) + " cells, header has " +
                        std::to_string(columns.size()));
    auto value = [&](int c) {
      double v = 0;
      if (!parse_double(cells[c], v)) fail(line_no, "'" + cells[c] + "' in column '" + columns[c] + "' is not a number");
      if (!std::isfinite(v)) fail(line_no, "non-finite value in column '" + columns[c] + "'");
      return v;
    };
    p.t_over_h.push_back(value(c_t));
    p.sigma_nn.push_back(value(c_nn));
    p.sigma_tn.push_back(value(c_tn));
    if (p.has_errors) {
      p.sigma_nn_err.push_back(value(c_nne));
      p.sigma_tn_err.push_back(value(c_tne));
      if (p.sigma_nn_err.back() < 0 || p.sigma_tn_err.back() < 0) fail(line_no, "negative standard error");
    }
  }
  if (p.size() < 2) throw std::runtime_error(path + ": fewer than two data rows");
  const double dt = p.spacing();
  for (std::size_t i = 1; i < p.size(); ++i) {
    const double step = p.t_over_h[i] - p.t_over_h[i - 1];
    if (!(step > 0)) throw std::runtime_error(path + ": t_over_h is not strictly increasing at row " + std::to_string(i + 1));
    if (grid == ProfileGrid::even && std::abs(step - dt) > 1e-6 * std::abs(dt) + 1e-9)
      throw std::runtime_error(path + ": t_over_h is not evenly spaced at row " + std::to_string(i + 1));
  }
  return p;
}

void write_profile(std::ostream& out, const Profile& p) {
  Header header = p.header;
  if (!header.has("kind")) {
    Header h;
    h.set("kind", "stress-response-profile");
    for (const auto& [k, v] : header.entries()) h.set(k, v);
    header = h;
  }
  write_header_lines(out, header);
  out << (p.has_errors ? "t_over_h,sigma_nn,sigma_nn_err,sigma_tn,sigma_tn_err\n" : "t_over_h,sigma_nn,sigma_tn\n");
  for (std::size_t i = 0; i < p.size(); ++i) {
    out << format_double(p.t_over_h[i]) << ',' << format_double(p.sigma_nn[i]);
    if (p.has_errors) out << ',' << format_double(p.sigma_nn_err[i]);
    out << ',' << format_double(p.sigma_tn[i]);
    if (p.has_errors) out << ',' << format_double(p.sigma_tn_err[i]);
    out << '\n';
  }
}

void write_profile(const std::string& path, const Profile& p) {
  write_file_atomically(path, [&](std::ostream& out) { write_profile(out, p); });
}

std::string profile_file_name(double theta_deg) {
  const long rounded = std::lround(theta_deg);
  char buf[64];
  std::snprintf(buf, sizeof buf, "profile_theta%c%03ld.csv", rounded < 0 ? '-' : '+', std::labs(rounded));
  return buf;
}

}  // namespace granular
