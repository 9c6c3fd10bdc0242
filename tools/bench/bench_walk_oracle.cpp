// What knowing the faces ahead is worth to one path out of cache (docs/performance.md,
// "Seventh pass"). The wander of bench_walk (wander_case.h) on the level-8 mesh (1.31M
// faces), walked once with a listener that records the slot of every face it enters; then walked again,
// timed, by a walk built with GG_WALK_ORACLE (dynamics/walk.cpp compiled into this
// executable only), which prefetches the face `depth` crossings on from that record:
//   depth 2: the face after the next one, the one the walk's lookahead names among two;
//   depth 3: the one after that, which no stored data names.
// at_entry: the prefetch is issued when the face is entered (before its exit search), else
// when its exit is known; own: the walk's own prefetches kept (1) or dropped (0).
// The same walk on the level-3 mesh (1,280 faces, cached) and on the level-8 mesh with the
// walk's own prefetches only are the rates the oracle's are read against, in the same run.
// Arguments: L (0 or 0.3, times 10), depth, at_entry, own. Rates per CPU second.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "dynamics/locate.h"
#include "dynamics/walk.h"
#include "geometry/field_model.h"
#include "mesh/halfedge_mesh.h"
#include "surfaces/surface.h"
#include "wander_case.h"

namespace gg::walk_oracle {
extern const Index* sequence;
extern std::uint64_t size;
extern int depth;
extern bool at_entry;
extern bool own;
}  // namespace gg::walk_oracle

namespace {

using namespace gg;

using bench::kWanderCrossings;

struct Wander {
  HalfedgeMesh mesh;
  FieldModel field;
  std::unique_ptr<WalkSurface> surface;
  WalkState start;
  std::vector<Index> faces;  // slot of the face entered by each crossing
  WalkResult recorded;       // the recording walk's result, which every timed walk must equal
};

Wander& wander(int level, int L10) {
  static std::map<std::pair<int, int>, std::unique_ptr<Wander>> w;
  auto& p = w[{level, L10}];
  if (!p) {
    p = std::make_unique<Wander>();
    p->mesh = bench::wander_mesh(level);
    p->field = FieldModel::build(p->mesh, FieldModelKind::face);
    p->surface = std::make_unique<WalkSurface>(WalkSurface::build(p->mesh, p->field, {1.0, L10 / 10.0, 1.0}, {}));
    p->start = start_state(*p->surface, bench::kWanderStart, bench::kWanderVelocity);
    WalkLimits lim;
    lim.max_crossings = kWanderCrossings;
    bench::SlotRecorder rec(p->faces);
    p->faces.reserve(kWanderCrossings);
    p->recorded = walk(*p->surface, p->start, lim, WalkOptions{}, &rec);
  }
  return *p;
}

void time_wander(benchmark::State& state, Wander& w) {
  WalkLimits lim;
  lim.max_crossings = kWanderCrossings;
  std::uint64_t total = 0;
  for (auto _ : state) {
    const WalkResult r = walk(*w.surface, w.start, lim, WalkOptions{});
    benchmark::DoNotOptimize(r.final.position);
    total += r.crossings;
    // Prefetches change no result: the same walk, bit for bit, as the recorded one.
    if (r.crossings != w.recorded.crossings || r.final.face != w.recorded.final.face ||
        r.final.position != w.recorded.final.position || r.final.t != w.recorded.final.t) {
      state.SkipWithError("the timed walk differs from the recorded one");
      break;
    }
  }
  state.counters["crossings_per_second"] = benchmark::Counter(double(total), benchmark::Counter::kIsRate);
}

void BM_Cached(benchmark::State& state) { time_wander(state, wander(3, int(state.range(0)))); }
void BM_OwnPrefetches(benchmark::State& state) {
  walk_oracle::sequence = nullptr;
  time_wander(state, wander(8, int(state.range(0))));
}
void BM_Oracle(benchmark::State& state) {
  Wander& w = wander(8, int(state.range(0)));
  walk_oracle::sequence = w.faces.data();
  walk_oracle::size = w.faces.size();
  walk_oracle::depth = int(state.range(1));
  walk_oracle::at_entry = state.range(2) != 0;
  walk_oracle::own = state.range(3) != 0;
  time_wander(state, w);
  walk_oracle::sequence = nullptr;
}

BENCHMARK(BM_Cached)->ArgName("L10")->Arg(0)->Arg(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OwnPrefetches)->ArgName("L10")->Arg(0)->Arg(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Oracle)
    ->ArgNames({"L10", "depth", "at_entry", "own"})
    ->Args({0, 2, 0, 1})
    ->Args({0, 2, 0, 0})
    ->Args({0, 2, 1, 0})
    ->Args({0, 3, 0, 0})
    ->Args({0, 3, 1, 0})
    ->Args({0, 4, 1, 0})
    ->Args({0, 6, 1, 0})
    ->Args({3, 2, 0, 0})
    ->Args({3, 2, 1, 0})
    ->Args({3, 3, 1, 0})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
