// The C++ side of the Python-overhead benchmark (tools/bench/python_overhead.py runs it and
// the same work through the module, and prints the ratio; docs/python.md has the figures).
//
//   bench_python_overhead MESH STARTS.bin TIME REPS THREADS
//
// Times, as the module's functions do them (minimum over REPS runs, seconds):
//   curvature      compute_curvature(mesh) (gyrogauss.curvature's library call);
//   simulate_many  the field model, the walk surface and simulate_many of the starts in
//                  STARTS.bin (k x 6 float64, position then velocity, row-major) for TIME,
//                  the start index (MeshLocator) built once beforehand, as the Python Mesh
//                  keeps it between calls.
// Times are CPU time of the calling thread (CLOCK_THREAD_CPUTIME_ID), meaningful for
// THREADS = 1. Prints one JSON object. Not a Google Benchmark: the Python side must repeat exactly the
// same calls, so both are plain loops with the same REPS.
#include <algorithm>
#include <ctime>
#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "geometry/curvature.h"
#include "geometry/field_model.h"
#include "mesh/load.h"
#include "reconstruction/surface_fields.h"
#if __has_include("dynamics/simulate_many.h")
#include "dynamics/simulate_many.h"
#define GG_BENCH_MANY 1
#endif

namespace {
// CPU time of the calling thread: on a machine shared with other jobs it does not count
// the time spent waiting for a core (the walks run in this thread with THREADS = 1).
double now() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: %s MESH STARTS.bin TIME REPS THREADS\n", argv[0]);
    return 2;
  }
  using namespace gg;
  const LoadedMesh m = load_mesh(argv[1]);
  [[maybe_unused]] const double time = std::atof(argv[3]);
  const int reps = std::atoi(argv[4]), threads = std::atoi(argv[5]);
  std::ifstream in(argv[2], std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "%s: cannot open\n", argv[2]);
    return 1;
  }
  in.seekg(0, std::ios::end);
  const std::size_t bytes = std::size_t(in.tellg());
  in.seekg(0);
  std::vector<double> starts(bytes / sizeof(double));
  in.read(reinterpret_cast<char*>(starts.data()), std::streamsize(starts.size() * sizeof(double)));
  const std::size_t k = starts.size() / 6;
  std::vector<Vec3> P(k), V(k);
  for (std::size_t i = 0; i < k; ++i) {
    P[i] = {starts[6 * i], starts[6 * i + 1], starts[6 * i + 2]};
    V[i] = {starts[6 * i + 3], starts[6 * i + 4], starts[6 * i + 5]};
  }

  double best_curv = std::numeric_limits<double>::infinity();
  double checksum = 0;
  for (int r = 0; r < reps; ++r) {
    const double t0 = now();
    const Curvature c = compute_curvature(m.mesh);
    best_curv = std::min(best_curv, now() - t0);
    checksum += c.curvature_density[0];
  }
  double best_many = std::numeric_limits<double>::quiet_NaN();
  unsigned long long crossings = 0;
#ifdef GG_BENCH_MANY
  best_many = std::numeric_limits<double>::infinity();
  const MeshLocator locator = MeshLocator::build(m.mesh);
  double min_edge = 1e300;
  for (int r = 0; r < reps; ++r) {
    const double t0 = now();
    const FieldModel field = build_field_model(m.mesh, FieldModelKind::face, {});
    const WalkSurface surface = WalkSurface::build(m.mesh, field, DiskParameters{1.0, 1.0, 1.0}, Vec3{});
    // The limits the module sets (as gyrogauss simulate): the crossing cap from the fastest
    // start and the shortest edge, the bounding box.
    double speed2 = 0;
    for (const Vec3& v : V) speed2 = std::max(speed2, norm2(v));
    min_edge = 1e300;
    for (const Triangle& t : m.mesh.triangles())
      for (int i = 0; i < 3; ++i)
        min_edge = std::min(min_edge, norm(m.mesh.position(t[(i + 1) % 3]) - m.mesh.position(t[i])));
    WalkLimits limits;
    limits.max_time = time;
    limits.crossing_cap_base = 1e7;
    limits.crossing_cap_per_time = 1e4 * std::sqrt(speed2) / min_edge;
    ManyOptions many;
    many.threads = threads;
    const std::vector<DiskResult> out = simulate_many(surface, locator, P, V, limits, WalkOptions{}, many);
    best_many = std::min(best_many, now() - t0);
    crossings = 0;
    for (const DiskResult& d : out) crossings += d.crossings;
  }
#endif
  std::printf("{\"faces\": %u, \"disks\": %zu, \"reps\": %d, \"threads\": %d, \"curvature_s\": %.6f, "
              "\"simulate_many_s\": %.6f, \"crossings\": %llu, \"checksum\": %.17g}\n",
              m.mesh.num_faces(), k, reps, threads, best_curv, best_many, crossings, checksum);
  return 0;
}
