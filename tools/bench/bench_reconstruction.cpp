// The reconstruction (docs/model.md section 10) on one core: fitting the vertex jets and
// building the blended surface S_h for icospheres of 20k and 1.31M faces (the 1.31M-face
// figure is the acceptance's, at most 5 s), the jet field's flux integrals, and the cost
// of the disk per unit of simulated time on S_h (--geometry smooth) against the exact
// polyhedral walk on the same mesh (--geometry mesh, face model), measured in the same run.
// Peak memory is a whole-process figure: tools/bench/reconstruction_memory.sh.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "dynamics/locate.h"
#include "dynamics/walk.h"
#include "geometry/field_model.h"
#include "mesh/halfedge_mesh.h"
#include "reconstruction/reconstructed_surface.h"
#include "reconstruction/smooth_walk.h"
#include "reconstruction/surface_fields.h"
#include "surfaces/surface.h"

namespace {

using namespace gg;

const HalfedgeMesh& icosphere(int level) {
  static std::unique_ptr<HalfedgeMesh> m[11];
  if (!m[level]) m[level] = std::make_unique<HalfedgeMesh>(HalfedgeMesh::build(unit_icosphere(level)));
  return *m[level];
}

void BM_JetsAndSurface(benchmark::State& state) {
  const HalfedgeMesh& mesh = icosphere(int(state.range(0)));
  for (auto _ : state) {
    Jets jets = fit_vertex_jets(mesh, {});
    ReconstructedSurface s(mesh, std::move(jets));
    benchmark::DoNotOptimize(s.num_faces());
  }
  state.counters["faces"] = mesh.num_faces();
  state.counters["us_per_vertex"] =
      benchmark::Counter(double(mesh.num_vertices()) * 1e-6, benchmark::Counter::kIsIterationInvariantRate |
                                                                  benchmark::Counter::kInvert);
}
BENCHMARK(BM_JetsAndSurface)->Arg(5)->Arg(8)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_JetFieldFlux(benchmark::State& state) {
  const HalfedgeMesh& mesh = icosphere(int(state.range(0)));
  const ReconstructedSurface s = ReconstructedSurface::build(mesh);
  for (auto _ : state) {
    FieldSources src;
    src.reconstruction = &s;
    benchmark::DoNotOptimize(build_field_model(mesh, FieldModelKind::jet, src).total_flux());
  }
  state.counters["faces"] = mesh.num_faces();
}
BENCHMARK(BM_JetFieldFlux)->Arg(5)->Unit(benchmark::kMillisecond)->Iterations(1);

// One unit of simulated time of a disk (L = 1, m = 1, |v| = 1) on the level-5 sphere.
void BM_SmoothWalkPerUnitTime(benchmark::State& state) {
  const ReconstructedSurface s = ReconstructedSurface::build(icosphere(5));
  const double T = 10;
  long long steps = 0;
  for (auto _ : state) {
    SmoothWalkOptions o;
    o.spin_momentum = 1;
    o.time = T;
    const SmoothWalkResult r = walk_smooth(s, {0.6, 0.0, 0.8}, {0.0, 1.0, 0.0}, o);
    steps = r.steps;
    benchmark::DoNotOptimize(r.samples.back().position);
  }
  state.counters["per_unit_time_s"] =
      benchmark::Counter(T, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["steps_per_unit_time"] = double(steps) / T;
}
BENCHMARK(BM_SmoothWalkPerUnitTime)->Unit(benchmark::kMillisecond);

void BM_MeshWalkPerUnitTime(benchmark::State& state) {
  const HalfedgeMesh& mesh = icosphere(5);
  const FieldModel field = FieldModel::build(mesh, FieldModelKind::face);
  const WalkSurface ws = WalkSurface::build(mesh, field, {1.0, 1.0, 1.0}, Vec3{});
  const WalkState start = start_state(ws, {0.6, 0.0, 0.8}, {0.0, 1.0, 0.0});
  const double T = 10;
  for (auto _ : state) {
    WalkLimits limits;
    limits.max_time = T;
    const WalkResult r = walk(ws, start, limits, {}, nullptr);
    benchmark::DoNotOptimize(r.final.t);
  }
  state.counters["per_unit_time_s"] =
      benchmark::Counter(T, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_MeshWalkPerUnitTime)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
