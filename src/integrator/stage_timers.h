// Per-thread cycle counters for the stages of a render (rdtsc: a few ns per read). Built with
// RS_STAGE_TIMERS=0 (CMake -DRS_STAGE_TIMERS=OFF) every timer is a no-op, for the A/B that
// measures what the timers cost (bench/RESULTS.md).
#pragma once
#include <cstdint>
#include "core/timer.h"

#ifndef RS_STAGE_TIMERS
#define RS_STAGE_TIMERS 1
#endif

namespace rs {

/// Whether this build reads the cycle counter for --stats' time_breakdown_seconds.
constexpr bool stage_timers_enabled = RS_STAGE_TIMERS != 0;

enum class Stage { ray_generation, intersection, sorting, shading, shadow, accumulation, count };

/// Cycles that a cycles() read adds to the interval it ends (the shortest of a few back-to-back
/// reads, measured once per process). The timers subtract it from every interval, so that a
/// stage that lasts a few hundred cycles per ray is not charged for the timer's own reads.
uint64_t timer_read_cycles();

/// b - a less one timer read, at least 0.
inline uint64_t timed_cycles(uint64_t a, uint64_t b, uint64_t read) { return b - a > read ? b - a - read : 0; }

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

/// Adds the cycles between construction and destruction, times `weight`, to one stage (two
/// reads: for stages that run over a whole stream or packet). A caller that times only every
/// k-th call passes weight k to the timed ones and 0 (no reads) to the others.
class StageScope {
 public:
  StageScope(StageTimers& t, Stage s, uint64_t weight = 1)
      : t_(t), s_(s), weight_(stage_timers_enabled ? weight : 0), start_(weight_ ? cycles() : 0) {}
  ~StageScope() {
    if (weight_) t_.cycles[int(s_)] += timed_cycles(start_, cycles(), timer_read_cycles()) * weight_;
  }
  StageScope(const StageScope&) = delete;
  StageScope& operator=(const StageScope&) = delete;

 private:
  StageTimers& t_;
  Stage s_;
  uint64_t weight_;
  uint64_t start_;
};

/// A running clock that charges the time since the last switch to the current stage: one read
/// per switch, for code that switches stages per ray. On = false compiles it away, so a caller
/// can time only a sample of its work (single mode times every k-th path). The times reach
/// `t` when the clock ends, unless one interval lasted over max_interval_cycles: the thread was
/// then descheduled (a per-ray stage takes microseconds), and on a shared machine one such
/// interval in a sampled path would outweigh thousands of others.
template <bool On>
class StageClock {
 public:
  static constexpr uint64_t max_interval_cycles = uint64_t(1) << 18;  ///< about 100 us

  StageClock(StageTimers& t, Stage first)
      : t_(t), s_(first), read_(on ? timer_read_cycles() : 0), last_(on ? cycles() : 0) {}
  void enter(Stage s) {
    if constexpr (on) {
      const uint64_t now = cycles();
      add(now);
      last_ = now;
      s_ = s;
    }
  }
  ~StageClock() {
    if constexpr (on) {
      add(cycles());
      if (!descheduled_) t_ += own_;
    }
  }
  StageClock(const StageClock&) = delete;
  StageClock& operator=(const StageClock&) = delete;

 private:
  static constexpr bool on = On && stage_timers_enabled;
  void add(uint64_t now) {
    const uint64_t c = timed_cycles(last_, now, read_);
    descheduled_ |= c > max_interval_cycles;
    own_.cycles[int(s_)] += c;
  }
  StageTimers& t_;
  StageTimers own_;
  Stage s_;
  uint64_t read_, last_;
  bool descheduled_ = false;
};

}  // namespace rs
