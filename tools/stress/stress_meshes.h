// Meshes that stress the walk (docs/model.md section 6), built in code: slivers (a corner
// angle of ~1e-7..1e-5 rad), needles (one edge ~1e-6..1e-4 of the others), vertices of
// valence 3 (a point inserted in a face) and 20 (the poles below), a cone apex (positive
// angle defect) and a saddle vertex (negative defect), closed so that walks never end at
// a boundary, and one open mesh for the boundary policies. Shared by
// tools/stress/walk_stress.cpp, tests/test_walk_stress.cpp and tools/fuzz/fuzz_walk.cpp.
// Header-only, no CGAL.
#pragma once

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/soup.h"
#include "core/vec.h"
#include "surfaces/surface.h"

namespace gg::stress {

struct StressMesh {
  std::string name;
  bool closed = true;
  TriangleSoup soup;
};

inline Index add_vertex(TriangleSoup& s, const Vec3& p) {
  s.positions.push_back(p);
  return Index(s.positions.size() - 1);
}

inline Vec3 unit_normal(const TriangleSoup& s, std::size_t f) {
  const Triangle& t = s.triangles[f];
  const Vec3 a = s.positions[t[0]], b = s.positions[t[1]], c = s.positions[t[2]];
  return normalized(cross(b - a, c - a));
}

// Replaces face f = (a, b, c) by (a, b, p), (b, c, p), (c, a, p): p gets valence 3.
// Keeps the orientation as long as p projects into the triangle.
inline void split_face(TriangleSoup& s, std::size_t f, const Vec3& p) {
  const Triangle t = s.triangles[f];
  const Index q = add_vertex(s, p);
  s.triangles[f] = {t[0], t[1], q};
  s.triangles.push_back({t[1], t[2], q});
  s.triangles.push_back({t[2], t[0], q});
}

// A cap sliver on edge `edge` (corner edge -> edge+1) of face f: the new vertex at
// tan(angle) |e| / 2 from the edge's midpoint towards the opposite corner, so the face
// (a, b, p) has corner angles ~angle at a and b and ~pi - 2 angle at p; lifted by
// lift |e| along the face normal (lift != 0 gives p an angle defect).
inline void insert_sliver(TriangleSoup& s, std::size_t f, int edge, double angle, double lift) {
  Triangle& t = s.triangles[f];
  t = {t[edge], t[(edge + 1) % 3], t[(edge + 2) % 3]};  // rotate: the edge is (t0, t1)
  const Vec3 a = s.positions[t[0]], b = s.positions[t[1]], c = s.positions[t[2]];
  const Vec3 m = 0.5 * (a + b);
  const double len = norm(b - a);
  const Vec3 towards = normalized((c - m) - dot(c - m, b - a) / (len * len) * (b - a));
  split_face(s, f, m + (0.5 * len * std::tan(angle)) * towards + (lift * len) * unit_normal(s, f));
}

// Needles at corner `corner` of face f: the new vertex at frac of the way from that
// corner to the centroid, so the two faces at the corner have one edge frac * |.| long.
inline void insert_needle(TriangleSoup& s, std::size_t f, int corner, double frac, double lift) {
  const Triangle& t = s.triangles[f];
  const Vec3 a = s.positions[t[corner]];
  const Vec3 g = (s.positions[t[0]] + s.positions[t[1]] + s.positions[t[2]]) / 3.0;
  split_face(s, f, a + frac * (g - a) + (lift * frac * norm(g - a)) * unit_normal(s, f));
}

// Log-uniform in [lo, hi].
inline double log_uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo * std::pow(hi / lo, std::uniform_real_distribution<double>(0, 1)(rng));
}

// Applies slivers, needles and centroid splits to a fraction of the faces (the original
// faces only, each at most once), seeded.
struct Defects {
  double sliver_fraction = 0, needle_fraction = 0, split_fraction = 0;
  bool lift = false;  // lift the new vertices off the face (angle defects at them)
  std::vector<Index> keep;  // faces at these vertices are left alone (their valence kept)
};
inline void add_defects(TriangleSoup& s, const Defects& d, unsigned long long seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const std::size_t nf = s.triangles.size();
  for (std::size_t f = 0; f < nf; ++f) {
    const double x = u(rng);
    const int k = int(rng() % 3);
    const double lift = d.lift ? (u(rng) < 0.5 ? -1.0 : 1.0) * log_uniform(rng, 1e-7, 1e-2) : 0.0;
    bool kept = false;
    for (Index v : d.keep) kept = kept || s.triangles[f][0] == v || s.triangles[f][1] == v || s.triangles[f][2] == v;
    if (kept) continue;
    if (x < d.sliver_fraction) {
      insert_sliver(s, f, k, log_uniform(rng, 1e-7, 1e-5), lift);
    } else if (x < d.sliver_fraction + d.needle_fraction) {
      insert_needle(s, f, k, log_uniform(rng, 1e-6, 1e-4), lift);
    } else if (x < d.sliver_fraction + d.needle_fraction + d.split_fraction) {
      const Triangle& t = s.triangles[f];
      const Vec3 g = (s.positions[t[0]] + s.positions[t[1]] + s.positions[t[2]]) / 3.0;
      split_face(s, f, g + (lift * norm(s.positions[t[1]] - s.positions[t[0]])) * unit_normal(s, f));
    }
  }
}

// A closed surface of revolution-like rings with n sectors: on top a saddle pole at the
// origin over a zigzag ring (radius 1, z = +-zig alternating; the pole's angle sum
// exceeds 2 pi), then plain rings going down, closed (closed = true) by a sharp cone
// apex of valence n (angle sum ~0.45 pi); open (closed = false) at the last ring.
inline TriangleSoup saddle_cone(int n, double zig, bool closed) {
  TriangleSoup s;
  constexpr double kPi = std::numbers::pi;
  const Index pole = add_vertex(s, {0, 0, 0});
  struct Ring { double radius, z, phase; };
  const Ring rings[] = {{1.0, 0.0, 0.0}, {0.7, -1.0, 0.5}, {0.35, -2.0, 0.0}};
  std::vector<Index> first;
  for (const Ring& r : rings) {
    first.push_back(Index(s.positions.size()));
    for (int k = 0; k < n; ++k) {
      const double a = 2 * kPi * (k + r.phase) / n;
      const double z = &r == &rings[0] ? (k % 2 ? zig : -zig) : r.z;
      add_vertex(s, {r.radius * std::cos(a), r.radius * std::sin(a), z});
    }
  }
  auto at = [&](int ring, int k) { return first[ring] + Index((k + n) % n); };
  for (int k = 0; k < n; ++k) s.triangles.push_back({pole, at(0, k), at(0, k + 1)});
  for (int r = 0; r + 1 < 3; ++r)
    for (int k = 0; k < n; ++k) {
      s.triangles.push_back({at(r, k), at(r + 1, k), at(r + 1, k + 1)});
      s.triangles.push_back({at(r, k), at(r + 1, k + 1), at(r, k + 1)});
    }
  if (closed) {
    const Index apex = add_vertex(s, {0, 0, -3.5});
    for (int k = 0; k < n; ++k) s.triangles.push_back({apex, at(2, k + 1), at(2, k)});
  }
  return s;
}

// saddle_cone(20, ...)'s saddle pole and (closed) cone apex.
inline constexpr Index kSaddlePole = 0, kConeApex = 1 + 3 * 20;

// The stress set. All but the last are closed. saddle_cone keeps its poles at valence 20
// (no defects at them); in mixed_* the defects around them raise it to ~40.
inline std::vector<StressMesh> stress_meshes() {
  std::vector<StressMesh> out;
  const auto sphere = parse_surface("sphere:R=1");
  {
    TriangleSoup s = generate_mesh(*sphere, {2, false, 1});
    add_defects(s, {0.6, 0.0, 0.2, true, {}}, 11);
    out.push_back({"sliver_sphere", true, std::move(s)});
  }
  {
    TriangleSoup s = generate_mesh(*sphere, {2, false, 1});
    add_defects(s, {0.0, 0.6, 0.2, true, {}}, 12);
    out.push_back({"needle_sphere", true, std::move(s)});
  }
  {
    TriangleSoup s = saddle_cone(20, 0.35, true);
    add_defects(s, {0.0, 0.0, 0.3, false, {kSaddlePole, kConeApex}}, 13);
    out.push_back({"saddle_cone", true, std::move(s)});
  }
  {
    TriangleSoup s = saddle_cone(20, 0.35, true);
    add_defects(s, {0.3, 0.3, 0.2, true, {}}, 14);
    out.push_back({"mixed_closed", true, std::move(s)});
  }
  {
    TriangleSoup s = saddle_cone(20, 0.35, false);
    add_defects(s, {0.3, 0.3, 0.2, true, {}}, 15);
    out.push_back({"mixed_open", false, std::move(s)});
  }
  return out;
}

}  // namespace gg::stress
