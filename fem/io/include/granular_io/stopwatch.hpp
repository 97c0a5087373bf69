// Wall seconds and CPU seconds of the calling thread since construction.
// The thread's CPU time is what a job cost without the machine's load: on a
// loaded machine wall time grows, the thread's CPU time does not (a study's
// cost model, the benchmarks).
#pragma once

#include <chrono>
#include <ctime>

namespace granular {

class Stopwatch {
public:
  double wall_s() const { return wall() - wall0_; }
  // Only meaningful on the thread that constructed the stopwatch.
  double cpu_s() const { return thread_cpu() - cpu0_; }

  static double thread_cpu() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
  }

private:
  static double wall() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  double cpu0_ = thread_cpu(), wall0_ = wall();
};

}  // namespace granular
