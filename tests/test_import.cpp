// Import (io/import.h): every shared mesh against the counts of its README table (V, F,
// Euler characteristic, orientation of the closed ones, the welded vertex counts); small
// hand-made files for each format variant; every bad input with the key words of its
// message; truncated and byte-mutated copies of the shared meshes must give InputError
// or a soup whose indices are in range, never a crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/error.h"
#include "io/import.h"
#include "mesh/weld.h"
#include "support/test_support.h"

namespace gg {
namespace {

namespace fs = std::filesystem;

void write_file(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  ASSERT_TRUE(out.good()) << path;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Expects import_mesh(path) to throw InputError whose message names the file and
// contains every key word (case-sensitive).
void expect_refused(const fs::path& path, const std::vector<std::string>& key_words) {
  try {
    const ImportResult r = import_mesh(path);
    ADD_FAILURE() << path << " accepted: " << r.soup.triangles.size() << " triangles";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path.string()), std::string::npos) << "message does not name the file: " << message;
    for (const std::string& word : key_words)
      EXPECT_NE(message.find(word), std::string::npos) << "'" << word << "' missing from: " << message;
  }
}

void expect_indices_in_range(const TriangleSoup& soup) {
  for (const Triangle& t : soup.triangles)
    for (Index i : t) ASSERT_LT(i, soup.positions.size());
}

// ---- binary STL construction --------------------------------------------------------

using StlTriangle = std::array<float, 9>;

std::string binary_stl(const std::vector<StlTriangle>& triangles, std::string header = "",
                       std::optional<std::uint32_t> claimed_count = std::nullopt) {
  header.resize(80, '\0');
  std::string s = header;
  const std::uint32_t n = claimed_count.value_or(std::uint32_t(triangles.size()));
  s.append(reinterpret_cast<const char*>(&n), 4);  // the test machine is little-endian
  for (const StlTriangle& t : triangles) {
    const float normal[3] = {0, 0, 0};
    s.append(reinterpret_cast<const char*>(normal), 12);
    s.append(reinterpret_cast<const char*>(t.data()), 36);
    s.append(2, '\0');
  }
  return s;
}

std::vector<StlTriangle> tetrahedron_stl() {
  // Four outward triangles of the tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1).
  return {StlTriangle{0, 0, 0, 0, 1, 0, 1, 0, 0}, StlTriangle{0, 0, 0, 1, 0, 0, 0, 0, 1},
          StlTriangle{0, 0, 0, 0, 0, 1, 0, 1, 0}, StlTriangle{1, 0, 0, 0, 1, 0, 0, 0, 1}};
}

// ---- counts of the shared meshes (../shared/meshes/README.md) ------------------------

struct ReadmeRow {
  std::size_t vertices;         // raw file vertices (STL: after exact welding)
  std::size_t faces;
  long long euler;              // V - E + F over all vertices (STL: welded)
  bool closed;                  // edge-wise closed and consistently oriented
  std::optional<std::size_t> welded_vertices;  // after exact welding, where the README states it
  std::optional<long long> welded_euler;
};

const std::map<std::string, ReadmeRow>& readme_table() {
  static const std::map<std::string, ReadmeRow> table = {
      {"spot.obj", {2930, 5856, 2, true, {}, {}}},
      {"bob_small.ply", {250, 500, 0, true, {}, {}}},
      {"fertility.off", {4494, 9000, -6, true, {}, {}}},
      {"torus.STL", {4350, 8700, 0, true, 4350, 0}},
      {"1002_tray_bottom.STL", {2216, 4520, -44, true, 2216, -44}},
      {"horse.ply", {48485, 96966, 2, true, {}, {}}},
      {"armadillo.obj", {43243, 86482, 2, true, {}, {}}},
      {"igea.ply", {134345, 268686, 2, true, {}, {}}},
      {"bunny.ply", {35947, 69451, 1110, false, {}, {}}},
      {"camelhead.off", {11381, 22704, 1, false, {}, {}}},
      {"cow.obj", {2903, 5804, 1, true, {}, {}}},
      {"beetle.obj", {1148, 2053, -3, false, {}, {}}},
      {"bunny-trimesh.ply", {8171, 16301, 109, false, {}, {}}},
      {"two-boxes-bad-self-union.ply", {486, 708, 12, false, 384, -10}},
      {"soup.stl", {300, 100, 100, false, 300, 100}},
      {"ogre.obj", {62194, 124008, 72, false, 62185, 81}},
  };
  return table;
}

std::uint64_t directed_key(Index a, Index b) { return (std::uint64_t(a) << 32) | b; }

long long euler_characteristic(const TriangleSoup& soup) {
  std::unordered_map<std::uint64_t, int> edges;
  edges.reserve(soup.triangles.size() * 3);
  for (const Triangle& t : soup.triangles)
    for (int i = 0; i < 3; ++i) {
      const Index a = t[i], b = t[(i + 1) % 3];
      edges[directed_key(std::min(a, b), std::max(a, b))] = 1;
    }
  return (long long)soup.positions.size() - (long long)edges.size() + (long long)soup.triangles.size();
}

// Closed and consistently oriented: every directed edge once, and its reverse once.
void expect_closed_and_oriented(const TriangleSoup& soup, const std::string& name) {
  std::unordered_map<std::uint64_t, int> directed;
  directed.reserve(soup.triangles.size() * 3);
  for (const Triangle& t : soup.triangles)
    for (int i = 0; i < 3; ++i) ++directed[directed_key(t[i], t[(i + 1) % 3])];
  std::size_t repeated = 0, unmatched = 0;
  for (const auto& [key, count] : directed) {
    if (count != 1) ++repeated;
    const auto reverse = directed.find((key << 32) | (key >> 32));
    if (reverse == directed.end() || reverse->second != 1) ++unmatched;
  }
  EXPECT_EQ(repeated, 0u) << name << ": directed edges used by more than one face";
  EXPECT_EQ(unmatched, 0u) << name << ": directed edges without exactly one reverse";
}

TEST(Import, EverySharedMeshHasTheCountsOfTheReadme) {
  GG_REQUIRE_SHARED_MESHES();
  const auto files = test::shared_mesh_files();
  EXPECT_EQ(files.size(), readme_table().size());
  for (const fs::path& file : files) {
    const std::string name = file.filename().string();
    SCOPED_TRACE(name);
    const auto row = readme_table().find(name);
    ASSERT_NE(row, readme_table().end()) << "not in the README table of this test";
    ImportResult r = import_mesh(file);
    expect_indices_in_range(r.soup);
    EXPECT_EQ(r.soup.triangles.size(), row->second.faces);
    const bool is_stl = file.extension() == ".stl" || file.extension() == ".STL";
    if (!is_stl) {
      EXPECT_EQ(r.soup.positions.size(), row->second.vertices);
      EXPECT_EQ(euler_characteristic(r.soup), row->second.euler);
    } else {
      EXPECT_EQ(r.soup.positions.size(), 3 * row->second.faces);  // one vertex per corner
    }
    for (const Vec3& p : r.soup.positions) ASSERT_TRUE(is_finite(p));
    TriangleSoup welded = r.soup;
    const WeldResult w = weld_vertices(welded);
    EXPECT_EQ(w.vertices_before, r.soup.positions.size());
    EXPECT_EQ(w.vertices_after, welded.positions.size());
    if (row->second.welded_vertices) {
      EXPECT_EQ(welded.positions.size(), *row->second.welded_vertices);
      EXPECT_EQ(euler_characteristic(welded), *row->second.welded_euler);
    }
    // README "extra checks": no face repeats a vertex, in any file (STL after welding).
    const TriangleSoup& checked = is_stl ? welded : r.soup;
    std::size_t repeated_corner = 0;
    for (const Triangle& t : checked.triangles)
      repeated_corner += (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]);
    EXPECT_EQ(repeated_corner, 0u);
    if (row->second.closed) expect_closed_and_oriented(checked, name);
  }
}

TEST(Import, IgeaTriangleStripDecodesToOrientedFaces) {
  GG_REQUIRE_SHARED_MESHES();
  // assimp 5.2 returns 1 triangle for this file; ours decodes the strip (README: 268,686
  // triangles, genus 0, consistently oriented; the orientation part is checked above).
  const ImportResult r = import_mesh(test::shared_meshes_dir() / "igea.ply");
  EXPECT_EQ(r.soup.triangles.size(), 268686u);
  EXPECT_EQ(euler_characteristic(r.soup), 2);
}

TEST(Import, BinaryStlWithSolidHeaderIsReadAsBinary) {
  GG_REQUIRE_SHARED_MESHES();
  const fs::path torus = test::shared_meshes_dir() / "torus.STL";
  ASSERT_EQ(read_file(torus).substr(0, 5), "solid");
  EXPECT_EQ(import_mesh(torus).format, "stl-binary");
  EXPECT_EQ(import_mesh(test::shared_meshes_dir() / "1002_tray_bottom.STL").format, "stl-ascii");
}

// ---- truncated and mutated copies of every shared mesh -------------------------------

void expect_input_error_or_valid(const fs::path& path) {
  try {
    const ImportResult r = import_mesh(path);
    expect_indices_in_range(r.soup);
    EXPECT_FALSE(r.soup.triangles.empty());
  } catch (const InputError&) {
    // refused with a message: fine
  } catch (const std::exception& e) {
    ADD_FAILURE() << path << ": not an InputError: " << e.what();
  }
}

TEST(Import, TruncatedSharedMeshesAreRefusedOrReadSafely) {
  GG_REQUIRE_SHARED_MESHES();
  const fs::path dir = test::scratch_dir("import-truncated");
  for (const fs::path& file : test::shared_mesh_files()) {
    SCOPED_TRACE(file.filename().string());
    const std::string bytes = read_file(file);
    for (double fraction : {0.001, 0.1, 0.5, 0.9, 0.9999}) {
      const fs::path cut = dir / file.filename();
      write_file(cut, bytes.substr(0, std::size_t(double(bytes.size()) * fraction)));
      expect_input_error_or_valid(cut);
    }
    // The binary formats carry their counts: a cut copy must be refused as truncated.
    const std::string text = bytes.substr(0, 300);
    const bool binary = text.find("binary_little_endian") != std::string::npos ||
                        (file.extension() != ".obj" && file.extension() != ".off" &&
                         text.find('\0') != std::string::npos);
    if (binary) {
      const fs::path cut = dir / file.filename();
      write_file(cut, bytes.substr(0, bytes.size() - 7));
      expect_refused(cut, {"truncated"});
    }
  }
}

TEST(Import, ByteMutatedSmallMeshesAreRefusedOrReadSafely) {
  GG_REQUIRE_SHARED_MESHES();
  const fs::path dir = test::scratch_dir("import-mutated");
  std::mt19937_64 rng(20261214);
  for (const char* name : {"bob_small.ply", "soup.stl", "two-boxes-bad-self-union.ply", "fertility.off",
                           "spot.obj", "torus.STL"}) {
    SCOPED_TRACE(name);
    const std::string bytes = read_file(test::shared_meshes_dir() / name);
    std::uniform_int_distribution<std::size_t> where(0, bytes.size() - 1);
    std::uniform_int_distribution<int> byte(0, 255);
    for (int trial = 0; trial < 40; ++trial) {
      std::string mutated = bytes;
      // Mutate the header region half of the time (counts, list types), else anywhere.
      for (int k = 0; k < 4; ++k) {
        const std::size_t at = trial % 2 == 0 ? where(rng) % std::min<std::size_t>(bytes.size(), 400) : where(rng);
        mutated[at] = char(byte(rng));
      }
      const fs::path path = dir / name;
      write_file(path, mutated);
      expect_input_error_or_valid(path);
    }
  }
}

// ---- format variants -----------------------------------------------------------------

TEST(Import, ObjFormsNegativeIndicesAndPolygons) {
  const fs::path dir = test::scratch_dir("import-obj");
  const fs::path path = dir / "forms.OBJ";  // upper-case extension
  write_file(path,
             "# comment\nmtllib none.mtl\no thing\n"
             "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
             "vt 0 0\nvt 1 0\nvn 0 0 1\n"
             "f 1/1 2/2 3/1\n"          // v/vt
             "f 1/1/1 3/1/1 4/2/1\n"    // v/vt/vn
             "f -4//1 -3//1 -2//1 -1//1 # quad, negative, v//vn\n"
             "l 1 2\np 3\n");
  const ImportResult r = import_mesh(path);
  EXPECT_EQ(r.format, "obj");
  ASSERT_EQ(r.soup.positions.size(), 4u);
  ASSERT_EQ(r.soup.triangles.size(), 4u);
  EXPECT_EQ(r.soup.triangles[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(r.soup.triangles[1], (Triangle{0, 2, 3}));
  EXPECT_EQ(r.soup.triangles[2], (Triangle{0, 1, 2}));  // fan of the quad
  EXPECT_EQ(r.soup.triangles[3], (Triangle{0, 2, 3}));
  EXPECT_EQ(r.polygons_triangulated, 1u);
  EXPECT_EQ(r.warnings.size(), 2u);  // the line and the point
}

TEST(Import, ObjCoordinatesAreReadExactly) {
  // Shortest round-trip decimals and %.17g both read back bit-exact.
  const fs::path path = test::scratch_dir("import-obj-exact") / "exact.obj";
  write_file(path, "v 0.1 -2.5e-310 1.0000000000000002\nv 1e300 +3 -0\nv 0.30000000000000004 7 8\nf 1 2 3\n");
  const ImportResult r = import_mesh(path);
  EXPECT_EQ(r.soup.positions[0], (Vec3{0.1, -2.5e-310, 1.0000000000000002}));
  EXPECT_EQ(r.soup.positions[1], (Vec3{1e300, 3, -0.0}));
  EXPECT_EQ(r.soup.positions[2].x, 0.30000000000000004);
}

TEST(Import, NonFiniteCoordinatesAreReturnedForValidationToRefuse) {
  const fs::path path = test::scratch_dir("import-nan") / "nan.obj";
  write_file(path, "v nan 0 0\nv inf 0 0\nv 0 1e999 0\nf 1 2 3\n");
  const ImportResult r = import_mesh(path);
  EXPECT_TRUE(std::isnan(r.soup.positions[0].x));
  EXPECT_TRUE(std::isinf(r.soup.positions[1].x));
  EXPECT_TRUE(std::isinf(r.soup.positions[2].y));
}

TEST(Import, OffWithCountsOnHeaderCommentsAndPolygons) {
  const fs::path dir = test::scratch_dir("import-off");
  const fs::path a = dir / "a.off";
  write_file(a, "OFF 5 2 0 # counts on the header line\n# a comment\n\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
                "0.5 0.5 1 # apex\n4 0 1 2 3\n3 0 1 4 255 0 0\n");
  ImportResult r = import_mesh(a);
  EXPECT_EQ(r.format, "off");
  ASSERT_EQ(r.soup.positions.size(), 5u);
  ASSERT_EQ(r.soup.triangles.size(), 3u);
  EXPECT_EQ(r.soup.triangles[1], (Triangle{0, 2, 3}));
  EXPECT_EQ(r.soup.triangles[2], (Triangle{0, 1, 4}));
  EXPECT_EQ(r.polygons_triangulated, 1u);
  const fs::path b = dir / "b.OFF";
  write_file(b, "COFF\n3 1 3\n0 0 0 1 1 1 1\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n3 0 1 2\n");
  r = import_mesh(b);
  EXPECT_EQ(r.soup.positions[1], (Vec3{1, 0, 0}));
  EXPECT_EQ(r.soup.triangles.size(), 1u);
}

// A tiny PLY: a unit square as a quad plus a triangle, in the given encoding.
std::string square_ply(const std::string& format) {
  std::string header = "ply\nformat " + format + " 1.0\ncomment test\nelement vertex 5\n"
                       "property float x\nproperty float y\nproperty double z\nproperty uchar red\n"
                       "element face 2\nproperty uchar flags\nproperty list uchar int vertex_indices\n"
                       "element extra 1\nproperty list int short stuff\nend_header\n";
  const float xy[5][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5f, 0.5f}};
  const double z[5] = {0, 0, 0, 0, 1};
  if (format == "ascii") {
    std::string s = header;
    for (int v = 0; v < 5; ++v)
      s += std::to_string(xy[v][0]) + " " + std::to_string(xy[v][1]) + " " + std::to_string(z[v]) + " 7\n";
    s += "0 4 0 1 2 3\n9 3 0 1 4\n2 5 6\n";
    return s;
  }
  const bool big = format == "binary_big_endian";
  std::string s = header;
  auto put = [&](const void* p, std::size_t n) {
    std::string bytes(static_cast<const char*>(p), n);
    if (big) std::reverse(bytes.begin(), bytes.end());
    s += bytes;
  };
  for (int v = 0; v < 5; ++v) {
    put(&xy[v][0], 4);
    put(&xy[v][1], 4);
    put(&z[v], 8);
    const std::uint8_t red = 7;
    put(&red, 1);
  }
  const std::uint8_t flag = 0, four = 4, three = 3;
  const std::int32_t quad[4] = {0, 1, 2, 3}, tri[3] = {0, 1, 4};
  put(&flag, 1);
  put(&four, 1);
  for (std::int32_t i : quad) put(&i, 4);
  put(&flag, 1);
  put(&three, 1);
  for (std::int32_t i : tri) put(&i, 4);
  const std::int32_t two = 2;
  const std::int16_t stuff[2] = {5, 6};
  put(&two, 4);
  for (std::int16_t i : stuff) put(&i, 2);
  return s;
}

TEST(Import, PlyAsciiLittleAndBigEndianAgree) {
  const fs::path dir = test::scratch_dir("import-ply");
  for (const char* format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    SCOPED_TRACE(format);
    const fs::path path = dir / (std::string(format) + ".PLY");
    write_file(path, square_ply(format));
    const ImportResult r = import_mesh(path);
    ASSERT_EQ(r.soup.positions.size(), 5u);
    EXPECT_EQ(r.soup.positions[4], (Vec3{0.5, 0.5, 1}));
    ASSERT_EQ(r.soup.triangles.size(), 3u);
    EXPECT_EQ(r.soup.triangles[0], (Triangle{0, 1, 2}));
    EXPECT_EQ(r.soup.triangles[1], (Triangle{0, 2, 3}));
    EXPECT_EQ(r.soup.triangles[2], (Triangle{0, 1, 4}));
    EXPECT_EQ(r.polygons_triangulated, 1u);
  }
}

TEST(Import, PlyTriangleStripsAlternateWindingAndDropDegenerates) {
  // Strip 0 1 2 3 4 -1 5 6 7 7 8: triangles (0,1,2), (2,1,3), (2,3,4); restart;
  // (5,6,7), then (6,7,7) and (7,7,8) degenerate. Every triangle is oriented like
  // the first: in a regular strip of a plane all normals point the same way.
  const fs::path path = test::scratch_dir("import-strip") / "strip.ply";
  std::string s = "ply\nformat ascii 1.0\nelement vertex 9\nproperty float x\nproperty float y\nproperty float z\n"
                  "element tristrips 1\nproperty list int int vertex_indices\nend_header\n";
  const float pts[9][2] = {{0, 0}, {0, 1}, {1, 0}, {1, 1}, {2, 0}, {5, 0}, {5, 1}, {6, 0}, {6, 1}};
  for (auto& p : pts) s += std::to_string(p[0]) + " " + std::to_string(p[1]) + " 0\n";
  s += "11 0 1 2 3 4 -1 5 6 7 7 8\n";
  write_file(path, s);
  const ImportResult r = import_mesh(path);
  ASSERT_EQ(r.soup.triangles.size(), 4u);
  EXPECT_EQ(r.soup.triangles[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(r.soup.triangles[1], (Triangle{2, 1, 3}));
  EXPECT_EQ(r.soup.triangles[2], (Triangle{2, 3, 4}));
  EXPECT_EQ(r.soup.triangles[3], (Triangle{5, 6, 7}));
  for (const Triangle& t : r.soup.triangles) {
    const Vec3 n = cross(r.soup.positions[t[1]] - r.soup.positions[t[0]], r.soup.positions[t[2]] - r.soup.positions[t[0]]);
    EXPECT_LT(n.z, 0.0);  // (0,0) (0,1) (1,0) is clockwise seen from +z
  }
}

TEST(Import, StlAsciiSeveralSolidsAndBinaryAgree) {
  const fs::path dir = test::scratch_dir("import-stl");
  const auto tets = tetrahedron_stl();
  std::string ascii;
  for (int solid = 0; solid < 2; ++solid) {
    ascii += "solid part" + std::to_string(solid) + "\n";
    for (std::size_t f = 2 * solid; f < 2 * solid + 2; ++f) {
      ascii += "  facet normal 0 0 0\n    outer loop\n";
      for (int c = 0; c < 3; ++c)
        ascii += "      vertex " + std::to_string(tets[f][3 * c]) + " " + std::to_string(tets[f][3 * c + 1]) + " " +
                 std::to_string(tets[f][3 * c + 2]) + "\n";
      ascii += "    endloop\n  endfacet\n";
    }
    ascii += "endsolid part" + std::to_string(solid) + "\n";
  }
  write_file(dir / "a.stl", ascii);
  write_file(dir / "b.Stl", binary_stl(tets, "solid looks like ascii"));
  const ImportResult a = import_mesh(dir / "a.stl");
  const ImportResult b = import_mesh(dir / "b.Stl");
  EXPECT_EQ(a.format, "stl-ascii");
  EXPECT_EQ(b.format, "stl-binary");
  EXPECT_EQ(a.soup.positions, b.soup.positions);
  EXPECT_EQ(a.soup.triangles, b.soup.triangles);
  TriangleSoup welded = b.soup;
  weld_vertices(welded);
  EXPECT_EQ(welded.positions.size(), 4u);
  EXPECT_EQ(euler_characteristic(welded), 2);
  expect_closed_and_oriented(welded, "tetrahedron");
}

// ---- glTF through assimp -------------------------------------------------------------

std::string base64(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    std::uint32_t chunk = std::uint32_t(std::uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) chunk |= std::uint32_t(std::uint8_t(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) chunk |= std::uint32_t(std::uint8_t(bytes[i + 2]));
    out += table[(chunk >> 18) & 63];
    out += table[(chunk >> 12) & 63];
    out += i + 1 < bytes.size() ? table[(chunk >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? table[chunk & 63] : '=';
  }
  return out;
}

// One triangle (0,0,0) (1,0,0) (0,1,0) instanced by two nodes, the first translated by
// (10, 0, 0) and the second a child of a node scaled by 2.
std::string gltf_buffer() {
  const float positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::uint32_t indices[3] = {0, 1, 2};
  std::string s(reinterpret_cast<const char*>(positions), 36);
  s.append(reinterpret_cast<const char*>(indices), 12);
  return s;
}

std::string gltf_json(const std::string& buffer_entry) {
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0,1]}],
 "nodes":[{"mesh":0,"translation":[10,0,0]},{"scale":[2,2,2],"children":[2]},{"mesh":0}],
 "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"mode":4}]}],
 "buffers":[)" + buffer_entry + R"(],
 "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36,"target":34962},
                {"buffer":0,"byteOffset":36,"byteLength":12,"target":34963}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},
              {"bufferView":1,"componentType":5125,"count":3,"type":"SCALAR"}]})";
}

void expect_two_instances(const ImportResult& r) {
  EXPECT_EQ(r.meshes_merged, 2u);
  ASSERT_EQ(r.soup.triangles.size(), 2u);
  ASSERT_EQ(r.soup.positions.size(), 6u);
  std::vector<Vec3> got = r.soup.positions;
  auto less = [](const Vec3& a, const Vec3& b) { return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z); };
  std::sort(got.begin(), got.end(), less);
  std::vector<Vec3> expected = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {10, 0, 0}, {11, 0, 0}, {10, 1, 0}};
  std::sort(expected.begin(), expected.end(), less);
  EXPECT_EQ(got, expected);  // node transforms applied (exact in float)
}

TEST(Import, GltfNodeTransformsAreApplied) {
  const fs::path path = test::scratch_dir("import-gltf") / "two.gltf";
  write_file(path, gltf_json(R"({"byteLength":48,"uri":"data:application/octet-stream;base64,)" +
                             base64(gltf_buffer()) + R"("})"));
  const ImportResult r = import_mesh(path);
  EXPECT_EQ(r.format, "gltf");
  expect_two_instances(r);
}

TEST(Import, GlbNodeTransformsAreApplied) {
  std::string json = gltf_json(R"({"byteLength":48})");
  while (json.size() % 4 != 0) json += ' ';
  const std::string bin = gltf_buffer();
  auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  std::string glb = "glTF" + u32(2) + u32(std::uint32_t(12 + 8 + json.size() + 8 + bin.size()));
  glb += u32(std::uint32_t(json.size())) + "JSON" + json;
  glb += u32(std::uint32_t(bin.size())) + std::string("BIN\0", 4) + bin;
  const fs::path path = test::scratch_dir("import-glb") / "two.glb";
  write_file(path, glb);
  expect_two_instances(import_mesh(path));
}

// ---- bad inputs ----------------------------------------------------------------------

TEST(ImportErrors, PathProblems) {
  const fs::path dir = test::scratch_dir("import-errors-path");
  expect_refused(dir / "missing.obj", {"no such file"});
  fs::create_directories(dir / "folder.obj");
  expect_refused(dir / "folder.obj", {"directory"});
  write_file(dir / "empty.stl", "");
  expect_refused(dir / "empty.stl", {"empty file"});
  write_file(dir / "mesh.xyz", "v 0 0 0\n");
  expect_refused(dir / "mesh.xyz", {"unknown mesh format", "'.xyz'", ".obj", ".stl", ".ply", ".off", ".gltf", ".glb"});
  write_file(dir / "noext", "v 0 0 0\n");
  expect_refused(dir / "noext", {"unknown mesh format", "no extension"});
}

TEST(ImportErrors, TextFileWithAMeshExtension) {
  const fs::path dir = test::scratch_dir("import-errors-text");
  const std::string text = "Hello, this is a note and not a mesh.\nSecond line.\n";
  for (const auto& [ext, words] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {".obj", {"no triangles"}},
           {".ply", {"not a PLY file"}},
           {".off", {"not an OFF file"}},
           {".stl", {"not an STL file"}},
           {".gltf", {"glTF"}},
           {".glb", {"glTF"}}}) {
    write_file(dir / ("note" + ext), text);
    expect_refused(dir / ("note" + ext), words);
  }
}

TEST(ImportErrors, ZeroFaces) {
  const fs::path dir = test::scratch_dir("import-errors-zero");
  write_file(dir / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  expect_refused(dir / "points.obj", {"no triangles"});
  write_file(dir / "points.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
  expect_refused(dir / "points.off", {"no triangles"});
  write_file(dir / "zero.stl", binary_stl({}));
  expect_refused(dir / "zero.stl", {"no triangles"});
  write_file(dir / "points.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                                 "property float z\nend_header\n0 0 0\n");
  expect_refused(dir / "points.ply", {"no triangles"});
}

TEST(ImportErrors, BinaryStlRenamedObj) {
  const fs::path path = test::scratch_dir("import-errors-renamed") / "really_stl.obj";
  write_file(path, binary_stl(tetrahedron_stl()));
  expect_refused(path, {"no triangles"});
}

TEST(ImportErrors, BinaryStlTruncatedOrClaimingTooManyFaces) {
  const fs::path dir = test::scratch_dir("import-errors-stl");
  std::vector<StlTriangle> ten;
  for (int i = 0; i < 10; ++i) ten.push_back(StlTriangle{float(i), 0, 0, 1, 0, 0, 0, 1, 0});
  const std::string full = binary_stl(ten);
  write_file(dir / "cut.stl", full.substr(0, 84 + 50 * 5 + 20));
  expect_refused(dir / "cut.stl", {"truncated", "10 triangles", "584 bytes", "354 bytes"});
  // A header starting with "solid" does not make a cut binary file ASCII.
  write_file(dir / "cut_solid.stl", binary_stl(ten, "solid binary").substr(0, 200));
  expect_refused(dir / "cut_solid.stl", {"truncated", "10 triangles"});
  // 2^31 triangles claimed, one present: refused before any allocation.
  write_file(dir / "huge.stl", binary_stl({ten[0]}, "", 2147483648u));
  expect_refused(dir / "huge.stl", {"truncated", "2147483648 triangles", "107374182484 bytes"});
  write_file(dir / "max.stl", binary_stl({ten[0]}, "", 0xffffffffu));
  expect_refused(dir / "max.stl", {"4294967295 triangles"});
  write_file(dir / "short.stl", std::string(40, '\0'));
  expect_refused(dir / "short.stl", {"not an STL file", "too short"});
}

TEST(ImportErrors, AsciiStlProblems) {
  const fs::path dir = test::scratch_dir("import-errors-stl-ascii");
  const std::string facet = "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n";
  write_file(dir / "cut.stl", "solid x\n" + facet + "facet normal 0 0 1\nouter loop\nvertex 0 0 0\n");
  expect_refused(dir / "cut.stl", {"truncated"});
  write_file(dir / "two.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid\n");
  expect_refused(dir / "two.stl", {"line 7", "2 vertices"});
  write_file(dir / "bad.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 zero 0\n");
  expect_refused(dir / "bad.stl", {"line 4", "bad vertex coordinate", "'zero'"});
}

TEST(ImportErrors, ObjIndexProblemsNameTheLine) {
  const fs::path dir = test::scratch_dir("import-errors-obj");
  const std::string vertices = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  write_file(dir / "zero.obj", vertices + "f 0 1 2\n");
  expect_refused(dir / "zero.obj", {"line 4", "index 0"});
  write_file(dir / "big.obj", vertices + "f 1 2 3\nf 1 2 7\n");
  expect_refused(dir / "big.obj", {"line 5", "vertex index 7 out of range", "3 vertices"});
  write_file(dir / "negative.obj", vertices + "f -1 -2 -4\n");
  expect_refused(dir / "negative.obj", {"line 4", "negative vertex index -4 out of range"});
  // A negative index counts back from this line, not from the end of the file.
  write_file(dir / "negative_early.obj", "v 0 0 0\nv 1 0 0\nf -1 -2 -3\nv 0 1 0\n");
  expect_refused(dir / "negative_early.obj", {"line 3", "negative"});
  write_file(dir / "garbage.obj", vertices + "f 1 2 x\n");
  expect_refused(dir / "garbage.obj", {"line 4", "bad face corner", "'x'"});
  write_file(dir / "two.obj", vertices + "f 1 2\n");
  expect_refused(dir / "two.obj", {"line 4", "2 corners"});
  write_file(dir / "coord.obj", "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  expect_refused(dir / "coord.obj", {"line 1", "bad vertex coordinate"});
}

TEST(ImportErrors, OffProblems) {
  const fs::path dir = test::scratch_dir("import-errors-off");
  const std::string head = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";
  write_file(dir / "range.off", head + "3 0 1 3\n");
  expect_refused(dir / "range.off", {"line 6", "vertex index 3 out of range", "3 vertices"});
  write_file(dir / "negative.off", head + "3 0 -1 2\n");
  expect_refused(dir / "negative.off", {"vertex index -1 out of range"});
  write_file(dir / "faces_cut.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  expect_refused(dir / "faces_cut.off", {"truncated", "2 faces", "after 1"});
  write_file(dir / "vertices_cut.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n");
  expect_refused(dir / "vertices_cut.off", {"truncated", "3 vertices", "after 2"});
  write_file(dir / "corner_cut.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n");
  expect_refused(dir / "corner_cut.off", {"line 6", "lists 2 of its 3 corners"});
  write_file(dir / "counts.off", "OFF\nthree 1 0\n");
  expect_refused(dir / "counts.off", {"bad counts"});
  write_file(dir / "binary.off", "OFF BINARY\n");
  expect_refused(dir / "binary.off", {"binary OFF"});
  write_file(dir / "huge.off", "OFF\n2000000000 2000000000 0\n0 0 0\n");
  expect_refused(dir / "huge.off", {"truncated"});
}

TEST(ImportErrors, PlyProblems) {
  const fs::path dir = test::scratch_dir("import-errors-ply");
  const std::string binary = square_ply("binary_little_endian");
  write_file(dir / "cut.ply", binary.substr(0, binary.size() - 10));
  expect_refused(dir / "cut.ply", {"truncated"});
  write_file(dir / "cut_vertices.ply", binary.substr(0, binary.find("end_header") + 11 + 30));
  expect_refused(dir / "cut_vertices.ply", {"truncated", "vertex 1 of 5"});
  const std::string ascii = square_ply("ascii");
  write_file(dir / "cut_ascii.ply", ascii.substr(0, ascii.size() - 12));
  expect_refused(dir / "cut_ascii.ply", {"truncated", "face 1 of 2"});
  std::string range = ascii;
  range.replace(range.find("0 4 0 1 2 3"), 11, "0 4 0 1 2 5");
  write_file(dir / "range.ply", range);
  expect_refused(dir / "range.ply", {"face 0", "vertex index 5 out of range", "5 vertices"});
  std::string negative = ascii;
  negative.replace(negative.find("9 3 0 1 4"), 9, "9 3 0 -1 4");
  write_file(dir / "negative.ply", negative);
  expect_refused(dir / "negative.ply", {"face 1", "vertex index -1 out of range"});
  write_file(dir / "no_end.ply", "ply\nformat ascii 1.0\nelement vertex 3\n");
  expect_refused(dir / "no_end.ply", {"truncated", "end_header"});
  write_file(dir / "format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n");
  expect_refused(dir / "format.ply", {"unknown PLY format"});
  // A list length claiming far more indices than the file holds.
  std::string huge = binary;
  const std::size_t data = huge.find("end_header\n") + 11;
  huge[data + 5 * 17 + 1] = char(0xff);  // first face's list length: 255 corners
  write_file(dir / "long_list.ply", huge);
  expect_refused(dir / "long_list.ply", {"truncated"});
}

}  // namespace
}  // namespace gg
