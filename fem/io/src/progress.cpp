#include "granular_io/progress.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

namespace granular {

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long long s = std::llround(seconds);
  char text[48];
  std::snprintf(text, sizeof text, "%lld:%02lld:%02lld", s / 3600, s / 60 % 60, s % 60);
  return text;
}

std::string format_rate(double per_second) {
  if (!std::isfinite(per_second) || per_second < 0) return "?";
  double value = per_second;
  const char* unit = "/s";
  if (value < 1) value *= 60, unit = "/min";
  if (value < 1) value *= 60, unit = "/h";
  // Three significant digits without an exponent; values below 1 /h keep two decimals.
  const int decimals = value >= 100 ? 0 : value >= 10 ? 1 : 2;
  char text[64];
  std::snprintf(text, sizeof text, "%.*f %s", decimals, value, unit);
  return text;
}

std::string format_progress(const std::string& label, long done, long total, long skipped, const std::string& unit,
                            double elapsed_seconds) {
  std::string line = label + ": " + std::to_string(done) + "/" + std::to_string(total);
  if (!unit.empty()) line += " " + unit;
  const long worked = done - skipped;
  const double rate = worked > 0 && elapsed_seconds > 0 ? worked / elapsed_seconds : NAN;
  if (std::isfinite(rate)) line += ", " + format_rate(rate);
  line += ", elapsed " + format_duration(elapsed_seconds);
  if (done < total) line += ", ETA " + format_duration(std::isfinite(rate) ? (total - done) / rate : NAN);
  return line;
}

ProgressReporter::ProgressReporter(std::string label, std::string unit, ProgressOptions options)
    : label_(std::move(label)), unit_(std::move(unit)), options_(std::move(options)) {
  start_ = last_ = now();
}

double ProgressReporter::now() const {
  if (options_.clock) return options_.clock();
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double ProgressReporter::elapsed() const { return now() - start_; }

void ProgressReporter::print(const std::string& line) {
  std::ostream& out = options_.out ? *options_.out : std::cerr;
  out << line << std::endl;
}

void ProgressReporter::update(long done, long total, long skipped) {
  if (options_.quiet) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  const double t = now();
  const bool last = done >= total;
  if (!last && t - last_ < options_.interval_seconds) return;
  finished_ = last;
  last_ = t;
  print(format_progress(label_, done, total, skipped, unit_, t - start_));
}

void ProgressReporter::note(const std::string& status) {
  if (options_.quiet) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const double t = now();
  if (t - last_ < options_.interval_seconds) return;
  last_ = t;
  print(label_ + ": " + status + ", elapsed " + format_duration(t - start_));
}

void ProgressReporter::say(const std::string& status) {
  if (options_.quiet) return;
  std::lock_guard<std::mutex> lock(mutex_);
  last_ = now();
  print(label_ + ": " + status);
}

ProgressHeartbeat::ProgressHeartbeat(std::string label, ProgressOptions options)
    : clock_(std::move(label), "", options) {
  if (options.quiet) return;
  thread_ = std::thread([this, interval = options.interval_seconds] {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_.wait_for(lock, std::chrono::duration<double>(interval), [this] { return stopping_; }))
      clock_.say("running, elapsed " + format_duration(clock_.elapsed()));
  });
}

ProgressHeartbeat::~ProgressHeartbeat() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  stop_.notify_all();
  thread_.join();
  clock_.say("done, elapsed " + format_duration(clock_.elapsed()));
}

}  // namespace granular
