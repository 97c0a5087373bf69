#include "granular_io/plot.hpp"

#include <cstdlib>
#include <iostream>
#include <sys/wait.h>

#ifndef GRANULAR_SOURCE_DIR
#error "GRANULAR_SOURCE_DIR must be defined by the build"
#endif
#ifndef GRANULAR_PYTHON
#define GRANULAR_PYTHON "python3"
#endif

namespace granular {

namespace {
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
}  // namespace

std::string plot_script_path(const std::string& script_relative_path) {
  if (const char* dir = std::getenv("GRANULAR_SCRIPT_DIR")) return std::string(dir) + "/" + script_relative_path;
  return std::string(GRANULAR_SOURCE_DIR) + "/" + script_relative_path;
}

std::string python_interpreter() { return GRANULAR_PYTHON; }

bool run_plot_script(const std::string& script_relative_path, const std::vector<std::string>& args) {
  std::string cmd = shell_quote(python_interpreter()) + " " + shell_quote(plot_script_path(script_relative_path));
  for (const auto& a : args) cmd += " " + shell_quote(a);
  const int status = std::system(cmd.c_str());
  if (status != 0) {
    std::cerr << "warning: figure not written (" << script_relative_path << " exited with status "
              << (WIFEXITED(status) ? WEXITSTATUS(status) : status) << ")\n";
    return false;
  }
  return true;
}

}  // namespace granular
