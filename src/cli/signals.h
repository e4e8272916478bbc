// SIGINT / SIGTERM during a render: the first asks the render to stop after the samples in
// flight (so the image can still be written), the second ends the process at once.
#pragma once
#include <atomic>

namespace rs::cli {

/// Exit code of a render stopped by SIGINT or SIGTERM (128 + SIGINT, as shells report Ctrl-C).
constexpr int interrupted_exit_code = 130;

/// Installs the handlers for its lifetime and restores the previous ones afterwards.
/// One guard at a time. While it lives, the first SIGINT/SIGTERM sets flag() and prints a note;
/// a second calls _exit(interrupted_exit_code) (outputs are written atomically, so no
/// half-written image is left in place).
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  /// Set once the first signal arrived; pass it to render() as the cancel flag.
  const std::atomic<bool>& flag() const;
  bool interrupted() const { return flag().load(); }
};

}  // namespace rs::cli
