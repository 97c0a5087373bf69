#include "granular_io/command_line.hpp"

#include "granular_io/profile.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <type_traits>
#include <iostream>
#include <sstream>

namespace granular {

namespace {
// All fields between separators, empty ones included ("1,2," -> "1", "2", "").
std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> fields(1);
  for (const char c : text) {
    if (c == separator) fields.emplace_back();
    else fields.back() += c;
  }
  return fields;
}

// The exact magnitude of a decimal integer written [+-]digits[.digits][(e|E)[+-]digits],
// e.g. "4e5" or "1.5e1"; read digit by digit, never through a double, so that
// 64-bit values stay exact.
struct ExactInteger {
  bool negative = false;
  bool fits = true;  // false: the magnitude exceeds 2^64 - 1
  std::uint64_t magnitude = 0;
};

ExactInteger exact_integer(const std::string& text, const std::string& what) {
  const auto not_integer = [&] { return UsageError(what + ": '" + text + "' is not an integer"); };
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  ExactInteger out;
  std::size_t i = 0;
  if (i < text.size() && (text[i] == '+' || text[i] == '-')) out.negative = text[i++] == '-';
  std::string significand;
  long exponent = 0;
  while (i < text.size() && digit(text[i])) significand += text[i++];
  if (i < text.size() && text[i] == '.')
    for (++i; i < text.size() && digit(text[i]); --exponent) significand += text[i++];
  if (significand.empty()) throw not_integer();
  if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
    ++i;
    const bool negative_exponent = i < text.size() && text[i] == '-';
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
    if (i == text.size() || !digit(text[i])) throw not_integer();
    long e = 0;
    for (; i < text.size() && digit(text[i]); ++i) e = std::min(10 * e + (text[i] - '0'), 1000000L);
    exponent += negative_exponent ? -e : e;
  }
  if (i != text.size()) throw not_integer();
  significand.erase(0, std::min(significand.find_first_not_of('0'), significand.size()));
  if (significand.empty()) return out;  // zero, whatever the exponent
  for (; significand.back() == '0'; ++exponent) significand.pop_back();
  if (exponent < 0) throw not_integer();
  if (long(significand.size()) + exponent > 20) {  // 2^64 has 20 digits
    out.fits = false;
    return out;
  }
  for (const char c : significand)
    out.fits = out.fits && !__builtin_mul_overflow(out.magnitude, 10u, &out.magnitude) &&
               !__builtin_add_overflow(out.magnitude, std::uint64_t(c - '0'), &out.magnitude);
  for (long k = 0; k < exponent; ++k)
    out.fits = out.fits && !__builtin_mul_overflow(out.magnitude, 10u, &out.magnitude);
  return out;
}

template <class T>
T parse_integer(const std::string& text, const std::string& what) {
  const ExactInteger x = exact_integer(text, what);
  constexpr auto lo = std::numeric_limits<T>::min();
  constexpr auto hi = std::numeric_limits<T>::max();
  if (std::is_unsigned_v<T> && x.negative && x.magnitude != 0)
    throw UsageError(what + ": '" + text + "' is negative (needs an integer >= 0)");
  // The largest magnitude allowed on this side of zero.
  const std::uint64_t limit = x.negative ? std::uint64_t(-(lo + 1)) + 1 : std::uint64_t(hi);
  if (!x.fits || x.magnitude > limit)
    throw UsageError(what + ": '" + text + "' is out of range (" + std::to_string(lo) + " to " +
                     std::to_string(hi) + ")");
  if (!x.negative || x.magnitude == 0) return T(x.magnitude);
  return T(-std::int64_t(x.magnitude - 1) - 1);  // reaches the type's minimum without overflow
}
}  // namespace

double parse_number(const std::string& text, const std::string& what) {
  // strtod would skip leading blanks; the end check catches trailing ones.
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0])))
    throw UsageError(what + ": '" + text + "' is not a number");
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) throw UsageError(what + ": '" + text + "' is not a number");
  if (errno == ERANGE && std::isinf(v)) throw UsageError(what + ": '" + text + "' is out of range of a double");
  if (!std::isfinite(v)) throw UsageError(what + ": '" + text + "' is not finite");
  return v;
}

int parse_int(const std::string& text, const std::string& what) { return parse_integer<int>(text, what); }

unsigned long parse_unsigned(const std::string& text, const std::string& what) {
  return parse_integer<unsigned long>(text, what);
}

std::vector<double> parse_range(const std::string& text, const std::string& what) {
  const std::vector<std::string> parts = split(text, ':');
  if (parts.size() == 1) return {parse_number(parts[0], what)};
  if (parts.size() != 3) throw UsageError(what + ": '" + text + "' is not a number or a range a:b:step");
  const std::string where = what + ": '" + text + "'";
  const double a = parse_number(parts[0], where), b = parse_number(parts[1], where),
               step = parse_number(parts[2], where);
  if (!(step > 0) || b < a) throw UsageError(where + " needs a <= b and step > 0");
  // A scan of more points than this is a typo in the step, not a plan.
  constexpr long max_points = 1000000;
  const double count = std::floor((b - a) / step + 1e-9) + 1;
  if (!(count <= double(max_points)))
    throw UsageError(where + " has more than " + std::to_string(max_points) + " points");
  std::vector<double> out;
  for (long i = 0; i < long(count); ++i) out.push_back(a + double(i) * step);
  return out;
}

CommandLine::CommandLine(std::string program, std::string summary)
    : program_(std::move(program)), summary_(std::move(summary)) {}

namespace {
// Options may be declared as "theta" or "--theta"; messages and matching use "--theta".
std::string dashed(const std::string& name) { return name.rfind("--", 0) == 0 ? name : "--" + name; }
}  // namespace

void CommandLine::add(Option o) {
  o.name = dashed(o.name);
  options_.push_back(std::move(o));
}

void CommandLine::flag(const std::string& name, const std::string& help, bool& target) {
  add({name, help, "", target ? "on" : "off", true, [&target](const std::string&) { target = true; }});
}

void CommandLine::option(const std::string& name, const std::string& help, std::string& target) {
  add({name, help, "TEXT", target, false, [&target](const std::string& v) { target = v; }});
}

void CommandLine::option(const std::string& name, const std::string& help, double& target) {
  add({name, help, "X", format_double(target), false,
       [&target, flag = dashed(name)](const std::string& v) { target = parse_number(v, flag); }});
}

void CommandLine::option(const std::string& name, const std::string& help, int& target) {
  add({name, help, "N", std::to_string(target), false,
       [&target, flag = dashed(name)](const std::string& v) { target = parse_int(v, flag); }});
}

void CommandLine::option(const std::string& name, const std::string& help, unsigned long& target) {
  add({name, help, "N", std::to_string(target), false,
       [&target, flag = dashed(name)](const std::string& v) { target = parse_unsigned(v, flag); }});
}

void CommandLine::option(const std::string& name, const std::string& help, std::vector<double>& target) {
  std::string def;
  for (std::size_t i = 0; i < target.size(); ++i) def += (i ? "," : "") + format_double(target[i]);
  add({name, help, "X,Y,...", def, false, [&target, flag = dashed(name)](const std::string& v) {
         if (v.empty()) throw UsageError(flag + ": '' is an empty list");
         const std::vector<std::string> items = split(v, ',');
         const std::string where = items.size() == 1 ? flag : flag + ": '" + v + "'";
         std::vector<double> values;
         for (const auto& item : items) {
           if (item.empty()) throw UsageError(flag + ": '" + v + "' has an empty item");
           values.push_back(parse_number(item, where));
         }
         target = std::move(values);
       }});
}

void CommandLine::positional(const std::string& name, const std::string& help,
                             std::vector<std::string>& target, std::size_t min_count) {
  positional_name_ = name;
  positional_help_ = help;
  positional_ = &target;
  positional_min_ = min_count;
}

bool CommandLine::given(const std::string& name) const {
  return std::find(given_.begin(), given_.end(), dashed(name)) != given_.end();
}

std::string CommandLine::usage() const {
  std::ostringstream out;
  out << "usage: " << program_;
  if (positional_) out << " " << positional_name_ << (positional_min_ ? "" : "...") ;
  out << " [options]\n\n" << summary_ << "\n";
  if (positional_) out << "\n  " << positional_name_ << "\n      " << positional_help_ << "\n";
  out << "\noptions:\n";
  for (const auto& o : options_) {
    out << "  " << o.name << (o.is_flag ? "" : " " + o.value_name) << "\n      " << o.help;
    if (!o.is_flag && !o.default_text.empty()) out << " (default: " << o.default_text << ")";
    out << "\n";
  }
  out << "  --help\n      print this help and exit\n";
  return out.str();
}

std::string shell_words(const std::vector<std::string>& words) {
  std::string line;
  for (const auto& w : words) {
    const bool plain = !w.empty() && w.find_first_of(" \t\n'\"\\$`*?[{;&|<>()#~!") == std::string::npos;
    std::string quoted = "'";
    for (char c : w) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += (line.empty() ? "" : " ") + (plain ? w : quoted + "'");
  }
  return line;
}

bool CommandLine::parse(int argc, const char* const* argv) {
  // The program's name stays as declared: it may name a subcommand ("dem-layer ensemble").
  invocation_ = program_;
  if (argc > 1) invocation_ += " " + shell_words(std::vector<std::string>(argv + 1, argv + argc));
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << usage();
      return false;
    }
    if (arg.rfind("--", 0) == 0 && arg.size() > 2) {
      std::string value;
      bool has_value = false;
      if (const auto eq = arg.find('='); eq != std::string::npos) {
        value = arg.substr(eq + 1);
        arg = arg.substr(0, eq);
        has_value = true;
      }
      const auto it = std::find_if(options_.begin(), options_.end(), [&](const Option& o) { return o.name == arg; });
      if (it == options_.end()) throw UsageError("unknown option '" + arg + "' (see --help)");
      if (it->is_flag) {
        if (has_value) throw UsageError("option '" + arg + "' takes no value");
      } else if (!has_value) {
        if (i + 1 >= argc) throw UsageError("option '" + arg + "' needs a value");
        value = argv[++i];
        // Negative numbers have one dash; two mean the value was left out.
        if (value.rfind("--", 0) == 0 && value.size() > 2)
          throw UsageError("option '" + arg + "' needs a value (got option '" + value + "')");
      }
      it->set(value);
      given_.push_back(arg);
      continue;
    }
    if (!positional_) throw UsageError("unexpected argument '" + arg + "' (see --help)");
    positional_->push_back(arg);
  }
  if (positional_ && positional_->size() < positional_min_)
    throw UsageError("missing " + positional_name_ + " (see --help)");
  return true;
}

int run_main(const std::string& program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace granular
