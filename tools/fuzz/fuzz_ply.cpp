// libFuzzer target: bytes as a .ply file through the whole load pipeline (fuzz_common.h).
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return gg::fuzz::run_pipeline(data, size, ".ply");
}
