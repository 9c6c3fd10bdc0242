// Synthetic triangle soups for the validation and repair tests: clean closed meshes
// (tetrahedron, cube, icosahedron, subdivided sphere), an open grid, and helpers to put
// disjoint copies side by side. Header-only; used by the validation, repair,
// connectivity and curvature tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/soup.h"
#include "mesh/validate.h"

namespace gg::test {

// Outward (counter-clockwise seen from outside) regular tetrahedron.
inline TriangleSoup tetrahedron() {
  return {{{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}}, {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}}};
}

// Outward unit cube [0,1]^3, 12 triangles.
inline TriangleSoup cube() {
  TriangleSoup s;
  for (int i = 0; i < 8; ++i) s.positions.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  s.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},   // z = 0 (down), z = 1 (up)
                 {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},   // y = 0, y = 1
                 {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};  // x = 0, x = 1
  return s;
}

// Outward icosahedron inscribed in the unit sphere.
inline TriangleSoup icosahedron() {
  const double t = (1 + std::sqrt(5.0)) / 2, s = 1 / std::sqrt(1 + t * t);
  TriangleSoup m;
  m.positions = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (Vec3& p : m.positions) p *= s;
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  return m;
}

// Icosahedron subdivided `levels` times (each face into four), vertices on the unit
// sphere: 20 * 4^levels faces, closed, genus 0, outward.
inline TriangleSoup subdivided_sphere(int levels) {
  TriangleSoup m = icosahedron();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<Index, Index>, Index> mid;
    auto midpoint = [&](Index a, Index b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      const Index v = Index(m.positions.size());
      m.positions.push_back(normalized(m.positions[a] + m.positions[b]));
      mid.emplace(key, v);
      return v;
    };
    std::vector<Triangle> next;
    for (const Triangle& t : m.triangles) {
      const Index a = midpoint(t[0], t[1]), b = midpoint(t[1], t[2]), c = midpoint(t[2], t[0]);
      next.push_back({t[0], a, c});
      next.push_back({t[1], b, a});
      next.push_back({t[2], c, b});
      next.push_back({a, b, c});
    }
    m.triangles = std::move(next);
  }
  return m;
}

// Open planar grid of nx * ny unit squares in z = 0, each split into two triangles,
// oriented with normal +z.
inline TriangleSoup grid(int nx, int ny) {
  TriangleSoup m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) m.positions.push_back({double(i), double(j), 0});
  auto id = [&](int i, int j) { return Index(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

// Appends `part`, translated by `offset`, to `soup` (a disjoint copy).
inline void append(TriangleSoup& soup, const TriangleSoup& part, Vec3 offset = {}) {
  const Index base = Index(soup.positions.size());
  for (const Vec3& p : part.positions) soup.positions.push_back(p + offset);
  for (const Triangle& t : part.triangles) soup.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

// `a` and `b` side by side, as one soup (b's indices shifted).
inline TriangleSoup concat(TriangleSoup a, const TriangleSoup& b) {
  append(a, b);
  return a;
}

inline void flip(Triangle& t) { std::swap(t[1], t[2]); }

// Faces of `s` chosen at random, pairwise sharing no vertex (so the defects they carry
// do not interact).
inline std::vector<Index> separated_faces(const TriangleSoup& s, std::size_t k, std::mt19937& rng) {
  std::vector<Index> order(s.triangles.size());
  for (Index i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  std::set<Index> used;
  std::vector<Index> out;
  for (Index f : order) {
    if (out.size() == k) break;
    const Triangle& t = s.triangles[f];
    if (used.count(t[0]) || used.count(t[1]) || used.count(t[2])) continue;
    used.insert(t.begin(), t.end());
    out.push_back(f);
  }
  return out;
}

// A clean closed soup with k defects of one kind put in at random, and what validate()
// and repair() must say about it.
struct InjectedSoup {
  std::string kind;
  TriangleSoup soup;
  std::map<Defect, std::size_t> expected;  // every finding, with its count
  Defect checked = Defect::NonFiniteCoordinate;
  std::string first;                       // expected `first` of finding `checked`, or "" (prefix match)
  bool repairable = true;
  std::vector<std::string> repair_changes; // expected repair report, in order
};

inline std::string plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// `base` must be a clean closed outward mesh with at least 6k pairwise separated faces
// (subdivided_sphere(2) is; the inward case uses 8 copies of subdivided_sphere(1)).
inline std::vector<InjectedSoup> injected_soups(const TriangleSoup& base, std::size_t k, std::mt19937& rng) {
  std::vector<InjectedSoup> out;
  const Index nv = Index(base.positions.size());
  {  // flipped faces: each breaks its three edges
    InjectedSoup x{"flipped faces", base};
    for (Index f : separated_faces(x.soup, k, rng)) flip(x.soup.triangles[f]);
    x.expected = {{Defect::InconsistentOrientation, 3 * k}};
    x.checked = Defect::InconsistentOrientation;
    x.repair_changes = {"reoriented " + plural(k, "face", "faces")};
    out.push_back(std::move(x));
  }
  {  // duplicated faces (random rotation, random orientation). A copy with the same
     // orientation goes anywhere in the list; a reversed one after all the faces, so
     // that repair, which keeps the first of a set, keeps the original (a reversed copy
     // kept instead would also be reoriented).
    InjectedSoup x{"duplicate faces", base};
    std::vector<Triangle> copies;
    for (Index f : separated_faces(x.soup, k, rng)) copies.push_back(x.soup.triangles[f]);
    for (Triangle t : copies) {
      std::rotate(t.begin(), t.begin() + rng() % 3, t.end());
      if (rng() % 2) {
        flip(t);
        x.soup.triangles.push_back(t);
      } else {
        x.soup.triangles.insert(x.soup.triangles.begin() + (rng() % (x.soup.triangles.size() + 1)), t);
      }
    }
    x.expected = {{Defect::DuplicateFace, k}, {Defect::NonManifoldEdge, 3 * k}};
    x.checked = Defect::DuplicateFace;
    x.repair_changes = {"removed " + plural(k, "duplicate face", "duplicate faces")};
    out.push_back(std::move(x));
  }
  {  // zero-area slivers: 3 new exactly collinear vertices each (dyadic coordinates,
     // c = a + t (b - a) exactly), inserted anywhere
    InjectedSoup x{"zero-area faces", base};
    std::uniform_int_distribution<int> coord(-1000, 1000);
    for (std::size_t i = 0; i < k; ++i) {
      const Index a = Index(x.soup.positions.size());
      const Vec3 p{coord(rng) / 64.0, coord(rng) / 64.0, coord(rng) / 64.0};
      const Vec3 d{coord(rng) / 256.0, coord(rng) / 256.0, coord(rng) / 256.0 + 8};
      const double t = (rng() % 2) ? 3.0 : -5.0;
      x.soup.positions.push_back(p);
      x.soup.positions.push_back(p + d);
      x.soup.positions.push_back(p + t * d);
      x.soup.triangles.insert(x.soup.triangles.begin() + (rng() % (x.soup.triangles.size() + 1)),
                              Triangle{a, a + 1, a + 2});
    }
    x.expected = {{Defect::ZeroAreaFace, k}};
    x.checked = Defect::ZeroAreaFace;
    x.repair_changes = {"removed " + plural(k, "zero-area face", "zero-area faces"),
                        "removed " + plural(3 * k, "unreferenced vertex", "unreferenced vertices")};
    out.push_back(std::move(x));
  }
  {  // faces with a repeated vertex, and unreferenced vertices
    InjectedSoup x{"repeated vertices", base};
    for (std::size_t i = 0; i < k; ++i) {
      const Index a = Index(rng() % nv), b = Index(rng() % nv);
      Triangle t{a, a, b};
      std::rotate(t.begin(), t.begin() + rng() % 3, t.end());
      x.soup.triangles.insert(x.soup.triangles.begin() + (rng() % (x.soup.triangles.size() + 1)), t);
      x.soup.positions.push_back({double(i), 5, 5});
    }
    x.expected = {{Defect::RepeatedVertex, k}, {Defect::UnreferencedVertex, k}};
    x.checked = Defect::UnreferencedVertex;
    x.first = "vertex " + std::to_string(nv);
    x.repair_changes = {"removed " + plural(k, "face with a repeated vertex", "faces with a repeated vertex"),
                        "removed " + plural(k, "unreferenced vertex", "unreferenced vertices")};
    out.push_back(std::move(x));
  }
  {  // fins: a new triangle on k distinct edges of the mesh, whose endpoints are split
    InjectedSoup x{"fins", base};
    for (Index f : separated_faces(x.soup, k, rng)) {
      const Triangle t = x.soup.triangles[f];
      const int i = int(rng() % 3);
      const Index w = Index(x.soup.positions.size());
      x.soup.positions.push_back(2.0 * x.soup.positions[t[i]]);
      x.soup.triangles.push_back({t[i], t[(i + 1) % 3], w});
    }
    x.expected = {{Defect::NonManifoldEdge, k}};
    x.checked = Defect::NonManifoldEdge;
    x.repair_changes = {"cut " + plural(k, "non-manifold edge", "non-manifold edges") + " apart",
                        "split " + plural(2 * k, "non-manifold vertex", "non-manifold vertices") + " into " +
                            std::to_string(4 * k)};
    out.push_back(std::move(x));
  }
  {  // bow-ties: k icosahedra each pinched onto a distinct vertex of the mesh
    InjectedSoup x{"bow-ties", base};
    std::vector<Index> order(nv);
    for (Index i = 0; i < nv; ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), rng);
    const TriangleSoup ico = icosahedron();
    Index lowest = nv;
    for (std::size_t i = 0; i < k; ++i) {
      const Index target = order[i], glued = Index(rng() % 12);
      lowest = std::min(lowest, target);
      // A copy of the icosahedron whose vertex `glued` lands on `target` and is
      // replaced by it (overlapping the mesh does not matter: validation is
      // combinatorial, and the copy keeps its positive volume).
      const Vec3 offset = x.soup.positions[target] - ico.positions[glued];
      std::vector<Index> map(12);
      for (Index v = 0; v < 12; ++v) {
        if (v == glued) {
          map[v] = target;
          continue;
        }
        map[v] = Index(x.soup.positions.size());
        x.soup.positions.push_back(ico.positions[v] + offset);
      }
      for (const Triangle& t : ico.triangles) x.soup.triangles.push_back({map[t[0]], map[t[1]], map[t[2]]});
    }
    x.expected = {{Defect::NonManifoldVertex, k}};
    x.checked = Defect::NonManifoldVertex;
    x.first = "vertex " + std::to_string(lowest) + ", 2 fans";
    x.repair_changes = {"split " + plural(k, "non-manifold vertex", "non-manifold vertices") + " into " +
                        std::to_string(2 * k)};
    out.push_back(std::move(x));
  }
  {  // inward components: k of 8 disjoint spheres turned inside out
    InjectedSoup x{"inward components"};
    std::vector<int> flipped(8, 0);
    for (std::size_t i = 0; i < k; ++i) flipped[i] = 1;
    std::shuffle(flipped.begin(), flipped.end(), rng);
    const TriangleSoup small = subdivided_sphere(1);
    for (int c = 0; c < 8; ++c) {
      TriangleSoup part = small;
      if (flipped[c])
        for (Triangle& t : part.triangles) flip(t);
      append(x.soup, part, {3.0 * c, 0, 0});
    }
    const int first = int(std::find(flipped.begin(), flipped.end(), 1) - flipped.begin());
    x.expected = {{Defect::InwardOrientation, k}};
    x.checked = Defect::InwardOrientation;
    x.first = "the component of face " + std::to_string(first * 80) + ", 80 faces";
    x.repair_changes = {"flipped " + plural(k, "inward component", "inward components") + " (" +
                        plural(80 * k, "face", "faces") + ")"};
    out.push_back(std::move(x));
  }
  {  // non-finite coordinates
    InjectedSoup x{"non-finite coordinates", base};
    std::vector<Index> order(nv);
    for (Index i = 0; i < nv; ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), rng);
    const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                          -std::numeric_limits<double>::infinity()};
    for (std::size_t i = 0; i < k; ++i) x.soup.positions[order[i]][int(rng() % 3)] = bad[rng() % 3];
    x.expected = {{Defect::NonFiniteCoordinate, k}};
    x.checked = Defect::NonFiniteCoordinate;
    x.first = "vertex " + std::to_string(*std::min_element(order.begin(), order.begin() + k));
    x.repairable = false;
    out.push_back(std::move(x));
  }
  {  // out-of-range indices
    InjectedSoup x{"out-of-range indices", base};
    std::vector<Index> faces(x.soup.triangles.size());
    for (Index i = 0; i < faces.size(); ++i) faces[i] = i;
    std::shuffle(faces.begin(), faces.end(), rng);
    for (std::size_t i = 0; i < k; ++i) x.soup.triangles[faces[i]][rng() % 3] = nv + Index(rng() % 1000);
    x.expected = {{Defect::IndexOutOfRange, k}};
    x.checked = Defect::IndexOutOfRange;
    x.first = "face " + std::to_string(*std::min_element(faces.begin(), faces.begin() + k)) + ",";
    x.repairable = false;
    out.push_back(std::move(x));
  }
  return out;
}

}  // namespace gg::test
