// Face crossings per second of the walk (docs/model.md section 6) on a 1.3M-face icosphere
// (level 8), one core: L = 0 (straightest geodesics), the face model with L != 0
// (circular arcs), and with gravity (trochoids); the face model also on a 20k-face mesh
// that fits in cache (the walk turns out compute-bound). In the same run, a naive baseline:
// fixed-step RK4 of the 3D equation m dv/dt = L B_f n x v + m g_t inside the current
// face, the position projected back onto the mesh by a closest-point query over the
// current face's one-ring after every step, the velocity carried to a new face by the
// rotation about the shared edge and re-projected. Its step is halved until it matches
// the exact walk to 1e-6 after 1000 crossings (or the step is 1e-5 of an edge); its
// crossings per second and the ratio are reported as counters. Rates are per CPU second
// (the benchmark's CPU time; std::clock for the baseline): per core, whatever the load.
#include <benchmark/benchmark.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <ctime>
#include <memory>
#include <numbers>
#include <random>
#include <unordered_map>
#include <vector>

#include "dynamics/locate.h"
#include "dynamics/walk.h"
#include "geometry/field_model.h"
#include "mesh/halfedge_mesh.h"
#include "surfaces/surface.h"
#include "wander_case.h"

namespace {

using namespace gg;

struct World {
  HalfedgeMesh mesh;
  FieldModel field;
  std::vector<std::vector<Index>> one_ring;  // faces sharing a vertex with each face (baseline)
};

World& world() {
  static std::unique_ptr<World> w = [] {
    auto p = std::make_unique<World>();
    p->mesh = HalfedgeMesh::build(unit_icosphere(8));
    p->field = FieldModel::build(p->mesh, FieldModelKind::face);
    return p;
  }();
  return *w;
}

void build_one_ring(World& w) {
  if (!w.one_ring.empty()) return;
  const HalfedgeMesh& m = w.mesh;
  std::vector<std::vector<Index>> vfaces(m.num_vertices());
  for (Index f = 0; f < m.num_faces(); ++f)
    for (int i = 0; i < 3; ++i) vfaces[m.triangle(f)[i]].push_back(f);
  w.one_ring.resize(m.num_faces());
  for (Index f = 0; f < m.num_faces(); ++f) {
    auto& r = w.one_ring[f];
    for (int i = 0; i < 3; ++i) r.insert(r.end(), vfaces[m.triangle(f)[i]].begin(), vfaces[m.triangle(f)[i]].end());
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
  }
}

const Vec3 kStart = normalized(Vec3{0.3, -0.5, 0.8});
const Vec3 kVelocity{0.9, 0.4, 0.1};

// 1e6 crossings per iteration from the same start; reports crossings per second.
void time_walk(benchmark::State& state, const WalkSurface& S) {
  const WalkState start = start_state(S, kStart, kVelocity);
  WalkLimits lim;
  lim.max_crossings = 1000000;
  std::uint64_t total = 0;
  for (auto _ : state) {
    const WalkResult r = walk(S, start, lim, WalkOptions{});
    benchmark::DoNotOptimize(r.final.position);
    total += r.crossings;
  }
  state.counters["crossings_per_second"] = benchmark::Counter(double(total), benchmark::Counter::kIsRate);
}

void run_walk(benchmark::State& state, double L, Vec3 gravity) {
  World& w = world();
  time_walk(state, WalkSurface::build(w.mesh, w.field, {1.0, L, 1.0}, gravity));
}

// The same on a 20480-face icosphere (level 5, whose walk arrays fit in L2): the
// difference to the big mesh is the cost of cache misses.
void BM_WalkFaceModelSmallMesh(benchmark::State& state) {
  const HalfedgeMesh mesh = HalfedgeMesh::build(unit_icosphere(5));
  const FieldModel field = FieldModel::build(mesh, FieldModelKind::face);
  time_walk(state, WalkSurface::build(mesh, field, {1.0, 0.7, 1.0}, {}));
}

void BM_WalkGeodesicL0(benchmark::State& s) { run_walk(s, 0.0, {}); }
void BM_WalkFaceModel(benchmark::State& s) { run_walk(s, 0.7, {}); }
void BM_WalkFaceModelGravity(benchmark::State& s) { run_walk(s, 0.7, {0, 0, -1}); }

// ---- out of cache: wandering paths and random starts (issue 16) ------------------------
// The ellipsoid a=1, b=1.5, c=2 at level 8 (1.31M faces) against level 3 (1,280 faces,
// the cached rate of the same walk in the same run), a disk wandering from one start;
// and 1000 random starts of length 10 (unit speed, max_time 10) on the 1.31M-face unit
// sphere, each from a random face, point and direction (fixed seed). Both at L = 0 and
// with the face model (L = 0.3). The ratio big / cached is the locality figure.
struct Ellipsoid {
  HalfedgeMesh mesh;
  FieldModel field;
};
Ellipsoid& ellipsoid(int level) {
  static std::unique_ptr<Ellipsoid> e[9];
  if (!e[level]) {
    e[level] = std::make_unique<Ellipsoid>();
    e[level]->mesh = bench::wander_mesh(level);
    e[level]->field = FieldModel::build(e[level]->mesh, FieldModelKind::face);
  }
  return *e[level];
}

void wander(benchmark::State& state, int level, double L) {
  Ellipsoid& e = ellipsoid(level);
  const WalkSurface S = WalkSurface::build(e.mesh, e.field, {1.0, L, 1.0}, {});
  const WalkState start = start_state(S, bench::kWanderStart, bench::kWanderVelocity);
  WalkLimits lim;
  lim.max_crossings = bench::kWanderCrossings;
  std::uint64_t total = 0, vertices = 0;
  for (auto _ : state) {
    const WalkResult r = walk(S, start, lim, WalkOptions{});
    benchmark::DoNotOptimize(r.final.position);
    total += r.crossings;
    vertices += r.vertex_events;
  }
  state.counters["crossings_per_second"] = benchmark::Counter(double(total), benchmark::Counter::kIsRate);
  state.counters["vertex_passes"] = double(vertices) / double(state.iterations());
}
void BM_WanderCachedL0(benchmark::State& s) { wander(s, 3, 0.0); }
void BM_WanderBigL0(benchmark::State& s) { wander(s, 8, 0.0); }
void BM_WanderCachedFace(benchmark::State& s) { wander(s, 3, 0.3); }
void BM_WanderBigFace(benchmark::State& s) { wander(s, 8, 0.3); }

// Not a timing: how near each other the wander's faces lie in the locality order on the
// 1.31M-face ellipsoid (range(0) = 0: L = 0, 1: the face model), the fractions of crossings
// whose next face is within 1, 8, 64 and 511 slots of the last (the lookahead's range), and
// that change huge page (2 MB of records): the order's figures in docs/performance.md.
// Then the 4 KiB pages of memory (the address translation's, "Ninth pass"): the fraction of
// crossings that change page, of those page changes whose next page is within one and two
// pages of the last in memory (what the walk's warm_pages asks for), and of crossings that
// enter a page not entered in the 3000 crossings before.
void BM_WanderLocality(benchmark::State& state) {
  Ellipsoid& e = ellipsoid(8);
  const WalkSurface S = WalkSurface::build(e.mesh, e.field, {1.0, state.range(0) ? 0.3 : 0.0, 1.0}, {});
  const WalkState start = start_state(S, bench::kWanderStart, bench::kWanderVelocity);
  WalkLimits lim;
  lim.max_crossings = bench::kWanderCrossings;
  std::vector<Index> slots;
  bench::SlotRecorder rec(slots);
  for (auto _ : state) {
    slots.clear();
    walk(S, start, lim, WalkOptions{}, &rec);
  }
  const std::int64_t within[4] = {1, 8, 64, 511};
  double count[4] = {0, 0, 0, 0}, page = 0;
  const std::size_t n = slots.size();
  // The 4 KiB pages by the records' addresses; the last crossing that entered each.
  std::unordered_map<std::uintptr_t, std::size_t> last_entered;
  double changes = 0, near1 = 0, near2 = 0, cold = 0;
  auto page_of = [&](Index w) { return reinterpret_cast<std::uintptr_t>(S.packed() + w) / 4096; };
  for (std::size_t k = 1; k < n; ++k) {
    const std::int64_t d = std::int64_t(slots[k]) - std::int64_t(slots[k - 1]);
    for (int i = 0; i < 4; ++i) count[i] += std::abs(d) <= within[i];
    page += (std::uint64_t(slots[k]) * sizeof(PackedWalkFace)) >> 21 !=
            (std::uint64_t(slots[k - 1]) * sizeof(PackedWalkFace)) >> 21;
    const std::uintptr_t p = page_of(slots[k]), q = page_of(slots[k - 1]);
    if (p != q) {
      ++changes;
      const std::uintptr_t pd = p > q ? p - q : q - p;
      near1 += pd <= 1, near2 += pd <= 2;
    }
    const auto it = last_entered.find(p);
    cold += it == last_entered.end() || k - it->second > 3000;
    last_entered[p] = k;
  }
  const double steps = n > 1 ? double(n - 1) : 1.0;
  state.counters["next_within_1"] = count[0] / steps;
  state.counters["next_within_8"] = count[1] / steps;
  state.counters["next_within_64"] = count[2] / steps;
  state.counters["next_within_511"] = count[3] / steps;
  state.counters["huge_page_changes"] = page / steps;
  state.counters["page_changes"] = changes / steps;
  state.counters["next_page_within_1"] = changes > 0 ? near1 / changes : 0;
  state.counters["next_page_within_2"] = changes > 0 ? near2 / changes : 0;
  state.counters["page_not_in_last_3000"] = cold / steps;
}

void random_starts(benchmark::State& state, double L, int interleave = 0) {
  World& w = world();
  const WalkSurface S = WalkSurface::build(w.mesh, w.field, {1.0, L, 1.0}, {});
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<WalkState> starts(1000);
  for (WalkState& st : starts) {
    st.face = Index(std::min<double>(u(rng) * w.mesh.num_faces(), w.mesh.num_faces() - 1));
    const WalkFace F = S.face(st.face);
    double b1 = u(rng), b2 = u(rng);
    if (b1 + b2 > 1) b1 = 1 - b1, b2 = 1 - b2;
    st.position = F.corner[0] + b1 * (F.corner[1] - F.corner[0]) + b2 * (F.corner[2] - F.corner[0]);
    st.velocity = std::polar(1.0, 2 * std::numbers::pi * u(rng));
  }
  WalkLimits lim;
  lim.max_time = 10.0;
  std::uint64_t total = 0;
  std::vector<WalkResult> results(starts.size());
  std::vector<std::exception_ptr> errors(starts.size());
  for (auto _ : state) {
    if (interleave == 0) {
      for (const WalkState& st : starts) {
        const WalkResult r = walk(S, st, lim, WalkOptions{});
        benchmark::DoNotOptimize(r.final.position);
        total += r.crossings;
      }
      continue;
    }
    walk_many(S, starts, lim, WalkOptions{}, results, errors, interleave);
    for (const WalkResult& r : results) total += r.crossings;
    benchmark::DoNotOptimize(results.data());
  }
  if (interleave > 0)  // the same walks as walk(), bit for bit, or the benchmark is void
    for (std::size_t i = 0; i < starts.size(); ++i) {
      const WalkResult r = walk(S, starts[i], lim, WalkOptions{});
      if (errors[i] || r.crossings != results[i].crossings || r.final.position != results[i].final.position ||
          r.final.psi != results[i].final.psi || r.final.face != results[i].final.face) {
        std::fprintf(stderr, "walk_many differs from walk() at start %zu\n", i);
        std::abort();
      }
    }
  state.counters["crossings_per_second"] = benchmark::Counter(double(total), benchmark::Counter::kIsRate);
}
void BM_RandomStartsL0(benchmark::State& s) { random_starts(s, 0.0); }
void BM_RandomStartsFace(benchmark::State& s) { random_starts(s, 0.3); }
// The same 1000 walks by walk_many, interleaving range(0) walks in one thread.
void BM_RandomStartsInterleavedL0(benchmark::State& s) { random_starts(s, 0.0, int(s.range(0))); }
void BM_RandomStartsInterleavedFace(benchmark::State& s) { random_starts(s, 0.3, int(s.range(0))); }

// Set-up: the face model and the walk surface of the 1.31M-face ellipsoid (issue 16 item 3:
// 0.3 s for both on one core), on range(0) threads (a TBB arena of that size; the results
// are the same bits for any count).
void BM_SetUpFieldModel(benchmark::State& state) {
  Ellipsoid& e = ellipsoid(8);
  tbb::task_arena arena(int(state.range(0)));
  for (auto _ : state)
    arena.execute([&] { benchmark::DoNotOptimize(FieldModel::build(e.mesh, FieldModelKind::face).total_flux()); });
}
void BM_SetUpWalkSurface(benchmark::State& state) {
  Ellipsoid& e = ellipsoid(8);
  tbb::task_arena arena(int(state.range(0)));
  for (auto _ : state)
    arena.execute([&] {
      const WalkSurface S = WalkSurface::build(e.mesh, e.field, {1.0, 0.3, 1.0}, {});
      benchmark::DoNotOptimize(&S);
    });
}
// Both, as a run sets up (the target's sum).
void BM_SetUpBoth(benchmark::State& state) {
  Ellipsoid& e = ellipsoid(8);
  tbb::task_arena arena(int(state.range(0)));
  for (auto _ : state)
    arena.execute([&] {
      const FieldModel field = FieldModel::build(e.mesh, FieldModelKind::face);
      const WalkSurface S = WalkSurface::build(e.mesh, field, {1.0, 0.3, 1.0}, {});
      benchmark::DoNotOptimize(&S);
    });
}

// ---- the naive baseline ---------------------------------------------------------------

struct Baseline {
  const World& w;
  const WalkSurface& S;
  double coupling;  // L / m
  Vec3 g;

  // Closest point on the one-ring of face f; returns the face.
  Index project(Index f, Vec3& x) const {
    MeshPoint best;
    best.distance = 1e300;
    for (Index h : w.one_ring[f]) {
      const MeshPoint m = closest_point_on_face(S.frames(), h, x);
      if (m.distance < best.distance) best = m;
    }
    x = best.point;
    return best.face;
  }
  // Runs until `crossings` face changes; returns the time and final position.
  std::uint64_t run(Vec3 x, Vec3 v, Index f, double dt, std::uint64_t crossings, double max_time, Vec3* out,
                    double* t_out) const {
    std::uint64_t n = 0;
    double t = 0;
    while (n < crossings && t < max_time) {
      const Vec3 nf = S.frames().normal(f);
      const double omega = coupling * w.field.face_mean(f);
      const Vec3 gt = g - dot(g, nf) * nf;
      auto acc = [&](const Vec3& u) { return omega * cross(nf, u) + gt; };
      const double h = std::min(dt, max_time - t);
      const Vec3 k1v = acc(v), k1x = v;
      const Vec3 k2v = acc(v + 0.5 * h * k1v), k2x = v + 0.5 * h * k1v;
      const Vec3 k3v = acc(v + 0.5 * h * k2v), k3x = v + 0.5 * h * k2v;
      const Vec3 k4v = acc(v + h * k3v), k4x = v + h * k3v;
      x += (h / 6) * (k1x + 2 * k2x + 2 * k3x + k4x);
      v += (h / 6) * (k1v + 2 * k2v + 2 * k3v + k4v);
      t += h;
      const Index g2 = project(f, x);
      if (g2 != f) {
        // Carry v into the new face: rotate about the normals' cross axis (unfolding).
        const Vec3 n2 = S.frames().normal(g2);
        const Vec3 axis = cross(nf, n2);
        const double s = norm(axis), c = dot(nf, n2);
        if (s > 0) {
          const Vec3 k = axis / s;
          v = v * c + cross(k, v) * s + k * dot(k, v) * (1 - c);
        }
        const double speed = norm(v);
        v -= dot(v, n2) * n2;
        v = v * (speed / norm(v));
        f = g2;
        ++n;
      }
    }
    *out = x;
    *t_out = t;
    return n;
  }
};

void BM_NaiveRk4Baseline(benchmark::State& state) {
  World& w = world();
  build_one_ring(w);
  const double L = 0.7;
  const WalkSurface S = WalkSurface::build(w.mesh, w.field, {1.0, L, 1.0}, {});
  const WalkState start = start_state(S, kStart, kVelocity);
  // The exact walk: time and position after 1000 crossings.
  WalkLimits lim;
  lim.max_crossings = 1000;
  const WalkResult exact = walk(S, start, lim, WalkOptions{});
  const Vec3 x_exact = S.position_3d(exact.final);
  Baseline b{w, S, L, {}};
  const Vec3 x0 = S.position_3d(start), v0 = S.velocity_3d(start);
  const double edge = S.face(start.face).diameter, speed = norm(v0);
  double dt = 0.1 * edge / speed, err = 1e300;
  for (;;) {
    Vec3 x;
    double t;
    b.run(x0, v0, start.face, dt, ~0ull, exact.final.t, &x, &t);
    err = norm(x - x_exact);
    if (err < 1e-6 || dt < 1e-5 * edge / speed) break;
    dt *= 0.5;
  }
  std::uint64_t total = 0;
  double naive_secs = 0;
  for (auto _ : state) {
    Vec3 x;
    double t;
    const std::clock_t c0 = std::clock();
    total += b.run(x0, v0, start.face, dt, 1000, 1e300, &x, &t);
    naive_secs += double(std::clock() - c0) / CLOCKS_PER_SEC;
    benchmark::DoNotOptimize(x);
  }
  state.counters["crossings_per_second"] = double(total) / naive_secs;  // CPU time, one core
  state.counters["steps_per_edge"] = edge / (speed * dt);
  state.counters["error_after_1000"] = err;
  // The exact walk's rate on the same problem, for the ratio.
  lim.max_crossings = 1000000;
  walk(S, start, lim, WalkOptions{});  // warm the caches as the other benchmarks are
  const std::clock_t t0 = std::clock();
  const WalkResult r = walk(S, start, lim, WalkOptions{});
  const double secs = double(std::clock() - t0) / CLOCKS_PER_SEC;
  const double exact_rate = double(r.crossings) / secs;
  state.counters["exact_crossings_per_second"] = exact_rate;
  state.counters["ratio_exact_over_naive"] = exact_rate / (double(total) / naive_secs);
}

BENCHMARK(BM_WalkGeodesicL0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WalkFaceModel)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WalkFaceModelGravity)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WalkFaceModelSmallMesh)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WanderCachedL0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WanderBigL0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WanderCachedFace)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WanderBigFace)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_WanderLocality)->Unit(benchmark::kMillisecond)->Arg(0)->Arg(1)->Iterations(1);
BENCHMARK(BM_RandomStartsL0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RandomStartsFace)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RandomStartsInterleavedL0)->Unit(benchmark::kMillisecond)->Arg(1)->Arg(4)->Arg(8)->Arg(16)->Arg(32);
BENCHMARK(BM_RandomStartsInterleavedFace)->Unit(benchmark::kMillisecond)->Arg(1)->Arg(4)->Arg(8)->Arg(16)->Arg(32);
BENCHMARK(BM_SetUpFieldModel)->Unit(benchmark::kMillisecond)->Arg(1)->Arg(2);
BENCHMARK(BM_SetUpWalkSurface)->Unit(benchmark::kMillisecond)->Arg(1)->Arg(2);
BENCHMARK(BM_SetUpBoth)->Unit(benchmark::kMillisecond)->Arg(1)->Arg(2);
BENCHMARK(BM_NaiveRk4Baseline)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
