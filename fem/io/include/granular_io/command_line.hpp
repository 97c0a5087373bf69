// A small command-line parser shared by every executable: --help text built
// from the declared options, one-line errors for bad values, and the exact
// invocation for output headers (the "command" key, fem/io/FORMATS.md).
// Kept instead of CLI11 because Debian's CLI11 2.1.2 reads "--seed -1" as
// 2^64 - 1, saturates overflow silently, takes "" as 0 and "010" as octal.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace granular {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class CommandLine {
public:
  CommandLine(std::string program, std::string summary);

  // Each option's default is the target's value at declaration time.
  void flag(const std::string& name, const std::string& help, bool& target);
  void option(const std::string& name, const std::string& help, std::string& target);
  void option(const std::string& name, const std::string& help, double& target);
  void option(const std::string& name, const std::string& help, int& target);
  void option(const std::string& name, const std::string& help, unsigned long& target);
  // Comma-separated list of numbers, e.g. --theta -60,0,60.
  void option(const std::string& name, const std::string& help, std::vector<double>& target);
  // Positional arguments, in order; the last may be repeated (min_count of them).
  void positional(const std::string& name, const std::string& help, std::vector<std::string>& target,
                  std::size_t min_count = 1);

  // Returns false if --help was asked (usage already printed to stdout).
  // Throws UsageError with a one-line message for anything else wrong.
  bool parse(int argc, const char* const* argv);
  std::string usage() const;
  // The invocation: the program's name, then the arguments quoted where a
  // POSIX shell would split or expand them, so a header's command can be
  // pasted back into a shell.
  const std::string& invocation() const { return invocation_; }
  // Whether the user gave this option explicitly.
  bool given(const std::string& name) const;

private:
  struct Option {
    std::string name, help, value_name, default_text;
    bool is_flag = false;
    std::function<void(const std::string&)> set;
  };
  std::string program_, summary_, invocation_;
  std::vector<Option> options_;
  std::vector<std::string> given_;
  std::string positional_name_, positional_help_;
  std::vector<std::string>* positional_ = nullptr;
  std::size_t positional_min_ = 0;
  void add(Option o);
};

// The words as one line that a POSIX shell splits back into the same words:
// a word with a blank or a shell metacharacter goes inside single quotes.
std::string shell_words(const std::vector<std::string>& words);

// Parses a finite double; throws UsageError naming what.
double parse_number(const std::string& text, const std::string& what);
// Parses an integer exactly ("4e5" = 400000, 64-bit values beyond 2^53 too) and
// refuses fractions, out-of-range values and, for unsigned, negative ones.
int parse_int(const std::string& text, const std::string& what);
unsigned long parse_unsigned(const std::string& text, const std::string& what);
// "a:b:step" -> a, a+step, ..., b (inclusive within 1e-9 step); a single number -> {a}.
std::vector<double> parse_range(const std::string& text, const std::string& what);

// Runs body, turning any exception into "program: error: message" on stderr
// and exit code 2 (UsageError) or 1 (anything else).
int run_main(const std::string& program, const std::function<int()>& body);

}  // namespace granular
