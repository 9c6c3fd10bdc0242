// Curvature benchmark (issue 3): angle defect + boundary turning + barycentric vertex
// areas on an icosphere of level 8 (1,310,720 faces), single thread, beside
//   - a naive baseline: a per-vertex loop over a halfedge traversal with acos of the
//     normalised dot product per corner (the textbook way),
//   - a face-wise variant with one atan2 per corner and plain summation (what the
//     complex-product sum replaces),
//   - the full compute_curvature (adds components, Gauss-Bonnet, K_v).
// Goal: under 25 ms per 1M faces on one core. Prints the ratio to the baseline.
//   bench_curvature [--level N] [google-benchmark flags]
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <numbers>
#include <string>

#include "geometry/curvature.h"
#include "geometry/face_geometry.h"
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
