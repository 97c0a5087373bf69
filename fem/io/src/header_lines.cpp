#include "granular_io/header_lines.hpp"

#include "granular_io_version.hpp"  // generated at configure time (fem/CMakeLists.txt)

#include <ostream>

namespace granular {

const char* source_version() { return granular_source_version; }

void write_header_lines(std::ostream& out, const Header& header) {
  const auto version = [&] { out << "# version: " << source_version() << '\n'; };
  const bool in_place = header.has("version"), after_command = !in_place && header.has("command");
  for (const auto& [key, value] : header.entries()) {
    if (key == "version") version();
    else out << "# " << key << ": " << value << '\n';
    if (key == "command" && after_command) version();
  }
  if (!in_place && !after_command) version();
}

}  // namespace granular
