// The "# key: value" header lines that open every text output (profiles,
// tables, realization records, snapshots, scans), with the version of the
// source that wrote them.
#pragma once

#include "granular_io/profile.hpp"

#include <iosfwd>

namespace granular {

// `git describe --always --dirty --tags` of the source tree when the build was
// configured; "unknown" when it was not a git checkout.
const char* source_version();

// header's lines, one per entry, with the key `version` set to
// source_version(): in place when header has it (a file read back and
// written again names the program that wrote it), else right after
// `command`, else last.
void write_header_lines(std::ostream& out, const Header& header);

}  // namespace granular
