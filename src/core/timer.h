// Wall-clock and low-overhead cycle timers.
#pragma once
#include <chrono>
#include <cstdint>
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

/// Time-stamp counter; cheap enough to read around every stage of every tile. Callers
/// scale summed cycles to wall time (the TSC rate is constant on the CPUs we target).
inline uint64_t cycles() { return __rdtsc(); }

}  // namespace rs
