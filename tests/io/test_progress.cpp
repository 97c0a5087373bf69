// Progress lines: h:mm:ss durations, rates in a unit that keeps them >= 1, the
// ETA from the rate of the items that needed work, and the throttle (with a
// hand-driven clock: no real time involved).
#include "granular_io/progress.hpp"

#include <gtest/gtest.h>

#include <sstream>

using namespace granular;

TEST(Progress, DurationsAreHoursMinutesSeconds) {
  EXPECT_EQ(format_duration(0), "0:00:00");
  EXPECT_EQ(format_duration(59.4), "0:00:59");
  EXPECT_EQ(format_duration(59.6), "0:01:00");
  EXPECT_EQ(format_duration(3600 + 2 * 60 + 3), "1:02:03");
  EXPECT_EQ(format_duration(1e4), "2:46:40");            // never "1e+04 s"
  EXPECT_EQ(format_duration(123 * 3600.0 + 4 * 60 + 5), "123:04:05");
  EXPECT_EQ(format_duration(-1), "?");
  EXPECT_EQ(format_duration(1.0 / 0.0), "?");
}

TEST(Progress, RatesUseTheFirstUnitThatMakesThemAtLeastOne) {
  EXPECT_EQ(format_rate(2.5), "2.50 /s");
  EXPECT_EQ(format_rate(1234.4), "1234 /s");             // no exponent
  EXPECT_EQ(format_rate(5.5 / 60), "5.50 /min");
  EXPECT_EQ(format_rate(330.0 / 3600), "5.50 /min");     // 330 per hour
  EXPECT_EQ(format_rate(30.0 / 3600), "30.0 /h");
  EXPECT_EQ(format_rate(12.34 / 3600), "12.3 /h");
  EXPECT_EQ(format_rate(0.5 / 3600), "0.50 /h");
}

// 12 of 150 done in 131 s, 2 of them resumed: 10 worked at 10/131 per s, 138 left:
// ETA 138 * 13.1 = 1807.8 s = 0:30:08.
TEST(Progress, LineHasCountRateElapsedAndEta) {
  EXPECT_EQ(format_progress("ensemble", 12, 150, 2, "realizations", 131),
            "ensemble: 12/150 realizations, 4.58 /min, elapsed 0:02:11, ETA 0:30:08");
  // Nothing worked on yet: no rate, the ETA is unknown; when all is done, no ETA.
  EXPECT_EQ(format_progress("scan", 3, 10, 3, "", 1), "scan: 3/10, elapsed 0:00:01, ETA ?");
  EXPECT_EQ(format_progress("scan", 10, 10, 0, "", 20), "scan: 10/10, 30.0 /min, elapsed 0:00:20");
}

TEST(Progress, ReporterPrintsAtMostEveryIntervalAndAtTheEnd) {
  double t = 100;
  std::ostringstream out;
  ProgressOptions o;
  o.out = &out;
  o.interval_seconds = 5;
  o.clock = [&] { return t; };
  ProgressReporter p("job", "items", o);
  t = 101, p.update(1, 4);  // within the interval: silent
  t = 106, p.update(2, 4);  // 6 s since the start: printed
  t = 108, p.update(3, 4);  // 2 s since the last line: silent
  t = 109, p.update(4, 4);  // the end: always printed
  t = 120, p.update(4, 4);  // once only
  EXPECT_EQ(out.str(), "job: 2/4 items, 20.0 /min, elapsed 0:00:06, ETA 0:00:06\n"
                       "job: 4/4 items, 26.7 /min, elapsed 0:00:09\n");
  std::ostringstream none;
  o.out = &none;
  o.quiet = true;
  ProgressReporter q("job", "", o);
  q.update(1, 1);
  q.say("done");
  EXPECT_EQ(none.str(), "");
}

// The heartbeat's lines, with a frozen clock: any number of "running" lines, then "done".
TEST(Progress, HeartbeatEndsWithItsDoneLine) {
  std::ostringstream out;
  ProgressOptions o;
  o.out = &out;
  o.interval_seconds = 1e-4;
  o.clock = [] { return 7.0; };
  { ProgressHeartbeat beat("solve", o); }
  std::istringstream lines(out.str());
  std::string line, last;
  while (std::getline(lines, line)) {
    if (!last.empty()) {
      EXPECT_EQ(last, "solve: running, elapsed 0:00:00");
    }
    last = line;
  }
  EXPECT_EQ(last, "solve: done, elapsed 0:00:00");
}
