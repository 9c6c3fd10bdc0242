// The load path's fast code (issue 16) against the code it replaced or a slower
// independent route, on random soups with fixed seeds and on every shared mesh:
//   - weld_float32_triangles (binary STL welded while read) == weld_vertices(.., 0) on the
//     widened soup, bit for bit, with +0/-0, NaN, Inf, duplicates and soups with no sharing;
//   - load_mesh (the fused STL path) == import_mesh + load_soup (the old one) on every
//     shared mesh and on binary STL files written here, weld tolerance 0 and > 0;
//   - EdgeTable::build (sorted in place) == the former bucket-array construction, restated
//     here, on soups with every kind of defect, buckets of more than 64 halfedges included;
//   - HalfedgeMesh::build(soup, EdgeTable&&) == build(soup, const EdgeTable&);
//   - is_exactly_collinear (a static filter before CGAL) == exact integer arithmetic on
//     lattice points scaled by powers of two from 2^-600 to 2^600;
//   - the binary PLY reader's fast paths (fixed vertex records, uchar-counted triangle
//     lists) == its general loop (the same files with a layout the fast paths do not
//     take), results and messages, on random meshes with polygons, bad indices and
//     truncations, both byte orders.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/import.h"
#include "mesh/edge_table.h"
#include "mesh/halfedge_mesh.h"
#include "mesh/load.h"
#include "mesh/validate.h"
#include "mesh/weld.h"
#include "support/defect_soups.h"
#include "support/test_support.h"

namespace gg {
namespace {

namespace fs = std::filesystem;

// 50-byte binary STL records of `corners` (3 per face), float32 little-endian.
std::string stl_records(const std::vector<float>& corners) {
  std::string bytes;
  const std::size_t faces = corners.size() / 9;
  bytes.resize(faces * 50, '\0');
  for (std::size_t f = 0; f < faces; ++f) std::memcpy(&bytes[f * 50 + 12], &corners[9 * f], 36);
  return bytes;
}

TriangleSoup widened(const std::vector<float>& corners) {
  TriangleSoup s;
  for (std::size_t i = 0; i + 2 < corners.size(); i += 3) s.positions.push_back({corners[i], corners[i + 1], corners[i + 2]});
  for (Index f = 0; f < Index(corners.size() / 9); ++f) s.triangles.push_back({3 * f, 3 * f + 1, 3 * f + 2});
  return s;
}

void expect_bit_identical(const TriangleSoup& a, const TriangleSoup& b, const std::string& what) {
  ASSERT_EQ(a.positions.size(), b.positions.size()) << what;
  ASSERT_EQ(a.triangles.size(), b.triangles.size()) << what;
  for (std::size_t i = 0; i < a.positions.size(); ++i)
    for (int c = 0; c < 3; ++c)
      ASSERT_EQ(std::bit_cast<std::uint64_t>(a.positions[i][c]), std::bit_cast<std::uint64_t>(b.positions[i][c]))
          << what << ": vertex " << i;
  for (std::size_t f = 0; f < a.triangles.size(); ++f) ASSERT_EQ(a.triangles[f], b.triangles[f]) << what << ": face " << f;
}

// Random float corners drawn from `distinct` base points (so that corners repeat), with
// signed zeros, NaN and Inf mixed in.
std::vector<float> random_corners(std::mt19937_64& rng, std::size_t distinct, std::size_t faces) {
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::vector<std::array<float, 3>> base(distinct);
  for (auto& p : base) p = {unit(rng), unit(rng), unit(rng)};
  // Specials: signed zeros in any coordinate, non-finite values.
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const std::vector<float> specials = {0.0f, -0.0f, nan, -nan, inf, -inf, 1.0f, -1.0f};
  std::uniform_int_distribution<std::size_t> pick(0, distinct - 1), pick_special(0, specials.size() - 1);
  std::uniform_int_distribution<int> coin(0, 15), axis(0, 2);
  std::vector<float> corners;
  for (std::size_t i = 0; i < 3 * faces; ++i) {
    std::array<float, 3> p = base[pick(rng)];
    if (coin(rng) == 0) p[axis(rng)] = specials[pick_special(rng)];
    corners.insert(corners.end(), p.begin(), p.end());
  }
  return corners;
}

TEST(LoadFastPaths, Float32WeldEqualsWeldVerticesOnRandomSoups) {
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    std::mt19937_64 rng(seed);
    const std::size_t distinct = seed % 8 == 0 ? 20000 : 3 + seed * 37;  // 20000: the table grows
    const std::size_t faces = seed % 5 == 0 ? distinct : 2 * distinct;
    const std::vector<float> corners = random_corners(rng, distinct, faces);
    TriangleSoup expected = widened(corners);
    const WeldResult want = weld_vertices(expected, 0.0);
    const std::string bytes = stl_records(corners);
    TriangleSoup got;
    const WeldResult r = weld_float32_triangles(bytes.data() + 12, faces, 50, got);
    EXPECT_EQ(r.vertices_before, want.vertices_before) << "seed " << seed;
    EXPECT_EQ(r.vertices_after, want.vertices_after) << "seed " << seed;
    expect_bit_identical(got, expected, "seed " + std::to_string(seed));
  }
}

TEST(LoadFastPaths, Float32WeldSignedZerosNaNAndNoSharing) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // -0 and +0 one position (the first occurrence's sign kept); NaN corners never merged.
  const std::vector<float> corners = {-0.0f, 0.0f, 1, 0.0f, -0.0f, 1, 1, 1, 1,  //
                                      nan,   0,    0, nan,  0,     0, 0, 0, 1};
  TriangleSoup expected = widened(corners);
  weld_vertices(expected, 0.0);
  const std::string bytes = stl_records(corners);
  TriangleSoup got;
  const WeldResult r = weld_float32_triangles(bytes.data() + 12, 2, 50, got);
  EXPECT_EQ(r.vertices_after, 4u);  // (-0,0,1), (1,1,1), NaN, NaN
  expect_bit_identical(got, expected, "specials");
  EXPECT_TRUE(std::signbit(got.positions[0].x));
  // Every corner distinct (a soup): nothing merged, every position kept in order.
  std::vector<float> distinct;
  for (int i = 0; i < 9 * 500; ++i) distinct.push_back(float(i) * 0.25f);
  TriangleSoup want = widened(distinct);
  weld_vertices(want, 0.0);
  TriangleSoup all;
  weld_float32_triangles(stl_records(distinct).data() + 12, 500, 50, all);
  EXPECT_EQ(all.positions.size(), 1500u);
  expect_bit_identical(all, want, "no sharing");
}

void write_stl(const fs::path& path, const std::vector<float>& corners) {
  std::string header(80, ' ');
  const std::uint32_t n = std::uint32_t(corners.size() / 9);
  std::string count(4, '\0');
  std::memcpy(count.data(), &n, 4);
  std::ofstream(path, std::ios::binary) << header << count << stl_records(corners);
}

// The old road: import (every STL corner its own vertex), then load_soup (which welds).
LoadedMesh load_old_way(const fs::path& path, const LoadOptions& options) {
  ImportResult imported = import_mesh(path);
  LoadedMesh m = load_soup(std::move(imported.soup), options, path.string());
  m.report.format = imported.format;
  return m;
}

void expect_same_load(const fs::path& path, const LoadOptions& options) {
  std::string old_error, new_error;
  LoadedMesh a, b;
  try {
    a = load_old_way(path, options);
  } catch (const InputError& e) {
    old_error = e.what();
  }
  try {
    b = load_mesh(path, options);
  } catch (const InputError& e) {
    new_error = e.what();
  }
  ASSERT_EQ(new_error, old_error) << path;
  if (!old_error.empty()) return;
  EXPECT_EQ(b.report.format, a.report.format) << path;
  EXPECT_EQ(b.report.weld.vertices_before, a.report.weld.vertices_before) << path;
  EXPECT_EQ(b.report.weld.vertices_after, a.report.weld.vertices_after) << path;
  ASSERT_EQ(b.report.validation.findings.size(), a.report.validation.findings.size()) << path;
  for (std::size_t i = 0; i < a.report.validation.findings.size(); ++i)
    EXPECT_EQ(b.report.validation.findings[i].describe(), a.report.validation.findings[i].describe()) << path;
  expect_bit_identical(b.mesh.soup(), a.mesh.soup(), path.string());
  EXPECT_TRUE(std::equal(a.mesh.twins().begin(), a.mesh.twins().end(), b.mesh.twins().begin(), b.mesh.twins().end()))
      << path;
}

TEST(LoadFastPaths, LoadMeshEqualsImportThenLoadSoupOnSharedMeshes) {
  GG_REQUIRE_SHARED_MESHES();
  for (const fs::path& file : test::shared_mesh_files()) {
    if (file.extension() == ".gltf" || file.extension() == ".glb") continue;
    LoadOptions options;
    expect_same_load(file, options);
    options.weld_tolerance = 1e-6;
    expect_same_load(file, options);
    options.weld_tolerance = 0;
    options.repair = true;
    expect_same_load(file, options);
  }
}

TEST(LoadFastPaths, LoadMeshEqualsImportThenLoadSoupOnBinaryStl) {
  const fs::path dir = test::scratch_dir("load-fast-paths");
  // A clean closed sphere, a random soup with specials (refused: the same message), and
  // the sphere with -0.0 corners written next to +0.0 ones.
  const TriangleSoup sphere = test::subdivided_sphere(3);
  std::vector<float> corners;
  for (const Triangle& t : sphere.triangles)
    for (Index v : t)
      for (int c = 0; c < 3; ++c) corners.push_back(float(sphere.positions[v][c]));
  write_stl(dir / "sphere.stl", corners);
  std::vector<float> signed_zeros = corners;
  for (std::size_t i = 0; i < signed_zeros.size(); i += 7)
    if (signed_zeros[i] == 0.0f) signed_zeros[i] = -0.0f;
  write_stl(dir / "zeros.stl", signed_zeros);
  std::mt19937_64 rng(7);
  write_stl(dir / "random.stl", random_corners(rng, 300, 600));
  for (const char* name : {"sphere.stl", "zeros.stl", "random.stl"})
    for (double tolerance : {0.0, 1e-3}) {
      LoadOptions options;
      options.weld_tolerance = tolerance;
      expect_same_load(dir / name, options);
      options.repair = true;
      expect_same_load(dir / name, options);
    }
}

// The edge table as it was built before (a 64-bit bucket array), restated.
EdgeTable reference_edge_table(const TriangleSoup& soup, std::vector<std::array<Index, 2>>& ends) {
  const std::size_t nv = soup.positions.size(), nh = soup.triangles.size() * 3;
  std::vector<Index> start(nv + 1, 0);
  for (std::size_t h = 0; h < nh; ++h) ++start[std::min(corner_tail(soup, Index(h)), corner_head(soup, Index(h))) + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<std::uint64_t> bucket(nh);
  std::vector<Index> fill(start.begin(), start.end() - 1);
  for (std::size_t h = 0; h < nh; ++h) {
    const Index a = corner_tail(soup, Index(h)), b = corner_head(soup, Index(h));
    bucket[fill[std::min(a, b)]++] = (std::uint64_t(std::max(a, b)) << 32) | h;
  }
  EdgeTable t;
  t.corner_edge.resize(nh);
  t.corners.resize(nh);
  std::size_t k = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    std::sort(bucket.begin() + start[v], bucket.begin() + start[v + 1]);
    for (std::size_t i = start[v]; i < start[v + 1];) {
      const Index w = Index(bucket[i] >> 32);
      const Index e = Index(t.offsets.size());
      t.offsets.push_back(Index(k));
      ends.push_back({Index(v), w});
      for (; i < start[v + 1] && Index(bucket[i] >> 32) == w; ++i) {
        t.corners[k++] = Index(bucket[i]);
        t.corner_edge[Index(bucket[i])] = e;
      }
    }
  }
  t.offsets.push_back(Index(k));
  return t;
}

// `ends`: the reference's edge ends, against EdgeTable::ends.
void expect_same_table(const TriangleSoup& soup, const EdgeTable& a, const EdgeTable& b,
                       const std::vector<std::array<Index, 2>>& ends, const std::string& what) {
  ASSERT_EQ(a.num_edges(), Index(ends.size())) << what;
  for (Index e = 0; e < a.num_edges(); ++e) ASSERT_EQ(a.ends(soup, e), ends[e]) << what << ": edge " << e;
  EXPECT_EQ(a.offsets, b.offsets) << what;
  EXPECT_EQ(a.corners, b.corners) << what;
  EXPECT_EQ(a.corner_edge, b.corner_edge) << what;
}

TEST(LoadFastPaths, EdgeTableEqualsTheBucketConstruction) {
  // Random soups on few vertices: repeated vertices, duplicate faces, non-manifold edges,
  // vertices that are the smaller end of hundreds of halfedges (the sorted-bucket path).
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    std::mt19937_64 rng(seed);
    const Index nv = Index(4 + seed * (seed % 3 == 0 ? 1 : 50));
    std::uniform_int_distribution<Index> pick(0, nv - 1);
    TriangleSoup soup;
    soup.positions.resize(nv);
    for (std::size_t f = 0; f < 40 * seed; ++f) soup.triangles.push_back({pick(rng), pick(rng), pick(rng)});
    std::vector<std::array<Index, 2>> ends;
    const EdgeTable reference = reference_edge_table(soup, ends);
    expect_same_table(soup, EdgeTable::build(soup), reference, ends, "seed " + std::to_string(seed));
  }
  for (int levels = 0; levels <= 3; ++levels) {
    const TriangleSoup s = test::subdivided_sphere(levels);
    std::vector<std::array<Index, 2>> ends;
    const EdgeTable reference = reference_edge_table(s, ends);
    expect_same_table(s, EdgeTable::build(s), reference, ends, "sphere " + std::to_string(levels));
  }
  TriangleSoup empty;
  std::vector<std::array<Index, 2>> no_ends;
  const EdgeTable reference = reference_edge_table(empty, no_ends);
  expect_same_table(empty, EdgeTable::build(empty), reference, no_ends, "empty");
}

TEST(LoadFastPaths, BuildConsumingTheEdgeTableEqualsBuildFromIt) {
  GG_REQUIRE_SHARED_MESHES();
  std::vector<TriangleSoup> soups = {test::subdivided_sphere(2), test::cube()};
  for (const fs::path& file : test::shared_mesh_files()) {
    if (file.extension() == ".gltf" || file.extension() == ".glb") continue;
    try {
      soups.push_back(load_mesh(file).mesh.soup());
    } catch (const InputError&) {  // refused meshes have no connectivity to compare
    }
  }
  for (const TriangleSoup& s : soups) {
    const EdgeTable table = EdgeTable::build(s);
    const HalfedgeMesh a = HalfedgeMesh::build(s, table);
    EdgeTable consumed = EdgeTable::build(s);
    const HalfedgeMesh b = HalfedgeMesh::build(s, std::move(consumed));
    ASSERT_EQ(a.num_halfedges(), b.num_halfedges());
    ASSERT_EQ(a.num_edges(), b.num_edges());
    for (Index h = 0; h < a.num_halfedges(); ++h) {
      ASSERT_EQ(a.twin(h), b.twin(h)) << h;
      ASSERT_EQ(a.tail(h), b.tail(h)) << h;
      ASSERT_EQ(a.edge(h), b.edge(h)) << h;
      ASSERT_EQ(a.next(h), b.next(h)) << h;
      ASSERT_EQ(a.prev(h), b.prev(h)) << h;
    }
    for (Index e = 0; e < a.num_edges(); ++e) ASSERT_EQ(a.edge_halfedge(e), b.edge_halfedge(e));
    for (Index v = 0; v < a.num_vertices(); ++v) ASSERT_EQ(a.vertex_halfedge(v), b.vertex_halfedge(v));
  }
}

TEST(LoadFastPaths, CollinearityMatchesExactIntegerArithmetic) {
  // Lattice points (integers below 2^20) times 2^k are exact in double, and so are their
  // differences and the products of the cross product: int64 arithmetic decides.
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<long long> coordinate(-(1 << 20), 1 << 20), small(-3, 3);
  std::size_t collinear = 0, tried = 0;
  for (int k : {-600, -300, -60, 0, 60, 300, 480}) {
    const double scale = std::ldexp(1.0, k);
    for (int i = 0; i < 3000; ++i) {
      long long a[3], b[3], c[3];
      for (int j = 0; j < 3; ++j) a[j] = coordinate(rng), b[j] = coordinate(rng);
      const int mode = i % 3;
      for (int j = 0; j < 3; ++j) {
        if (mode == 0) c[j] = coordinate(rng);                   // generic
        else if (mode == 1) c[j] = a[j] + 2 * (b[j] - a[j]);     // exactly collinear
        else c[j] = a[j] + 2 * (b[j] - a[j]) + (j == (i / 3) % 3 ? small(rng) : 0);  // nearly
      }
      // Differences need 22 bits, products 44: int64 is exact.
      const long long u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      const bool exact = u[1] * w[2] - u[2] * w[1] == 0 && u[2] * w[0] - u[0] * w[2] == 0 && u[0] * w[1] - u[1] * w[0] == 0;
      const Vec3 pa{a[0] * scale, a[1] * scale, a[2] * scale}, pb{b[0] * scale, b[1] * scale, b[2] * scale},
          pc{c[0] * scale, c[1] * scale, c[2] * scale};
      ASSERT_EQ(is_exactly_collinear(pa, pb, pc), exact) << "scale 2^" << k << ", case " << i;
      collinear += exact;
      ++tried;
    }
  }
  EXPECT_GT(collinear, tried / 3);  // both answers exercised
  EXPECT_LT(collinear, tried);
}

// A binary PLY of `positions` and `faces`; `general` gives the layout the reader's fast
// paths do not take (an extra empty list on each vertex, ushort face counts). The bytes
// end `cut` bytes into face `cut_face`'s record when cut_face < faces.size().
std::string ply_bytes(const std::vector<Vec3>& positions, const std::vector<std::vector<std::int32_t>>& faces,
                      bool general, bool big_endian, bool doubles, std::size_t cut_face, std::size_t cut) {
  std::string h = "ply\nformat " + std::string(big_endian ? "binary_big_endian" : "binary_little_endian") + " 1.0\n";
  h += "element vertex " + std::to_string(positions.size()) + "\n";
  const char* t = doubles ? "double" : "float";
  h += std::string("property ") + t + " x\nproperty " + t + " y\nproperty " + t + " z\n";
  if (general) h += "property list uchar int extra\n";
  h += "element face " + std::to_string(faces.size()) + "\n";
  h += std::string("property list ") + (general ? "ushort" : "uchar") + " int vertex_indices\nend_header\n";
  std::string d = h;
  auto put = [&](const void* p, std::size_t n) {
    std::string b(static_cast<const char*>(p), n);
    if (big_endian) std::reverse(b.begin(), b.end());
    d += b;
  };
  for (const Vec3& p : positions) {
    for (int c = 0; c < 3; ++c) {
      const double x = p[c];
      if (doubles) put(&x, 8);
      else {
        const float f = float(x);
        put(&f, 4);
      }
    }
    if (general) d += '\0';
  }
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const std::size_t start = d.size();
    if (general) {
      const std::uint16_t n = std::uint16_t(faces[f].size());
      put(&n, 2);
    } else {
      const std::uint8_t n = std::uint8_t(faces[f].size());
      put(&n, 1);
    }
    for (std::int32_t v : faces[f]) put(&v, 4);
    if (f == cut_face) return d.substr(0, start + (general ? cut + 1 : cut));  // the same index bytes
  }
  return d;
}

std::string import_outcome(const std::string& bytes, TriangleSoup& soup, std::size_t& polygons) {
  try {
    ImportResult r = import_mesh_bytes(bytes, "ply");
    soup = std::move(r.soup);
    polygons = r.polygons_triangulated;
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

TEST(LoadFastPaths, BinaryPlyFastPathsEqualTheGeneralLoop) {
  std::size_t refused = 0, truncated = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(-1, 1);
    const std::size_t nv = 5 + seed % 23;
    std::vector<Vec3> positions(nv);
    for (Vec3& p : positions) p = {unit(rng), unit(rng), unit(rng)};
    if (seed % 7 == 0) positions[seed % nv].y = -0.0;
    std::uniform_int_distribution<std::int32_t> vertex(0, std::int32_t(nv) - 1);
    std::vector<std::vector<std::int32_t>> faces(20 + seed % 17);
    for (auto& f : faces) {
      const std::size_t corners = rng() % 6 == 0 ? 4 + rng() % 2 : 3;
      for (std::size_t k = 0; k < corners; ++k) f.push_back(vertex(rng));
    }
    if (seed % 4 == 1) faces[rng() % faces.size()][rng() % 3] = (seed % 8 == 1) ? -1 : std::int32_t(nv);
    if (seed % 9 == 2) faces[rng() % faces.size()] = {0, 1};  // too few corners
    std::size_t cut_face = faces.size(), cut = 0;
    if (seed % 5 == 3) cut_face = rng() % faces.size(), cut = rng() % (1 + 4 * faces[cut_face].size());
    for (bool big : {false, true})
      for (bool doubles : {false, true}) {
        TriangleSoup fast, general;
        std::size_t fast_polygons = 0, general_polygons = 0;
        const std::string a = import_outcome(ply_bytes(positions, faces, false, big, doubles, cut_face, cut), fast, fast_polygons);
        const std::string b =
            import_outcome(ply_bytes(positions, faces, true, big, doubles, cut_face, cut), general, general_polygons);
        ASSERT_EQ(a, b) << "seed " << seed;
        if (!a.empty()) {
          ++refused;
          truncated += a.find("truncated") != std::string::npos;
          continue;
        }
        EXPECT_EQ(fast_polygons, general_polygons) << "seed " << seed;
        expect_bit_identical(fast, general, "seed " + std::to_string(seed));
      }
  }
  EXPECT_GT(refused, 20u);  // bad indices, short faces and truncations all met
  EXPECT_GT(truncated, 8u);
}

}  // namespace
}  // namespace gg
