// Shared by the harnesses: the loaders read paths, so each input is written to files in a
// private temporary folder first. An input may carry a second file after a separator line
// (a glTF's external .bin, an OBJ's .mtl), so the fuzzer can reach the code that reads it.
#pragma once
#include <unistd.h>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

namespace rs::fuzz {

/// Separates the main file from the side file in an input (and in the seed corpus).
inline constexpr std::string_view side_separator = "\n@@SIDE@@\n";

/// The harness's temporary folder, created once per process and removed at exit. Never
/// destroyed, so the atexit cleanup can still use it.
inline const std::string& work_dir() {
  static const std::string* dir = new std::string([] {
    const char* base = std::getenv("TMPDIR");
    std::string templ = std::string(base && *base ? base : "/tmp") + "/rs-fuzz-XXXXXX";
    if (!::mkdtemp(templ.data())) {
      std::perror("mkdtemp");
      std::abort();
    }
    return templ;
  }());
  return *dir;
}

inline void write_bytes(const std::string& path, const uint8_t* data, size_t size) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    std::perror(path.c_str());
    std::abort();
  }
  if (size) std::fwrite(data, 1, size, f);
  std::fclose(f);
}

/// Writes the input's main part to dir/main_name and, if present, its side part to
/// dir/side_name (else removes a stale side file). Returns the main path.
inline std::string write_input(const uint8_t* data, size_t size, const std::string& main_name,
                               const std::string& side_name) {
  const std::string dir = work_dir();
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  const size_t sep = in.find(side_separator);
  const size_t main_size = sep == std::string_view::npos ? size : sep;
  write_bytes(dir + "/" + main_name, data, main_size);
  const std::string side = dir + "/" + side_name;
  if (sep != std::string_view::npos) {
    const size_t off = sep + side_separator.size();
    write_bytes(side, data + off, size - off);
  } else {
    ::unlink(side.c_str());
  }
  return dir + "/" + main_name;
}

/// Removes the folder and the files the harness writes into it.
inline void remove_work_dir(std::initializer_list<const char*> names) {
  for (const char* n : names) ::unlink((work_dir() + "/" + n).c_str());
  ::rmdir(work_dir().c_str());
}

}  // namespace rs::fuzz
