// tinygltf's implementation, compiled with the fuzz build's instrumentation (see CMakeLists.txt).
#pragma clang diagnostic ignored "-Weverything"
#define TINYGLTF_IMPLEMENTATION
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <tiny_gltf.h>
