#include "integrator/stage_timers.h"
#include <algorithm>

namespace rs {

uint64_t timer_read_cycles() {
  static const uint64_t read = [] {
    uint64_t best = ~uint64_t(0);
    for (int i = 0; i < 64; ++i) {
      const uint64_t a = cycles(), b = cycles();
      best = std::min(best, b - a);
    }
    return best;
  }();
  return read;
}

}  // namespace rs
