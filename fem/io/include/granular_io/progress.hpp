// Progress of long work, one line at a time on stderr:
//   "label: 12/150 realizations, 5.50 /min, elapsed 0:02:11, ETA 0:25:05"
// at most every few seconds (and once at the end), silent when quiet (the
// programs' --quiet).  The formatting functions are separate so that they can
// be tested without a clock.
#pragma once

#include <condition_variable>
#include <functional>
#include <iosfwd>
#include <mutex>
#include <string>
#include <thread>

namespace granular {

// "h:mm:ss" (hours unbounded: "123:04:05"), rounded to the second; "?" for a
// negative or non-finite duration (an ETA that cannot be estimated yet).
std::string format_duration(double seconds);
// A rate in the first of /s, /min, /h that makes it at least 1: "2.50 /s",
// "5.50 /min", "330 /h" (3 significant digits, never an exponent).
std::string format_rate(double per_second);
// The progress line.  skipped: of the done items, those that needed no work
// (resumed from a previous run), left out of the rate and so of the ETA.
std::string format_progress(const std::string& label, long done, long total, long skipped, const std::string& unit,
                            double elapsed_seconds);

struct ProgressOptions {
  bool quiet = false;
  double interval_seconds = 5;    // least time between two lines
  std::ostream* out = nullptr;    // nullptr: std::cerr
  std::function<double()> clock;  // seconds, monotonic; empty: std::chrono::steady_clock
};

// Counts done items out of a total; the clock starts at construction.  Thread safe.
class ProgressReporter {
public:
  explicit ProgressReporter(std::string label, std::string unit = "", ProgressOptions options = {});
  // done items out of total so far, of which `skipped` needed no work.  Prints
  // when the interval has passed since the last line, and once when done
  // reaches total.
  void update(long done, long total, long skipped = 0);
  // A status without a count ("relax: 4000 steps, ..."), with the elapsed
  // time, throttled like update().
  void note(const std::string& status);
  // "label: status" at once, unthrottled.
  void say(const std::string& status);
  double elapsed() const;

private:
  std::string label_, unit_;
  ProgressOptions options_;
  double start_, last_;
  bool finished_ = false;
  mutable std::mutex mutex_;
  double now() const;
  void print(const std::string& line);
};

// For one long call that reports nothing (a dense eigen-solve): while alive, a
// thread prints "label: running, elapsed h:mm:ss" every interval; the
// destructor stops it and prints "label: done, elapsed h:mm:ss".
class ProgressHeartbeat {
public:
  ProgressHeartbeat(std::string label, ProgressOptions options = {});
  ~ProgressHeartbeat();
  ProgressHeartbeat(const ProgressHeartbeat&) = delete;
  ProgressHeartbeat& operator=(const ProgressHeartbeat&) = delete;

private:
  ProgressReporter clock_;
  std::mutex mutex_;
  std::condition_variable stop_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace granular
