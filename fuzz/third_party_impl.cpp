// The header-only libraries' implementations, compiled here with the fuzzer's instrumentation
// (the Debian shared libraries are not instrumented, so libFuzzer could not see inside them).
#define TINYGLTF_IMPLEMENTATION
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define TINYOBJLOADER_IMPLEMENTATION
#include <stb_image.h>
#include <stb_image_write.h>
#include <tiny_gltf.h>
#include <tiny_obj_loader.h>
