// libFuzzer target: bytes as a glTF 2 file through the whole load pipeline
// (fuzz_common.h), in this process (not contained: crashes inside assimp are what this
// target looks for; import_mesh runs the same code in a child, io/contained.h). Inputs
// that start with the GLB magic "glTF" are read as .glb, all others as .gltf (JSON,
// whose buffers can only be data URIs: import_mesh_bytes refuses external files).
#include <cstring>

#include "fuzz_common.h"

// assimp 5.2 leaks on some of its error paths (96 bytes from an operator new[] inside
// libassimp on a malformed GLB: found by this target at once). Those leaks are not ours
// to fix and would stop every run; leaks with our code alone on the stack still count
// (and the other four targets cover the same pipeline after the importer).
extern "C" const char* __lsan_default_suppressions() { return "leak:libassimp.so\n"; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  return gg::fuzz::run_pipeline(data, size, glb ? ".glb" : ".gltf");
}
