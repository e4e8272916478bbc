#include "cli/memory_limits.h"
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include "core/error.h"

namespace rs::cli {

namespace {

/// The cgroup v2 limit a container imposes; SIZE_MAX if absent or "max".
size_t cgroup_headroom() {
  std::ifstream max_file("/sys/fs/cgroup/memory.max"), cur_file("/sys/fs/cgroup/memory.current");
  std::string max_s;
  size_t cur = 0;
  if (!(max_file >> max_s) || max_s == "max" || !(cur_file >> cur)) return SIZE_MAX;
  try {
    const size_t max = std::stoull(max_s);
    return max > cur ? max - cur : 0;
  } catch (const std::exception&) {
    return SIZE_MAX;
  }
}

size_t mem_available() {
  std::ifstream in("/proc/meminfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("MemAvailable:", 0) != 0) continue;
    std::istringstream ss(line.substr(13));
    size_t kib = 0;
    if (ss >> kib) return kib * 1024;
  }
  return SIZE_MAX;
}

std::string gib(size_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f GiB", double(bytes) / double(size_t(1) << 30));
  return buf;
}

/// RS_MAX_MEMORY (bytes, or with a K/M/G suffix): a cap the user sets for a shared machine.
size_t env_cap() {
  const char* v = std::getenv("RS_MAX_MEMORY");
  if (!v || !*v) return SIZE_MAX;
  char* end = nullptr;
  const double x = std::strtod(v, &end);
  const std::string unit = end ? end : "";
  const double mult = unit == "" ? 1.0 : unit == "K" ? 1024.0 : unit == "M" ? 1048576.0 : unit == "G" ? 1073741824.0 : -1;
  if (!(x >= 0) || mult < 0) throw InputError(std::string("RS_MAX_MEMORY '") + v + "': expected bytes, e.g. 512M or 8G");
  return x * mult >= double(SIZE_MAX) ? SIZE_MAX : size_t(x * mult);
}

}  // namespace

size_t available_memory() { return std::min({mem_available(), cgroup_headroom(), env_cap()}); }

void require_memory(size_t need, const std::string& what) {
  const size_t avail = available_memory();
  if (need > avail)
    throw InputError(what + " needs " + gib(need) + " but only " + gib(avail) + " of memory is available");
}

}  // namespace rs::cli
