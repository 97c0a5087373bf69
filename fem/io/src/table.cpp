#include "granular_io/table.hpp"

#include "granular_io/atomic_file.hpp"
#include "granular_io/header_lines.hpp"

#include <cmath>
#include <stdexcept>

namespace granular {

Table::Table(Header header, std::vector<std::string> columns) : header_(std::move(header)), columns_(std::move(columns)) {}

Table& Table::row() {
  rows_.emplace_back();
  return *this;
}

Table& Table::add(double value) { return add(std::isnan(value) ? std::string("nan") : format_double(value)); }

Table& Table::add(const std::string& text) {
  if (rows_.empty()) throw std::logic_error("Table::add before Table::row");
  if (text.find_first_of(",\n") != std::string::npos) throw std::invalid_argument("table cell with a comma: " + text);
  rows_.back().push_back(text);
  return *this;
}

Table& Table::add_row(const std::vector<std::string>& cells) {
  row();
  for (const auto& c : cells) add(c);
  return *this;
}

void Table::write(const std::string& path) const {
  for (const auto& r : rows_)
    if (r.size() != columns_.size()) throw std::logic_error(path + ": ragged table row");
  write_file_atomically(path, [&](std::ostream& out) {
    write_header_lines(out, header_);
    for (std::size_t c = 0; c < columns_.size(); ++c) out << (c ? "," : "") << columns_[c];
    out << '\n';
    for (const auto& r : rows_) {
      for (std::size_t c = 0; c < r.size(); ++c) out << (c ? "," : "") << r[c];
      out << '\n';
    }
  });
}

}  // namespace granular
