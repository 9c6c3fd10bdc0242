// Many disks at once (dynamics/simulate_many.h) on a level-8 icosphere (1,310,720 faces),
// wall-clock time:
//   Locate/scan_per_start   the baseline: one start located by scanning every face
//                           (closest_point_on_mesh over FaceFrames), per start;
//   Locate/build            MeshLocator::build (the BVH over the faces), once per mesh;
//   Locate/1e5_starts/T     1e5 random starts located (start_states) on T threads, with
//                           the counter speedup_vs_scan (1e5 scans over this time);
//   Walk/1e4_disks/T        1e4 random starts walked (500 crossings each, face field,
//                           L = 4) on T = 1, 2 threads, with the counter
//                           speedup_vs_1_thread (the T = 1 run of the same process). The
//                           results of T = 2 are checked equal to T = 1 (abort if not);
//                           and cpu_vs_1_thread, the process CPU time over T = 1's.
// Run: build/tools/bench/bench_simulate_many (targets of issue 14: Locate/1e5_starts
// under 1 s; Walk 2 threads >= 1.8x one). The machine must have 2 idle cores for the
// speedup to mean anything.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <vector>

#include "dynamics/locate.h"
#include "dynamics/simulate_many.h"
#include "dynamics/walk.h"
#include "geometry/field_model.h"
#include "mesh/halfedge_mesh.h"
#include "surfaces/surface.h"

namespace {

using namespace gg;

struct Big {
  HalfedgeMesh mesh = HalfedgeMesh::build(unit_icosphere(8));
  FieldModel field = FieldModel::build(mesh, FieldModelKind::face);
  WalkSurface surface = WalkSurface::build(mesh, field, {1, 4, 1}, {});
  MeshLocator locator = MeshLocator::build(mesh);
};
const Big& big() {
  static const Big b;
  return b;
}

struct Starts {
  std::vector<Vec3> positions, velocities;
};
// n starts near the unit sphere (|p| in [0.99, 1.01]), random directions (fixed seed).
Starts starts(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(-0.01, 0.01);
  Starts s;
  while (int(s.positions.size()) < n) {
    const Vec3 d{g(rng), g(rng), g(rng)}, v{g(rng), g(rng), g(rng)};
    if (norm(d) < 1e-6 || norm(cross(d, v)) < 1e-3) continue;
    s.positions.push_back((1 + u(rng)) * normalized(d));
    s.velocities.push_back(v);
  }
  return s;
}

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

double g_scan_seconds_per_start = 0;
double g_walk_seconds_one_thread = 0, g_walk_cpu_one_thread = 0;
std::vector<DiskResult> g_walk_one_thread;

void scan_per_start(benchmark::State& state) {
  const Big& b = big();
  const Starts s = starts(20, 1);
  double total = 0;
  int n = 0;
  for (auto _ : state) {
    const double t0 = now();
    for (const Vec3& p : s.positions) benchmark::DoNotOptimize(closest_point_on_mesh(b.surface.frames(), p));
    total += now() - t0;
    n += int(s.positions.size());
  }
  g_scan_seconds_per_start = total / n;
  state.counters["seconds_per_start"] = g_scan_seconds_per_start;
}

void locator_build(benchmark::State& state) {
  const Big& b = big();
  for (auto _ : state) benchmark::DoNotOptimize(MeshLocator::build(b.mesh));
  state.counters["faces"] = b.mesh.num_faces();
}

void locate_many(benchmark::State& state) {
  const Big& b = big();
  const Starts s = starts(100000, 2);
  const int threads = int(state.range(0));
  double total = 0;
  int runs = 0;
  for (auto _ : state) {
    const double t0 = now();
    const LocatedStarts l = start_states(b.surface, b.locator, s.positions, s.velocities, {.threads = threads});
    total += now() - t0;
    ++runs;
    benchmark::DoNotOptimize(l.states.data());
  }
  const double per_run = total / runs;
  state.counters["starts"] = double(s.positions.size());
  state.counters["speedup_vs_scan"] = g_scan_seconds_per_start * double(s.positions.size()) / per_run;
}

void walk_many(benchmark::State& state) {
  const Big& b = big();
  const Starts s = starts(10000, 3);
  const int threads = int(state.range(0));
  WalkLimits lim;
  lim.max_crossings = 500;
  double total = 0;
  int runs = 0;
  std::vector<DiskResult> r;
  const std::clock_t c0 = std::clock();  // CPU time of the whole process (all threads)
  for (auto _ : state) {
    const double t0 = now();
    r = simulate_many(b.surface, b.locator, s.positions, s.velocities, lim, {}, {.threads = threads});
    total += now() - t0;
    ++runs;
  }
  const double per_run = total / runs;
  const double cpu_per_run = double(std::clock() - c0) / CLOCKS_PER_SEC / runs;
  // Where the cores are shared with other work the wall-clock speedup says little; the
  // process CPU time of T threads over one thread's says what the parallel run costs
  // (1.0: no work added, so the speedup on T idle cores is T).
  state.counters["process_cpu_seconds"] = cpu_per_run;
  std::uint64_t crossings = 0;
  for (const DiskResult& d : r) crossings += d.crossings;
  state.counters["crossings_per_second"] = double(crossings) / per_run;
  if (threads == 1) {
    g_walk_seconds_one_thread = per_run;
    g_walk_cpu_one_thread = cpu_per_run;
    g_walk_one_thread = r;
  } else if (!g_walk_one_thread.empty()) {
    state.counters["speedup_vs_1_thread"] = g_walk_seconds_one_thread / per_run;
    state.counters["cpu_vs_1_thread"] = cpu_per_run / g_walk_cpu_one_thread;
    for (std::size_t i = 0; i < r.size(); ++i)
      if (r[i].face != g_walk_one_thread[i].face || r[i].t != g_walk_one_thread[i].t ||
          r[i].psi != g_walk_one_thread[i].psi || r[i].crossings != g_walk_one_thread[i].crossings) {
        std::fprintf(stderr, "bench_simulate_many: disk %zu differs between 1 and %d threads\n", i, threads);
        std::abort();
      }
  }
}

}  // namespace

BENCHMARK(scan_per_start)->Name("Locate/scan_per_start")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(locator_build)->Name("Locate/build")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(locate_many)->Name("Locate/1e5_starts")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(walk_many)->Name("Walk/1e4_disks")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

BENCHMARK_MAIN();
