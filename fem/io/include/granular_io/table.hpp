// CSV tables in the fem/io/FORMATS.md style ("# key: value" header lines, one row of
// column names, data rows), written atomically.  Numbers are written with
// granular::format_double (they read back bit-identical).
#pragma once

#include "granular_io/profile.hpp"

#include <string>
#include <vector>

namespace granular {

class Table {
public:
  Table(Header header, std::vector<std::string> columns);
  // Starts a row; then add() each cell in column order.
  Table& row();
  Table& add(double value);
  Table& add(const std::string& text);
  // A whole row of cells already formatted (e.g. copied from a finished run).
  Table& add_row(const std::vector<std::string>& cells);
  void write(const std::string& path) const;  // throws if a row is ragged or I/O fails

private:
  Header header_;
  std::vector<std::string> columns_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace granular
