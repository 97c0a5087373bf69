#include "granular_io/grid_vtu.hpp"

#include "granular_io/atomic_file.hpp"
#include "granular_io/profile.hpp"

#include <ostream>
#include <stdexcept>

namespace granular {

namespace {
void write_values(std::ostream& s, const std::vector<double>& v) {
  for (double x : v) s << format_double(x) << ' ';
  s << '\n';
}
}  // namespace

void GridVtu::write(const std::string& path) const {
  const std::size_t np = nt * nn;
  if (nt < 2 || nn < 2 || t.size() != np || n.size() != np) throw std::invalid_argument(path + ": bad grid");
  for (const auto& [name, v] : scalars)
    if (v.size() != np) throw std::invalid_argument(path + ": array " + name + " has the wrong size");
  for (const auto& [name, v] : vectors)
    if (v.first.size() != np || v.second.size() != np)
      throw std::invalid_argument(path + ": array " + name + " has the wrong size");
  const std::size_t cells = (nt - 1) * (nn - 1);
  write_file_atomically(path, [&](std::ostream& s) {
    s << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << "<UnstructuredGrid>\n<Piece NumberOfPoints=\"" << np << "\" NumberOfCells=\"" << cells << "\">\n";
    s << "<PointData>\n";
    for (const auto& [name, v] : scalars) {
      s << "<DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
      write_values(s, v);
      s << "</DataArray>\n";
    }
    for (const auto& [name, v] : vectors) {
      s << "<DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
      for (std::size_t k = 0; k < np; ++k) s << format_double(v.first[k]) << ' ' << format_double(v.second[k]) << " 0 ";
      s << "\n</DataArray>\n";
    }
    s << "</PointData>\n<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (std::size_t k = 0; k < np; ++k) s << format_double(t[k]) << ' ' << format_double(n[k]) << " 0 ";
    s << "\n</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (std::size_t j = 0; j + 1 < nn; ++j)
      for (std::size_t i = 0; i + 1 < nt; ++i) {
        const std::size_t a = j * nt + i;
        s << a << ' ' << a + 1 << ' ' << a + 1 + nt << ' ' << a + nt << ' ';
      }
    s << "\n</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (std::size_t c = 1; c <= cells; ++c) s << 4 * c << ' ';
    s << "\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (std::size_t c = 0; c < cells; ++c) s << "9 ";
    s << "\n</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  });
}

}  // namespace granular
