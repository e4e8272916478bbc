#include "image/atomic_file.h"
#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include "core/error.h"

namespace rs {

void write_atomically(const std::string& path, const std::function<void(const std::string& tmp)>& write) {
  namespace fs = std::filesystem;
  fs::path p(path);
  // Keep the real extension last: some writers pick the format from it.
  std::string name = ".";
  name += p.stem().string();
  name += ".tmp";
  name += std::to_string(getpid());
  name += p.extension().string();
  const std::string tmp = (p.parent_path() / name).string();
  try {
    write(tmp);
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) throw InputError(path + ": cannot write: " + ec.message());
  } catch (const InputError&) {
    std::remove(tmp.c_str());
    throw;
  } catch (const std::exception& e) {
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot write: " + e.what());
  }
}

}  // namespace rs
