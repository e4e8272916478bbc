// Error types: bad user input (exit code 2) versus internal invariant failures.
#pragma once
#include <stdexcept>
#include <string>

namespace rs {

/// Bad input from the user (scene file, ray file, CLI value). The CLI prints what() on one
/// line and exits with code 2. Messages name the file and the problem.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void fail_check(const char* expr, const char* file, int line, const std::string& msg);

}  // namespace rs

/// Internal invariant; always checked (cheap checks only), throws std::logic_error.
#define RS_CHECK(cond, msg)                                                   \
  do {                                                                        \
    if (!(cond)) ::rs::fail_check(#cond, __FILE__, __LINE__, (msg));          \
  } while (0)
