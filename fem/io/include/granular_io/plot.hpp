// PNG figures are drawn by small matplotlib scripts (Debian python3-matplotlib)
// kept beside the code that needs them; this runs one of them.
#pragma once

#include <string>
#include <vector>

namespace granular {

// Runs "python3 <source>/<script_relative_path> args...".  The script writes
// its PNG atomically.  Returns false, with a one-line warning on stderr, when
// python3 or matplotlib is missing or the script fails: a missing figure never
// fails a computation whose numbers are already written.
bool run_plot_script(const std::string& script_relative_path, const std::vector<std::string>& args);

// Absolute path of a script shipped with the sources.
std::string plot_script_path(const std::string& script_relative_path);

// The python3 the build found, for the shipped scripts that compute (jackknife_fits.py).
std::string python_interpreter();

}  // namespace granular
