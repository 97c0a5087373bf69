#include "crosscheck_core/field_table.hpp"

#include <dirent.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace granular::crosscheck {

namespace {
std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}
}  // namespace

bool FieldTable::has(const std::string& name) const {
  return std::find(names.begin(), names.end(), name) != names.end();
}

const std::vector<double>& FieldTable::column(const std::string& name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw std::runtime_error(path + ": no column '" + name + "'");
  return columns[std::size_t(it - names.begin())];
}

FieldTable read_field_table(const std::string& path, const std::vector<std::string>& text_columns) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  FieldTable t;
  t.path = path;
  std::string line;
  long number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string where = path + ":" + std::to_string(number) + ": ";
    line = trim(line);
    if (line.empty()) continue;
    if (line[0] == '#') {
      const auto colon = line.find(':');
      if (colon != std::string::npos) t.header.set(trim(line.substr(1, colon - 1)), trim(line.substr(colon + 1)));
      continue;
    }
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(trim(c));
    if (t.names.empty()) {
      t.names = cells;
      t.columns.assign(cells.size(), {});
      continue;
    }
    if (cells.size() != t.names.size())
      throw std::runtime_error(where + std::to_string(cells.size()) + " cells, " + std::to_string(t.names.size()) +
                               " columns");
    for (std::size_t k = 0; k < cells.size(); ++k) {
      double v = NAN;
      const bool text = std::find(text_columns.begin(), text_columns.end(), t.names[k]) != text_columns.end();
      if (!text && cells[k] != "nan") {
        std::size_t used = 0;
        try {
          v = std::stod(cells[k], &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != cells[k].size() || !std::isfinite(v))
          throw std::runtime_error(where + "column " + t.names[k] + ": '" + cells[k] + "' is not a number");
      }
      t.columns[k].push_back(v);
    }
  }
  if (t.names.empty()) throw std::runtime_error(path + ": no column names (not a table)");
  if (t.rows() == 0) throw std::runtime_error(path + ": no data rows");
  return t;
}

std::vector<std::string> field_files(const std::string& dir) {
  std::vector<std::string> files;
  DIR* d = opendir(dir.c_str());
  if (!d) throw std::runtime_error(dir + ": cannot open the folder");
  while (const dirent* e = readdir(d)) {
    const std::string name = e->d_name;
    if (name.rfind("fields_theta", 0) == 0 && name.size() > 4 && name.substr(name.size() - 4) == ".csv")
      files.push_back(dir + "/" + name);
  }
  closedir(d);
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::runtime_error(dir + ": no fields_theta*.csv (written by dem-layer fields)");
  return files;
}

void require_same(const FieldTable& a, const FieldTable& b, const std::string& key) {
  if (a.header.get_or(key, "?") != b.header.get_or(key, "?"))
    throw std::runtime_error(b.path + ": " + key + " differs from " + a.path);
}

}  // namespace granular::crosscheck
