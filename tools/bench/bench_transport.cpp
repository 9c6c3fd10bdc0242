// Speed of discrete parallel transport (docs/model.md section 5): one face crossing (point
// and vector through the halfedge's map, as the walk does), building the maps, and
// one-ring holonomy.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "geometry/face_frames.h"
#include "geometry/holonomy.h"
#include "geometry/transport.h"
#include "mesh/halfedge_mesh.h"
#include "surfaces/surface.h"

namespace {

gg::HalfedgeMesh sphere(int level) {
  gg::GenerateOptions o;
  o.resolution = level;
  o.irregular = true;
  return gg::HalfedgeMesh::build(gg::generate_mesh(*gg::parse_surface("sphere:R=1"), o));
}

// A random walk of face crossings, precomputed: the benchmark times only the maps.
std::vector<gg::Index> random_crossings(const gg::HalfedgeMesh& m, std::size_t n) {
  std::mt19937 rng(3);
  std::vector<gg::Index> hs;
  hs.reserve(n);
  gg::Index f = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const gg::Index h = 3 * f + gg::Index(rng() % 3);
    hs.push_back(h);
    f = m.face(m.twin(h));
  }
  return hs;
}

void BM_FaceCrossing(benchmark::State& state) {
  const gg::HalfedgeMesh m = sphere(6);
  const gg::FaceFrames fr = gg::FaceFrames::build(m);
  const gg::FaceTransport tr = gg::FaceTransport::build(m, fr);
  const std::vector<gg::Index> hs = random_crossings(m, 1 << 16);
  gg::Complex p{0.01, 0.01}, w{1.0, 0.0};
  for (auto _ : state) {
    for (gg::Index h : hs) {
      p = tr.map_point(h, p);
      w = tr.map_vector(h, w);
    }
    benchmark::DoNotOptimize(p);
    benchmark::DoNotOptimize(w);
  }
  state.SetItemsProcessed(state.iterations() * int64_t(hs.size()));
}
BENCHMARK(BM_FaceCrossing);

void BM_BuildFramesAndTransport(benchmark::State& state) {
  const gg::HalfedgeMesh m = sphere(int(state.range(0)));
  for (auto _ : state) {
    const gg::FaceFrames fr = gg::FaceFrames::build(m);
    const gg::FaceTransport tr = gg::FaceTransport::build(m, fr);
    benchmark::DoNotOptimize(tr.rotations().data());
  }
  state.SetItemsProcessed(state.iterations() * int64_t(m.num_faces()));
}
BENCHMARK(BM_BuildFramesAndTransport)->Arg(5)->Arg(7);

void BM_OneRingHolonomy(benchmark::State& state) {
  const gg::HalfedgeMesh m = sphere(5);
  const gg::FaceFrames fr = gg::FaceFrames::build(m);
  const gg::FaceTransport tr = gg::FaceTransport::build(m, fr);
  gg::Index v = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(gg::vertex_ring_holonomy(m, fr, tr, v, false).holonomy);
    v = (v + 1) % m.num_vertices();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_OneRingHolonomy);

}  // namespace

BENCHMARK_MAIN();
