#include "crosscheck_core/fitted_material.hpp"

#include "crosscheck_core/field_table.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace granular::crosscheck {

namespace {

using Object = std::map<std::string, double>;  // the numeric members of one fit object

// The numeric members of every JSON object that has an "alpha_deg" member,
// read by a scanner that follows strings, nesting and numbers only (orthofit's
// output; nested objects and arrays are skipped, not interpreted).
std::vector<Object> fit_objects(const std::string& text, const std::string& path) {
  std::vector<Object> found;
  std::vector<Object> stack;
  std::string key;
  bool expect_value = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"') {
      const auto end = text.find('"', i + 1);
      if (end == std::string::npos) throw std::runtime_error(path + ": unterminated string");
      const std::string s = text.substr(i + 1, end - i - 1);
      i = end;
      if (!expect_value) key = s;
      expect_value = false;
    } else if (c == ':') {
      expect_value = true;
    } else if (c == '{') {
      stack.emplace_back();
      expect_value = false;
    } else if (c == '}') {
      if (stack.empty()) throw std::runtime_error(path + ": unbalanced braces");
      if (stack.back().count("alpha_deg")) found.push_back(stack.back());
      stack.pop_back();
    } else if (c == ',' || c == '[' || c == ']') {
      expect_value = false;
    } else if (expect_value && (c == '-' || (c >= '0' && c <= '9'))) {
      std::size_t used = 0;
      const double v = std::stod(text.substr(i, 40), &used);
      if (!stack.empty()) stack.back()[key] = v;
      i += used - 1;
      expect_value = false;
    }
  }
  return found;
}

OrthotropicMaterial from_object(const Object& o, const std::string& path) {
  OrthotropicMaterial m;
  const char* keys[4] = {"G_over_E1", "E2_over_E1", "nu21", "tau_deg"};
  double* targets[4] = {&m.G_over_E1, &m.E2_over_E1, &m.nu21, &m.tau_deg};
  for (int k = 0; k < 4; ++k) {
    const auto it = o.find(keys[k]);
    if (it == o.end()) throw std::runtime_error(path + ": the fit has no " + keys[k]);
    *targets[k] = it->second;
  }
  m.validate();
  return m;
}

}  // namespace

OrthotropicMaterial read_fitted_material(const std::string& path, double alpha_deg) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first != std::string::npos && text[first] == '{') {
    for (const Object& o : fit_objects(text, path))
      if (std::abs(o.at("alpha_deg") - alpha_deg) < 1e-9) return from_object(o, path);
    throw std::runtime_error(path + ": no fit at alpha_deg " + format_double(alpha_deg));
  }
  const FieldTable t = read_field_table(path, {"preparation", "model"});
  const auto& alpha = t.column("alpha_deg");
  for (std::size_t r = 0; r < t.rows(); ++r)
    if (std::abs(alpha[r] - alpha_deg) < 1e-9) {
      OrthotropicMaterial m;
      m.G_over_E1 = t.column("G_over_E1")[r];
      m.E2_over_E1 = t.column("E2_over_E1")[r];
      m.nu21 = t.column("nu21")[r];
      m.tau_deg = t.column("tau_deg")[r];
      m.validate();
      return m;
    }
  throw std::runtime_error(path + ": no row at alpha_deg " + format_double(alpha_deg));
}

}  // namespace granular::crosscheck
