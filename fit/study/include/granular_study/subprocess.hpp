// Runs one stage's program as a child process, its stdout and stderr appended
// to a log file.  SIGINT and SIGTERM received meanwhile are passed on to the
// child (an MPI launcher passes them on to its ranks), so an interrupted
// study stops its running program, which keeps every finished record.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace granular::study {

struct Interrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Returns the exit status (128 + signal number if the child was killed).
// Throws Interrupted after the child ended if a signal came in, and
// std::runtime_error if the program cannot be started.
int run_program(const std::vector<std::string>& argv, const std::vector<std::pair<std::string, std::string>>& env,
                const std::string& log_path);

// The last lines of a text file (a failed stage's log).
std::string last_lines(const std::string& path, int lines);

}  // namespace granular::study
