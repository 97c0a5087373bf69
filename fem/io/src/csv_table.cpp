#include "granular_io/csv_table.hpp"

#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace granular {

namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return {};
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

std::vector<std::string> split_commas(const std::string& line) {
  std::vector<std::string> v;
  std::stringstream in(line);
  std::string item;
  while (std::getline(in, item, ',')) v.push_back(trim(item));
  return v;
}

}  // namespace

double number_in(const std::map<std::string, std::string>& entries, const std::string& key) {
  const auto it = entries.find(key);
  if (it == entries.end()) return std::numeric_limits<double>::quiet_NaN();
  try {
    return std::stod(it->second);
  } catch (const std::exception&) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

double CsvTable::number(std::size_t row, const std::string& column) const {
  return row < rows.size() ? number_in(rows[row], column) : std::numeric_limits<double>::quiet_NaN();
}

CsvTable read_csv_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open table '" + path + "'");
  CsvTable t;
  std::vector<std::string> columns;
  std::string line;
  while (std::getline(in, line)) {
    line = trim(line);
    if (line.empty()) continue;
    if (line[0] == '#') {
      const auto colon = line.find(':');
      if (colon != std::string::npos) t.header[trim(line.substr(1, colon - 1))] = trim(line.substr(colon + 1));
      continue;
    }
    const auto cells = split_commas(line);
    if (columns.empty()) {
      columns = cells;
      continue;
    }
    if (cells.size() != columns.size())
      throw std::runtime_error("table '" + path + "': a row has " + std::to_string(cells.size()) + " cells, not " +
                               std::to_string(columns.size()));
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < cells.size(); ++k) row[columns[k]] = cells[k];
    t.rows.push_back(row);
  }
  if (columns.empty()) throw std::runtime_error("table '" + path + "' has no column names");
  return t;
}

}  // namespace granular
