// Discrete Gaussian curvature (docs/model.md section 3): Gauss-Bonnet on every mesh we have,
// exact small cases with independently computed answers, precision of corner angles and
// of nearly flat defects against long-double references, the convergence facts of
// docs/model.md section 8, and the `curvature` subcommand.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <malloc.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <set>
#include <sstream>

#include "core/error.h"
#include "geometry/curvature.h"
#include "io/export.h"
#include "mesh/halfedge_mesh.h"
#include "mesh/load.h"
#include "mesh/mesh_info.h"
#include "support/defect_soups.h"
#include "support/test_support.h"
#include "surfaces/surface.h"

namespace gg {
namespace {

constexpr double kPi = std::numbers::pi;

using test::concat;

HalfedgeMesh generated(const std::string& spec, int resolution, bool irregular, unsigned long long seed = 1) {
  auto surface = parse_surface(spec);
  return HalfedgeMesh::build(generate_mesh(*surface, {resolution, irregular, seed}));
}

// Gauss-Bonnet: total and per component, with chi checked against mesh_info's own count.
// Tolerance 1e-12 * V: each defect carries an absolute error of a few ulps of 2 pi
// (~1e-15); their compensated sum adds nothing, so 1e-12 per vertex leaves a margin of
// ~100 for high-valence vertices; a wrong winding (2 pi off) or a boundary vertex
// counted as interior (pi off) fails by many orders.
void expect_gauss_bonnet(const HalfedgeMesh& mesh, const std::string& name) {
  const Curvature c = compute_curvature(mesh);
  const MeshInfo info = mesh_info(mesh);
  const double tol = 1e-12 * double(mesh.num_vertices());
  EXPECT_LT(std::abs(c.total.residual), tol) << name;
  EXPECT_EQ(c.total.euler_characteristic, info.euler_characteristic) << name;
  ASSERT_EQ(c.components.size(), info.components.size()) << name;
  for (std::size_t k = 0; k < c.components.size(); ++k) {
    EXPECT_LT(std::abs(c.components[k].residual), tol) << name << " component " << k;
    EXPECT_EQ(c.components[k].euler_characteristic, info.components[k].euler_characteristic)
        << name << " component " << k;
  }
  // Without boundary the turning sum is exactly zero (no boundary vertices at all).
  if (info.boundary_edges == 0) EXPECT_EQ(c.total.sum_boundary_turning, 0.0) << name;
}

TEST(GaussBonnet, EverySharedMeshThatLoads) {
  GG_REQUIRE_SHARED_MESHES();
  int loaded = 0;
  for (const auto& path : test::shared_mesh_files()) {
    LoadedMesh m;
    try {
      m = load_mesh(path);
    } catch (const InputError& e) {
      std::cout << "[ skipped ] " << path.filename() << ": " << e.what() << "\n";
      continue;
    }
    ++loaded;
    expect_gauss_bonnet(m.mesh, path.filename().string());
  }
  // 16 files; at least the 8 clean closed ones and the disk (camelhead) must load.
  EXPECT_GE(loaded, 9);
}

TEST(GaussBonnet, EveryRepairedSharedMesh) {
  GG_REQUIRE_SHARED_MESHES();
  for (const auto& path : test::shared_mesh_files()) {
    LoadedMesh m;
    try {
      m = load_mesh(path, {.repair = true});
    } catch (const InputError&) {
      continue;
    }
    expect_gauss_bonnet(m.mesh, path.filename().string() + " (repaired)");
  }
}

TEST(GaussBonnet, BundledMeshes) {
  const auto dir = test::bundled_meshes_dir();
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) GTEST_SKIP() << "no meshes/ directory";
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (!e.is_regular_file() || e.path().extension() == ".md") continue;
    LoadedMesh m;
    try {
      m = load_mesh(e.path());
    } catch (const InputError&) {
      continue;
    }
    expect_gauss_bonnet(m.mesh, e.path().filename().string());
  }
}

const std::vector<std::string> kSurfaces = {
    "sphere:R=1",       "ellipsoid:a=1,b=1.5,c=2", "torus:a=2,b=1", "torus:a=3,b=0.5",
    "cylinder:r=1,h=2", "cone:r=1,h=2",            "saddle:c=1,size=1", "catenoid:c=1,h=1",
    "plane:size=1"};

TEST(GaussBonnet, EveryGeneratedSurfaceRegularAndIrregular) {
  for (const auto& spec : kSurfaces)
    for (bool irregular : {false, true})
      for (int res : {3, 4, 12}) {
        const int r = spec.starts_with("sphere") || spec.starts_with("ellipsoid") ? res / 2 : res;
        expect_gauss_bonnet(generated(spec, r, irregular, 7), spec + (irregular ? " irregular " : " ") +
                                                                  std::to_string(r));
      }
}

TEST(GaussBonnet, SeveralComponentsAndGenera) {
  auto sphere = parse_surface("sphere:R=1");
  auto torus = parse_surface("torus:a=2,b=1");
  auto plane = parse_surface("plane:size=1");
  TriangleSoup s = concat(generate_mesh(*sphere, {3, true, 3}), generate_mesh(*torus, {20, true, 4}));
  TriangleSoup shifted = generate_mesh(*plane, {6, true, 5});
  for (auto& p : shifted.positions) p += Vec3{10, 0, 0};
  s = concat(s, shifted);
  const HalfedgeMesh mesh = HalfedgeMesh::build(s);
  expect_gauss_bonnet(mesh, "sphere + torus + plane");
  const Curvature c = compute_curvature(mesh);
  ASSERT_EQ(c.components.size(), 3u);
  EXPECT_EQ(c.components[0].euler_characteristic, 2);
  EXPECT_EQ(c.components[1].euler_characteristic, 0);
  EXPECT_EQ(c.components[2].euler_characteristic, 1);
  EXPECT_EQ(c.total.euler_characteristic, 3);
  // The plane's interior defects are zero to rounding: its balance is all boundary turning.
  EXPECT_NEAR(c.components[2].sum_boundary_turning, 2 * kPi, 1e-12);
}

// Second method: the complex-product angle sums (face-wise, one atan2 per vertex, winding
// counted) against plain sums of per-corner atan2 angles gathered by a halfedge
// traversal around each vertex. A winding or branch error shows up as 2 pi.
void expect_angle_sums_match_traversal(const HalfedgeMesh& mesh, const std::string& name) {
  const Curvature c = compute_curvature(mesh);
  const auto angles = corner_angles(mesh);
  int bad = 0;
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    double sum = 0;
    int valence = 0;
    mesh.for_each_outgoing(v, [&](Index h) {
      sum += angles[h];
      ++valence;
    });
    // Plain summation: an ulp of the running sum (<= 2 pi * ...) per corner.
    const double tol = 2e-15 * (valence + 1) * std::max(1.0, sum / 6.3);
    if (std::abs(sum - c.angle_sum[v]) > tol && bad++ < 5)
      ADD_FAILURE() << name << " vertex " << v << " valence " << valence << ": traversal " << sum
                    << " vs face-wise " << c.angle_sum[v];
  }
}

TEST(AngleSums, FaceWiseProductMatchesTraversalOnEveryMesh) {
  for (const auto& spec : kSurfaces)
    expect_angle_sums_match_traversal(generated(spec, spec.starts_with("sphere") || spec.starts_with("ellipsoid") ? 3 : 16, true, 8), spec);
  for (const auto& path : test::shared_mesh_files())
    for (bool repair : {false, true}) {
      try {
        expect_angle_sums_match_traversal(load_mesh(path, {.repair = repair}).mesh, path.filename().string());
      } catch (const InputError&) {
      }
    }
}

// --- exact small cases -------------------------------------------------------------

TEST(ExactCases, RegularTetrahedronHasDefectPi) {
  TriangleSoup s;
  s.positions = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  s.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {1, 3, 2}};
  const Curvature c = compute_curvature(HalfedgeMesh::build(s));
  for (int v = 0; v < 4; ++v) {
    EXPECT_NEAR(c.angle_defect[v], kPi, 4e-15);  // three angles pi/3, a few ulps each
    EXPECT_EQ(c.boundary[v], 0);
  }
  // K_v = pi / (A / 4 * 3 / 3): each face has area 2 sqrt 3 (edge 2 sqrt 2).
  const double face_area = std::sqrt(3.0) / 4 * 8;
  for (int v = 0; v < 4; ++v) EXPECT_NEAR(c.curvature_density[v], kPi / face_area, 1e-14);
}

TriangleSoup cube(unsigned seed) {
  TriangleSoup s;
  for (int i = 0; i < 8; ++i) s.positions.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  // Outward quads (counter-clockwise from outside), each split by a random diagonal.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  std::mt19937 rng(seed);
  for (const auto& q : quads) {
    if (rng() & 1) {
      s.triangles.push_back({Index(q[0]), Index(q[1]), Index(q[2])});
      s.triangles.push_back({Index(q[0]), Index(q[2]), Index(q[3])});
    } else {
      s.triangles.push_back({Index(q[0]), Index(q[1]), Index(q[3])});
      s.triangles.push_back({Index(q[1]), Index(q[2]), Index(q[3])});
    }
  }
  return s;
}

TEST(ExactCases, TriangulatedCubeHasDefectHalfPiWhateverTheDiagonals) {
  for (unsigned seed = 1; seed <= 8; ++seed) {
    const Curvature c = compute_curvature(HalfedgeMesh::build(cube(seed)));
    for (int v = 0; v < 8; ++v) EXPECT_NEAR(c.angle_defect[v], kPi / 2, 4e-15) << "seed " << seed;
  }
}

// Rotation taking (x, y, z) to a generic orientation (so no coordinate is special).
Vec3 rotate(const Vec3& p, double a, double b, double c) {
  auto rz = [](Vec3 v, double t) { return Vec3{std::cos(t) * v.x - std::sin(t) * v.y, std::sin(t) * v.x + std::cos(t) * v.y, v.z}; };
  auto rx = [](Vec3 v, double t) { return Vec3{v.x, std::cos(t) * v.y - std::sin(t) * v.z, std::sin(t) * v.y + std::cos(t) * v.z}; };
  return rz(rx(rz(p, a), b), c);
}

TEST(ExactCases, FlatJitteredGridHasZeroInteriorDefectAndCornerTurning) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  const int n = 12;
  TriangleSoup s;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      // Interior points jittered within the plane; the border stays straight.
      const bool border = i == 0 || j == 0 || i == n || j == n;
      Vec3 p{i + (border ? 0 : jitter(rng)), j + (border ? 0 : jitter(rng)), 0};
      s.positions.push_back(rotate(p, 0.3, 1.1, -0.7) + Vec3{0.25, -3, 7});
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Index a = Index(j * (n + 1) + i), b = a + 1, c = a + Index(n + 1), d = c + 1;
      s.triangles.push_back({a, b, d});
      s.triangles.push_back({a, d, c});
    }
  const HalfedgeMesh mesh = HalfedgeMesh::build(s);
  const Curvature c = compute_curvature(mesh);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const Index v = Index(j * (n + 1) + i);
      const bool corner = (i == 0 || i == n) && (j == 0 || j == n);
      const bool border = i == 0 || j == 0 || i == n || j == n;
      EXPECT_EQ(c.boundary[v], border ? 1 : 0);
      // Coordinates of size ~10: rounding of positions makes the plane flat to ~1e-15.
      if (!border) EXPECT_NEAR(c.angle_defect[v], 0.0, 1e-14);
      if (border) EXPECT_NEAR(c.boundary_turning[v], corner ? kPi / 2 : 0.0, 1e-14);
      EXPECT_NEAR(c.curvature_density[v], 0.0, 1e-13);
    }
}

// A fan around an apex: ring points q_i, triangles (apex, q_i, q_{i+1}). The apex is
// interior; its defect is checked against an independent long-double law-of-cosines sum.
TriangleSoup fan(const Vec3& apex, const std::vector<Vec3>& ring) {
  TriangleSoup s;
  s.positions.push_back(apex);
  for (const auto& q : ring) s.positions.push_back(q);
  const Index n = Index(ring.size());
  for (Index i = 0; i < n; ++i) s.triangles.push_back({0, 1 + i, 1 + (i + 1) % n});
  return s;
}

long double law_of_cosines_angle(const Vec3& o, const Vec3& p, const Vec3& q) {
  auto d2 = [](const Vec3& a, const Vec3& b) {
    const long double x = (long double)a.x - b.x, y = (long double)a.y - b.y, z = (long double)a.z - b.z;
    return x * x + y * y + z * z;
  };
  const long double a2 = d2(o, p), b2 = d2(o, q), c2 = d2(p, q);
  return std::acos((a2 + b2 - c2) / (2 * std::sqrt(a2 * b2)));
}

TEST(ExactCases, ConeApexDefect) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u01(0, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 3 + int(rng() % 20);
    const double h = 0.1 + 3 * u01(rng), r = 0.5 + u01(rng);
    std::vector<Vec3> ring;
    for (int i = 0; i < n; ++i) {
      const double t = 2 * kPi * (i + 0.4 * (u01(rng) - 0.5)) / n;
      ring.push_back({r * std::cos(t), r * std::sin(t), 0});
    }
    const Vec3 apex{0.05 * (u01(rng) - 0.5), 0.05 * (u01(rng) - 0.5), h};
    const Curvature c = compute_curvature(HalfedgeMesh::build(fan(apex, ring)));
    long double sum = 0;
    for (int i = 0; i < n; ++i) sum += law_of_cosines_angle(apex, ring[i], ring[(i + 1) % n]);
    const double expected = double(2 * std::numbers::pi_v<long double> - sum);
    // Angles here are >= ~0.1 rad, where the law of cosines in long double is good to ~1e-17.
    EXPECT_NEAR(c.angle_defect[0], expected, 4e-15) << "trial " << trial;
    EXPECT_GT(c.angle_defect[0], 0.0);
    // Regular ring, centred apex: 2 pi - n * 2 asin(r sin(pi/n) / slant).
  }
  for (int n : {3, 4, 7, 16}) {
    const double h = 1.3, r = 0.8;
    std::vector<Vec3> ring;
    for (int i = 0; i < n; ++i) ring.push_back({r * std::cos(2 * kPi * i / n), r * std::sin(2 * kPi * i / n), 0});
    const Curvature c = compute_curvature(HalfedgeMesh::build(fan({0, 0, h}, ring)));
    const double apex_angle = 2 * std::asin(r * std::sin(kPi / n) / std::hypot(r, h));
    EXPECT_NEAR(c.angle_defect[0], 2 * kPi - n * apex_angle, 1e-14) << n;
  }
}

TEST(ExactCases, SaddleAndMonkeySaddleFansHaveNegativeDefect) {
  for (int lobes : {2, 3, 5}) {  // saddle, monkey saddle, 5-fold
    for (int n : {12, 30, 90}) {
      std::vector<Vec3> ring;
      for (int i = 0; i < n; ++i) {
        const double t = 2 * kPi * i / n;
        ring.push_back({std::cos(t), std::sin(t), 0.8 * std::cos(lobes * t)});
      }
      const TriangleSoup s = fan({0, 0, 0}, ring);
      const Curvature c = compute_curvature(HalfedgeMesh::build(s));
      long double sum = 0;
      for (int i = 0; i < n; ++i) sum += law_of_cosines_angle(s.positions[0], ring[i], ring[(i + 1) % n]);
      const double expected = double(2 * std::numbers::pi_v<long double> - sum);
      EXPECT_LT(expected, -0.1);  // the construction really has total angle > 2 pi
      EXPECT_NEAR(c.angle_defect[0], expected, 1e-14) << lobes << " lobes, " << n;
      EXPECT_NEAR(c.angle_sum[0], double(sum), 1e-14);
    }
  }
}

TEST(ExactCases, TotalAngleAboveFourPiKeepsItsWinding) {
  // A ring winding twice around the apex, lifted to stay embedded-ish: total angle ~ 4 pi
  // and more; a branch error of the complex-product sum would be 2 pi off.
  for (int turns : {2, 3}) {
    const int n = 40 * turns;
    std::vector<Vec3> ring;
    for (int i = 0; i < n; ++i) {
      const double t = 2 * kPi * i / n * turns;
      ring.push_back({std::cos(t), std::sin(t), 0.3 * double(i) / n});
    }
    const TriangleSoup s = fan({0, 0, 0.15}, ring);
    // Not a closed ring geometrically (the last point is below the first), but the fan
    // is combinatorially a disk with the apex interior.
    const Curvature c = compute_curvature(HalfedgeMesh::build(s));
    long double sum = 0;
    for (int i = 0; i < n; ++i) sum += law_of_cosines_angle(s.positions[0], ring[i], ring[(i + 1) % n]);
    EXPECT_GT(double(sum), 2 * kPi * (turns - 0.5));
    EXPECT_NEAR(c.angle_sum[0], double(sum), 1e-13);
  }
}

// --- precision ---------------------------------------------------------------------

// Exact |u x v| and u . v of double vectors, in long double with error-free products.
long double exact_angle(const Vec3& u, const Vec3& v) {
  auto dop = [](double a, double b, double c, double d) {
    const double p = a * b, pe = std::fma(a, b, -p), q = c * d, qe = std::fma(c, d, -q);
    return ((long double)p - q) + ((long double)pe - qe);
  };
  const long double x = dop(u.y, v.z, u.z, v.y), y = dop(u.z, v.x, u.x, v.z), z = dop(u.x, v.y, u.y, v.x);
  const long double d = (long double)u.x * v.x + (long double)u.y * v.y + (long double)u.z * v.z;
  return std::atan2(std::sqrt(x * x + y * y + z * z), d);
}

TEST(Precision, CornerAnglesNearZeroAndNearPi) {
  // Corner 0 at the origin, so its two edge vectors are the exact positions p1, p2 and
  // the reference angle is that of exactly these doubles. 1e-15 relative: a few ulps.
  // A plain cross product would be off by ~1e-16 absolute = 1e-8 relative here, acos
  // of the normalised dot by ~1e-8 absolute.
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u01(0, 1);
  double worst = 0;
  for (double target : {1e-8, 3e-11, kPi - 1e-8, kPi - 1e-6, 1e-3, kPi / 2}) {
    for (int trial = 0; trial < 300; ++trial) {
      const double l1 = 0.5 + 1.5 * u01(rng), l2 = 0.5 + 1.5 * u01(rng);
      const double a = 6 * u01(rng), b = 3 * u01(rng), c = 6 * u01(rng);
      TriangleSoup s;
      s.positions = {{0, 0, 0}, rotate({l1, 0, 0}, a, b, c),
                     rotate({l2 * std::cos(target), l2 * std::sin(target), 0}, a, b, c)};
      s.triangles = {{0, 1, 2}};
      const auto angles = corner_angles(HalfedgeMesh::build(s));
      const long double ref = exact_angle(s.positions[1], s.positions[2]);
      const double rel = double(std::abs((long double)angles[0] - ref) / ref);
      worst = std::max(worst, rel);
      EXPECT_LT(rel, 1e-15) << "target " << target << " trial " << trial;
      // The three angles of a triangle add up to pi (to rounding of pi-sized numbers).
      EXPECT_NEAR(angles[0] + angles[1] + angles[2], kPi, 2e-15);
    }
  }
  std::cout << "worst relative corner-angle error " << worst << "\n";
}

TEST(Precision, NearlyFlatVertexDefectAgainstLongDouble) {
  // Interior vertex of a fan whose ring lies in a generic plane, the apex lifted by a
  // tiny delta: the defect is O(delta^2), the angle sum 2 pi minus that. Reference: each
  // corner angle in long double (atan2 of long-double cross and dot of the exact
  // long-double edge vectors), summed in long double, subtracted from a long-double 2 pi.
  // 1e-14 absolute: the defect is the difference of numbers ~2 pi, so this is a few ulps
  // of 2 pi (8.9e-16) over up to 64 corners.
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u01(0, 1);
  double worst = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 3 + int(rng() % 62);
    const double delta = std::pow(10.0, -9 + 4 * u01(rng)) * (rng() & 1 ? 1 : -1);
    const double a = 6 * u01(rng), b = 3 * u01(rng), c = 6 * u01(rng);
    const Vec3 origin{3 * u01(rng) - 1.5, 2 * u01(rng), -u01(rng)};
    std::vector<double> t(n);
    for (int i = 0; i < n; ++i) t[i] = 2 * kPi * (i + 0.45 * (u01(rng) - 0.5)) / n;
    std::vector<Vec3> ring;
    for (int i = 0; i < n; ++i) {
      const double r = 0.3 + u01(rng);
      ring.push_back(origin + rotate({r * std::cos(t[i]), r * std::sin(t[i]), 0}, a, b, c));
    }
    const Vec3 apex = origin + rotate({0.01 * u01(rng), 0.01 * u01(rng), delta}, a, b, c);
    const TriangleSoup s = fan(apex, ring);
    const Curvature cv = compute_curvature(HalfedgeMesh::build(s));
    long double sum = 0;
    for (int i = 0; i < n; ++i) {
      const Vec3& p = ring[i];
      const Vec3& q = ring[(i + 1) % n];
      const long double ux = (long double)p.x - apex.x, uy = (long double)p.y - apex.y, uz = (long double)p.z - apex.z;
      const long double vx = (long double)q.x - apex.x, vy = (long double)q.y - apex.y, vz = (long double)q.z - apex.z;
      const long double cx = uy * vz - uz * vy, cy = uz * vx - ux * vz, cz = ux * vy - uy * vx;
      sum += std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), ux * vx + uy * vy + uz * vz);
    }
    const long double ref = 2 * std::numbers::pi_v<long double> - sum;
    const double err = double(std::abs((long double)cv.angle_defect[0] - ref));
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-14) << "trial " << trial << " valence " << n << " delta " << delta;
  }
  std::cout << "worst absolute defect error at nearly flat vertices " << worst << "\n";
}

TEST(Precision, ScaleInvarianceFromTinyToHugeAndHighValence) {
  // Scaling a mesh by a power of two scales every coordinate exactly, so angles and
  // defects must not change at all; at 2^-200 each corner factor |a||b| is ~2^-400, and a
  // valence-2000 vertex would underflow its product without the exact rescaling.
  for (int n : {6, 50, 2000}) {
    std::vector<Vec3> ring;
    for (int i = 0; i < n; ++i) {
      const double t = 2 * kPi * i / n;
      ring.push_back({std::cos(t), std::sin(t), 0.3 * std::cos(3 * t)});
    }
    const TriangleSoup base = fan({0.01, -0.02, 0.4}, ring);
    const Curvature ref = compute_curvature(HalfedgeMesh::build(base));
    for (double scale : {0x1p-200, 0x1p-60, 0x1p60, 0x1p200}) {
      TriangleSoup s = base;
      for (auto& p : s.positions) p *= scale;
      const Curvature c = compute_curvature(HalfedgeMesh::build(s));
      for (std::size_t v = 0; v < s.positions.size(); ++v) {
        EXPECT_EQ(c.angle_defect[v], ref.angle_defect[v]) << n << " scale " << scale;
        EXPECT_EQ(c.boundary_turning[v], ref.boundary_turning[v]) << n << " scale " << scale;
      }
      EXPECT_LT(std::abs(c.total.residual), 1e-12 * n);
    }
  }
}

// --- vertex areas --------------------------------------------------------------------

TEST(VertexAreas, BothKindsAddUpToTheTotalArea) {
  for (const auto& spec : kSurfaces) {
    const HalfedgeMesh mesh = generated(spec, spec.starts_with("sphere") || spec.starts_with("ellipsoid") ? 3 : 14,
                                        true, 3);
    const MeshInfo info = mesh_info(mesh);
    for (auto kind : {VertexAreaKind::barycentric, VertexAreaKind::voronoi}) {
      const Curvature c = compute_curvature(mesh, {kind});
      double sum = 0;
      for (double a : c.vertex_area) {
        sum += a;
        EXPECT_GT(a, 0.0);
      }
      EXPECT_NEAR(sum, info.area, 1e-12 * info.area) << spec << " " << to_string(kind);
    }
  }
}

TEST(VertexAreas, VoronoiOfAnAcuteTriangleIsTheCircumcentreSplit) {
  // Equilateral triangle: each corner's Voronoi region is one third (the circumcentre is
  // the centroid); a right isosceles triangle (legs 1): the right corner gets 1/4, each
  // acute corner 1/8 (circumcentre at the hypotenuse midpoint).
  TriangleSoup eq;
  eq.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, std::sqrt(3.0) / 2, 0}};
  eq.triangles = {{0, 1, 2}};
  const auto a = mixed_voronoi_areas(HalfedgeMesh::build(eq));
  for (double x : a) EXPECT_NEAR(x, std::sqrt(3.0) / 12, 1e-16);
  TriangleSoup right;
  right.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  right.triangles = {{0, 1, 2}};
  const auto b = mixed_voronoi_areas(HalfedgeMesh::build(right));
  EXPECT_NEAR(b[0], 0.25, 1e-16);
  EXPECT_NEAR(b[1], 0.125, 1e-16);
  EXPECT_NEAR(b[2], 0.125, 1e-16);
  // Obtuse at corner 2: A/2 there, A/4 at the others.
  TriangleSoup obtuse;
  obtuse.positions = {{0, 0, 0}, {2, 0, 0}, {1, 0.3, 0}};
  obtuse.triangles = {{0, 1, 2}};
  const auto o = mixed_voronoi_areas(HalfedgeMesh::build(obtuse));
  EXPECT_NEAR(o[2], 0.15, 1e-16);
  EXPECT_NEAR(o[0], 0.075, 1e-16);
  EXPECT_NEAR(o[1], 0.075, 1e-16);
}

TEST(VertexAreas, BoundaryVertexTakesAreaWeightedMeanOfInteriorNeighbours) {
  const HalfedgeMesh mesh = generated("saddle:c=1,size=1", 8, true, 2);
  const Curvature c = compute_curvature(mesh);
  int checked = 0;
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    if (!c.boundary[v]) {
      EXPECT_DOUBLE_EQ(c.curvature_density[v], c.angle_defect[v] / c.vertex_area[v]);
      continue;
    }
    // Neighbours through the faces (independent of the edge loop the library uses).
    std::set<Index> nbrs;
    for (Index f = 0; f < mesh.num_faces(); ++f) {
      const Triangle& t = mesh.triangle(f);
      if (t[0] == v || t[1] == v || t[2] == v)
        for (Index w : t)
          if (w != v) nbrs.insert(w);
    }
    double num2 = 0, den2 = 0;
    for (Index w : nbrs)
      if (!c.boundary[w]) { num2 += c.vertex_area[w] * c.curvature_density[w]; den2 += c.vertex_area[w]; }
    EXPECT_NEAR(c.curvature_density[v], den2 > 0 ? num2 / den2 : 0.0, 1e-12);
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(VertexAreas, UnknownKindIsAUsageError) {
  EXPECT_THROW(parse_vertex_area_kind("cotan"), UsageError);
  EXPECT_EQ(parse_vertex_area_kind("voronoi"), VertexAreaKind::voronoi);
}

// --- convergence (docs/model.md section 8) ------------------------------------------------

double mean_edge_length(const HalfedgeMesh& m) { return mesh_info(m).mean_edge_length; }

// Least-squares slope of log e against log h.
double fitted_order(const std::vector<double>& h, const std::vector<double>& e) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = double(h.size());
  for (std::size_t i = 0; i < h.size(); ++i) {
    const double x = std::log(h[i]), y = std::log(e[i]);
    sx += x; sy += y; sxx += x * x; sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// phi for the weak error: smooth, no symmetry of the torus.
double test_function(const Vec3& p) { return std::exp(p.x / 3) * (1 + 0.5 * p.z) + 0.2 * p.y * p.y; }

// integral over the torus (a, b) of K phi dA by the trapezoidal rule in (u, v), which is
// spectrally accurate for this periodic analytic integrand; K dA = cos v du dv.
double exact_weak_integral(double a, double b) {
  const int n = 400;
  double sum = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double u = 2 * kPi * i / n, v = 2 * kPi * j / n;
      const Vec3 p{(a + b * std::cos(v)) * std::cos(u), (a + b * std::cos(v)) * std::sin(u), b * std::sin(v)};
      sum += std::cos(v) * test_function(p);
    }
  return sum * (2 * kPi / n) * (2 * kPi / n);
}

struct TorusLevel { double h, max_error, weak_error; };

std::vector<TorusLevel> torus_levels(bool irregular) {
  const double a = 2, b = 1;
  auto torus = parse_surface("torus:a=2,b=1");
  const double exact = exact_weak_integral(a, b);
  std::vector<TorusLevel> out;
  for (int res : {16, 32, 64, 128}) {
    const HalfedgeMesh mesh = HalfedgeMesh::build(generate_mesh(*torus, {res, irregular, 17}));
    const Curvature c = compute_curvature(mesh);
    const CurvatureError err = compare_with_surface(mesh, c, *torus);
    double weak = 0;
    for (Index v = 0; v < mesh.num_vertices(); ++v) weak += c.angle_defect[v] * test_function(mesh.position(v));
    out.push_back({mean_edge_length(mesh), err.max, std::abs(weak - exact)});
    std::cout << (irregular ? "irregular" : "regular") << " torus res " << res << ": h " << out.back().h
              << " max |K_v - K| " << err.max << " l2 " << err.l2 << " weak error " << out.back().weak_error << "\n";
  }
  return out;
}

TEST(Convergence, ExactWeakIntegralMatchesItsClosedFormForPhiCosV) {
  // Sanity of the quadrature itself: with phi = cos v the integral is 2 pi^2 exactly.
  const int n = 64;
  double sum = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) sum += std::cos(2 * kPi * j / n) * std::cos(2 * kPi * j / n);
  EXPECT_NEAR(sum * (2 * kPi / n) * (2 * kPi / n), 2 * kPi * kPi, 1e-12);
}

TEST(Convergence, RegularTorusPointwiseSecondOrderAndWeakConvergence) {
  const auto levels = torus_levels(false);
  std::vector<double> h, e, w;
  for (const auto& l : levels) { h.push_back(l.h); e.push_back(l.max_error); w.push_back(l.weak_error); }
  const double p = fitted_order(h, e), q = fitted_order(h, w);
  std::cout << "regular torus: pointwise order " << p << ", weak order " << q << "\n";
  // Valence-6 grid with parallelogram symmetry in (u, v): O(h^2) (Xu 2006).
  EXPECT_GT(p, 1.8);
  EXPECT_GT(q, 1.8);
}

TEST(Convergence, JitteredTorusPointwiseStallsButWeakConverges) {
  const auto levels = torus_levels(true);
  std::vector<double> h, e, w;
  for (const auto& l : levels) { h.push_back(l.h); e.push_back(l.max_error); w.push_back(l.weak_error); }
  const double p = fitted_order(h, e), q = fitted_order(h, w);
  std::cout << "jittered torus: pointwise order " << p << ", weak order " << q << "\n";
  // Borrelli-Cazals-Morvan: the pointwise error stays O(1) under refinement; the
  // finest level's max error is no better than a third of the coarsest's.
  EXPECT_LT(p, 0.5);
  EXPECT_GT(e.back(), e.front() / 3);
  // Cheeger-Mueller-Schrader: as a measure it converges; ~O(h^2) in practice.
  EXPECT_GT(q, 1.5);
}

// --- the `curvature` subcommand --------------------------------------------------------

std::filesystem::path write_torus(const std::filesystem::path& dir, bool irregular) {
  auto torus = parse_surface("torus:a=2,b=1");
  const auto path = dir / (irregular ? "torus_irregular.obj" : "torus.obj");
  write_mesh(path, generate_mesh(*torus, {24, irregular, 3}));
  return path;
}

TEST(CurvatureCli, JsonMatchesTheLibrary) {
  const auto dir = test::scratch_dir("curvature_cli_json");
  const auto mesh_path = write_torus(dir, true);
  for (std::string area : {"barycentric", "voronoi"}) {
    const auto r = test::run_cli({"curvature", mesh_path.string(), "--area", area, "--reference",
                                  "torus:a=2,b=1", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    const LoadedMesh m = load_mesh(mesh_path);
    const Curvature c = compute_curvature(m.mesh, {parse_vertex_area_kind(area)});
    const auto& gb = j.at("gauss_bonnet");
    EXPECT_NEAR(gb.at("sum_angle_defect").get<double>(), c.total.sum_angle_defect, 1e-12);
    EXPECT_NEAR(gb.at("sum_boundary_turning").get<double>(), 0.0, 1e-12);
    EXPECT_NEAR(gb.at("two_pi_chi").get<double>(), 0.0, 0.0);
    EXPECT_LT(std::abs(gb.at("residual").get<double>()), 1e-12 * m.mesh.num_vertices());
    double kmin = 1e300, kmax = -1e300, area_sum = 0;
    for (Index v = 0; v < m.mesh.num_vertices(); ++v) {
      kmin = std::min(kmin, c.curvature_density[v]);
      kmax = std::max(kmax, c.curvature_density[v]);
    }
    for (double a : c.face_area) area_sum += a;
    EXPECT_DOUBLE_EQ(j.at("K_min").get<double>(), kmin);
    EXPECT_DOUBLE_EQ(j.at("K_max").get<double>(), kmax);
    EXPECT_NEAR(j.at("area").get<double>(), area_sum, 1e-12 * area_sum);
    auto torus = parse_surface("torus:a=2,b=1");
    const CurvatureError err = compare_with_surface(m.mesh, c, *torus);
    EXPECT_DOUBLE_EQ(j.at("error").at("max").get<double>(), err.max);
    EXPECT_DOUBLE_EQ(j.at("error").at("l2").get<double>(), err.l2);
  }
  // Without --reference there is no error object.
  const auto r = test::run_cli({"curvature", mesh_path.string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(nlohmann::json::parse(r.out).contains("error"));
}

TEST(CurvatureCli, CsvHeaderAndRows) {
  const auto dir = test::scratch_dir("curvature_cli_csv");
  const auto mesh_path = write_torus(dir, false);
  const auto csv = dir / "k.csv";
  const auto r = test::run_cli({"curvature", mesh_path.string(), "-o", csv.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(r.out.empty());  // the human summary
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "vertex,x,y,z,boundary,angle_defect,area,K");
  const LoadedMesh m = load_mesh(mesh_path);
  const Curvature c = compute_curvature(m.mesh);
  Index rows = 0;
  double defect_sum = 0;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string field;
    std::vector<std::string> f;
    while (std::getline(ss, field, ',')) f.push_back(field);
    ASSERT_EQ(f.size(), 8u) << line;
    const Index v = Index(std::stoul(f[0]));
    EXPECT_EQ(v, rows);
    EXPECT_DOUBLE_EQ(std::stod(f[5]), c.angle_defect[v]);  // written with 17 digits
    EXPECT_DOUBLE_EQ(std::stod(f[7]), c.curvature_density[v]);
    defect_sum += std::stod(f[5]);
    ++rows;
  }
  EXPECT_EQ(rows, m.mesh.num_vertices());
  EXPECT_NEAR(defect_sum, 0.0, 1e-12 * rows);
}

TEST(CurvatureCli, PlyAndVtkWritten) {
  const auto dir = test::scratch_dir("curvature_cli_ply");
  const auto mesh_path = write_torus(dir, true);
  for (std::string ext : {".ply", ".vtk"}) {
    const auto out = dir / ("k" + ext);
    const auto r = test::run_cli({"curvature", mesh_path.string(), "-o", out.string(), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(nlohmann::json::accept(r.out));
    std::ifstream in(out, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("angle_defect"), std::string::npos) << ext;
    EXPECT_NE(text.find("K"), std::string::npos) << ext;
    if (ext == ".ply") EXPECT_NE(text.find("red"), std::string::npos);
    if (ext == ".ply") {  // read the geometry back (VTK has no reader here): same counts
      const LoadedMesh back = load_mesh(out);
      const LoadedMesh orig = load_mesh(mesh_path);
      EXPECT_EQ(back.mesh.num_vertices(), orig.mesh.num_vertices());
      EXPECT_EQ(back.mesh.num_faces(), orig.mesh.num_faces());
    } else {
      EXPECT_NE(text.find("POINT_DATA"), std::string::npos);
    }
  }
}

TEST(CurvatureCli, BadInputsAndUsage) {
  const auto dir = test::scratch_dir("curvature_cli_bad");
  const auto mesh_path = write_torus(dir, false);
  EXPECT_EQ(test::run_cli({"curvature", (dir / "missing.obj").string()}).exit_code, 1);
  {
    std::ofstream(dir / "garbage.obj") << "v 0 0 0\nf 1 2 3\n";
    const auto r = test::run_cli({"curvature", (dir / "garbage.obj").string()});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_FALSE(r.err.empty());
  }
  auto r = test::run_cli({"curvature", mesh_path.string(), "--area", "cotan"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cotan"), std::string::npos) << r.err;
  r = test::run_cli({"curvature", mesh_path.string(), "--reference", "donut:a=1"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  r = test::run_cli({"curvature", mesh_path.string(), "-o", (dir / "k.xyz").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  r = test::run_cli({"curvature", mesh_path.string(), "-o", (dir / "no" / "such" / "dir" / "k.csv").string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(test::run_cli({"curvature"}).exit_code, 2);
  EXPECT_EQ(test::run_cli({"curvature", "--help"}).exit_code, 0);
}

// The kernel keeps nothing allocated after it returns: its per-vertex accumulators (32
// bytes per vertex) were a thread_local that stayed for the process's life, 164 MB beside a
// 10.24M-face walk (issue 16, fifth pass). The heap in use after a call, less before it,
// is the output's arrays and no more (glibc's mallinfo2: in-use heap and mmapped blocks;
// skipped under a sanitizer, whose allocator mallinfo2 does not see). Several meshes, two
// calls each (the second reuses the output's storage, so it adds nothing at all).
TEST(AngleDefectAndArea, KeepsNothingAllocatedAfterItReturns) {
#if defined(__SANITIZE_ADDRESS__) || !defined(__GLIBC__)
  GTEST_SKIP() << "needs glibc's own allocator (mallinfo2)";
#else
  auto in_use = [] {
    const struct mallinfo2 m = mallinfo2();
    return std::int64_t(m.uordblks + m.hblkhd);
  };
  for (const auto& spec : {"sphere:R=1", "torus:a=2,b=1", "saddle:c=1,size=1"})
    for (int res : {160}) {
      // At least 12,800 vertices: blocks this large come from mmap or the heap's top, so
      // mallinfo2 counts them exactly (small freed blocks sit in malloc's caches, still
      // counted as in use).
      const HalfedgeMesh mesh = generated(spec, spec[1] == 'p' ? res / 40 + 2 : res, true, 5);
      AngleDefectAndArea out;
      const std::int64_t before = in_use();
      compute_angle_defect_and_area(mesh, out);
      const std::int64_t after = in_use();
      const std::int64_t outputs = std::int64_t(
          out.boundary.capacity() + sizeof(double) * (out.angle_sum.capacity() + out.angle_defect.capacity() +
                                                      out.boundary_turning.capacity() + out.face_area.capacity() +
                                                      out.barycentric_area.capacity()));
      const std::int64_t accumulators = 32 * std::int64_t(mesh.num_vertices());
      // Malloc's own bookkeeping: 16 bytes a block, six blocks.
      EXPECT_LE(after - before, outputs + 6 * 16) << spec << " " << res << ": accumulators " << accumulators;
      compute_angle_defect_and_area(mesh, out);
      EXPECT_EQ(in_use(), after) << spec << " " << res;
    }
#endif
}

}  // namespace
}  // namespace gg
