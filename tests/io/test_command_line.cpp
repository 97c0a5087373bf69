#include "granular_io/command_line.hpp"

#include <gtest/gtest.h>

#include <cstdio>

using namespace granular;

TEST(CommandLine, ParsesOptionsListsAndPositionals) {
  double tau = 0;
  int points = 281;
  std::vector<double> theta{0};
  std::string model = "fem";
  bool verbose = false;
  std::vector<std::string> files;
  CommandLine cli("prog", "test");
  cli.option("tau", "axis angle", tau);
  cli.option("points", "count", points);
  cli.option("theta", "angles", theta);
  cli.option("model", "which", model);
  cli.flag("verbose", "talk", verbose);
  cli.positional("FILES", "inputs", files, 1);
  const char* argv[] = {"prog", "a.csv", "--tau", "-20", "--theta", "-60,0,60", "--model=spectral", "--verbose", "b.csv"};
  ASSERT_TRUE(cli.parse(9, argv));
  EXPECT_EQ(tau, -20);
  EXPECT_EQ(points, 281);
  EXPECT_EQ(theta, (std::vector<double>{-60, 0, 60}));
  EXPECT_EQ(model, "spectral");
  EXPECT_TRUE(verbose);
  EXPECT_EQ(files, (std::vector<std::string>{"a.csv", "b.csv"}));
  EXPECT_TRUE(cli.given("tau"));
  EXPECT_FALSE(cli.given("points"));
  EXPECT_EQ(cli.invocation(), "prog a.csv --tau -20 --theta -60,0,60 --model=spectral --verbose b.csv");
}

// The quoted line must split back into the same words: checked against
// /bin/sh itself, which prints each word it received on its own line.
TEST(CommandLine, InvocationIsALineTheShellSplitsBackIntoItsWords) {
  const std::vector<std::string> words{"granular-study", "run", "--set", "DEM/mu = 0.1; ensembles/alpha GG = 0, 2",
                                       "it's", "$HOME", "a*b", "", "--out=x y", "plain,1:2"};
  const std::string line = shell_words(words);
  EXPECT_EQ(line.rfind("granular-study run --set 'DEM/mu = 0.1; ensembles/alpha GG = 0, 2' 'it'\\''s' '$HOME' ", 0), 0u)
      << line;
  std::string expected;
  for (std::size_t i = 1; i < words.size(); ++i) expected += "[" + words[i] + "]\n";
  FILE* sh = popen(("sh -c 'printf \"[%s]\\n\" \"$@\"' " + line).c_str(), "r");
  ASSERT_NE(sh, nullptr);
  std::string printed;
  for (int c; (c = std::fgetc(sh)) != EOF;) printed += static_cast<char>(c);
  EXPECT_EQ(pclose(sh), 0);
  EXPECT_EQ(printed, expected);

  std::vector<const char*> argv;
  for (const auto& w : words) argv.push_back(w.c_str());
  std::string set, out;
  std::vector<std::string> rest;
  CommandLine cli("granular-study", "test");  // a subcommand in the name stays as it is: see below
  cli.option("set", "overrides", set);
  cli.option("out", "folder", out);
  cli.positional("ARGS", "words", rest, 0);
  ASSERT_TRUE(cli.parse(static_cast<int>(argv.size()), argv.data()));
  EXPECT_EQ(cli.invocation(), line);

  CommandLine sub("granular-study run", "test");
  sub.option("set", "overrides", set);
  sub.positional("PRM", "file", rest, 0);
  const char* sub_argv[] = {"granular-study", "study.prm", "--set", "a = 1"};
  ASSERT_TRUE(sub.parse(4, sub_argv));
  EXPECT_EQ(sub.invocation(), "granular-study run study.prm --set 'a = 1'");
}

TEST(CommandLine, BadInputThrowsUsageError) {
  double x = 1;
  int n = 1;
  CommandLine cli("prog", "test");
  cli.option("x", "a number", x);
  cli.option("n", "an integer", n);
  const char* a1[] = {"prog", "--x", "nan"};
  EXPECT_THROW(cli.parse(3, a1), UsageError);
  const char* a2[] = {"prog", "--y", "1"};
  EXPECT_THROW(cli.parse(3, a2), UsageError);
  const char* a3[] = {"prog", "--n", "2.5"};
  EXPECT_THROW(cli.parse(3, a3), UsageError);
  const char* a4[] = {"prog", "--x"};
  EXPECT_THROW(cli.parse(2, a4), UsageError);
  const char* a5[] = {"prog", "stray"};
  EXPECT_THROW(cli.parse(2, a5), UsageError);
  // The message names the option once, with its dashes.
  CommandLine dashed("prog", "test");
  dashed.option("--x", "a number", x);
  const char* a6[] = {"prog", "--x", "abc"};
  try {
    dashed.parse(3, a6);
    ADD_FAILURE();
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()), "--x: 'abc' is not a number");
  }
}

TEST(CommandLine, HelpListsEveryOptionWithItsDefault) {
  double width = 7;
  CommandLine cli("prog", "summary");
  cli.option("width", "periodic width", width);
  const std::string u = cli.usage();
  EXPECT_NE(u.find("--width X"), std::string::npos);
  EXPECT_NE(u.find("(default: 7)"), std::string::npos);
  EXPECT_NE(u.find("--help"), std::string::npos);
}

TEST(CommandLine, Ranges) {
  EXPECT_EQ(parse_range("18:19:0.25", "alpha"), (std::vector<double>{18, 18.25, 18.5, 18.75, 19}));
  EXPECT_EQ(parse_range("20", "alpha"), (std::vector<double>{20}));
  EXPECT_THROW(parse_range("20:18:1", "alpha"), UsageError);
  EXPECT_THROW(parse_range("1:2", "alpha"), UsageError);
}

namespace {
// Parses "prog --NAME VALUE" with one option of type T declared; returns the
// value taken, or the one-line error.
template <class T>
T parsed(const std::string& value, T start = T{}) {
  CommandLine cli("prog", "test");
  cli.option("n", "the option", start);
  const char* argv[] = {"prog", "--n", value.c_str()};
  cli.parse(3, argv);
  return start;
}

template <class T>
std::string error_of(const std::string& value) {
  try {
    parsed<T>(value);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "accepted";
}

// Every refusal is one line that names the option and quotes the value.
template <class T>
void expect_refused(const std::string& value) {
  const std::string message = error_of<T>(value);
  EXPECT_EQ(message.rfind("--n: '" + value + "'", 0), 0u) << "value '" << value << "': " << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}
}  // namespace

// Integer options take their value exactly: a decimal integer, possibly in
// exponent form, whose exact value is an integer within the type's range.
TEST(CommandLine, IntegerOptionsTakeTheirValueExactly) {
  EXPECT_EQ(parsed<unsigned long>("4e5"), 400000ul);
  EXPECT_EQ(parsed<unsigned long>("1e3"), 1000ul);
  EXPECT_EQ(parsed<unsigned long>("1.5e1"), 15ul);
  EXPECT_EQ(parsed<unsigned long>("400000e-5"), 4ul);
  EXPECT_EQ(parsed<unsigned long>("+7"), 7ul);
  EXPECT_EQ(parsed<unsigned long>("0"), 0ul);
  // 2^64 - 1 and 2^53 + 1: neither survives a trip through a double.
  EXPECT_EQ(parsed<unsigned long>("18446744073709551615"), 18446744073709551615ul);
  EXPECT_EQ(parsed<unsigned long>("9007199254740993"), 9007199254740993ul);
  EXPECT_EQ(parsed<unsigned long>("1.8446744073709551615e19"), 18446744073709551615ul);
  EXPECT_EQ(parsed<int>("4e5"), 400000);
  EXPECT_EQ(parsed<int>("-1"), -1);
  EXPECT_EQ(parsed<int>("-3e2"), -300);
  EXPECT_EQ(parsed<int>("2147483647"), 2147483647);
  EXPECT_EQ(parsed<int>("-2147483648"), -2147483647 - 1);
}

TEST(CommandLine, IntegerOptionsRefuseWhatIsNotAnExactInteger) {
  for (const std::string bad : {"1.5", "", "abc", "1e400", "nan", "inf", "12abc", "1.25e1", "1e-400", "0x10",
                                " 5", "5 ", "1e", "e5", ".", "-", "1,2"}) {
    expect_refused<unsigned long>(bad);
    expect_refused<int>(bad);
  }
  for (const std::string out : {"18446744073709551616", "99999999999999999999", "1.9e19", "1e20",
                                "1e99999999999999999999"})
    expect_refused<unsigned long>(out);
  for (const std::string out : {"2147483648", "-2147483649", "3e9", "-1e10"}) expect_refused<int>(out);
  // Negative values are refused for unsigned options, not wrapped around.
  for (const std::string negative : {"-1", "-1e3", "-18446744073709551615"}) expect_refused<unsigned long>(negative);
  EXPECT_EQ(error_of<unsigned long>("1.5"), "--n: '1.5' is not an integer");
  EXPECT_EQ(error_of<unsigned long>("-1"), "--n: '-1' is negative (needs an integer >= 0)");
  EXPECT_EQ(error_of<unsigned long>("18446744073709551616"),
            "--n: '18446744073709551616' is out of range (0 to 18446744073709551615)");
  EXPECT_EQ(error_of<int>("3e9"), "--n: '3e9' is out of range (-2147483648 to 2147483647)");
}

TEST(CommandLine, NumberOptionsTakeFiniteDecimalsOnly) {
  EXPECT_EQ(parsed<double>("4e5"), 4e5);
  EXPECT_EQ(parsed<double>("-1"), -1.0);
  EXPECT_EQ(parsed<double>("1.5"), 1.5);
  for (const std::string bad : {"", "abc", "1e400", "-1e400", "nan", "inf", "12abc", " 5", "5 "})
    expect_refused<double>(bad);
  EXPECT_EQ(error_of<double>("1e400"), "--n: '1e400' is out of range of a double");
  EXPECT_EQ(error_of<double>("nan"), "--n: 'nan' is not finite");
}

TEST(CommandLine, ListOptionsRefuseEmptyItems) {
  EXPECT_EQ(parsed<std::vector<double>>("-60,0,60"), (std::vector<double>{-60, 0, 60}));
  EXPECT_EQ(parsed<std::vector<double>>("4e5"), (std::vector<double>{4e5}));
  for (const std::string bad : {"", ",", "1,,2", "1,2,", ",1", "1,abc", "1,nan", "1e400", "12abc"})
    expect_refused<std::vector<double>>(bad);
  EXPECT_EQ(error_of<std::vector<double>>("1,abc"), "--n: '1,abc': 'abc' is not a number");
}

TEST(CommandLine, TextOptionsAndFlags) {
  EXPECT_EQ(parsed<std::string>("-1"), "-1");
  EXPECT_EQ(parsed<std::string>(""), "");
  EXPECT_EQ(parsed<std::string>("1e3"), "1e3");
  // A value that is itself an option means the value was forgotten.
  std::string out = "x";
  unsigned long seed = 1;
  CommandLine cli("prog", "test");
  cli.option("out", "output", out);
  cli.option("seed", "seed", seed);
  const char* forgot[] = {"prog", "--out", "--seed", "3"};
  try {
    cli.parse(4, forgot);
    ADD_FAILURE() << "accepted --out --seed";
  } catch (const UsageError& e) {
    EXPECT_EQ(std::string(e.what()), "option '--out' needs a value (got option '--seed')");
  }
  bool verbose = false;
  CommandLine flags("prog", "test");
  flags.flag("verbose", "talk", verbose);
  const char* with_value[] = {"prog", "--verbose=1"};
  EXPECT_THROW(flags.parse(2, with_value), UsageError);
  const char* plain[] = {"prog", "--verbose"};
  ASSERT_TRUE(flags.parse(2, plain));
  EXPECT_TRUE(verbose);
}

TEST(CommandLine, RangesRefuseBadBoundsAndHugeCounts) {
  EXPECT_EQ(parse_range("4e0:5:1", "--alpha"), (std::vector<double>{4, 5}));
  for (const std::string bad : {"", "abc", "1e400", "nan", "12abc", "1:2:0", "1:2:-1", "1:2:nan", "1:2:3:4",
                                "1:2:0.5:", ":1:1", "1::1", "0:1:1e-12"}) {
    try {
      parse_range(bad, "--alpha");
      ADD_FAILURE() << "accepted range '" << bad << "'";
    } catch (const UsageError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("--alpha: '" + bad + "'", 0), 0u) << e.what();
    }
  }
}

TEST(RunMain, ExceptionsBecomeExitCodes) {
  EXPECT_EQ(run_main("p", [] { return 0; }), 0);
  EXPECT_EQ(run_main("p", []() -> int { throw UsageError("bad flag"); }), 2);
  EXPECT_EQ(run_main("p", []() -> int { throw std::runtime_error("io"); }), 1);
}
