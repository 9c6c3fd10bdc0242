// Jet fits per second (reconstruction/jet_fit.h) against CGAL's Monge_via_jet_fitting on
// the same points in the same run, one core: degree 4 on 37 points (the 3-ring of a
// valence-6 vertex) and on 19 points (its 2-ring), degree 3 on 19 points.
//
// The point sets: 512 vertices at seeded random places on the ellipsoid (1.5, 1, 0.75),
// each with the rings of a regular hexagonal grid of spacing 0.008 (the edge length of a
// 1.3M-face mesh of that size) in its tangent plane, jittered by up to 0.2 of the spacing
// and projected onto the surface; the frame normal is the true normal turned by 3 degrees
// (a mesh vertex normal). The benchmarks cycle through the 512 sets.
//
// CGAL's fitter is built as jets.cpp builds it, with its Eigen support (CGAL_EIGEN3_ENABLED,
// set for this target in tools/bench/CMakeLists.txt). BM_JetFit
// reports, besides its own rate, CGAL's time on the same sets measured right after it
// (counters cgal_us_per_fit and speedup); BM_JetFitPortable is fit_jet's portable 2-double
// path (fit_jet itself takes the AVX2 path where the CPU has it); BM_CgalMonge is CGAL
// alone. Times are CPU time.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <ctime>
#include <random>
#include <vector>

// CGAL with its Eigen support (CGAL_EIGEN3_ENABLED, Eigen's include path: see the
// CMakeLists.txt), as src/reconstruction/jets.cpp is built.
#include <CGAL/Monge_via_jet_fitting.h>
#include <CGAL/Simple_cartesian.h>

#include "reconstruction/jet_fit.h"
#include "surfaces/analytic_surfaces.h"

namespace {

using namespace gg;

using Kernel = CGAL::Simple_cartesian<double>;
using Monge = CGAL::Monge_via_jet_fitting<Kernel>;  // CGAL::Eigen_svd

struct PointSet {
  std::vector<Vec3> pts;
  std::vector<Kernel::Point_3> cgal;
  Vec3 normal;
};

constexpr int kSets = 512;

// Hexagonal rings 0..rings of spacing h around the vertex, in ring order (as a mesh's
// breadth-first rings): 1 + 3 rings (rings + 1) points.
std::vector<PointSet> make_sets(int rings) {
  const Ellipsoid E(1.5, 1.0, 0.75);
  const double h = 0.008, kPi = 3.14159265358979323846;
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<PointSet> sets(kSets);
  for (PointSet& s : sets) {
    const ParameterDomain d = E.domain();
    const Vec3 p = E.point(d.u_min + (d.u_max - d.u_min) * U(rng), -1.2 + 2.4 * U(rng));
    const Vec3 n = E.normal(p);
    const Vec3 t1 = normalized(cross(n, std::abs(n.x) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0})), t2 = cross(n, t1);
    s.pts.push_back(p);
    // Axial hex coordinates (a, b) at ring distance k: the k-th ring has 6 k points.
    static const int dir[6][2] = {{1, 0}, {0, 1}, {-1, 1}, {-1, 0}, {0, -1}, {1, -1}};
    for (int k = 1; k <= rings; ++k) {
      int a = k * dir[4][0], b = k * dir[4][1];  // a corner; each side runs along dir[side]
      for (int side = 0; side < 6; ++side)
        for (int step = 0; step < k; ++step) {
          const double x = h * (a + 0.5 * b) + 0.2 * h * (2 * U(rng) - 1);
          const double y = h * (std::sqrt(3.0) / 2 * b) + 0.2 * h * (2 * U(rng) - 1);
          s.pts.push_back(E.closest_point(p + x * t1 + y * t2));
          a += dir[side][0];
          b += dir[side][1];
        }
    }
    const double axis = 2 * kPi * U(rng), tilt = 3 * kPi / 180;
    const Vec3 ax = std::cos(axis) * t1 + std::sin(axis) * t2;
    s.normal = std::cos(tilt) * n + std::sin(tilt) * cross(ax, n);
    for (const Vec3& q : s.pts) s.cgal.emplace_back(q.x, q.y, q.z);
  }
  return sets;
}

const std::vector<PointSet>& sets(int rings) {
  static const std::vector<PointSet> two = make_sets(2), three = make_sets(3);
  return rings == 2 ? two : three;
}

double cgal_pass(const std::vector<PointSet>& S, int degree) {
  double sink = 0;
  for (const PointSet& s : S) {
    Monge fitting;
    Monge::Monge_form m = fitting(s.cgal.begin(), s.cgal.end(), std::size_t(degree), std::size_t(degree));
    m.comply_wrt_given_normal(Kernel::Vector_3(s.normal.x, s.normal.y, s.normal.z));
    sink += m.coefficients()[0] + m.coefficients()[1];
  }
  return sink;
}

// CPU seconds per CGAL fit on these sets (whole passes, at least 0.3 s).
double cgal_seconds_per_fit(const std::vector<PointSet>& S, int degree) {
  cgal_pass(S, degree);  // warm
  long fits = 0;
  double sink = 0;
  const std::clock_t t0 = std::clock();
  while (double(std::clock() - t0) / CLOCKS_PER_SEC < 0.3) {
    sink += cgal_pass(S, degree);
    fits += long(S.size());
  }
  const double secs = double(std::clock() - t0) / CLOCKS_PER_SEC;
  benchmark::DoNotOptimize(sink);
  return secs / double(fits);
}

// args: degree, rings (2: 19 points, 3: 37 points)
void BM_JetFit(benchmark::State& state) {
  const int degree = int(state.range(0));
  const std::vector<PointSet>& S = sets(int(state.range(1)));
  std::size_t i = 0;
  long fits = 0, failed = 0;
  double max_condition = 0;
  for (auto _ : state) {
    const PointSet& s = S[i];
    const JetFit j = fit_jet(s.pts, degree, s.normal);
    benchmark::DoNotOptimize(j.k1);
    failed += !j.ok;
    max_condition = std::max(max_condition, j.condition);
    if (++i == S.size()) i = 0;
    ++fits;
  }
  const double us = 1e6 * [&] {
    // Our CPU time per fit, measured the same way as CGAL's below.
    double sink = 0;
    long n = 0;
    const std::clock_t t0 = std::clock();
    while (double(std::clock() - t0) / CLOCKS_PER_SEC < 0.3) {
      for (const PointSet& s : S) sink += fit_jet(s.pts, degree, s.normal).k1;
      n += long(S.size());
    }
    benchmark::DoNotOptimize(sink);
    return double(std::clock() - t0) / CLOCKS_PER_SEC / double(n);
  }();
  const double cgal_us = 1e6 * cgal_seconds_per_fit(S, degree);
  state.counters["points"] = double(S.front().pts.size());
  state.counters["fits_per_second"] = benchmark::Counter(double(fits), benchmark::Counter::kIsRate);
  state.counters["us_per_fit"] = us;
  state.counters["cgal_us_per_fit"] = cgal_us;
  state.counters["speedup"] = cgal_us / us;
  state.counters["failed"] = double(failed);
  state.counters["max_condition"] = max_condition;
}

// The portable path (2-double vectors) alone, where fit_jet takes the AVX2 one.
void BM_JetFitPortable(benchmark::State& state) {
  const int degree = int(state.range(0));
  const std::vector<PointSet>& S = sets(int(state.range(1)));
  std::size_t i = 0;
  long fits = 0;
  for (auto _ : state) {
    const PointSet& s = S[i];
    const JetFit j = detail::fit_jet_portable(s.pts, degree, s.normal);
    benchmark::DoNotOptimize(j.k1);
    if (++i == S.size()) i = 0;
    ++fits;
  }
  state.counters["fits_per_second"] = benchmark::Counter(double(fits), benchmark::Counter::kIsRate);
  state.counters["avx2_in_fit_jet"] = detail::fit_jet_uses_avx2() ? 1 : 0;
}

void BM_CgalMonge(benchmark::State& state) {
  const int degree = int(state.range(0));
  const std::vector<PointSet>& S = sets(int(state.range(1)));
  std::size_t i = 0;
  long fits = 0;
  double max_condition = 0;
  for (auto _ : state) {
    const PointSet& s = S[i];
    Monge fitting;
    Monge::Monge_form m = fitting(s.cgal.begin(), s.cgal.end(), std::size_t(degree), std::size_t(degree));
    m.comply_wrt_given_normal(Kernel::Vector_3(s.normal.x, s.normal.y, s.normal.z));
    benchmark::DoNotOptimize(m.coefficients()[0]);
    max_condition = std::max(max_condition, fitting.condition_number());
    if (++i == S.size()) i = 0;
    ++fits;
  }
  state.counters["fits_per_second"] = benchmark::Counter(double(fits), benchmark::Counter::kIsRate);
  state.counters["max_condition"] = max_condition;
}

BENCHMARK(BM_JetFit)->Args({4, 3})->Args({4, 2})->Args({3, 2})->ArgNames({"degree", "rings"});
BENCHMARK(BM_JetFitPortable)->Args({4, 3})->Args({4, 2})->Args({3, 2})->ArgNames({"degree", "rings"});
BENCHMARK(BM_CgalMonge)->Args({4, 3})->Args({4, 2})->Args({3, 2})->ArgNames({"degree", "rings"});

}  // namespace

BENCHMARK_MAIN();
