// libFuzzer harness for the .rays / .hits / .occl readers: the same bytes go to all three
// (each checks its own magic, then the declared count against the file size).
#include <cstdlib>
#include "core/error.h"
#include "fuzz_files.h"
#include "scene/ray_file.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::atexit([] { rs::fuzz::remove_work_dir({"r.bin"}); });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rs::fuzz::work_dir() + "/r.bin";
  rs::fuzz::write_bytes(path, data, size);
  size_t n = 0;
  try {
    n += rs::read_rays(path).size();
  } catch (const rs::InputError&) {
  }
  try {
    n += rs::read_hits(path).size();
  } catch (const rs::InputError&) {
  }
  try {
    n += rs::read_occlusion(path).size();
  } catch (const rs::InputError&) {
  }
  // At most one magic matches, and a file holds at most size bytes of records.
  if (n > size) std::abort();
  return 0;
}
