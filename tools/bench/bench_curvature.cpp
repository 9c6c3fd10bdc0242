// Curvature benchmark (issue 3): angle defect + boundary turning + barycentric vertex
// areas on an icosphere of level 8 (1,310,720 faces), single thread, beside
//   - a naive baseline: a per-vertex loop over a halfedge traversal with acos of the
//     normalised dot product per corner (the textbook way),
//   - a face-wise variant with one atan2 per corner and plain summation (what the
//     complex-product sum replaces),
//   - the full compute_curvature (adds components, Gauss-Bonnet, K_v),
//   - a blocked, structure-of-arrays (SSE2-vectorised) face pass tried for issue 16,
//     bit-identical to the library and checked against it, kept as a measured negative result.
// Goal: under 25 ms per 1M faces on one core. Prints the ratio to the baseline.
//   bench_curvature [--level N] [google-benchmark flags]
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <algorithm>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <map>
#include <numbers>
#include <string>

#include "geometry/curvature.h"
#include "geometry/face_geometry.h"
#include "geometry/vertex_angle_accumulator.h"
#include "mesh/halfedge_mesh.h"
#include "surfaces/surface.h"

namespace {

int g_level = 8;

const gg::HalfedgeMesh& mesh() {
  static const gg::HalfedgeMesh m =
      gg::HalfedgeMesh::build(gg::generate_mesh(*gg::parse_surface("sphere:R=1"), {g_level, false, 1}));
  return m;
}

void set_counters(benchmark::State& state) {
  const double faces = double(mesh().num_faces());
  state.counters["faces"] = faces;
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(faces));
}

// The library's kernel: per face, one cross product and three dots; corner rotations
// multiplied into the vertices' products; one atan2 per vertex.
void BM_CurvatureFacewise(benchmark::State& state) {
  const auto& m = mesh();
  gg::AngleDefectAndArea out;
  gg::compute_angle_defect_and_area(m, out);  // warm: buffers sized once
  for (auto _ : state) {
    gg::compute_angle_defect_and_area(m, out);
    benchmark::DoNotOptimize(out.angle_defect.data());
    benchmark::ClobberMemory();
  }
  set_counters(state);
}

// A variant of the library kernel tried for issue 16 and kept here as a measured
// negative result: the face pass in blocks of 256 faces as structure of arrays (gather
// the corners' positions, then a branch-free loop that GCC vectorises with SSE2, blends
// for the choice of the edges next to the longest one, sqrtpd; software prefetch of the
// corners 16 faces ahead and of the block's accumulators), then the same scalar
// scatter into the vertices' products. Bit-identical to the library (the same operations
// in the same order per face), but not faster: the gather into the block and the reload
// cost what the vector arithmetic saves; the pass is bound by the scattered reads of
// positions and accumulators, and the per-vertex atan2, not by the face arithmetic.
using PrevAccumulator = gg::VertexAccumulator;  // the library's own (geometry/vertex_angle_accumulator.h)

constexpr gg::Index kBlock = 256;

struct FaceBlock {
  alignas(64) double x[3][kBlock], y[3][kBlock], z[3][kBlock];
  alignas(64) double dot[3][kBlock], c2[kBlock], bound[kBlock];
};

constexpr gg::Index kPrefetch = 16;

[[gnu::always_inline]] inline void face_block(const gg::Vec3* __restrict pos, const gg::Triangle* __restrict tris, gg::Index f0,
                                              gg::Index n, gg::Index nf, const PrevAccumulator* acc, FaceBlock& b,
                                              double* __restrict face_area) {
  for (gg::Index j = 0; j < n; ++j) {
    const gg::Triangle& t = tris[f0 + j];
    // The corners of a face kPrefetch ahead (within the mesh) and this face's
    // accumulators, which the scatter after this block touches: both are scattered
    // reads that miss the cache on big meshes.
    if (f0 + j + kPrefetch < nf) {
      const gg::Triangle& ahead = tris[f0 + j + kPrefetch];
      for (int i = 0; i < 3; ++i) __builtin_prefetch(pos + ahead[i]);
    }
    for (int i = 0; i < 3; ++i) __builtin_prefetch(acc + t[i], 1);
    for (int i = 0; i < 3; ++i) {
      const gg::Vec3& p = pos[t[i]];
      b.x[i][j] = p.x;
      b.y[i][j] = p.y;
      b.z[i][j] = p.z;
    }
  }
  double* __restrict d0 = b.dot[0];
  double* __restrict d1 = b.dot[1];
  double* __restrict d2 = b.dot[2];
  double* __restrict c2 = b.c2;
  double* __restrict bound = b.bound;
  const double* __restrict x0 = b.x[0];
  const double* __restrict x1 = b.x[1];
  const double* __restrict x2 = b.x[2];
  const double* __restrict y0 = b.y[0];
  const double* __restrict y1 = b.y[1];
  const double* __restrict y2 = b.y[2];
  const double* __restrict z0 = b.z[0];
  const double* __restrict z1 = b.z[1];
  const double* __restrict z2 = b.z[2];
  for (gg::Index j = 0; j < n; ++j) {
    // e0 = p1 - p0, e1 = p2 - p1, e2 = p0 - p2 (face_geometry's order).
    const double e0x = x1[j] - x0[j], e0y = y1[j] - y0[j], e0z = z1[j] - z0[j];
    const double e1x = x2[j] - x1[j], e1y = y2[j] - y1[j], e1z = z2[j] - z1[j];
    const double e2x = x0[j] - x2[j], e2y = y0[j] - y2[j], e2z = z0[j] - z2[j];
    const double l0 = e0x * e0x + e0y * e0y + e0z * e0z;
    const double l1 = e1x * e1x + e1y * e1y + e1z * e1z;
    const double l2 = e2x * e2x + e2y * e2y + e2z * e2z;
    d0[j] = -(e0x * e2x + e0y * e2y + e0z * e2z);
    d1[j] = -(e1x * e0x + e1y * e0y + e1z * e0z);
    d2[j] = -(e2x * e1x + e2y * e1y + e2z * e1z);
    // k = longest edge (face_geometry's tie rule); u = e[k + 1], v = e[k + 2].
    const bool s1 = l1 >= l0 && l1 >= l2;
    const bool s2 = !s1 && l2 >= l0;
    const double ux = s1 ? e2x : (s2 ? e0x : e1x), uy = s1 ? e2y : (s2 ? e0y : e1y), uz = s1 ? e2z : (s2 ? e0z : e1z);
    const double vx = s1 ? e0x : (s2 ? e1x : e2x), vy = s1 ? e0y : (s2 ? e1y : e2y), vz = s1 ? e0z : (s2 ? e1z : e2z);
    const double lu = s1 ? l2 : (s2 ? l0 : l1), lv = s1 ? l0 : (s2 ? l1 : l2);
    const double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    c2[j] = nx * nx + ny * ny + nz * nz;
    bound[j] = 0.5 * lu * lv;
  }
  for (gg::Index j = 0; j < n; ++j)
    if (c2[j] < bound[j]) [[unlikely]] {  // a needle: see face_geometry
      const gg::Triangle& t = tris[f0 + j];
      c2[j] = gg::twice_area_squared_accurate(pos[t[0]], pos[t[1]], pos[t[2]]);
    }
  gg::Index j = 0;
#if defined(__SSE2__)
  // std::sqrt does not vectorise under -fmath-errno; sqrtpd is the same correctly
  // rounded square root, two at a time.
  for (; j + 2 <= n; j += 2) _mm_store_pd(c2 + j, _mm_sqrt_pd(_mm_load_pd(c2 + j)));
#endif
  for (; j < n; ++j) c2[j] = std::sqrt(c2[j]);
  for (j = 0; j < n; ++j) face_area[f0 + j] = 0.5 * c2[j];
}

void BM_BlockedSoaFacePass(benchmark::State& state) {
  const auto& m = mesh();
  const auto pos = m.positions();
  const auto tris = m.triangles();
  const gg::Index nv = m.num_vertices(), nf = m.num_faces();
  std::vector<PrevAccumulator> acc(nv);
  static FaceBlock block;
  gg::AngleDefectAndArea out;
  gg::compute_angle_defect_and_area(m, out);  // sized once
  for (auto _ : state) {
    acc.assign(nv, PrevAccumulator{});
    for (gg::Index f0 = 0; f0 < nf; f0 += kBlock) {
      const gg::Index n = std::min(kBlock, nf - f0);
      face_block(pos.data(), tris.data(), f0, n, nf, acc.data(), block, out.face_area.data());
      for (gg::Index j = 0; j < n; ++j) {
        const gg::Triangle& t = tris[f0 + j];
        const double c = block.c2[j], third = c / 6.0;  // c2 now holds |n_f|
        for (int i = 0; i < 3; ++i) {
          PrevAccumulator& a = acc[t[i]];
          a.area += third;
          const double d = block.dot[i][j];
          if (std::abs(d) + c > 0) [[likely]]
            a.multiply(d, c);
        }
      }
    }
    out.boundary.assign(nv, 0);
    for (gg::Index h = m.num_interior_halfedges(); h < m.num_halfedges(); ++h) out.boundary[m.tail(h)] = 1;
    for (gg::Index v = 0; v < nv; ++v) {
      const PrevAccumulator& z = acc[v];
      out.barycentric_area[v] = z.area;
      if (m.is_isolated_vertex(v)) {
        out.angle_sum[v] = out.angle_defect[v] = out.boundary_turning[v] = 0;
        continue;
      }
      const gg::VertexAngles r = gg::finish_vertex_angles(z, out.boundary[v] != 0);
      out.angle_sum[v] = r.angle_sum;
      out.angle_defect[v] = r.angle_defect;
      out.boundary_turning[v] = r.boundary_turning;
    }
    benchmark::DoNotOptimize(out.angle_defect.data());
    benchmark::ClobberMemory();
  }
  // Bit-identical to the library kernel, or the comparison above means nothing.
  gg::AngleDefectAndArea lib;
  gg::compute_angle_defect_and_area(m, lib);
  if (lib.angle_sum != out.angle_sum || lib.angle_defect != out.angle_defect ||
      lib.boundary_turning != out.boundary_turning || lib.face_area != out.face_area ||
      lib.barycentric_area != out.barycentric_area)
    state.SkipWithError("blocked variant differs from the library kernel");
  set_counters(state);
}

// Face-wise, one atan2 per corner, plain sums.
void BM_CurvatureAtan2PerCorner(benchmark::State& state) {
  const auto& m = mesh();
  const auto pos = m.positions();
  const auto tris = m.triangles();
  std::vector<double> sum(m.num_vertices()), area(m.num_vertices()), defect(m.num_vertices());
  for (auto _ : state) {
    std::fill(sum.begin(), sum.end(), 0.0);
    std::fill(area.begin(), area.end(), 0.0);
    for (gg::Index f = 0; f < m.num_faces(); ++f) {
      const gg::Triangle& t = tris[f];
      gg::FaceGeometry g;
      gg::face_geometry(pos[t[0]], pos[t[1]], pos[t[2]], g);
      const double third = g.twice_area / 6;
      for (int i = 0; i < 3; ++i) {
        sum[t[i]] += std::atan2(g.twice_area, g.dot[i]);
        area[t[i]] += third;
      }
    }
    for (gg::Index v = 0; v < m.num_vertices(); ++v)
      defect[v] = m.is_boundary_vertex(v) ? std::numbers::pi - sum[v] : 2 * std::numbers::pi - sum[v];
    benchmark::DoNotOptimize(defect.data());
    benchmark::ClobberMemory();
  }
  set_counters(state);
}

// Naive baseline: for each vertex, walk its outgoing halfedges; per corner acos of the
// normalised dot product and |a x b| / 6 for the area.
void BM_NaiveBaselineAcosPerVertex(benchmark::State& state) {
  const auto& m = mesh();
  std::vector<double> defect(m.num_vertices()), area(m.num_vertices());
  for (auto _ : state) {
    for (gg::Index v = 0; v < m.num_vertices(); ++v) {
      double s = 0, a = 0;
      const gg::Vec3 p = m.position(v);
      m.for_each_outgoing(v, [&](gg::Index h) {
        const gg::Vec3 e1 = m.position(m.head(h)) - p;
        const gg::Vec3 e2 = m.position(m.tail(m.prev(h))) - p;
        s += std::acos(gg::dot(e1, e2) / (gg::norm(e1) * gg::norm(e2)));
        a += gg::norm(gg::cross(e1, e2)) / 6;
      });
      defect[v] = (m.is_boundary_vertex(v) ? std::numbers::pi : 2 * std::numbers::pi) - s;
      area[v] = a;
    }
    benchmark::DoNotOptimize(defect.data());
    benchmark::DoNotOptimize(area.data());
    benchmark::ClobberMemory();
  }
  set_counters(state);
}

void BM_ComputeCurvatureFull(benchmark::State& state) {
  const auto& m = mesh();
  for (auto _ : state) {
    gg::Curvature c = gg::compute_curvature(m);
    benchmark::DoNotOptimize(c.curvature_density.data());
  }
  set_counters(state);
}

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> seconds, cpu_seconds;  // per iteration
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs)
      if (r.run_type == Run::RT_Iteration && r.iterations > 0) {
        seconds[r.benchmark_name()] = r.real_accumulated_time / double(r.iterations);
        cpu_seconds[r.benchmark_name()] = r.cpu_accumulated_time / double(r.iterations);
      }
    ConsoleReporter::ReportRuns(runs);
  }
};

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--level") == 0 && i + 1 < argc) {
      g_level = std::atoi(argv[i + 1]);
      for (int j = i; j + 2 <= argc; ++j) argv[j] = argv[j + 2];
      argc -= 2;
      break;
    }
  benchmark::RegisterBenchmark("curvature_facewise", BM_CurvatureFacewise)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("blocked_soa_face_pass", BM_BlockedSoaFacePass)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("atan2_per_corner", BM_CurvatureAtan2PerCorner)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("naive_baseline_acos_per_vertex", BM_NaiveBaselineAcosPerVertex)
      ->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("compute_curvature_full", BM_ComputeCurvatureFull)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::Initialize(&argc, argv);
  (void)mesh();  // build outside the timings
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const double mf = double(mesh().num_faces()) / 1e6;
  std::printf("\nmesh: icosphere level %d, %u faces, %u vertices\n", g_level, mesh().num_faces(), mesh().num_vertices());
  // Real and CPU time: on a shared machine the CPU time is the honest single-core figure.
  const auto base = reporter.seconds.find("naive_baseline_acos_per_vertex/real_time");
  const auto base_cpu = reporter.cpu_seconds.find("naive_baseline_acos_per_vertex/real_time");
  std::printf("  %-42s %10s %12s %10s %12s %s\n", "", "real ms", "real/1M f", "cpu ms", "cpu/1M f",
              "baseline/this (real, cpu)");
  for (const auto& [name, s] : reporter.seconds) {
    const double c = reporter.cpu_seconds[name];
    std::printf("  %-42s %10.2f %12.2f %10.2f %12.2f", name.c_str(), 1e3 * s, 1e3 * s / mf, 1e3 * c, 1e3 * c / mf);
    if (base != reporter.seconds.end() && base_cpu != reporter.cpu_seconds.end())
      std::printf("   %.2f, %.2f", base->second / s, base_cpu->second / c);
    std::printf("\n");
  }
  return 0;
}
