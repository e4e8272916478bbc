// Per-thread cycle counters for the stages of a render (rdtsc: a few ns per read).
#pragma once
#include <cstdint>
#include "core/timer.h"

namespace rs {

enum class Stage { ray_generation, intersection, sorting, shading, shadow, accumulation, count };

struct StageTimers {
  uint64_t cycles[int(Stage::count)] = {};
  StageTimers& operator+=(const StageTimers& o) {
    for (int i = 0; i < int(Stage::count); ++i) cycles[i] += o.cycles[i];
    return *this;
  }
  uint64_t total() const {
    uint64_t t = 0;
    for (uint64_t c : cycles) t += c;
    return t;
  }
};

/// Adds the cycles between construction and destruction to one stage.
class StageScope {
 public:
  StageScope(StageTimers& t, Stage s) : t_(t), s_(s), start_(cycles()) {}
  ~StageScope() { t_.cycles[int(s_)] += cycles() - start_; }
  StageScope(const StageScope&) = delete;
  StageScope& operator=(const StageScope&) = delete;

 private:
  StageTimers& t_;
  Stage s_;
  uint64_t start_;
};

}  // namespace rs
