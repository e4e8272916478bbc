// libFuzzer harness for the glTF loader: .gltf text and .glb binary (picked by the "glTF"
// magic, which the loader sniffs too), with an optional external buffer "b.bin".
// Every input must either load and finalize or throw InputError; anything else is a bug.
#include <cstdlib>
#include <cstring>
#include "core/error.h"
#include "fuzz_files.h"
#include "scene/load_scene_file.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::atexit([] { rs::fuzz::remove_work_dir({"s.gltf", "s.glb", "b.bin"}); });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const std::string path = rs::fuzz::write_input(data, size, glb ? "s.glb" : "s.gltf", "b.bin");
  try {
    rs::Scene scene = rs::load_scene_file(path);
    (void)scene.bounds();
  } catch (const rs::InputError&) {
  }
  return 0;
}
