// tinyobjloader's implementation with the fuzzer's instrumentation.
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>
