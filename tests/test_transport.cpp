// Discrete parallel transport and holonomy (docs/model.md sections 2 and 5): face frames,
// the per-halfedge unfolding maps, loop holonomy against angle defects, the enclosed
// region, and the vertex-based connection. Properties over every mesh built here, every
// generated surface and every valid mesh in ../shared/meshes.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <queue>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "core/error.h"
#include "geometry/face_frames.h"
#include "geometry/face_geometry.h"  // cross_accurate, compiled here without FMA
#include "geometry/holonomy.h"
#include "geometry/transport.h"
#include "geometry/vertex_connection.h"
#include "mesh/halfedge_mesh.h"
#include "mesh/load.h"
#include "support/test_support.h"
#include "surfaces/surface.h"

namespace gg {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2 * kPi;

// Difference of two angles modulo 2 pi, in [-pi, pi].
double angle_diff(double a, double b) { return std::remainder(a - b, kTwoPi); }

// ---------------------------------------------------------------------------------
// Meshes built here (independent of the generators).

// Flip every triangle whose normal points against outward(centroid).
void orient(TriangleSoup& s, const std::function<Vec3(const Vec3&)>& outward) {
  for (auto& t : s.triangles) {
    const Vec3& a = s.positions[t[0]];
    const Vec3& b = s.positions[t[1]];
    const Vec3& c = s.positions[t[2]];
    if (dot(cross(b - a, c - a), outward((a + b + c) / 3.0)) < 0) std::swap(t[1], t[2]);
  }
}
Vec3 radial(const Vec3& p) { return p; }

TriangleSoup icosahedron() {
  const double t = (1 + std::sqrt(5.0)) / 2;
  TriangleSoup s;
  s.positions = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                 {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  s.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  orient(s, radial);
  return s;
}

// Midpoint subdivision, new vertices pushed onto the unit sphere (optionally jittered).
TriangleSoup subdivided_sphere(int levels, double jitter, unsigned seed) {
  TriangleSoup s = icosahedron();
  for (auto& p : s.positions) p = normalized(p);
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<Index, Index>, Index> mid;
    auto midpoint = [&](Index a, Index b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      s.positions.push_back(normalized(s.positions[a] + s.positions[b]));
      return mid[key] = Index(s.positions.size() - 1);
    };
    std::vector<Triangle> next;
    for (const auto& t : s.triangles) {
      const Index ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
      next.push_back({t[0], ab, ca});
      next.push_back({ab, t[1], bc});
      next.push_back({ca, bc, t[2]});
      next.push_back({ab, bc, ca});
    }
    s.triangles = std::move(next);
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  for (auto& p : s.positions) p = normalized(p + Vec3{u(rng), u(rng), u(rng)});
  return s;
}

// Latitude-longitude sphere: pole 0, rings 1..n-1 at polar angle r pi / n, pole last.
// Vertex (ring r, segment k) is 1 + (r-1) m + k.
TriangleSoup uv_sphere(int n, int m, double radius) {
  TriangleSoup s;
  s.positions.push_back({0, 0, radius});
  for (int r = 1; r < n; ++r)
    for (int k = 0; k < m; ++k) {
      const double th = r * kPi / n, ph = k * kTwoPi / m;
      s.positions.push_back({radius * std::sin(th) * std::cos(ph), radius * std::sin(th) * std::sin(ph),
                             radius * std::cos(th)});
    }
  s.positions.push_back({0, 0, -radius});
  const Index south = Index(s.positions.size() - 1);
  auto vid = [&](int r, int k) { return Index(1 + (r - 1) * m + (k % m)); };
  for (int k = 0; k < m; ++k) {
    s.triangles.push_back({0, vid(1, k), vid(1, k + 1)});
    s.triangles.push_back({south, vid(n - 1, k + 1), vid(n - 1, k)});
    for (int r = 1; r + 1 < n; ++r) {
      s.triangles.push_back({vid(r, k), vid(r + 1, k), vid(r + 1, k + 1)});
      s.triangles.push_back({vid(r, k), vid(r + 1, k + 1), vid(r, k + 1)});
    }
  }
  orient(s, radial);
  return s;
}

// Open cylinder of radius 1: rows 0..rows at z = row / rows, m segments, vertex row*m+k.
TriangleSoup cylinder(int m, int rows) {
  TriangleSoup s;
  for (int r = 0; r <= rows; ++r)
    for (int k = 0; k < m; ++k)
      s.positions.push_back({std::cos(k * kTwoPi / m), std::sin(k * kTwoPi / m), double(r) / rows});
  auto vid = [&](int r, int k) { return Index(r * m + (k % m)); };
  for (int r = 0; r < rows; ++r)
    for (int k = 0; k < m; ++k) {
      s.triangles.push_back({vid(r, k), vid(r, k + 1), vid(r + 1, k + 1)});
      s.triangles.push_back({vid(r, k), vid(r + 1, k + 1), vid(r + 1, k)});
    }
  orient(s, [](const Vec3& p) { return Vec3{p.x, p.y, 0}; });
  return s;
}

// Torus (a + b cos v)(cos u, sin u), b sin v.
TriangleSoup torus(int nu, int nv, double a, double b) {
  TriangleSoup s;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = i * kTwoPi / nu, v = j * kTwoPi / nv;
      s.positions.push_back({(a + b * std::cos(v)) * std::cos(u), (a + b * std::cos(v)) * std::sin(u), b * std::sin(v)});
    }
  auto vid = [&](int i, int j) { return Index((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      s.triangles.push_back({vid(i, j), vid(i + 1, j), vid(i + 1, j + 1)});
      s.triangles.push_back({vid(i, j), vid(i + 1, j + 1), vid(i, j + 1)});
    }
  orient(s, [a](const Vec3& p) {
    const double rho = std::hypot(p.x, p.y);
    return p - Vec3{a * p.x / rho, a * p.y / rho, 0};
  });
  return s;
}

// Flat jittered grid of n x n quads in a tilted plane through (1, 2, 3).
TriangleSoup flat_grid(int n, double jitter, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  const Vec3 ex = normalized(Vec3{1, 0.3, -0.2});
  const Vec3 ey = normalized(cross(Vec3{0.1, 0.2, 1}, ex));
  TriangleSoup s;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const bool inner = i > 0 && j > 0 && i < n && j < n;
      const double x = (i + (inner ? u(rng) : 0)) / n, y = (j + (inner ? u(rng) : 0)) / n;
      s.positions.push_back(Vec3{1, 2, 3} + x * ex + y * ey);
    }
  auto vid = [&](int i, int j) { return Index(i * (n + 1) + j); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      s.triangles.push_back({vid(i, j), vid(i + 1, j), vid(i + 1, j + 1)});
      s.triangles.push_back({vid(i, j), vid(i + 1, j + 1), vid(i, j + 1)});
    }
  return s;  // counter-clockwise in (x, y): normal ex x ey; jitter <= 0.2 folds no triangle
}

// A fan of k triangles around an apex at the origin; rim point k at angle 2 pi k / k,
// radius 1, height z(phi). Only the apex is interior.
TriangleSoup fan(int k, const std::function<double(double)>& z) {
  TriangleSoup s;
  s.positions.push_back({0, 0, 0});
  for (int i = 0; i < k; ++i) {
    const double ph = i * kTwoPi / k;
    s.positions.push_back({std::cos(ph), std::sin(ph), z(ph)});
  }
  for (int i = 0; i < k; ++i) s.triangles.push_back({0, Index(1 + i), Index(1 + (i + 1) % k)});
  return s;
}

struct NamedMesh {
  std::string name;
  HalfedgeMesh mesh;
};

std::vector<NamedMesh> built_meshes() {
  std::vector<NamedMesh> out;
  auto add = [&](std::string name, TriangleSoup s) { out.push_back({std::move(name), HalfedgeMesh::build(std::move(s))}); };
  add("icosahedron", icosahedron());
  add("icosphere-2", subdivided_sphere(2, 0.0, 1));
  add("icosphere-3-jittered", subdivided_sphere(3, 0.02, 2));
  add("uv-sphere-8x12", uv_sphere(8, 12, 2.0));
  add("cylinder", cylinder(16, 6));
  add("torus", torus(24, 12, 2.0, 0.7));
  add("flat-grid", flat_grid(8, 0.2, 3));
  add("cone-fan-sharp", fan(6, [](double) { return -8.0; }));        // defect close to 2 pi
  add("cone-fan", fan(7, [](double) { return -0.6; }));
  add("saddle-fan", fan(12, [](double ph) { return 0.5 * std::cos(2 * ph); }));
  add("saddle-fan-wild", fan(24, [](double ph) { return 2.0 * std::cos(5 * ph); }));  // defect < -pi
  return out;
}

// Generated surfaces (surfaces/surface.h), regular and jittered.
std::vector<NamedMesh> generated_meshes() {
  const std::vector<std::pair<std::string, int>> specs = {
      {"sphere:R=1", 2},        {"sphere:R=2", 3},         {"ellipsoid:a=1,b=1.5,c=2", 2},
      {"torus:a=2,b=1", 16},    {"cylinder:r=1,h=2", 12}, {"cone:r=1,h=2", 12},
      {"saddle:c=1,size=1", 10}, {"catenoid:c=1,h=1", 12}, {"plane:size=1", 8}};
  std::vector<NamedMesh> out;
  for (const auto& [spec, res] : specs)
    for (bool irregular : {false, true}) {
      GenerateOptions o;
      o.resolution = res;
      o.irregular = irregular;
      o.seed = 7;
      out.push_back({spec + (irregular ? " irregular" : ""), HalfedgeMesh::build(generate_mesh(*parse_surface(spec), o))});
    }
  return out;
}

std::vector<NamedMesh> all_small_meshes() {
  std::vector<NamedMesh> a = built_meshes(), b = generated_meshes();
  for (auto& m : b) a.push_back(std::move(m));
  return a;
}

// The valid meshes of ../shared/meshes with fewer than 12000 vertices (refused ones are
// the loader's business, tested in test_load); empty without ../shared.
std::vector<NamedMesh> small_shared_meshes() {
  std::vector<NamedMesh> out;
  for (const auto& path : test::shared_mesh_files()) {
    try {
      LoadedMesh lm = load_mesh(path);
      if (lm.mesh.num_vertices() < 12000) out.push_back({path.filename().string(), std::move(lm.mesh)});
    } catch (const InputError&) {
    }
  }
  return out;
}

std::vector<NamedMesh> small_and_shared_meshes() {
  std::vector<NamedMesh> a = all_small_meshes(), b = small_shared_meshes();
  for (auto& m : b) a.push_back(std::move(m));
  return a;
}

// Angle defect per vertex computed here, face by face (not through the library's
// traversal); boundary vertices get NaN.
std::vector<double> test_angle_defects(const HalfedgeMesh& m) {
  std::vector<double> sum(m.num_vertices(), 0.0);
  for (Index f = 0; f < m.num_faces(); ++f) {
    const Triangle& t = m.triangle(f);
    for (int i = 0; i < 3; ++i) {
      const Vec3& p = m.position(t[i]);
      const Vec3 a = m.position(t[(i + 1) % 3]) - p, b = m.position(t[(i + 2) % 3]) - p;
      sum[t[i]] += std::atan2(norm(cross(a, b)), dot(a, b));
    }
  }
  std::vector<double> d(m.num_vertices());
  for (Index v = 0; v < m.num_vertices(); ++v)
    d[v] = m.is_boundary_vertex(v) || m.is_isolated_vertex(v) ? std::nan("") : kTwoPi - sum[v];
  return d;
}

long euler_characteristic(const HalfedgeMesh& m) {
  long nv = 0;
  for (Index v = 0; v < m.num_vertices(); ++v) nv += !m.is_isolated_vertex(v);
  return nv - long(m.num_edges()) + long(m.num_faces());
}

// The loops of faces bounding a vertex set S: the faces with vertices on both sides,
// each crossing into the next through an edge with one end in S, travelling with S on
// the left (head of each crossed halfedge in S). One cycle per boundary curve of S.
std::vector<std::vector<Index>> boundary_loops_of(const HalfedgeMesh& m, const std::vector<char>& in_s) {
  std::vector<std::vector<Index>> loops;
  std::vector<char> used(m.num_faces(), 0);
  auto exit_of = [&](Index f) {  // the halfedge of f from outside S into S
    for (int i = 0; i < 3; ++i) {
      const Index h = HalfedgeMesh::halfedge(f, i);
      if (!in_s[m.tail(h)] && in_s[m.head(h)]) return h;
    }
    return kInvalidIndex;
  };
  for (Index f0 = 0; f0 < m.num_faces(); ++f0) {
    if (used[f0] || exit_of(f0) == kInvalidIndex) continue;
    std::vector<Index> loop;
    Index f = f0;
    bool ok = true;
    do {
      used[f] = 1;
      loop.push_back(f);
      const Index h = exit_of(f);
      if (m.is_boundary_halfedge(m.twin(h))) { ok = false; break; }
      f = m.face(m.twin(h));
    } while (f != f0);
    if (ok) loops.push_back(loop);
  }
  return loops;
}

// Vertices within graph distance `radius` of v.
std::vector<char> vertex_ball(const HalfedgeMesh& m, Index v, int radius) {
  std::vector<int> dist(m.num_vertices(), -1);
  std::queue<Index> q;
  dist[v] = 0;
  q.push(v);
  while (!q.empty()) {
    const Index u = q.front();
    q.pop();
    if (dist[u] == radius) continue;
    m.for_each_outgoing(u, [&](Index h) {
      for (Index w : {m.head(h), m.tail(m.prev(h))})
        if (dist[w] < 0) { dist[w] = dist[u] + 1; q.push(w); }
    });
  }
  std::vector<char> in(m.num_vertices(), 0);
  for (Index u = 0; u < m.num_vertices(); ++u) in[u] = dist[u] >= 0;
  return in;
}

// ---------------------------------------------------------------------------------
// Face frames.

TEST(FaceFrames, CornersReproduceTheTriangleAndFramesAreOrthonormal) {
  for (const auto& [name, m] : small_and_shared_meshes()) {
    const FaceFrames fr = FaceFrames::build(m);
    for (Index f = 0; f < m.num_faces(); ++f) {
      const Triangle& t = m.triangle(f);
      const double scale = norm(m.position(t[1]) - m.position(t[0])) + norm(m.position(t[2]) - m.position(t[0]));
      // Orthonormal, right-handed: e_x, e_y, n to a few ulps.
      EXPECT_NEAR(norm(fr.x_axis(f)), 1, 1e-15);
      EXPECT_NEAR(norm(fr.y_axis(f)), 1, 1e-15);
      EXPECT_NEAR(dot(fr.x_axis(f), fr.y_axis(f)), 0, 1e-15);
      EXPECT_NEAR(norm(cross(fr.x_axis(f), fr.y_axis(f)) - fr.normal(f)), 0, 1e-15);
      EXPECT_EQ(fr.corner(f, 0), Complex(0, 0));
      EXPECT_EQ(fr.corner(f, 1).imag(), 0.0);
      EXPECT_GT(fr.corner(f, 2).imag(), 0.0) << name << " face " << f << " not counter-clockwise";
      // Back to 3D through the frame: origin + x e_x + y e_y rounds at the scale of the
      // coordinates, |p0| + the face size; a few ulps of that.
      const double tol3d = 1e-15 * (norm(m.position(t[0])) + scale);
      for (int i = 0; i < 3; ++i)
        EXPECT_LT(norm(fr.to_3d(f, fr.corner(f, i)) - m.position(t[i])), tol3d) << name << " " << f;
      EXPECT_NEAR(fr.area(f), 0.5 * fr.corner(f, 1).real() * fr.corner(f, 2).imag(), 1e-15 * fr.area(f));
    }
  }
}

// face_frame has an FMA clone that the loader picks on a CPU with FMA (geometry/
// face_frames.cpp). This file is compiled without FMA, so cross_accurate here calls libm's
// fma: the normal, area and corner 2 built on it must equal the library's bit for bit,
// on triangles where the error-free products matter (needles, far from the origin).
TEST(FaceFrames, TheFmaCloneGivesTheBitsOfLibmFma) {
  const bool fma = __builtin_cpu_supports("fma");
  RecordProperty("cpu_has_fma", fma ? "yes (the FMA clone was tested)" : "no (the default clone)");
  std::mt19937_64 rng(1616);
  std::uniform_real_distribution<double> u(-1, 1);
  const auto point = [&](double scale) { return Vec3{u(rng), u(rng), u(rng)} * scale; };
  const auto same = [](const Vec3& a, const Vec3& b) {
    return std::bit_cast<std::uint64_t>(a.x) == std::bit_cast<std::uint64_t>(b.x) &&
           std::bit_cast<std::uint64_t>(a.y) == std::bit_cast<std::uint64_t>(b.y) &&
           std::bit_cast<std::uint64_t>(a.z) == std::bit_cast<std::uint64_t>(b.z);
  };
  int checked = 0;
  for (int k = 0; k < 60000; ++k) {
    const Vec3 offset = point(k % 3 == 0 ? 1e6 : 1.0);
    const Vec3 p0 = offset + point(1), p1 = offset + point(1);
    // A third of them needles: p2 within 1e-9 of the segment p0 p1.
    const Vec3 p2 = k % 3 == 1 ? p0 + (p1 - p0) * (0.5 + 0.5 * u(rng)) + point(1e-9) : offset + point(1);
    const FaceFrame fr = face_frame(p0, p1, p2);
    const Vec3 c = cross_accurate(p0, p1, p2);
    const double twice_area = norm(c), len0 = norm(p1 - p0);
    if (!(twice_area > 0 && len0 > 0)) continue;
    ASSERT_TRUE(same(fr.normal, c / twice_area)) << "triangle " << k;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(fr.area), std::bit_cast<std::uint64_t>(0.5 * twice_area)) << k;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(fr.corner[2].imag()), std::bit_cast<std::uint64_t>(twice_area / len0))
        << k;
    ++checked;
  }
  EXPECT_GT(checked, 59000);
}

// ---------------------------------------------------------------------------------
// The per-halfedge maps.

TEST(FaceTransport, MapsAreIsometriesWithExactInversesAndUnfoldTheSharedEdge) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const auto& [name, m] : small_and_shared_meshes()) {
    const FaceFrames fr = FaceFrames::build(m);
    const FaceTransport tr = FaceTransport::build(m, fr);
    for (Index h = 0; h < m.num_interior_halfedges(); ++h) {
      const Index ht = m.twin(h);
      if (m.is_boundary_halfedge(ht)) {
        EXPECT_FALSE(tr.has_map(h));
        continue;
      }
      ASSERT_TRUE(tr.has_map(h));
      const Index f = h / 3, g = ht / 3;
      const int i = int(h % 3), j = int(ht % 3);
      // Frame coordinates carry a rounding of a few ulps of the face's size (its corners
      // sit at up to the face diameter from corner 0), so "relative" means relative to
      // the larger of the two faces' diameters.
      double len = 0;
      for (int k = 0; k < 3; ++k)
        len = std::max({len, std::abs(fr.corner(f, k) - fr.corner(f, (k + 1) % 3)),
                        std::abs(fr.corner(g, k) - fr.corner(g, (k + 1) % 3))});
      // A rotation: unit modulus to a few ulps; twice across is the identity.
      EXPECT_NEAR(std::abs(tr.rotation(h)), 1.0, 1e-15);
      EXPECT_LT(std::abs(tr.rotation(ht) * tr.rotation(h) - 1.0), 1e-15);
      EXPECT_LT(std::abs(std::polar(1.0, tr.rotation_angle(h)) - tr.rotation(h)), 1e-15);
      EXPECT_LT(std::abs(angle_diff(tr.rotation_angle(h), -tr.rotation_angle(ht))), 1e-15);
      // The shared edge's endpoints land on the neighbour's corners (1e-14 relative).
      EXPECT_LT(std::abs(tr.map_point(h, fr.corner(f, i)) - fr.corner(g, (j + 1) % 3)), 1e-14 * len) << name;
      EXPECT_LT(std::abs(tr.map_point(h, fr.corner(f, (i + 1) % 3)) - fr.corner(g, j)), 1e-14 * len) << name;
      // Unfolding, not folding: f's third corner lands on the other side of the edge
      // from g's third corner.
      const Complex a = fr.corner(g, (j + 1) % 3), d = fr.corner(g, j) - a;
      const Complex third_f = tr.map_point(h, fr.corner(f, (i + 2) % 3)), third_g = fr.corner(g, (j + 2) % 3);
      EXPECT_LT((std::conj(d) * (third_f - a)).imag() * (std::conj(d) * (third_g - a)).imag(), 0.0) << name;
      // Isometry: lengths and angles of random vectors kept; and across and back is the
      // identity for points (1e-14 relative to the face size).
      const Complex p{u(rng) * len, u(rng) * len}, w1{u(rng), u(rng)}, w2{u(rng), u(rng)};
      const Complex v1 = tr.map_vector(h, w1), v2 = tr.map_vector(h, w2);
      EXPECT_NEAR(std::abs(v1), std::abs(w1), 1e-15);
      EXPECT_NEAR((std::conj(v1) * v2).real(), (std::conj(w1) * w2).real(), 1e-15);
      EXPECT_NEAR((std::conj(v1) * v2).imag(), (std::conj(w1) * w2).imag(), 1e-15);
      EXPECT_LT(std::abs(tr.map_point(ht, tr.map_point(h, p)) - p), 1e-14 * len);
      EXPECT_LT(std::abs(tr.map_vector(ht, tr.map_vector(h, w1)) - w1), 1e-14);
      // Levi-Civita across the edge, checked in 3D: the edge direction maps to itself,
      // and n_f x edge (f's in-plane normal of the edge) to n_g x edge.
      const Vec3 e3 = normalized(m.position(m.head(h)) - m.position(m.tail(h)));
      EXPECT_LT(std::abs(tr.map_vector(h, fr.vector_to_2d(f, e3)) - fr.vector_to_2d(g, e3)), 1e-14);
      EXPECT_LT(std::abs(tr.map_vector(h, fr.vector_to_2d(f, cross(fr.normal(f), e3))) -
                         fr.vector_to_2d(g, cross(fr.normal(g), e3))),
                1e-14);
    }
  }
}

// ---------------------------------------------------------------------------------
// Holonomy around one-rings: Theta_v mod 2 pi.

void check_one_rings(const std::string& name, const HalfedgeMesh& m, bool with_region, int& checked,
                     double& max_error) {
  const FaceFrames fr = FaceFrames::build(m);
  const FaceTransport tr = FaceTransport::build(m, fr);
  const std::vector<double> defect = test_angle_defects(m);
  for (Index v = 0; v < m.num_vertices(); ++v) {
    if (m.is_boundary_vertex(v) || m.is_isolated_vertex(v)) continue;
    const LoopHolonomy h = vertex_ring_holonomy(m, fr, tr, v, with_region);
    ASSERT_GT(h.holonomy, -kPi);
    ASSERT_LE(h.holonomy, kPi);
    // 1e-12: the product of ~6-20 unit rotations and the sum of as many corner angles
    // each carry a few ulps of pi; 1e-12 leaves three orders of margin.
    max_error = std::max(max_error, std::abs(angle_diff(h.holonomy, defect[v])));
    ASSERT_LT(std::abs(angle_diff(h.holonomy, defect[v])), 1e-12)
        << name << " vertex " << v << ": holonomy " << h.holonomy << ", defect " << defect[v];
    if (with_region) {
      ASSERT_TRUE(h.encloses_disk) << name << " vertex " << v << ": " << h.region_note;
      ASSERT_EQ(h.enclosed_vertices, std::vector<Index>{v});
      ASSERT_NEAR(h.unwrapped, defect[v], 1e-12) << name << " vertex " << v;
      ASSERT_NEAR(h.enclosed_angle_defect, defect[v], 1e-12) << name << " vertex " << v;
    }
    ++checked;
  }
}

TEST(Holonomy, OneRingEqualsAngleDefectOnBuiltAndGeneratedMeshes) {
  int checked = 0;
  double max_error = 0;
  for (const auto& [name, m] : all_small_meshes()) check_one_rings(name, m, true, checked, max_error);
  std::printf("  %d one-rings, max |holonomy - defect| mod 2 pi = %.3e\n", checked, max_error);
  EXPECT_GT(checked, 3000);
}

TEST(Holonomy, SignIsPositiveForAPositivelyCurvedVertex) {
  // Cone apex with corner angles summing to less than 2 pi (rim below the apex, faces
  // counter-clockwise seen from +z, so the normals point up), its one-ring traversed
  // counter-clockwise seen from the normal: holonomy = +Theta_v > 0.
  const HalfedgeMesh m = HalfedgeMesh::build(fan(7, [](double) { return -0.6; }));
  const FaceFrames fr = FaceFrames::build(m);
  const FaceTransport tr = FaceTransport::build(m, fr);
  ASSERT_GT(fr.normal(0).z, 0);
  const LoopHolonomy h = vertex_ring_holonomy(m, fr, tr, 0);
  EXPECT_GT(h.holonomy, 0.1);
  EXPECT_NEAR(h.holonomy, test_angle_defects(m)[0], 1e-12);
  // Traversed clockwise: the negative.
  std::vector<Index> cw = h.faces;
  std::reverse(cw.begin(), cw.end());
  EXPECT_NEAR(loop_holonomy(m, fr, tr, cw).holonomy, -h.holonomy, 1e-12);
}

TEST(Holonomy, UnwrapsDefectsBeyondPi) {
  // A sharp cone (defect near 2 pi) and a wild saddle (defect about -16): the principal
  // holonomy wraps, the unwrapped one does not.
  for (const auto& [soup, sign] : {std::pair{fan(6, [](double) { return -8.0; }), 1.0},
                                   std::pair{fan(24, [](double ph) { return 2.0 * std::cos(5 * ph); }), -1.0}}) {
    const HalfedgeMesh m = HalfedgeMesh::build(soup);
    const FaceFrames fr = FaceFrames::build(m);
    const FaceTransport tr = FaceTransport::build(m, fr);
    const double defect = test_angle_defects(m)[0];
    ASSERT_GT(sign * defect, kPi);
    const LoopHolonomy h = vertex_ring_holonomy(m, fr, tr, 0);
    std::printf("  defect %.12f: holonomy %.12f, unwrapped %.12f\n", defect, h.holonomy, h.unwrapped);
    EXPECT_GT(std::abs(h.holonomy - defect), kPi);  // wrapped into (-pi, pi]
    EXPECT_LT(std::abs(angle_diff(h.holonomy, defect)), 1e-12);
    EXPECT_NEAR(h.unwrapped, defect, 1e-12);  // the saddle winds more than twice
  }
}

TEST(Holonomy, OneRingEqualsAngleDefectOnSharedMeshes) {
  GG_REQUIRE_SHARED_MESHES();
  int loaded = 0, checked = 0;
  double max_error = 0;
  for (const auto& path : test::shared_mesh_files()) {
    LoadedMesh lm;
    try {
      lm = load_mesh(path);
    } catch (const InputError&) {
      continue;  // refused meshes are the loader's business (test_load)
    }
    ++loaded;
    // The enclosed region costs O(V) per vertex: check it on the small meshes only.
    double mesh_error = 0;
    check_one_rings(path.filename().string(), lm.mesh, lm.mesh.num_vertices() < 3000, checked, mesh_error);
    std::printf("  %s: %u vertices, max |holonomy - defect| mod 2 pi = %.3e\n", path.filename().c_str(),
                lm.mesh.num_vertices(), mesh_error);
    max_error = std::max(max_error, mesh_error);
  }
  std::printf("  %d one-rings, max |holonomy - defect| mod 2 pi = %.3e\n", checked, max_error);
  EXPECT_GT(loaded, 3);
  EXPECT_GT(checked, 100000);
}

// ---------------------------------------------------------------------------------
// Loops around vertex balls: the enclosed defect sum, unwrapped.

TEST(Holonomy, LoopAroundAVertexBallEqualsItsEnclosedDefectSum) {
  std::mt19937 rng(5);
  int disks = 0, complements = 0;
  double max_error = 0;
  for (const auto& [name, m] : all_small_meshes()) {
    const FaceFrames fr = FaceFrames::build(m);
    const FaceTransport tr = FaceTransport::build(m, fr);
    const std::vector<double> defect = test_angle_defects(m);
    const long chi = euler_characteristic(m);
    bool closed = true;
    for (Index v = 0; v < m.num_vertices(); ++v) closed = closed && !m.is_boundary_vertex(v);
    std::uniform_int_distribution<Index> pick(0, m.num_vertices() - 1);
    for (int trial = 0; trial < 12; ++trial) {
      const Index v0 = pick(rng);
      const int radius = 1 + trial % 4;
      std::vector<char> in_s = vertex_ball(m, v0, radius);
      const auto loops = boundary_loops_of(m, in_s);
      if (loops.size() != 1) continue;  // S touches the boundary, or has holes
      double sum = 0;
      std::vector<Index> s_list;
      bool touches_boundary = false;
      for (Index v = 0; v < m.num_vertices(); ++v)
        if (in_s[v]) {
          s_list.push_back(v);
          touches_boundary = touches_boundary || m.is_boundary_vertex(v);
          sum += defect[v];
        }
      const LoopHolonomy h = loop_holonomy(m, fr, tr, loops[0]);
      // The single boundary cycle of S: holonomy = sum of S's defects mod 2 pi, by
      // Gauss-Bonnet for S (any topology). 1e-12: |S| < 100 terms of a few ulps.
      if (!touches_boundary) EXPECT_LT(std::abs(angle_diff(h.holonomy, sum)), 1e-12) << name << " v0 " << v0;
      if (!h.encloses_disk) continue;
      ++disks;
      EXPECT_EQ(h.enclosed_vertices, s_list) << name;
      EXPECT_NEAR(h.enclosed_angle_defect, sum, 1e-12) << name;
      EXPECT_NEAR(h.unwrapped, sum, 1e-12) << name;
      max_error = std::max(max_error, std::abs(h.unwrapped - sum));
      EXPECT_NEAR(h.unwrapped, kTwoPi - h.total_turning, 1e-12) << name;  // discrete Gauss-Bonnet
      // The other way round encloses the complement: a disk only on a sphere, then the
      // two add up to 2 pi chi = 4 pi.
      std::vector<Index> rev = loops[0];
      std::reverse(rev.begin(), rev.end());
      const LoopHolonomy hr = loop_holonomy(m, fr, tr, rev);
      EXPECT_NEAR(angle_diff(hr.holonomy, -h.holonomy), 0, 1e-12);
      if (closed && chi == 2) {
        EXPECT_TRUE(hr.encloses_disk) << name << ": " << hr.region_note;
        EXPECT_NEAR(hr.unwrapped + h.unwrapped, 4 * kPi, 1e-11) << name;
        ++complements;
      } else {
        EXPECT_FALSE(hr.encloses_disk) << name;
      }
    }
  }
  std::printf("  %d disk loops (%d with the complement too), max |unwrapped - enclosed defect| = %.3e\n", disks,
              complements, max_error);
  EXPECT_GT(disks, 100);
  EXPECT_GT(complements, 30);
}

// A latitude band of a latitude-longitude sphere: the enclosed defect (north cap) is
// exact to rounding and converges to the smooth cap's total curvature 2 pi (1 - cos th)
// at the band's midline th.
TEST(Holonomy, LatitudeBandOfASphereConvergesToTheCapArea) {
  double previous_error = 0;
  for (int level = 0; level < 4; ++level) {
    const int n = 6 << level, m_seg = 2 * n;  // polar angle step pi/n
    const HalfedgeMesh m = HalfedgeMesh::build(uv_sphere(n, m_seg, 1.0));
    const FaceFrames fr = FaceFrames::build(m);
    const FaceTransport tr = FaceTransport::build(m, fr);
    const std::vector<double> defect = test_angle_defects(m);
    const int top_rings = n / 3;  // cap: pole and rings 1 .. n/3 - 1; band up to pi/3
    std::vector<char> cap(m.num_vertices(), 0);
    cap[0] = 1;
    for (int r = 1; r < top_rings; ++r)
      for (int k = 0; k < m_seg; ++k) cap[1 + (r - 1) * m_seg + k] = 1;
    const auto loops = boundary_loops_of(m, cap);
    ASSERT_EQ(loops.size(), 1u);
    ASSERT_EQ(loops[0].size(), std::size_t(2 * m_seg));
    const LoopHolonomy h = loop_holonomy(m, fr, tr, loops[0]);
    ASSERT_TRUE(h.encloses_disk) << h.region_note;
    double sum = 0;
    for (Index v = 0; v < m.num_vertices(); ++v)
      if (cap[v]) sum += defect[v];
    EXPECT_NEAR(h.unwrapped, sum, 1e-12);
    EXPECT_NEAR(h.enclosed_angle_defect, sum, 1e-12);
    const double th_mid = (top_rings - 0.5) * kPi / n;
    const double smooth = kTwoPi * (1 - std::cos(th_mid));
    const double error = std::abs(h.unwrapped - smooth);
    std::printf("  band at %.4f rad, %d faces: unwrapped holonomy %.12f, smooth %.12f, error %.3e\n", th_mid,
                int(loops[0].size()), h.unwrapped, smooth, error);
    // The band is a chordal frustum whose slant is parallel to the midline's tangent;
    // only the polygonal longitude (m segments) differs from the smooth cap: O(h^2),
    // so each halving of h divides the error by about 4. Require better than 3.5.
    if (level > 0) EXPECT_LT(error, previous_error / 3.5) << "level " << level;
    previous_error = error;
  }
  EXPECT_LT(previous_error, 1e-2);
}

TEST(Holonomy, FlatMeshHasZeroHolonomyForEveryLoop) {
  const HalfedgeMesh m = HalfedgeMesh::build(flat_grid(12, 0.2, 9));
  const FaceFrames fr = FaceFrames::build(m);
  const FaceTransport tr = FaceTransport::build(m, fr);
  std::mt19937 rng(21);
  std::uniform_int_distribution<Index> pick(0, m.num_faces() - 1);
  // Random closed loops: a random walk of faces, closed by a shortest path back.
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Index> loop{pick(rng)};
    const int steps = 3 + trial % 40;
    for (int s = 0; s < steps; ++s) {
      std::vector<Index> nb;
      for (int i = 0; i < 3; ++i) {
        const Index g = m.face(m.twin(HalfedgeMesh::halfedge(loop.back(), i)));
        if (g != kInvalidIndex && (loop.size() < 2 || g != loop[loop.size() - 2])) nb.push_back(g);
      }
      if (nb.empty()) nb.push_back(loop[loop.size() - 2]);  // a corner face: back out
      loop.push_back(nb[rng() % nb.size()]);
    }
    // BFS from the last face back to the first.
    std::vector<Index> parent(m.num_faces(), kInvalidIndex);
    std::queue<Index> q;
    q.push(loop.back());
    parent[loop.back()] = loop.back();
    while (!q.empty() && parent[loop.front()] == kInvalidIndex) {
      const Index f = q.front();
      q.pop();
      for (int i = 0; i < 3; ++i) {
        const Index g = m.face(m.twin(HalfedgeMesh::halfedge(f, i)));
        if (g != kInvalidIndex && parent[g] == kInvalidIndex) { parent[g] = f; q.push(g); }
      }
    }
    std::vector<Index> back;
    for (Index f = parent[loop.front()]; f != loop.back(); f = parent[f]) back.push_back(f);
    std::reverse(back.begin(), back.end());  // from just after loop.back() to just before front
    std::vector<Index> path = loop;
    path.insert(path.end(), back.begin(), back.end());
    // As a closed trajectory (repeats where the walk and the path back meet collapse).
    const LoopHolonomy h = trajectory_holonomy(m, fr, tr, [&] { auto p = path; p.push_back(p.front()); return p; }());
    // 1e-12: at most ~100 unit-rotation products of a few ulps each.
    EXPECT_LT(std::abs(h.holonomy), 1e-12) << "trial " << trial;
  }
  int rings = 0;
  for (Index v = 0; v < m.num_vertices(); ++v) {
    if (m.is_boundary_vertex(v)) continue;
    EXPECT_LT(std::abs(vertex_ring_holonomy(m, fr, tr, v).holonomy), 1e-12);
    ++rings;
  }
  EXPECT_GT(rings, 100);
}

TEST(Holonomy, CylinderWaistHasZeroHolonomyAndEnclosesNoDisk) {
  const HalfedgeMesh m = HalfedgeMesh::build(cylinder(20, 8));
  const FaceFrames fr = FaceFrames::build(m);
  const FaceTransport tr = FaceTransport::build(m, fr);
  for (int rows_below = 1; rows_below <= 8; ++rows_below) {
    std::vector<char> lower(m.num_vertices(), 0);
    for (Index v = 0; v < Index(rows_below * 20); ++v) lower[v] = 1;
    const auto loops = boundary_loops_of(m, lower);
    ASSERT_EQ(loops.size(), 1u);
    const LoopHolonomy h = loop_holonomy(m, fr, tr, loops[0]);
    EXPECT_LT(std::abs(h.holonomy), 1e-12) << rows_below;  // developable: no holonomy
    EXPECT_FALSE(h.encloses_disk);
    EXPECT_TRUE(std::isnan(h.enclosed_angle_defect));
    EXPECT_NE(h.region_note.find("boundary"), std::string::npos) << h.region_note;
  }
}

TEST(Holonomy, NonSeparatingLoopOnATorusEnclosesNoDisk) {
  const int nu = 24, nv = 12;
  const HalfedgeMesh m = HalfedgeMesh::build(torus(nu, nv, 2.0, 0.7));
  const FaceFrames fr = FaceFrames::build(m);
  const FaceTransport tr = FaceTransport::build(m, fr);
  // The meridian strip between u-rings 0 and 1: faces 2 (0 * nv + j) and 2 (0 * nv + j) + 1.
  std::vector<char> ring0(m.num_vertices(), 0);
  for (int j = 0; j < nv; ++j) ring0[j] = 1;
  const auto loops = boundary_loops_of(m, ring0);  // two cycles: both sides of the ring
  ASSERT_EQ(loops.size(), 2u);
  for (const auto& loop : loops) {
    const LoopHolonomy h = loop_holonomy(m, fr, tr, loop);
    EXPECT_FALSE(h.encloses_disk);
    EXPECT_NE(h.region_note.find("does not separate"), std::string::npos) << h.region_note;
  }
}

// ---------------------------------------------------------------------------------
// Paths, trajectories and bad loops.

TEST(Transport, AlongAPathIsTheProductOfTheEdgeMaps) {
  for (const auto& [name, m] : built_meshes()) {
    const FaceFrames fr = FaceFrames::build(m);
    const FaceTransport tr = FaceTransport::build(m, fr);
    for (Index v = 0; v < m.num_vertices(); ++v) {
      if (m.is_boundary_vertex(v)) continue;
      const std::vector<Index> ring = vertex_ring_faces(m, v);
      const Complex w{0.3, -0.8};
      // Half-way round and the rest: composing the two open paths gives the loop.
      const std::size_t half = ring.size() / 2;
      std::vector<Index> first(ring.begin(), ring.begin() + half + 1), second(ring.begin() + half, ring.end());
      second.push_back(ring.front());
      const Complex w1 = transport_along_path(m, tr, first, w);
      const Complex w2 = transport_along_path(m, tr, second, w1);
      EXPECT_LT(std::abs(w2 - loop_rotation(m, tr, ring) * w), 1e-14) << name;
      EXPECT_NEAR(std::abs(w2), std::abs(w), 1e-15);
    }
  }
}

TEST(Transport, TrajectoryRingCollapsesRepeatsAndMatchesTheLoop) {
  const HalfedgeMesh m = HalfedgeMesh::build(subdivided_sphere(2, 0.0, 1));
  const FaceFrames fr = FaceFrames::build(m);
  const FaceTransport tr = FaceTransport::build(m, fr);
  for (Index v = 0; v < m.num_vertices(); v += 7) {
    const std::vector<Index> ring = vertex_ring_faces(m, v);
    std::vector<Index> visited;
    for (std::size_t k = 0; k < ring.size(); ++k)
      for (std::size_t r = 0; r <= k % 3; ++r) visited.push_back(ring[k]);
    visited.push_back(ring.front());
    const LoopHolonomy a = trajectory_holonomy(m, fr, tr, visited, true);
    const LoopHolonomy b = loop_holonomy(m, fr, tr, ring);
    EXPECT_EQ(a.faces, ring);
    EXPECT_EQ(a.holonomy, b.holonomy);
    EXPECT_NEAR(a.unwrapped, b.unwrapped, 0);
  }
  // Over an edge and back, or never leaving the face: no rotation.
  const Index f = 0, g = m.face(m.twin(0));
  EXPECT_EQ(trajectory_holonomy(m, fr, tr, std::vector<Index>{f, f, g, g, f}).holonomy, 0.0);
  EXPECT_EQ(trajectory_holonomy(m, fr, tr, std::vector<Index>{f, f}).holonomy, 0.0);
  // Not closed; through a vertex only; empty.
  EXPECT_THROW(trajectory_holonomy(m, fr, tr, std::vector<Index>{f, g}), InputError);
  EXPECT_THROW(trajectory_holonomy(m, fr, tr, std::vector<Index>{}), InputError);
  const std::vector<Index> ring = vertex_ring_faces(m, 0);
  EXPECT_THROW(trajectory_holonomy(m, fr, tr, std::vector<Index>{ring[0], ring[2], ring[0]}), InputError);
}

std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Holonomy, BrokenLoopsAreInputErrorsNamingTheProblem) {
  const HalfedgeMesh m = HalfedgeMesh::build(icosahedron());
  const FaceFrames fr = FaceFrames::build(m);
  const FaceTransport tr = FaceTransport::build(m, fr);
  auto run = [&](std::vector<Index> faces) { return error_of([&] { loop_holonomy(m, fr, tr, faces); }); };
  const std::vector<Index> ring = vertex_ring_faces(m, 0);  // 5 faces
  EXPECT_NE(run({ring[0], ring[1]}).find("at least 3 faces"), std::string::npos);
  EXPECT_NE(run({}).find("at least 3 faces"), std::string::npos);
  EXPECT_NE(run({ring[0], ring[1], 20, ring[3]}).find("position 3 is out of range"), std::string::npos);
  EXPECT_NE(run({ring[0], ring[1], ring[3], ring[4]}).find("position 2) and"), std::string::npos)
      << run({ring[0], ring[1], ring[3], ring[4]});
  EXPECT_NE(run({ring[0], ring[1], ring[2]}).find("not adjacent"), std::string::npos);  // last -> first
  EXPECT_NE(run({ring[0], ring[1], ring[1], ring[2]}).find("repeats"), std::string::npos);
  EXPECT_NE(error_of([&] { vertex_ring_faces(m, 12); }).find("out of range"), std::string::npos);
  const HalfedgeMesh open = HalfedgeMesh::build(fan(5, [](double) { return -0.3; }));
  EXPECT_NE(error_of([&] { vertex_ring_faces(open, 1); }).find("boundary"), std::string::npos);
  TriangleSoup with_isolated = icosahedron();
  with_isolated.positions.push_back({5, 5, 5});
  const HalfedgeMesh iso = HalfedgeMesh::build(with_isolated);
  EXPECT_NE(error_of([&] { vertex_ring_faces(iso, 12); }).find("belongs to no face"), std::string::npos);
}

// ---------------------------------------------------------------------------------
// The vertex-based connection.

double check_vertex_connection(const std::string& name, const HalfedgeMesh& m) {
  const VertexConnection c = VertexConnection::build(m);
  double total = 0, magnitude = 0, worst = 0;
  Index worst_face = 0;
  for (Index f = 0; f < m.num_faces(); ++f) {
    const double e = std::abs(angle_diff(c.face_holonomy(f), c.face_curvature(f)));
    if (e > worst) worst = e, worst_face = f;
    total += c.face_curvature(f);
    magnitude += std::abs(c.face_curvature(f)) + kPi;
  }
  // The composed rotation's angle is the face's share mod 2 pi (three rotations and
  // three rescaled corner angles, a few ulps of 2 pi each).
  EXPECT_LT(worst, 1e-12) << name << " face " << worst_face;
  // Sum over faces = 2 pi chi exactly up to rounding: each term carries a few ulps of
  // its size (~pi), accumulated linearly at worst: 1e-14 (about 10 ulps) per term.
  EXPECT_NEAR(total, kTwoPi * double(euler_characteristic(m)), 1e-14 * magnitude + 1e-12) << name;
  for (Index h = 0; h < m.num_halfedges(); ++h) {
    // Across and back is the identity; the edge direction arrives reversed-as-seen-from-head.
    EXPECT_LT(std::abs(angle_diff(c.transport_angle(h) + c.transport_angle(m.twin(h)), 0)), 1e-13);
    EXPECT_LT(std::abs(angle_diff(c.halfedge_angle(h) + c.transport_angle(h), c.halfedge_angle(m.twin(h)) + kPi)),
              1e-13);
    if (m.is_boundary_halfedge(h)) EXPECT_EQ(c.halfedge_angle(h), kPi);
  }
  for (Index v = 0; v < m.num_vertices(); ++v)
    if (!m.is_isolated_vertex(v)) EXPECT_EQ(c.halfedge_angle(m.vertex_halfedge(v)), 0.0);
  return std::abs(total - kTwoPi * double(euler_characteristic(m)));
}

TEST(VertexConnection, FaceHolonomyIsTheFaceShareAndSumsTo2PiChi) {
  for (const auto& [name, m] : all_small_meshes()) check_vertex_connection(name, m);
}

TEST(VertexConnection, FaceHolonomyOnSharedMeshes) {
  GG_REQUIRE_SHARED_MESHES();
  int loaded = 0;
  for (const auto& path : test::shared_mesh_files()) {
    LoadedMesh lm;
    try {
      lm = load_mesh(path);
    } catch (const InputError&) {
      continue;
    }
    ++loaded;
    const double residual = check_vertex_connection(path.filename().string(), lm.mesh);
    std::printf("  %s: %u faces, |sum of face curvatures - 2 pi chi| = %.3e\n", path.filename().c_str(),
                lm.mesh.num_faces(), residual);
  }
  EXPECT_GT(loaded, 3);
}

TEST(VertexConnection, UniformSphereFacesShareCurvatureEqually) {
  // Icosahedron: every vertex has five corners of pi/3, scale 6/5, so every face gets
  // 3 (6/5)(pi/3) - pi = pi/5, and 20 faces give 4 pi.
  const VertexConnection c = VertexConnection::build(HalfedgeMesh::build(icosahedron()));
  for (Index f = 0; f < 20; ++f) EXPECT_NEAR(c.face_curvature(f), kPi / 5, 1e-14);
}

}  // namespace
}  // namespace gg
