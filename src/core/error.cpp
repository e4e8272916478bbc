#include "core/error.h"

namespace rs {

void fail_check(const char* expr, const char* file, int line, const std::string& msg) {
  throw std::logic_error(std::string(file) + ":" + std::to_string(line) + ": check failed: " + expr +
                         (msg.empty() ? "" : " (" + msg + ")"));
}

}  // namespace rs
