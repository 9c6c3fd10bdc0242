// Welding (mesh/weld.h) against a brute-force O(n^2) reference on random soups with
// fixed seeds: exact mode (duplicates, +0/-0, NaN/Inf never merged) and tolerance mode
// (jitter well below and well above the tolerance, and points near cell borders).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "core/error.h"
#include "mesh/weld.h"

namespace gg {
namespace {

// The reference: for each vertex in order, the earliest earlier representative that it
// matches (exact: equal coordinates, with 0.0 == -0.0 as double comparison gives;
// tolerance: Euclidean distance < tol); else it becomes a representative itself.
TriangleSoup reference_weld(const TriangleSoup& in, double tol) {
  const std::size_t n = in.positions.size();
  std::vector<Index> rep(n), new_index(n);
  std::vector<Index> reps;
  TriangleSoup out;
  for (std::size_t v = 0; v < n; ++v) {
    const Vec3& p = in.positions[v];
    rep[v] = Index(v);
    if (is_finite(p)) {
      for (Index r : reps) {
        const Vec3& q = in.positions[r];
        const bool match = tol == 0.0 ? (p.x == q.x && p.y == q.y && p.z == q.z)
                                      : std::hypot(p.x - q.x, p.y - q.y, p.z - q.z) < tol;
        if (match) {
          rep[v] = r;
          break;  // reps are in increasing order: the first match is the earliest
        }
      }
    }
    if (rep[v] == v) {
      if (is_finite(p)) reps.push_back(Index(v));
      new_index[v] = Index(out.positions.size());
      out.positions.push_back(p);
    } else {
      new_index[v] = new_index[rep[v]];
    }
  }
  for (const Triangle& t : in.triangles)
    out.triangles.push_back({new_index[t[0]], new_index[t[1]], new_index[t[2]]});
  return out;
}

// A soup of `triangles` faces whose corners are drawn from `distinct` base points, each
// corner possibly jittered by up to `jitter` per coordinate.
TriangleSoup random_soup(std::mt19937_64& rng, std::size_t distinct, std::size_t triangles, double jitter,
                         double scale = 1.0) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<Vec3> base(distinct);
  for (Vec3& p : base) p = Vec3{unit(rng), unit(rng), unit(rng)} * scale;
  std::uniform_int_distribution<std::size_t> pick(0, distinct - 1);
  TriangleSoup soup;
  for (std::size_t f = 0; f < triangles; ++f) {
    Triangle t;
    for (Index& i : t) {
      Vec3 p = base[pick(rng)];
      if (jitter > 0) p += Vec3{unit(rng), unit(rng), unit(rng)} * jitter;
      i = Index(soup.positions.size());
      soup.positions.push_back(p);
    }
    soup.triangles.push_back(t);
  }
  return soup;
}

void expect_same_soup(const TriangleSoup& a, const TriangleSoup& b) {
  ASSERT_EQ(a.positions.size(), b.positions.size());
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  for (std::size_t i = 0; i < a.positions.size(); ++i) {
    const Vec3 &p = a.positions[i], &q = b.positions[i];
    // Bit-identical (NaN included), except that the kept vertex may be -0 or +0.
    for (int c = 0; c < 3; ++c)
      EXPECT_TRUE(p[c] == q[c] || (std::isnan(p[c]) && std::isnan(q[c]))) << "vertex " << i;
  }
  for (std::size_t f = 0; f < a.triangles.size(); ++f) EXPECT_EQ(a.triangles[f], b.triangles[f]) << "face " << f;
}

TEST(Weld, ExactMatchesBruteForceOnRandomSoups) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    const std::size_t distinct = 5 + seed * 13;
    TriangleSoup soup = random_soup(rng, distinct, 3 * distinct, 0.0);
    const TriangleSoup expected = reference_weld(soup, 0.0);
    const std::size_t before = soup.positions.size();
    const WeldResult r = weld_vertices(soup);
    EXPECT_EQ(r.vertices_before, before);
    EXPECT_EQ(r.vertices_after, soup.positions.size());
    EXPECT_LE(soup.positions.size(), distinct);
    expect_same_soup(soup, expected);
  }
}

TEST(Weld, ExactDoesNotMergeNearbyPoints) {
  // Points one ulp apart are different positions.
  TriangleSoup soup;
  const double x = 0.1;
  soup.positions = {{x, 0, 0}, {std::nextafter(x, 1.0), 0, 0}, {x, 0, 0}};
  soup.triangles = {{0, 1, 2}};
  weld_vertices(soup);
  EXPECT_EQ(soup.positions.size(), 2u);
  EXPECT_EQ(soup.triangles[0], (Triangle{0, 1, 0}));
}

TEST(Weld, SignedZerosAreOnePosition) {
  TriangleSoup soup;
  soup.positions = {{0.0, -0.0, 1}, {-0.0, 0.0, 1}, {1, 1, 1}, {-0.0, -0.0, 1}};
  soup.triangles = {{0, 2, 1}, {3, 2, 0}};
  weld_vertices(soup);
  EXPECT_EQ(soup.positions.size(), 2u);
  EXPECT_EQ(soup.triangles[0], (Triangle{0, 1, 0}));
  EXPECT_EQ(soup.triangles[1], (Triangle{0, 1, 0}));
}

TEST(Weld, NonFinitePositionsAreNeverMerged) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (double tol : {0.0, 0.5}) {
    TriangleSoup soup;
    soup.positions = {{nan, 0, 0}, {nan, 0, 0}, {inf, 0, 0}, {inf, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    soup.triangles = {{0, 1, 4}, {2, 3, 5}};
    weld_vertices(soup, tol);
    EXPECT_EQ(soup.positions.size(), 5u) << "tolerance " << tol;
    EXPECT_EQ(soup.triangles[0], (Triangle{0, 1, 4}));
    EXPECT_EQ(soup.triangles[1], (Triangle{2, 3, 4}));
  }
}

TEST(Weld, KeepsFirstOccurrenceOrderAndUnreferencedVertices) {
  TriangleSoup soup;
  soup.positions = {{5, 0, 0}, {1, 0, 0}, {5, 0, 0}, {9, 9, 9}, {1, 0, 0}, {2, 0, 0}};
  soup.triangles = {{4, 2, 5}};
  weld_vertices(soup);
  ASSERT_EQ(soup.positions.size(), 4u);
  EXPECT_EQ(soup.positions[0], (Vec3{5, 0, 0}));
  EXPECT_EQ(soup.positions[1], (Vec3{1, 0, 0}));
  EXPECT_EQ(soup.positions[2], (Vec3{9, 9, 9}));  // unreferenced, kept for validation
  EXPECT_EQ(soup.positions[3], (Vec3{2, 0, 0}));
  EXPECT_EQ(soup.triangles[0], (Triangle{1, 0, 3}));
}

TEST(Weld, OutOfRangeIndicesStayOutOfRange) {
  TriangleSoup soup;
  soup.positions = {{0, 0, 0}, {0, 0, 0}, {1, 0, 0}};
  soup.triangles = {{0, 2, 7}};
  weld_vertices(soup);
  EXPECT_EQ(soup.positions.size(), 2u);
  EXPECT_GE(soup.triangles[0][2], soup.positions.size());
}

TEST(Weld, ToleranceMatchesBruteForceOnRandomSoups) {
  // Jitter well below the tolerance (clusters merge back), comparable to it (the greedy
  // order matters: the reference decides), and well above it (few merges).
  const double tol = 1e-3;
  for (double jitter : {1e-5, 4e-4, 1e-3, 1e-2}) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      std::mt19937_64 rng(seed * 977 + std::uint64_t(jitter * 1e6));
      const std::size_t distinct = 20 + seed * 20;
      TriangleSoup soup = random_soup(rng, distinct, 2 * distinct, jitter, /*scale=*/0.05);
      const TriangleSoup expected = reference_weld(soup, tol);
      weld_vertices(soup, tol);
      expect_same_soup(soup, expected);
    }
  }
}

TEST(Weld, ToleranceMergesAcrossGridCells) {
  // Two points closer than the tolerance on opposite sides of a cell border (x = 0),
  // and a pair just farther than the tolerance that must stay apart.
  const double tol = 0.1;
  TriangleSoup soup;
  soup.positions = {{-0.01, 0, 0}, {0.01, 0, 0}, {1.0, 0, 0}, {1.0 + 0.1000001, 0, 0}};
  soup.triangles = {{0, 1, 2}, {1, 2, 3}};
  weld_vertices(soup, tol);
  ASSERT_EQ(soup.positions.size(), 3u);
  EXPECT_EQ(soup.positions[0].x, -0.01);  // the representative is the first in file order
  EXPECT_EQ(soup.triangles[0], (Triangle{0, 0, 1}));
  EXPECT_EQ(soup.triangles[1], (Triangle{0, 1, 2}));
}

TEST(Weld, ToleranceIsDeterministicAndGreedy) {
  // A chain a - b - c with |ab| < tol, |bc| < tol, |ac| > tol: b joins a; c is compared
  // with the representative a only, so it stays. File order decides, not geometry.
  TriangleSoup soup;
  soup.positions = {{0, 0, 0}, {0.8, 0, 0}, {1.6, 0, 0}};
  soup.triangles = {{0, 1, 2}};
  weld_vertices(soup, 1.0);
  ASSERT_EQ(soup.positions.size(), 2u);
  EXPECT_EQ(soup.triangles[0], (Triangle{0, 0, 1}));
}

TEST(Weld, RefusesBadTolerance) {
  TriangleSoup soup;
  soup.positions = {{0, 0, 0}};
  for (double tol : {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    try {
      weld_vertices(soup, tol);
      ADD_FAILURE() << "tolerance " << tol << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("tolerance"), std::string::npos) << e.what();
    }
  }
}

TEST(Weld, HugeCoordinatesWithTinyToleranceStayCorrect) {
  // x / tol overflows the cell index range: cells are clamped, distances still exact.
  TriangleSoup soup;
  soup.positions = {{1e300, 0, 0}, {1e300, 0, 0}, {-1e300, 0, 0}, {2e300, 0, 0}};
  soup.triangles = {{0, 1, 2}, {1, 2, 3}};
  weld_vertices(soup, 1e-300);
  EXPECT_EQ(soup.positions.size(), 3u);
}

}  // namespace
}  // namespace gg
