// Wall-clock and low-overhead cycle timers.
#pragma once
#include <chrono>
#include <cstdint>
#include <ctime>
#include <x86intrin.h>

namespace rs {

/// Seconds since construction (steady clock).
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  void reset() { start_ = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

/// CPU seconds this process has run, all threads together (less than threads x wall time when
/// other processes share the cores).
inline double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

/// Time-stamp counter; cheap enough to read around every stage of every tile. Callers
/// scale summed cycles to wall time (the TSC rate is constant on the CPUs we target).
inline uint64_t cycles() { return __rdtsc(); }

}  // namespace rs
