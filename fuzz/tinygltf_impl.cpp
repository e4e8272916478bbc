// tinygltf's implementation with the fuzzer's instrumentation (stb's is in stb_impl.cpp).
#define TINYGLTF_IMPLEMENTATION
#include <tiny_gltf.h>
