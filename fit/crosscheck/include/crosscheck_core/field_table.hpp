// Tables of fields on a grid (dem-layer fields: fields_theta+XXX.csv,
// modes.csv, mode_fields.csv): "# key: value" header lines, one row of column
// names, rows of numbers (nan allowed), as written by the DEM's Table.
#pragma once

#include "granular_io/profile.hpp"  // Header

#include <string>
#include <vector>

namespace granular::crosscheck {

struct FieldTable {
  std::string path;
  Header header;
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  std::size_t rows() const { return columns.empty() ? 0 : columns[0].size(); }
  // Throws std::runtime_error naming the file and the column when it is missing.
  const std::vector<double>& column(const std::string& name) const;
  bool has(const std::string& name) const;
};

// Throws std::runtime_error "FILE:LINE: problem" (missing file, no columns,
// ragged row, not a number).  Columns named in text_columns hold words (e.g.
// orthofit's preparation and model): they are checked for shape only and read as NaN.
FieldTable read_field_table(const std::string& path, const std::vector<std::string>& text_columns = {});

// The response files of a folder written by dem-layer fields
// (fields_theta*.csv, sorted); throws naming the folder if it cannot be read
// or holds none.
std::vector<std::string> field_files(const std::string& dir);

// Throws "B: KEY differs from A" unless both headers hold the same value.
void require_same(const FieldTable& a, const FieldTable& b, const std::string& key);

}  // namespace granular::crosscheck
