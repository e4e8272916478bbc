#include "cli/progress.h"
#include <unistd.h>
#include <algorithm>
#include <cstdio>

namespace rs::cli {

Progress::Progress(bool enabled) : enabled_(enabled), tty_(isatty(STDERR_FILENO) != 0) {}

void Progress::update(double fraction, uint64_t rays) {
  if (!enabled_ || !tty_) return;
  const double t = clock_.seconds();
  if (t < 1.0 || (t - last_draw_ < 0.1 && fraction < 1.0)) return;
  last_draw_ = t;
  fraction = std::clamp(fraction, 0.0, 1.0);
  const int width = 30, filled = int(fraction * width);
  char bar[width + 1];
  for (int i = 0; i < width; ++i) bar[i] = i < filled ? '#' : '-';
  bar[width] = 0;
  const double eta = fraction > 0 ? t * (1.0 - fraction) / fraction : 0.0;
  std::fprintf(stderr, "\r[%s] %5.1f%%  %7.2f Mray/s  ETA %5.1f s ", bar, fraction * 100.0, double(rays) / t * 1e-6, eta);
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::finish() {
  if (drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace rs::cli
