// CSV tables read back (the study's stage outputs, the DEM's micro profiles
// that a graded fit follows): the project's style, '# key: value' header
// lines, one row of column names, data rows.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace granular {

struct CsvTable {
  std::map<std::string, std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  double number(std::size_t row, const std::string& column) const;  // NaN when absent or not a number
};
CsvTable read_csv_table(const std::string& path);  // throws naming the file

// The value of a table's cell or header entry, NaN when absent or not a number.
double number_in(const std::map<std::string, std::string>& entries, const std::string& key);

}  // namespace granular
