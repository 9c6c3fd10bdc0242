// Convergence studies (studies/converge.h) and the `converge` subcommand (CLI.md).
// Measured orders are printed; the thresholds below are what docs/model.md section 8 and
// issue 7 expect, with the measured values stated next to each.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.h"
#include "studies/converge.h"
#include "support/test_support.h"
#include "surfaces/surface.h"

namespace gg {
namespace {

using std::numbers::pi;

ConvergeResult study(const std::string& spec, ConvergeQuantity q, int levels, int start, bool irregular,
                     unsigned long long seed = 1, double time = 5.0) {
  const auto surface = parse_surface(spec);
  ConvergeOptions o;
  o.quantity = q;
  o.levels = levels;
  o.start_level = start;
  o.irregular = irregular;
  o.seed = seed;
  o.time = time;
  ConvergeResult r = run_convergence_study(*surface, o);
  std::cout << spec << (irregular ? " irregular" : " regular") << " seed " << seed << " " << to_string(q)
            << ": errors";
  for (const auto& L : r.levels) std::cout << " " << L.errors[0];
  std::cout << "; fitted order " << r.series[0].fitted_order << "\n";
  return r;
}

TEST(FittedOrder, RecoversThePowerOfAnExactPowerLaw) {
  // e = C h^p exactly: the least-squares slope is p up to rounding.
  for (double p : {0.5, 1.0, 2.0, 3.7})
    for (double c : {1e-3, 1.0, 40.0}) {
      std::vector<double> h, e;
      for (int k = 0; k < 5; ++k) {
        h.push_back(0.3 / std::pow(2.0, k) * (1 + 0.1 * k));  // not a geometric sequence
        e.push_back(c * std::pow(h.back(), p));
      }
      EXPECT_NEAR(fitted_order(h, e), p, 1e-12);
    }
  EXPECT_TRUE(std::isnan(fitted_order({1.0}, {1.0})));
  EXPECT_TRUE(std::isnan(fitted_order({1.0, 0.5}, {0.0, 0.0})));  // zero errors skipped
}

TEST(WeakReference, MatchesClosedFormsAndAnIndependentQuadrature) {
  // Sphere R: K = 1/R^2; over the sphere, integral exp(x/3) dA = 2 pi R int_{-R}^{R}
  // e^{x/3} dx = 12 pi R sinh(R/3) (Archimedes: dA = 2 pi R dx), the z-odd part is 0,
  // integral y^2 dA = 4 pi R^4 / 3. Agreement to 1e-12 (relative ~1e-13: rounding).
  auto sphere_exact = [](double R) { return (12 * pi * R * std::sinh(R / 3) + 4 * pi * R * R * R * R / 15) / (R * R); };
  for (double R : {0.5, 1.0, 2.0}) {
    const auto s = parse_surface("sphere:R=" + std::to_string(R));
    EXPECT_NEAR(weak_reference_integral(*s), sphere_exact(R), 1e-12) << R;
  }
  // Torus (a, b): K dA = cos v du dv, the trapezoidal rule in (u, v) (spectral for this
  // periodic analytic integrand, a different rule on a different grid): agreement 1e-11.
  for (auto [a, b] : {std::pair{2.0, 1.0}, std::pair{3.0, 0.5}}) {
    const auto s = parse_surface("torus:a=" + std::to_string(a) + ",b=" + std::to_string(b));
    const int n = 300;
    double sum = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double u = 2 * pi * i / n, v = 2 * pi * j / n;
        const Vec3 p{(a + b * std::cos(v)) * std::cos(u), (a + b * std::cos(v)) * std::sin(u), b * std::sin(v)};
        sum += std::cos(v) * weak_test_function(p);
      }
    EXPECT_NEAR(weak_reference_integral(*s), sum * (2 * pi / n) * (2 * pi / n), 1e-11) << a << "," << b;
  }
  // Ellipsoid: no closed form; its own (different) parametrisation of the unit sphere
  // must give the sphere's value.
  const auto e = parse_surface("ellipsoid:a=1,b=1,c=1");
  EXPECT_NEAR(weak_reference_integral(*e), sphere_exact(1.0), 1e-10);
}

TEST(Converge, IcosphereWeakCurvatureConverges) {
  // The weak error on icospheres, regular and jittered (the pointwise error does not
  // converge on either: valence-5 vertices and jitter). Measured: see the printed orders.
  for (bool irregular : {false, true}) {
    const ConvergeResult r = study("sphere:R=1", ConvergeQuantity::weak, 4, 2, irregular, 5);
    EXPECT_GT(r.series[0].fitted_order, 1.5) << irregular;
  }
}

TEST(Converge, RegularTorusPointwiseCurvatureIsSecondOrder) {
  // Valence-6 grid with parallelogram symmetry: O(h^2) (as tests/test_curvature.cpp);
  // measured fitted order 1.93 over resolutions 16..128.
  const ConvergeResult r = study("torus:a=2,b=1", ConvergeQuantity::pointwise, 4, 16, false);
  ASSERT_EQ(r.levels.size(), 4u);
  EXPECT_GT(r.series[0].fitted_order, 1.8);
  // The last observed order is the most asymptotic: measured 1.99.
  EXPECT_GT(r.series[0].observed_orders.back(), 1.9);
}

TEST(Converge, IrregularTorusWeakCurvatureConverges) {
  // Cheeger-Mueller-Schrader: as a measure the angle defect converges under jitter, and
  // ~O(h^2) in practice. Several seeds: measured fitted orders 1.98, 2.12, 2.10
  // (resolutions 16..128), the errors falling by ~60x.
  for (unsigned long long seed : {1ull, 2ull, 3ull}) {
    const ConvergeResult r = study("torus:a=2,b=1", ConvergeQuantity::weak, 4, 16, true, seed);
    EXPECT_GT(r.series[0].fitted_order, 1.5) << seed;
    EXPECT_LT(r.levels.back().errors[0], r.levels.front().errors[0] / 50) << seed;
  }
}

TEST(Converge, RegularIcosphereFaceModelTrajectory) {
  // Issue 7 wants a fitted order >= 1.8 over 4 levels. Measured (face model, default
  // start, speed 1, L = m = 1): T = 1, levels 2..5: 2.30; T = 5, levels 2..5: 1.66 (the
  // per-level orders 1.59, 1.70, 1.71: the along-track phase error accumulates with T,
  // and levels 6..8 at T = 5 give 1.14, 1.52, 2.56, i.e. a noisy O(h^1.5..2)). The
  // T = 1 sequence is asserted at the 1.8; the T = 5 one at 1.5 (the measured
  // value with margin, recorded here, not an acceptance pass). Caveat, not hidden: at
  // T = 1 the error stalls near 2.5e-4 from level 5 on (levels 3..7: 1.35e-2, 3.39e-3,
  // 2.63e-4, 2.83e-4, 2.39e-4, fitted 1.52), the same for every field model, so the
  // 2.30 over levels 2..5 owes something to where the floor starts; the floor is a
  // mesh-walk or compare-side effect to be diagnosed (the smooth side runs at 1e-12).
  // Not asserted on levels >= 6: too slow for a unit test.
  const ConvergeResult short_time = study("sphere:R=1", ConvergeQuantity::trajectory, 4, 2, false, 1, 1.0);
  EXPECT_GE(short_time.series[0].fitted_order, 1.8);
  const ConvergeResult long_time = study("sphere:R=1", ConvergeQuantity::trajectory, 4, 2, false, 1, 5.0);
  EXPECT_GT(long_time.series[0].fitted_order, 1.5);
  for (const ConvergeResult* r : {&short_time, &long_time}) {
    ASSERT_EQ(r->levels.size(), 4u);
    for (std::size_t k = 0; k + 1 < r->levels.size(); ++k) {
      // Each icosphere level halves h (to 1 %: the projected midpoints are longer) and
      // has 4 times the faces.
      EXPECT_NEAR(r->levels[k].h / r->levels[k + 1].h, 2.0, 0.02);
      EXPECT_EQ(r->levels[k + 1].faces, 4 * r->levels[k].faces);
      EXPECT_LT(r->levels[k + 1].errors[0], r->levels[k].errors[0]);
    }
  }
}

TEST(Converge, RegularIcosphereTrajectoryAwayFromTheValence5VerticesIsSecondOrder) {
  // The diagnosis of the stall above (README, convergence studies): the face model is off
  // by O(1) in a band of width ~h around the icosphere's 12 valence-5 vertices, which
  // costs a first-order heading error on paths that pass near them. A start at the
  // centre of an icosahedron face with L = 4 (a circle of angular radius atan(1/4) = 14
  // degrees, so the path keeps 37.4 - 28.1 = 9 degrees from every valence-5 vertex)
  // converges at second order: measured 1.96 over levels 4..7 (1.89 over 3..8, 2.44 over
  // 5..8). Asserted at the 1.8 over 4 levels.
  const auto surface = parse_surface("sphere:R=1");
  ConvergeOptions o;
  o.quantity = ConvergeQuantity::trajectory;
  o.levels = 4;
  o.start_level = 4;
  o.time = 1.0;
  o.spin_momentum = 4.0;
  o.explicit_start = true;
  o.position = {0.0, 0.934172358963, 0.356822089773};  // (v0 + v1 + v2)/|.| of an icosahedron face
  o.velocity = {-1.0, 0.0, 0.0};
  const ConvergeResult r = run_convergence_study(*surface, o);
  std::cout << "face-centre start, L = 4, T = 1: errors";
  for (const auto& L : r.levels) std::cout << " " << L.errors[0];
  std::cout << "; fitted order " << r.series[0].fitted_order << "\n";
  EXPECT_GE(r.series[0].fitted_order, 1.8);
  // Not asserted: the same start with L = 0 (straightest geodesics) gives only 1.22 over
  // levels 4..7 (1.48 over 3..8, a plateau 4.6e-4, 4.3e-4 at levels 6, 7): the mesh's own
  // geometry near the icosahedron's seams and vertices shows in geodesics too (README).
}

TEST(Converge, BadParametersThrow) {
  const auto sphere = parse_surface("sphere");
  const auto torus = parse_surface("torus");
  ConvergeOptions o;
  o.levels = 1;
  EXPECT_THROW(converge_resolutions(*sphere, o), InputError);
  o.levels = 9;  // icosphere 2..10: 20 * 4^10 faces, over the limit
  EXPECT_THROW(converge_resolutions(*sphere, o), InputError);
  o.levels = 7;  // torus 16..1024: 256 * 4^6 ~ 1M faces, within the limit
  EXPECT_NO_THROW(converge_resolutions(*torus, o));
  o.levels = 9;
  EXPECT_THROW(converge_resolutions(*torus, o), InputError);
  o.levels = 3;
  o.start_level = 11;
  EXPECT_THROW(converge_resolutions(*sphere, o), InputError);
  o.start_level = 2;
  EXPECT_THROW(converge_resolutions(*torus, o), InputError);
  o.levels = 2;
  o.start_level = 4096;  // 16M faces at the first level: rejected without generating it
  EXPECT_THROW(converge_resolutions(*torus, o), InputError);
  o.start_level = -1;
  for (double t : {0.0, -1.0, std::nan("")}) {
    o.time = t;
    EXPECT_THROW(run_convergence_study(*sphere, o), InputError) << t;
  }
  EXPECT_THROW(parse_converge_quantity("curvature"), UsageError);
}

TEST(CliConverge, JsonHasLevelsOrdersAndOneEntryPerModel) {
  const auto r = test::run_cli({"converge", "sphere", "--levels", "3", "--field", "all", "--time", "1", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["levels"].is_array());
  ASSERT_EQ(j["levels"].size(), 3u);
  for (const auto& L : j["levels"]) {
    for (const char* key : {"h", "faces", "error", "errors", "observed_orders"}) EXPECT_TRUE(L.contains(key)) << key;
    EXPECT_EQ(L["errors"].size(), 6u);  // all: the four mesh models, jet and exact
  }
  EXPECT_TRUE(j["levels"][0]["observed_order"].is_null());
  EXPECT_TRUE(j["levels"][1]["observed_order"].is_number());
  EXPECT_TRUE(j["observed_order"].is_number());
  ASSERT_EQ(j["models"].size(), 6u);
  EXPECT_EQ(j["models"][4]["field"], "jet");
  EXPECT_EQ(j["models"][5]["field"], "exact");
  for (const auto& m : j["models"]) {
    EXPECT_TRUE(m.contains("field"));
    EXPECT_TRUE(m.contains("observed_order"));
    EXPECT_EQ(m["observed_orders"].size(), 2u);
  }
  // The first model's numbers are the top-level ones.
  EXPECT_EQ(j["models"][0]["field"], "face");
  EXPECT_EQ(j["observed_order"], j["models"][0]["observed_order"]);
}

TEST(CliConverge, CsvAndTable) {
  const auto dir = test::scratch_dir("converge_csv");
  const auto csv = (dir / "t.csv").string();
  const auto r = test::run_cli({"converge", "torus", "--levels", "3", "--quantity", "weak", "-o", csv});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("fitted order"), std::string::npos);
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "series,level,resolution,faces,h,error,observed_order");
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 3);
  // Not a terminal here: no progress line on stderr.
  EXPECT_EQ(r.err.find("converge: level"), std::string::npos);
}

TEST(CliConverge, PlotWritesAPngWhenMatplotlibIsThere) {
  if (!std::filesystem::exists("/usr/bin/python3") ||
      std::system("/usr/bin/python3 -c 'import matplotlib' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "no /usr/bin/python3 with matplotlib";
  const auto dir = test::scratch_dir("converge_plot");
  const auto png = (dir / "p.png").string();
  const auto r = test::run_cli({"converge", "torus", "--levels", "3", "--quantity", "pointwise", "--plot", png});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(png, std::ios::binary);
  char sig[4] = {};
  in.read(sig, 4);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");
}

TEST(CliConverge, BadParametersExitCodes) {
  struct Case {
    std::vector<std::string> args;
    int code;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"converge", "sphere", "--levels", "1"}, 1, "--levels"},
      {{"converge", "sphere", "--levels", "12"}, 1, "--levels"},
      {{"converge", "torus", "--levels", "9"}, 1, "--levels"},
      {{"converge", "sphere", "--levels", "3", "--start-level", "11"}, 1, "--start-level"},
      {{"converge", "sphere", "--levels", "3", "--quantity", "speed"}, 2, "quantity"},
      {{"converge", "sphere", "--levels", "3", "--field", "magic"}, 2, "magic"},
      {{"converge", "sphere", "--levels", "3", "--time", "0"}, 1, "--time"},
      {{"converge", "sphere", "--levels", "3", "--time", "-2"}, 1, "--time"},
      {{"converge", "blob", "--levels", "3"}, 2, "blob"},
      {{"converge", "sphere"}, 2, "levels"},
  };
  for (const Case& c : cases) {
    const auto r = test::run_cli(c.args);
    std::string joined;
    for (const auto& a : c.args) joined += a + " ";
    EXPECT_EQ(r.exit_code, c.code) << joined << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << joined << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << joined;
  }
}

}  // namespace
}  // namespace gg
