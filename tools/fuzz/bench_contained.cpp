// Overhead of containment (io/contained.h) on one mesh file: the median over REPEATS of
//   in-process   import_mesh_bytes(bytes, ext)            (the file already in memory)
//   contained    run_contained(name, import_mesh_bytes)    (fork + memfd + copy back)
//   import_mesh  import_mesh(path)                         (what the program does: reads
//                the file, contained for glTF/GLB only)
// and the ratio contained / in-process. Not a test (no timing in tests); built and run
// by tools/fuzz/bench_contained.sh.
//
//   bench_contained FILE [REPEATS=7]      all three, repeated in this process
//   bench_contained FILE once MODE         one import (MODE: direct, contained, file) in a
//                                          fresh process, printing its milliseconds
// Repeats in one process favour the in-process import: glibc keeps the freed heap and the
// next import writes into pages already faulted in, while a child writes into the
// parent's pages copy-on-write. The program imports once per run, so the script also
// times each mode once per fresh process ("cold"), which is what a user sees.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/contained.h"
#include "io/import.h"

namespace {

double median_ms(int repeats, const std::function<std::size_t()>& run, std::size_t& faces) {
  std::vector<double> ms;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    faces = run();
    const auto t1 = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_contained FILE [REPEATS]\n");
    return 2;
  }
  const std::string path = argv[1];
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  const std::string ext = path.substr(path.rfind('.'));
  if (argc > 3 && std::string(argv[2]) == "once") {
    const std::string mode = argv[3];
    std::size_t faces = 0;
    const double ms = median_ms(1, [&] {
      if (mode == "direct") return gg::import_mesh_bytes(bytes, ext).soup.triangles.size();
      if (mode == "contained")
        return gg::run_contained(path, [&] { return gg::import_mesh_bytes(bytes, ext); }).soup.triangles.size();
      return gg::import_mesh(path).soup.triangles.size();
    }, faces);
    std::printf("%.1f\n", ms);
    return faces > 0 ? 0 : 1;
  }
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 7;
  try {
    std::size_t f1 = 0, f2 = 0, f3 = 0;
    const double direct = median_ms(repeats, [&] { return gg::import_mesh_bytes(bytes, ext).soup.triangles.size(); }, f1);
    const double contained = median_ms(repeats, [&] {
      return gg::run_contained(path, [&] { return gg::import_mesh_bytes(bytes, ext); }).soup.triangles.size();
    }, f2);
    const double file = median_ms(repeats, [&] { return gg::import_mesh(path).soup.triangles.size(); }, f3);
    std::printf("%s: %zu bytes, %zu faces, median of %d\n", path.c_str(), bytes.size(), f1, repeats);
    std::printf("  in-process  %9.1f ms\n  contained   %9.1f ms  (ratio %.2f, +%.1f ms)\n  import_mesh %9.1f ms\n",
                direct, contained, contained / direct, contained - direct, file);
    if (f1 != f2 || f1 != f3) std::printf("  MISMATCH: %zu %zu %zu faces\n", f1, f2, f3);
  } catch (const gg::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
