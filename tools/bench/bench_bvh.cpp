// The triangle BVH (geometry/triangle_bvh.h), one core: build time on a level-8
// icosphere (1,310,720 faces) with its memory per face, and exact closest-point queries
// per second on it for 1e5 random points near the surface (|p| within 1e-3 of 1, a
// fifth of an edge) and off it (|p| in [0.9, 1.1]). Beside them the brute force it
// replaces, a scan of every face with the same point-triangle function (the same
// answer, checked): on the big mesh for 200 of the points, and on a small mesh (level 4,
// 5120 faces) against the BVH on the same points, with locate.h's scan
// (closest_point_on_mesh over FaceFrames) too. Ratios are reported as counters. Rates
// are per CPU second (std::clock for the timed comparisons).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <vector>

#include "dynamics/locate.h"
#include "geometry/face_frames.h"
#include "geometry/triangle_bvh.h"
#include "mesh/halfedge_mesh.h"
#include "surfaces/surface.h"

namespace {

using namespace gg;

const TriangleSoup& big_soup() {
  static const TriangleSoup s = unit_icosphere(8);
  return s;
}
const TriangleBvh& big_bvh() {
  static const TriangleBvh b = TriangleBvh::build(big_soup());
  return b;
}

// n points at radius 1 + U(-spread, spread) in uniformly random directions (fixed seed).
std::vector<Vec3> points(int n, double spread, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(-spread, spread);
  std::vector<Vec3> out;
  out.reserve(n);
  while (int(out.size()) < n) {
    const Vec3 d{g(rng), g(rng), g(rng)};
    if (norm(d) > 1e-6) out.push_back((1 + u(rng)) * normalized(d));
  }
  return out;
}

struct Brute {
  Index face = kInvalidIndex;
  double distance2 = 1e300;
};
Brute brute_force(const TriangleSoup& s, const Vec3& p) {
  Brute best;
  for (Index f = 0; f < s.triangles.size(); ++f) {
    const Triangle& t = s.triangles[f];
    const double d2 =
        closest_point_on_triangle(p, s.positions[t[0]], s.positions[t[1]], s.positions[t[2]]).distance2;
    if (d2 < best.distance2) best = {f, d2};
  }
  return best;
}

double seconds_since(std::clock_t t0) { return double(std::clock() - t0) / CLOCKS_PER_SEC; }

// BVH queries per CPU second over pts (one untimed pass first, as the benchmark loops are).
double bvh_rate(const TriangleBvh& bvh, const std::vector<Vec3>& pts) {
  double sum = 0;
  for (const Vec3& p : pts) sum += bvh.closest_point(p).distance;
  const std::clock_t t0 = std::clock();
  for (const Vec3& p : pts) sum += bvh.closest_point(p).distance;
  const double secs = seconds_since(t0);
  benchmark::DoNotOptimize(sum);
  return double(pts.size()) / secs;
}

// Brute force over pts, checked against the BVH; queries per CPU second.
double brute_rate(const TriangleSoup& s, const TriangleBvh& bvh, const std::vector<Vec3>& pts) {
  std::vector<Brute> out(pts.size());
  const std::clock_t t0 = std::clock();
  for (std::size_t i = 0; i < pts.size(); ++i) out[i] = brute_force(s, pts[i]);
  const double secs = seconds_since(t0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const TriangleBvh::Hit h = bvh.closest_point(pts[i]);
    if (h.face != out[i].face || h.distance != std::sqrt(out[i].distance2)) {
      std::fprintf(stderr, "bench_bvh: BVH and brute force disagree at point %zu\n", i);
      std::abort();
    }
  }
  return double(pts.size()) / secs;
}

void BM_BvhBuildLevel8(benchmark::State& state) {
  const TriangleSoup& s = big_soup();
  std::size_t bytes = 0, nodes = 0;
  int depth = 0;
  for (auto _ : state) {
    const TriangleBvh bvh = TriangleBvh::build(s);
    bytes = bvh.memory_bytes();
    nodes = bvh.num_nodes();
    depth = bvh.depth();
    benchmark::DoNotOptimize(bytes);
  }
  const double F = double(s.triangles.size());
  state.counters["faces"] = F;
  state.counters["nodes"] = double(nodes);
  state.counters["depth"] = depth;
  state.counters["bytes_per_face"] = double(bytes) / F;
  state.counters["faces_per_second"] = benchmark::Counter(F * double(state.iterations()), benchmark::Counter::kIsRate);
}

void run_queries(benchmark::State& state, double spread, std::uint64_t seed) {
  const TriangleBvh& bvh = big_bvh();
  const std::vector<Vec3> pts = points(100000, spread, seed);
  double sum = 0;
  for (auto _ : state) {
    for (const Vec3& p : pts) sum += bvh.closest_point(p).distance;
    benchmark::DoNotOptimize(sum);
  }
  state.counters["queries_per_second"] =
      benchmark::Counter(double(pts.size()) * double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_BvhQueryNearSurfaceLevel8(benchmark::State& s) { run_queries(s, 1e-3, 1); }
void BM_BvhQueryOffSurfaceLevel8(benchmark::State& s) { run_queries(s, 0.1, 2); }

// The scan on the big mesh: 200 of the near points (1.31M faces each).
void BM_BruteForceLevel8(benchmark::State& state) {
  const std::vector<Vec3> all = points(100000, 1e-3, 1);
  const std::vector<Vec3> few(all.begin(), all.begin() + 200);
  double brute = 0;
  for (auto _ : state) brute = brute_rate(big_soup(), big_bvh(), few);
  const double bvh = bvh_rate(big_bvh(), all);
  state.counters["brute_queries_per_second"] = brute;
  state.counters["bvh_queries_per_second"] = bvh;
  state.counters["ratio_bvh_over_brute"] = bvh / brute;
}

// A small mesh (level 4, 5120 faces): 1e5 near points for the BVH, 1e4 of them for the
// scans.
void BM_SmallMeshBvhVsBruteForce(benchmark::State& state) {
  const TriangleSoup s = unit_icosphere(4);
  const TriangleBvh bvh = TriangleBvh::build(s);
  const HalfedgeMesh mesh = HalfedgeMesh::build(s);
  const FaceFrames frames = FaceFrames::build(mesh);
  const std::vector<Vec3> all = points(100000, 1e-3, 3);
  const std::vector<Vec3> few(all.begin(), all.begin() + 10000);
  double brute = 0, locate = 0, bvh_q = 0;
  for (auto _ : state) {
    brute = brute_rate(s, bvh, few);
    double sum = 0;
    const std::clock_t t0 = std::clock();
    for (const Vec3& p : few) sum += closest_point_on_mesh(frames, p).distance;
    locate = double(few.size()) / seconds_since(t0);
    benchmark::DoNotOptimize(sum);
    bvh_q = bvh_rate(bvh, all);
  }
  state.counters["faces"] = double(s.triangles.size());
  state.counters["bvh_queries_per_second"] = bvh_q;
  state.counters["brute_queries_per_second"] = brute;
  state.counters["locate_scan_queries_per_second"] = locate;
  state.counters["ratio_bvh_over_brute"] = bvh_q / brute;
  state.counters["ratio_bvh_over_locate_scan"] = bvh_q / locate;
}

BENCHMARK(BM_BvhBuildLevel8)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_BvhQueryNearSurfaceLevel8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BvhQueryOffSurfaceLevel8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BruteForceLevel8)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_SmallMeshBvhVsBruteForce)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
