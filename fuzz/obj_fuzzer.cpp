// libFuzzer harness for the OBJ + MTL loader: the input is an OBJ, optionally followed by the
// separator and the bytes of "m.mtl" (which seeds name with `mtllib m.mtl`).
#include <cstdlib>
#include "core/error.h"
#include "fuzz_files.h"
#include "scene/load_scene_file.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::atexit([] { rs::fuzz::remove_work_dir({"s.obj", "m.mtl"}); });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = rs::fuzz::write_input(data, size, "s.obj", "m.mtl");
  try {
    rs::Scene scene = rs::load_scene_file(path);
    (void)scene.bounds();
  } catch (const rs::InputError&) {
  }
  return 0;
}
