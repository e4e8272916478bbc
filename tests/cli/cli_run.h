// Runs the built raystream binary (RS_BINARY_DIR/raystream) for the CLI tests: fork + exec
// with stdout / stderr captured in files, exit code as a shell reports it (128 + signal).
#pragma once
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
#include "scene/scene_test_util.h"

namespace rs::test {

inline std::string raystream_path() { return RS_BINARY_DIR "/raystream"; }

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline size_t line_count(const std::string& s) {
  size_t n = 0;
  for (char c : s) n += c == '\n';
  return n + (!s.empty() && s.back() != '\n');
}

/// A running raystream process.
class Child {
 public:
  /// Starts raystream with args in folder cwd (empty = current); env entries are "NAME=value".
  Child(const std::vector<std::string>& args, const std::string& cwd = "", const std::vector<std::string>& env = {}) {
    static int serial = 0;
    const std::string base = std::filesystem::temp_directory_path().string() + "/rs_cli_" +
                             std::to_string(::getpid()) + "_" + std::to_string(serial++);
    out_path_ = base + ".out";
    err_path_ = base + ".err";
    std::vector<std::string> argv = {raystream_path()};
    argv.insert(argv.end(), args.begin(), args.end());
    pid_ = ::fork();
    if (pid_ == 0) {
      if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) ::_exit(126);
      const int o = ::open(out_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      const int e = ::open(err_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      if (o < 0 || e < 0 || ::dup2(o, 1) < 0 || ::dup2(e, 2) < 0) ::_exit(126);
      for (const std::string& kv : env) ::putenv(const_cast<char*>(kv.c_str()));
      std::vector<char*> cargv;
      for (std::string& a : argv) cargv.push_back(a.data());
      cargv.push_back(nullptr);
      ::execv(cargv[0], cargv.data());
      ::_exit(127);
    }
  }
  ~Child() {
    if (pid_ > 0 && code_ == -2) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    std::remove(out_path_.c_str());
    std::remove(err_path_.c_str());
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  void signal(int sig) const { ::kill(pid_, sig); }
  /// Waits up to timeout seconds; returns the exit code (128 + signal if killed by one), or -1
  /// on timeout (the process is then killed).
  int wait(double timeout = 120.0) {
    if (code_ != -2) return code_;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
    int status = 0;
    while (::waitpid(pid_, &status, WNOHANG) == 0) {
      if (std::chrono::steady_clock::now() > end) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        return code_ = -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return reap(status);
  }
  bool running() {
    if (code_ != -2) return false;
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == 0) return true;
    reap(status);
    return false;
  }
  /// True if the process was ended by a signal's default action (no handler ran).
  bool killed() const { return killed_; }
  std::string out() const { return slurp(out_path_); }
  std::string err() const { return slurp(err_path_); }

 private:
  int reap(int status) {
    killed_ = WIFSIGNALED(status);
    code_ = WIFEXITED(status) ? WEXITSTATUS(status) : killed_ ? 128 + WTERMSIG(status) : -1;
    return code_;
  }
  bool killed_ = false;
  pid_t pid_ = -1;
  int code_ = -2;  // -2: not reaped yet
  std::string out_path_, err_path_;
};

struct RunResult {
  int code;
  std::string out, err;
};

/// Runs raystream to completion.
inline RunResult run_cli(const std::vector<std::string>& args, const std::string& cwd = "",
                         const std::vector<std::string>& env = {}) {
  Child c(args, cwd, env);
  const int code = c.wait();
  return {code, c.out(), c.err()};
}

inline std::string describe(const std::vector<std::string>& args, const RunResult& r) {
  std::string s = "raystream";
  for (const std::string& a : args) s += " " + a;
  return s + "\n  exit " + std::to_string(r.code) + "\n  stderr: " + r.err;
}

/// Expects exit code 2 and exactly one line on stderr containing every fragment.
inline void expect_usage_error(const std::vector<std::string>& args, const std::vector<std::string>& fragments = {},
                               const std::string& cwd = "") {
  const RunResult r = run_cli(args, cwd);
  EXPECT_EQ(r.code, 2) << describe(args, r);
  EXPECT_EQ(line_count(r.err), 1u) << describe(args, r);
  for (const std::string& f : fragments) EXPECT_NE(r.err.find(f), std::string::npos) << "want '" << f << "'\n" << describe(args, r);
}

/// Files in dir (names only, sorted).
inline std::vector<std::string> list_dir(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace rs::test
