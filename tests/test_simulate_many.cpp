// Many disks at once (dynamics/simulate_many.h) and the BVH start location behind it
// (dynamics/locate.h MeshLocator), checked against independent references:
//   - MeshLocator against the scan of every face (closest_point_on_mesh over FaceFrames):
//     the same face and the same bits, on random points near and on several meshes
//     (generated, bundled, ../shared/meshes), at vertices and edge midpoints (exact ties);
//     and that scan, which skips faces too far to be closer, against every face computed;
//   - simulate_many against a loop of single walk() calls from start_state (the scan), bit
//     for bit, field by field, on several meshes and field models, with and without gravity
//     and boundaries;
//   - the same bits for 1, 2, 3 and 8 threads (and interleave widths), and a permuted input
//     giving the permuted output (the input order is kept);
//   - walk_many (several walks interleaved in one thread) against walk() alone, bit for
//     bit, for interleave widths 1 to 1000, with bad starts among good ones;
//   - bad starts (NaN, infinite, zero velocity, velocity normal to the face, NaN psi0) refused
//     naming the first bad index, or reported per disk with the others unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "core/error.h"
#include "dynamics/locate.h"
#include "dynamics/simulate_many.h"
#include "dynamics/walk.h"
#include "geometry/face_frames.h"
#include "geometry/field_model.h"
#include "mesh/halfedge_mesh.h"
#include "mesh/load.h"
#include "support/test_support.h"
#include "surfaces/surface.h"

namespace gg {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

HalfedgeMesh generated(const std::string& spec, int resolution, bool irregular = false, unsigned long long seed = 1) {
  auto s = parse_surface(spec);
  return HalfedgeMesh::build(generate_mesh(*s, {resolution, irregular, seed}));
}

struct Scene {
  std::string name;
  HalfedgeMesh mesh;
  FieldModel field;
  WalkSurface surface;
  Scene(std::string n, HalfedgeMesh m, FieldModelKind kind, DiskParameters disk, Vec3 gravity = {})
      : name(std::move(n)),
        mesh(std::move(m)),
        field(FieldModel::build(mesh, kind)),
        surface(WalkSurface::build(mesh, field, disk, gravity)) {}
  Scene(const Scene&) = delete;
};

bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }
bool same_bits(const Vec3& a, const Vec3& b) { return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z); }
bool same_bits(Complex a, Complex b) { return same_bits(a.real(), b.real()) && same_bits(a.imag(), b.imag()); }

// Every field of two results, bit for bit.
void expect_same(const DiskResult& a, const DiskResult& b, const std::string& what) {
  ASSERT_EQ(a.ok, b.ok) << what;
  EXPECT_EQ(a.error, b.error) << what;
  if (!a.ok) return;
  EXPECT_EQ(a.start_face, b.start_face) << what;
  EXPECT_TRUE(same_bits(a.start_position, b.start_position)) << what;
  EXPECT_TRUE(same_bits(a.start_velocity, b.start_velocity)) << what;
  EXPECT_EQ(a.face, b.face) << what;
  EXPECT_TRUE(same_bits(a.position, b.position)) << what;
  EXPECT_TRUE(same_bits(a.velocity, b.velocity)) << what;
  EXPECT_TRUE(same_bits(a.t, b.t)) << what;
  EXPECT_TRUE(same_bits(a.psi, b.psi)) << what;
  EXPECT_TRUE(same_bits(a.holonomy, b.holonomy)) << what;
  EXPECT_TRUE(same_bits(a.energy, b.energy)) << what;
  EXPECT_EQ(a.crossings, b.crossings) << what;
  EXPECT_EQ(a.vertex_events, b.vertex_events) << what;
  EXPECT_EQ(a.boundary_events, b.boundary_events) << what;
  EXPECT_EQ(a.stop_reason, b.stop_reason) << what;
}

struct Box {
  Vec3 lo, hi;
};
Box bounds(const HalfedgeMesh& m) {
  Box b{m.position(0), m.position(0)};
  for (const Vec3& p : m.positions())
    for (int k = 0; k < 3; ++k) b.lo[k] = std::min(b.lo[k], p[k]), b.hi[k] = std::max(b.hi[k], p[k]);
  return b;
}

// Query points: uniform in the bounding box grown by 20% of its diagonal, on random faces
// (random barycentric points), at vertices and at edge midpoints (exact ties between
// faces), and a few far away.
std::vector<Vec3> query_points(const HalfedgeMesh& m, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const Box b = bounds(m);
  const double d = norm(b.hi - b.lo);
  std::vector<Vec3> pts;
  for (int i = 0; i < n; ++i) {
    Vec3 p;
    for (int k = 0; k < 3; ++k) p[k] = b.lo[k] - 0.2 * d + (b.hi[k] - b.lo[k] + 0.4 * d) * u(rng);
    pts.push_back(p);
  }
  std::uniform_int_distribution<Index> face(0, m.num_faces() - 1), vertex(0, m.num_vertices() - 1);
  for (int i = 0; i < n / 2; ++i) {
    const Triangle& t = m.triangle(face(rng));
    double a = u(rng), c = u(rng);
    if (a + c > 1) a = 1 - a, c = 1 - c;
    const Vec3 p0 = m.position(t[0]), p1 = m.position(t[1]), p2 = m.position(t[2]);
    pts.push_back(p0 + a * (p1 - p0) + c * (p2 - p0));
    pts.push_back(0.5 * (p0 + p1));
    pts.push_back(m.position(vertex(rng)));
  }
  for (int i = 0; i < 5; ++i) pts.push_back(b.hi + (10 * d * (1 + i)) * Vec3{u(rng), u(rng), u(rng)});
  return pts;
}

bool share_a_vertex(const HalfedgeMesh& m, Index f, Index g) {
  for (Index a : m.triangle(f))
    for (Index b : m.triangle(g))
      if (a == b) return true;
  return false;
}

// The scan skips faces whose bounding box is too far to be strictly closer
// (locate.cpp): its answer must be the answer of computing every face, bit for bit.
void check_scan_against_every_face(const std::string& name, const HalfedgeMesh& mesh, const std::vector<Vec3>& points) {
  SCOPED_TRACE(name);
  const FaceFrames frames = FaceFrames::build(mesh);
  for (const Vec3& p : points) {
    MeshPoint all;
    all.distance = std::numeric_limits<double>::infinity();
    for (Index f = 0; f < mesh.num_faces(); ++f) {
      const MeshPoint m = closest_point_on_face(frames, f, p);
      if (m.distance < all.distance) all = m;
    }
    const MeshPoint scan = closest_point_on_mesh(frames, p);
    ASSERT_EQ(scan.face, all.face) << "point " << p.x << ", " << p.y << ", " << p.z;
    ASSERT_TRUE(same_bits(scan.position, all.position) && same_bits(scan.point, all.point) &&
                same_bits(scan.distance, all.distance));
  }
}

// The locator against the scan on one mesh (and the scan against every face computed).
// The documented exception (locate.h): two
// faces that share no vertex within rounding of the same distance; counted, and must be
// rare.
void check_locator(const std::string& name, const HalfedgeMesh& mesh, int n, unsigned seed) {
  SCOPED_TRACE(name);
  const FaceFrames frames = FaceFrames::build(mesh);
  const MeshLocator loc = MeshLocator::build(mesh);
  const std::vector<Vec3> pts = query_points(mesh, n, seed);
  check_scan_against_every_face(name, mesh, pts);  // the scan itself, first
  int different = 0;
  for (const Vec3& p : pts) {
    const MeshPoint scan = closest_point_on_mesh(frames, p);
    const MeshPoint fast = loc.closest_point(frames, p);
    if (fast.face == scan.face) {
      ASSERT_TRUE(same_bits(fast.position, scan.position) && same_bits(fast.point, scan.point) &&
                  same_bits(fast.distance, scan.distance))
          << "face " << scan.face;
      continue;
    }
    ++different;
    EXPECT_FALSE(share_a_vertex(mesh, fast.face, scan.face)) << fast.face << " vs " << scan.face;
    EXPECT_NEAR(fast.distance, scan.distance, 1e-13 * (norm(p) + scan.distance + 1)) << fast.face << " vs " << scan.face;
  }
  EXPECT_LE(different, int(pts.size()) / 1000) << different << " of " << pts.size() << " points";
}

// A face of zero area, which loading refuses but HalfedgeMesh::build takes: its frame has
// no normal and its computed distance leaves out the offset across its line (0 for a point
// above the segment), so a box bound must not skip it. Faces A B D, then B A C with C on
// A B (flat), A E C and E B C.
TEST(ClosestPointOnMesh, TheScanNeverSkipsAFaceOfZeroArea) {
  TriangleSoup soup;
  soup.positions = {{0, 0, 0}, {2, 0, 0}, {1, 0, 0}, {1, 1, 0}, {1, -1, 0}};  // A B C D E
  soup.triangles = {{0, 1, 3}, {1, 0, 2}, {0, 4, 2}, {4, 1, 2}};
  const HalfedgeMesh mesh = HalfedgeMesh::build(soup);
  std::vector<Vec3> points = query_points(mesh, 100, 40);
  for (double z : {0.5, 0.01, -2.0})
    for (double y : {0.3, -0.3, 0.9}) points.push_back({1.0, y, z});
  check_scan_against_every_face("a face of zero area", mesh, points);
}

TEST(MeshLocator, MatchesTheScanOnGeneratedMeshes) {
  check_locator("icosphere 3", HalfedgeMesh::build(unit_icosphere(3)), 600, 1);
  check_locator("irregular torus", generated("torus:a=1,b=0.4", 24, true, 3), 600, 2);
  check_locator("saddle (boundary)", generated("saddle", 20, true, 4), 600, 3);
  check_locator("ellipsoid", generated("ellipsoid:a=1,b=0.7,c=0.4", 3), 600, 4);
  check_locator("ellipsoid far from the origin", generated("ellipsoid:a=1e6,b=0.7e6,c=0.4e6", 3), 300, 5);
}

TEST(MeshLocator, MatchesTheScanOnBundledMeshes) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(test::bundled_meshes_dir())) {
    if (e.path().extension() != ".obj") continue;
    check_locator(e.path().filename().string(), load_mesh(e.path()).mesh, 300, 10 + n++);
  }
  EXPECT_GE(n, 5);
}

TEST(MeshLocator, MatchesTheScanOnSharedMeshes) {
  GG_REQUIRE_SHARED_MESHES();
  int n = 0;
  for (const auto& path : test::shared_mesh_files()) {
    // The smaller ones (the scan is O(F) a point); the refused ones are other tests' business.
    if (std::filesystem::file_size(path) > 1'400'000) continue;
    LoadedMesh m;
    try {
      m = load_mesh(path);
    } catch (const InputError&) {
      continue;
    }
    check_locator(path.filename().string(), m.mesh, 120, 100 + n++);
  }
  EXPECT_GE(n, 4);
}

TEST(MeshLocator, RefusesBadQueries) {
  const HalfedgeMesh mesh = HalfedgeMesh::build(unit_icosphere(1));
  const HalfedgeMesh other = HalfedgeMesh::build(unit_icosphere(2));
  const FaceFrames frames = FaceFrames::build(mesh), other_frames = FaceFrames::build(other);
  const MeshLocator loc = MeshLocator::build(mesh);
  EXPECT_THROW(loc.closest_point(frames, {kNaN, 0, 0}), InputError);
  EXPECT_THROW(loc.closest_point(frames, {std::numeric_limits<double>::infinity(), 0, 0}), InputError);
  EXPECT_THROW(loc.closest_point(other_frames, {0, 0, 0}), InputError);
  EXPECT_THROW(MeshLocator{}.closest_point(frames, {0, 0, 0}), InputError);
  EXPECT_THROW(MeshLocator::build(HalfedgeMesh{}), InputError);
}

// ---- simulate_many ------------------------------------------------------------------

struct Starts {
  std::vector<Vec3> positions, velocities;
  std::vector<double> psi0;
};
Starts random_starts(const HalfedgeMesh& m, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(-3, 3);
  const Box b = bounds(m);
  const Vec3 c = 0.5 * (b.lo + b.hi), h = 0.5 * (b.hi - b.lo);
  Starts s;
  for (int i = 0; i < n; ++i) {
    s.positions.push_back(c + Vec3{h.x * u(rng) / 3, h.y * u(rng) / 3, h.z * u(rng) / 3});
    s.velocities.push_back(Vec3{g(rng), g(rng), g(rng)});
    s.psi0.push_back(u(rng));
  }
  // A few on vertices exactly (the start moves off the vertex along the velocity).
  for (int i = 0; i < n / 10; ++i) s.positions[i * 7 % n] = m.position(Index(i * 13) % m.num_vertices());
  return s;
}

// The reference: one start_state (the scan) and one walk per disk, in a loop.
std::vector<DiskResult> loop_of_walks(const WalkSurface& S, const Starts& s, const WalkLimits& lim,
                                      const WalkOptions& opt) {
  std::vector<DiskResult> out(s.positions.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    const WalkState st = start_state(S, s.positions[i], s.velocities[i], s.psi0[i]);
    const WalkResult w = walk(S, st, lim, opt);
    DiskResult& r = out[i];
    r.ok = true;
    r.start_face = st.face;
    r.start_position = S.position_3d(st);
    r.start_velocity = S.velocity_3d(st);
    r.face = w.final.face;
    r.position = S.position_3d(w.final);
    r.velocity = S.velocity_3d(w.final);
    r.t = w.final.t;
    r.psi = w.final.psi;
    r.holonomy = w.final.holonomy;
    r.energy = S.energy(w.final);
    r.crossings = w.crossings;
    r.vertex_events = w.vertex_events;
    r.boundary_events = w.boundary_events;
    r.stop_reason = w.stop_reason;
  }
  return out;
}

struct Case {
  std::unique_ptr<Scene> scene;
  WalkLimits limits;
  WalkOptions options;
  int disks;
};

std::vector<Case> cases() {
  std::vector<Case> c;
  auto add = [&](Scene* s, double time, std::uint64_t crossings, BoundaryPolicy b, int disks) {
    Case k;
    k.scene.reset(s);
    k.limits.max_time = time;
    k.limits.max_crossings = crossings;
    k.options.boundary = b;
    k.disks = disks;
    c.push_back(std::move(k));
  };
  add(new Scene("torus, face field", generated("torus:a=1,b=0.4", 24, true, 5), FieldModelKind::face, {1, 3, 1}),
      8.0, 4000, BoundaryPolicy::stop, 150);
  add(new Scene("icosphere, vertex field, gravity", HalfedgeMesh::build(unit_icosphere(3)), FieldModelKind::vertex,
                {2, 1, 0.5}, {0, 0, -1}),
      4.0, 3000, BoundaryPolicy::stop, 120);
  add(new Scene("saddle, face field, reflect", generated("saddle", 16, true, 6), FieldModelKind::face, {1, -2, 1}), 6.0,
      3000, BoundaryPolicy::reflect, 120);
  add(new Scene("saddle, face field, stop", generated("saddle", 16, true, 7), FieldModelKind::face, {1, 1, 1}), 6.0,
      3000, BoundaryPolicy::stop, 120);
  add(new Scene("icosphere, linear field", HalfedgeMesh::build(unit_icosphere(2)), FieldModelKind::linear, {1, 2, 1}),
      1.5, 400, BoundaryPolicy::stop, 40);
  return c;
}

TEST(SimulateMany, EqualsALoopOfSingleWalksBitForBit) {
  for (const Case& k : cases()) {
    SCOPED_TRACE(k.scene->name);
    const WalkSurface& S = k.scene->surface;
    const Starts s = random_starts(k.scene->mesh, k.disks, 42);
    const std::vector<DiskResult> ref = loop_of_walks(S, s, k.limits, k.options);
    const std::vector<DiskResult> many =
        simulate_many(S, s.positions, s.velocities, k.limits, k.options, {.threads = 2}, s.psi0);
    ASSERT_EQ(many.size(), ref.size());
    std::uint64_t crossings = 0;
    for (std::size_t i = 0; i < ref.size(); ++i) {
      expect_same(many[i], ref[i], "disk " + std::to_string(i));
      crossings += ref[i].crossings;
    }
    EXPECT_GT(crossings, 10 * ref.size());  // the disks really walk
  }
}

TEST(SimulateMany, SameBitsForAnyThreadCountAndInputOrderKept) {
  for (const Case& k : cases()) {
    SCOPED_TRACE(k.scene->name);
    const WalkSurface& S = k.scene->surface;
    const Starts s = random_starts(k.scene->mesh, k.disks, 7);
    const MeshLocator loc = MeshLocator::build(k.scene->mesh);
    const std::vector<DiskResult> one =
        simulate_many(S, loc, s.positions, s.velocities, k.limits, k.options, {.threads = 1}, s.psi0);
    for (int threads : {2, 3, 8, 0}) {
      const std::vector<DiskResult> r = simulate_many(S, loc, s.positions, s.velocities, k.limits, k.options,
                                                      {.threads = threads, .interleave = threads + 1}, s.psi0);
      ASSERT_EQ(r.size(), one.size());
      for (std::size_t i = 0; i < r.size(); ++i)
        expect_same(r[i], one[i], std::to_string(threads) + " threads, disk " + std::to_string(i));
    }
    // A permutation of the starts gives the same permutation of the results.
    std::vector<std::size_t> perm(s.positions.size());
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), std::mt19937(11));
    Starts p;
    for (std::size_t i : perm) {
      p.positions.push_back(s.positions[i]);
      p.velocities.push_back(s.velocities[i]);
      p.psi0.push_back(s.psi0[i]);
    }
    const std::vector<DiskResult> r =
        simulate_many(S, loc, p.positions, p.velocities, k.limits, k.options, {.threads = 3}, p.psi0);
    for (std::size_t j = 0; j < perm.size(); ++j) expect_same(r[j], one[perm[j]], "permuted disk " + std::to_string(j));
  }
}

TEST(SimulateMany, BadStartsRefusedOrReported) {
  // A flat plane mesh: the velocity (0, 0, 1) is normal to every face.
  Scene sc("plane", generated("plane", 8), FieldModelKind::face, {1, 1, 1});
  const WalkSurface& S = sc.surface;
  WalkLimits lim;
  lim.max_time = 1;
  Starts s = random_starts(sc.mesh, 12, 3);
  for (Vec3& p : s.positions) p.z = 0.01;  // near the plane
  for (Vec3& v : s.velocities) v.z = 0;
  const std::vector<DiskResult> good = simulate_many(S, s.positions, s.velocities, lim, {}, {}, s.psi0);
  for (const DiskResult& r : good) ASSERT_TRUE(r.ok) << r.error;

  const double inf = std::numeric_limits<double>::infinity();
  struct Bad {
    int index;
    Vec3 position, velocity;
    double psi0;
    const char* says;
  };
  const Bad bads[] = {
      {2, {kNaN, 0, 0}, {1, 0, 0}, 0, "start position must be finite"},
      {3, {0, 0, 0}, {0, kNaN, 0}, 0, "start velocity must be finite"},
      {5, {0, inf, 0}, {1, 0, 0}, 0, "start position must be finite"},
      {6, {0, 0, 0}, {0, 0, 0}, 0, "velocity is zero"},
      {8, {0.1, 0.1, 0}, {0, 0, 2}, 0, "normal to the start face"},
      {9, {0.1, 0.1, 0}, {1, 0, 0}, kNaN, "psi0 must be finite"},
  };
  Starts b = s;
  for (const Bad& x : bads) {
    b.positions[x.index] = x.position;
    b.velocities[x.index] = x.velocity;
    b.psi0[x.index] = x.psi0;
  }
  // refuse (the default): the first bad index named, with its reason.
  try {
    simulate_many(S, b.positions, b.velocities, lim, {}, {.threads = 3}, b.psi0);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("start 2: ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find(bads[0].says), std::string::npos) << e.what();
  }
  // Each bad start alone is refused, naming itself.
  for (const Bad& x : bads) {
    Starts one = s;
    one.positions[x.index] = x.position, one.velocities[x.index] = x.velocity, one.psi0[x.index] = x.psi0;
    try {
      simulate_many(S, one.positions, one.velocities, lim, {}, {.threads = 2}, one.psi0);
      ADD_FAILURE() << "start " << x.index << " not refused";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind("start " + std::to_string(x.index) + ": ", 0), 0u) << m;
      EXPECT_NE(m.find(x.says), std::string::npos) << m;
    }
  }
  // report: the bad ones marked, the others exactly as without them.
  for (int threads : {1, 2, 8}) {
    const std::vector<DiskResult> r =
        simulate_many(S, b.positions, b.velocities, lim, {}, {.threads = threads, .bad_starts = BadStarts::report}, b.psi0);
    ASSERT_EQ(r.size(), good.size());
    for (std::size_t i = 0; i < r.size(); ++i) {
      const Bad* bad = nullptr;
      for (const Bad& x : bads)
        if (std::size_t(x.index) == i) bad = &x;
      if (!bad) {
        expect_same(r[i], good[i], "disk " + std::to_string(i));
        continue;
      }
      EXPECT_FALSE(r[i].ok);
      EXPECT_EQ(r[i].error.rfind("start " + std::to_string(i) + ": ", 0), 0u) << r[i].error;
      EXPECT_NE(r[i].error.find(bad->says), std::string::npos) << r[i].error;
      EXPECT_EQ(r[i].face, kInvalidIndex);
      EXPECT_TRUE(std::isnan(r[i].position.x) && std::isnan(r[i].t));
      EXPECT_EQ(r[i].crossings, 0u);
    }
  }
  // The same starts located alone.
  const LocatedStarts ls =
      start_states(S, MeshLocator::build(sc.mesh), b.positions, b.velocities, {.bad_starts = BadStarts::report}, b.psi0);
  for (const Bad& x : bads) EXPECT_EQ(ls.states[x.index].face, kInvalidIndex);
  EXPECT_TRUE(ls.errors[0].empty());
}

// ---- walk_many: the interleaved walks behind simulate_many -----------------------------

void expect_same(const WalkResult& a, const WalkResult& b, const std::string& what) {
  EXPECT_EQ(a.final.face, b.final.face) << what;
  EXPECT_TRUE(same_bits(a.final.position, b.final.position)) << what;
  EXPECT_TRUE(same_bits(a.final.velocity, b.final.velocity)) << what;
  EXPECT_TRUE(same_bits(a.final.psi, b.final.psi)) << what;
  EXPECT_TRUE(same_bits(a.final.holonomy, b.final.holonomy)) << what;
  EXPECT_TRUE(same_bits(a.final.t, b.final.t)) << what;
  EXPECT_EQ(a.crossings, b.crossings) << what;
  EXPECT_EQ(a.vertex_events, b.vertex_events) << what;
  EXPECT_EQ(a.boundary_events, b.boundary_events) << what;
  EXPECT_EQ(a.stop_reason, b.stop_reason) << what;
}

std::vector<WalkState> start_states_by_scan(const WalkSurface& S, const Starts& s) {
  std::vector<WalkState> out;
  for (std::size_t i = 0; i < s.positions.size(); ++i)
    out.push_back(start_state(S, s.positions[i], s.velocities[i], s.psi0[i]));
  return out;
}

// Every interleave width gives every walk's result bit for bit as walk() alone, on every
// case (field models, gravity, stop and reflect boundaries, starts on vertices), with
// walks of very different lengths ending and their lanes refilled at different times.
TEST(WalkMany, EqualsSingleWalksForEveryInterleave) {
  for (const Case& k : cases()) {
    SCOPED_TRACE(k.scene->name);
    const WalkSurface& S = k.scene->surface;
    const std::vector<WalkState> st = start_states_by_scan(S, random_starts(k.scene->mesh, k.disks, 3));
    std::vector<WalkResult> ref;
    for (const WalkState& x : st) ref.push_back(walk(S, x, k.limits, k.options));
    std::uint64_t stops_early = 0;
    for (const WalkResult& r : ref) stops_early += r.stop_reason != StopReason::time_limit;
    for (int interleave : {1, 2, 3, 8, 64, 1000}) {
      std::vector<WalkResult> out(st.size());
      std::vector<std::exception_ptr> err(st.size());
      walk_many(S, st, k.limits, k.options, out, err, interleave);
      for (std::size_t i = 0; i < st.size(); ++i) {
        ASSERT_FALSE(err[i]) << "interleave " << interleave << ", disk " << i;
        expect_same(out[i], ref[i], "interleave " + std::to_string(interleave) + ", disk " + std::to_string(i));
      }
    }
    if (k.options.boundary == BoundaryPolicy::stop && k.scene->name.find("saddle") != std::string::npos)
      EXPECT_GT(stops_early, 0u);  // some lanes end early and are refilled
  }
}

// A start walk() refuses, in the middle of good ones: its exception (the same message as
// walk()'s) in its error slot, its result untouched, every other walk unchanged; limits
// that end a walk at once (no crossing allowed, zero time) handled per start.
TEST(WalkMany, ErrorsStayWithTheirStart) {
  Scene sc("torus", generated("torus:a=1,b=0.4", 16, true, 9), FieldModelKind::face, {1, 2, 1});
  const WalkSurface& S = sc.surface;
  std::vector<WalkState> st = start_states_by_scan(S, random_starts(sc.mesh, 30, 5));
  const Index nf = sc.mesh.num_faces();
  st[0].face = nf;                          // out of range
  st[7].velocity = {0.0, 0.0};              // zero velocity
  st[8].velocity = {kNaN, 1.0};             // not finite
  st[29].face = nf + 5;                     // the last one
  WalkLimits lim;
  lim.max_time = 5;
  const std::set<std::size_t> bad{0, 7, 8, 29};
  for (int interleave : {1, 4, 8}) {
    std::vector<WalkResult> out(st.size());
    for (WalkResult& r : out) r.crossings = 12345;  // sentinel: untouched on error
    std::vector<std::exception_ptr> err(st.size());
    walk_many(S, st, lim, {}, out, err, interleave);
    for (std::size_t i = 0; i < st.size(); ++i) {
      SCOPED_TRACE("interleave " + std::to_string(interleave) + ", start " + std::to_string(i));
      if (bad.count(i)) {
        ASSERT_TRUE(err[i]);
        std::string expected;
        try {
          walk(S, st[i], lim, {});
        } catch (const InputError& e) {
          expected = e.what();
        }
        ASSERT_FALSE(expected.empty());
        try {
          std::rethrow_exception(err[i]);
        } catch (const InputError& e) {
          EXPECT_EQ(std::string(e.what()), expected);
        }
        EXPECT_EQ(out[i].crossings, 12345u);
        continue;
      }
      ASSERT_FALSE(err[i]);
      expect_same(out[i], walk(S, st[i], lim, {}), "good start");
    }
  }
  // Walks that end before their first face: no crossing allowed, or no time.
  std::vector<WalkState> good(st.begin() + 1, st.begin() + 7);
  for (WalkLimits l : {WalkLimits{.max_crossings = 0}, WalkLimits{.max_time = 0}}) {
    std::vector<WalkResult> out(good.size());
    std::vector<std::exception_ptr> err(good.size());
    walk_many(S, good, l, {}, out, err, 4);
    for (std::size_t i = 0; i < good.size(); ++i) {
      ASSERT_FALSE(err[i]);
      expect_same(out[i], walk(S, good[i], l, {}), "ends at once");
    }
  }
}

TEST(WalkMany, RefusesBadCalls) {
  Scene sc("sphere", HalfedgeMesh::build(unit_icosphere(2)), FieldModelKind::face, {1, 1, 1});
  const std::vector<WalkState> st = start_states_by_scan(sc.surface, random_starts(sc.mesh, 3, 1));
  std::vector<WalkResult> out(3), short_out(2);
  std::vector<std::exception_ptr> err(3), short_err(1);
  EXPECT_THROW(walk_many(sc.surface, st, {}, {}, short_out, err), InputError);
  EXPECT_THROW(walk_many(sc.surface, st, {}, {}, out, short_err), InputError);
  EXPECT_THROW(walk_many(sc.surface, st, {}, {}, out, err, 0), InputError);
  walk_many(sc.surface, {}, {}, {}, {}, {});  // nothing to walk
}

TEST(SimulateMany, RefusesBadCalls) {
  Scene sc("sphere", HalfedgeMesh::build(unit_icosphere(2)), FieldModelKind::face, {1, 1, 1});
  const Scene other("other sphere", HalfedgeMesh::build(unit_icosphere(2)), FieldModelKind::face, {1, 1, 1});
  const WalkSurface& S = sc.surface;
  WalkLimits lim;
  lim.max_time = 1;
  const std::vector<Vec3> p{{1, 0, 0}, {0, 1, 0}}, v{{0, 1, 0}, {1, 0, 0}}, v1{{0, 1, 0}};
  EXPECT_TRUE(simulate_many(S, {}, {}, lim, {}).empty());
  EXPECT_THROW(simulate_many(S, p, v1, lim, {}), InputError);
  const std::vector<double> psi1{0.0};
  EXPECT_THROW(simulate_many(S, p, v, lim, {}, {}, psi1), InputError);
  EXPECT_THROW(simulate_many(S, p, v, lim, {}, {.threads = -1}), InputError);
  EXPECT_THROW(simulate_many(S, MeshLocator::build(other.mesh), p, v, lim, {}), InputError);
  WalkLimits bad = lim;
  bad.max_time = -1;
  EXPECT_THROW(simulate_many(S, p, v, bad, {}), InputError);
  bad.max_time = kNaN;
  EXPECT_THROW(simulate_many(S, p, v, bad, {}), InputError);
  EXPECT_EQ(resolve_thread_count(3), 3);
  EXPECT_GE(resolve_thread_count(0), 1);
}

}  // namespace
}  // namespace gg
