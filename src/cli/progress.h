// Progress bar on stderr: percent, rays/s, ETA; only on a terminal and after one second.
#pragma once
#include <cstdint>
#include "core/timer.h"

namespace rs::cli {

class Progress {
 public:
  /// enabled = false (--quiet) prints nothing at all.
  explicit Progress(bool enabled);
  void update(double fraction, uint64_t rays);
  /// Ends the bar line (if one was drawn).
  void finish();

 private:
  bool enabled_, tty_, drawn_ = false;
  Stopwatch clock_;
  double last_draw_ = 0.0;
};

}  // namespace rs::cli
