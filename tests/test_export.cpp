// Export (io/export.h): round trips through import_mesh for every shared mesh and for
// random soups (PLY doubles and OBJ shortest round-trip decimals both bit-exact), the
// PLY and VTK layouts read back by independent little parsers here, atomic writes, bad
// arguments, and the diverging colour map's symmetry, monotonicity and clamping.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/export.h"
#include "io/import.h"
#include "support/test_support.h"

namespace gg {
namespace {

namespace fs = std::filesystem;

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

bool bit_equal(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_bit_exact_round_trip(const TriangleSoup& written, const TriangleSoup& read, const std::string& what) {
  ASSERT_EQ(read.positions.size(), written.positions.size()) << what;
  ASSERT_EQ(read.triangles.size(), written.triangles.size()) << what;
  std::size_t differing = 0;
  for (std::size_t i = 0; i < written.positions.size(); ++i)
    for (int c = 0; c < 3; ++c) differing += !bit_equal(read.positions[i][c], written.positions[i][c]);
  EXPECT_EQ(differing, 0u) << what << ": coordinates not bit-identical";
  EXPECT_EQ(read.triangles, written.triangles) << what;
}

// Awkward doubles: full 17-digit mantissas, subnormals, -0, huge and tiny magnitudes.
TriangleSoup random_soup(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-300, 300);
  TriangleSoup soup;
  const std::size_t n = 3 + seed % 50;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 p;
    for (int c = 0; c < 3; ++c) p[c] = std::ldexp(unit(rng), exponent(rng) % (seed % 3 == 0 ? 1000 : 20));
    if (i == 1) p = Vec3{-0.0, 5e-324, 1.0 / 3.0};
    soup.positions.push_back(p);
  }
  std::uniform_int_distribution<Index> pick(0, Index(n - 1));
  for (std::size_t f = 0; f < 2 * n; ++f) soup.triangles.push_back({pick(rng), pick(rng), pick(rng)});
  return soup;
}

TEST(Export, RandomSoupsRoundTripBitExactThroughPlyAndObj) {
  const fs::path dir = test::scratch_dir("export-random");
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const TriangleSoup soup = random_soup(seed);
    for (const char* ext : {".ply", ".obj"}) {
      const fs::path path = dir / ("soup" + std::to_string(seed) + ext);
      write_mesh(path, soup);
      expect_bit_exact_round_trip(soup, import_mesh(path).soup, path.string());
    }
  }
}

TEST(Export, EverySharedMeshRoundTripsBitExact) {
  GG_REQUIRE_SHARED_MESHES();
  const fs::path dir = test::scratch_dir("export-shared");
  for (const fs::path& file : test::shared_mesh_files()) {
    const TriangleSoup soup = import_mesh(file).soup;
    for (const char* ext : {".ply", ".obj"}) {
      const fs::path path = dir / (file.stem().string() + ext);
      write_mesh(path, soup);
      expect_bit_exact_round_trip(soup, import_mesh(path).soup, file.filename().string() + " via " + ext);
    }
  }
}

// A small mesh with two scalars and colours.
struct Sample {
  TriangleSoup soup;
  VertexAttributes attributes;
};

Sample sample() {
  Sample s;
  s.soup.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.1, 0.2, 1.0 / 3.0}};
  s.soup.triangles = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
  s.attributes.scalars = {{"angle_defect", {0.5, -1e-17, 3.0, -0.25}},
                          {"K", {1.0 / 7.0, std::numeric_limits<double>::quiet_NaN(), 0.0, -2.0}}};
  for (double v : s.attributes.scalars[0].values) s.attributes.colors.push_back(diverging_color(v, 1.0));
  return s;
}

TEST(Export, PlyLayoutHasNamedDoubleScalarsAndColours) {
  const Sample s = sample();
  const fs::path path = test::scratch_dir("export-ply") / "out.ply";
  write_mesh(path, s.soup, s.attributes);
  const std::string bytes = read_file(path);
  const std::string end = "end_header\n";
  const std::size_t data = bytes.find(end);
  ASSERT_NE(data, std::string::npos);
  const std::string header = bytes.substr(0, data + end.size());
  EXPECT_EQ(header,
            "ply\nformat binary_little_endian 1.0\ncomment written by gyrogauss\nelement vertex 4\n"
            "property double x\nproperty double y\nproperty double z\nproperty double angle_defect\n"
            "property double K\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
            "element face 4\nproperty list uchar int vertex_indices\nend_header\n");
  // Vertex records: 5 doubles + 3 bytes; face records: 1 + 3 * 4 bytes.
  const std::size_t vertex_bytes = 5 * 8 + 3, face_bytes = 13;
  ASSERT_EQ(bytes.size(), header.size() + 4 * vertex_bytes + 4 * face_bytes);
  const char* p = bytes.data() + header.size();
  for (std::size_t v = 0; v < 4; ++v, p += vertex_bytes) {
    double values[5];
    std::memcpy(values, p, sizeof values);  // little-endian test machine
    for (int c = 0; c < 3; ++c) EXPECT_TRUE(bit_equal(values[c], s.soup.positions[v][c]));
    EXPECT_TRUE(bit_equal(values[3], s.attributes.scalars[0].values[v]));
    EXPECT_TRUE(bit_equal(values[4], s.attributes.scalars[1].values[v]));
    for (int c = 0; c < 3; ++c) EXPECT_EQ(std::uint8_t(p[40 + c]), s.attributes.colors[v][c]);
  }
  for (std::size_t f = 0; f < 4; ++f, p += face_bytes) {
    EXPECT_EQ(p[0], 3);
    std::int32_t idx[3];
    std::memcpy(idx, p + 1, sizeof idx);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(Index(idx[c]), s.soup.triangles[f][c]);
  }
  // The importer skips the extra properties and still reads the geometry.
  expect_bit_exact_round_trip(s.soup, import_mesh(path).soup, "ply with attributes");
}

TEST(Export, VtkIsLegacyPolydataWithPointDataScalars) {
  const Sample s = sample();
  const fs::path path = test::scratch_dir("export-vtk") / "out.vtk";
  write_mesh(path, s.soup, s.attributes);
  std::istringstream in(read_file(path));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "# vtk DataFile Version 3.0");
  std::getline(in, line);  // title
  std::getline(in, line);
  EXPECT_EQ(line, "ASCII");
  std::getline(in, line);
  EXPECT_EQ(line, "DATASET POLYDATA");
  std::string word, type;
  std::size_t n = 0;
  in >> word >> n >> type;
  EXPECT_EQ(word, "POINTS");
  EXPECT_EQ(type, "double");
  ASSERT_EQ(n, 4u);
  auto read_double = [&] {
    std::string token;
    in >> token;
    return std::strtod(token.c_str(), nullptr);  // "nan" included
  };
  for (std::size_t v = 0; v < n; ++v)
    for (int c = 0; c < 3; ++c) EXPECT_TRUE(bit_equal(read_double(), s.soup.positions[v][c]));
  std::size_t faces = 0, size = 0;
  in >> word >> faces >> size;
  EXPECT_EQ(word, "POLYGONS");
  EXPECT_EQ(faces, 4u);
  EXPECT_EQ(size, 16u);
  for (std::size_t f = 0; f < faces; ++f) {
    int corners = 0;
    Index a, b, c;
    in >> corners >> a >> b >> c;
    EXPECT_EQ(corners, 3);
    EXPECT_EQ((Triangle{a, b, c}), s.soup.triangles[f]);
  }
  std::size_t points = 0;
  in >> word >> points;
  EXPECT_EQ(word, "POINT_DATA");
  EXPECT_EQ(points, 4u);
  for (const VertexScalar& scalar : s.attributes.scalars) {
    std::string name, components, lookup, table;
    in >> word >> name >> type >> components >> lookup >> table;
    EXPECT_EQ(word, "SCALARS");
    EXPECT_EQ(name, scalar.name);
    EXPECT_EQ(type, "double");
    EXPECT_EQ(components, "1");
    EXPECT_EQ(lookup, "LOOKUP_TABLE");
    EXPECT_EQ(table, "default");
    for (double expected : scalar.values) {
      const double got = read_double();
      EXPECT_TRUE(bit_equal(got, expected) || (std::isnan(got) && std::isnan(expected)));
    }
  }
  std::string colour_name;
  int components = 0;
  in >> word >> colour_name >> components;
  EXPECT_EQ(word, "COLOR_SCALARS");
  EXPECT_EQ(components, 3);
  for (const auto& colour : s.attributes.colors)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(read_double() * 255.0, colour[c], 1e-9);
  in >> word;
  EXPECT_TRUE(in.eof());
}

TEST(Export, WritesAreAtomic) {
  const fs::path dir = test::scratch_dir("export-atomic");
  const Sample s = sample();
  const fs::path target = dir / "mesh.ply";
  {
    std::ofstream old(target);
    old << "old content";
  }
  // A refused write leaves the old file alone and no temporary behind.
  VertexAttributes bad = s.attributes;
  bad.scalars[0].values.pop_back();
  EXPECT_THROW(write_mesh(target, s.soup, bad), InputError);
  EXPECT_EQ(read_file(target), "old content");
  // A successful one replaces it and leaves only the target in the directory.
  write_mesh(target, s.soup, s.attributes);
  EXPECT_EQ(read_file(target).substr(0, 4), "ply\n");
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++entries;
    EXPECT_EQ(e.path(), target);
  }
  EXPECT_EQ(entries, 1u);
  // A target that is a directory, or in a missing directory: InputError, nothing left.
  fs::create_directories(dir / "sub.obj");
  EXPECT_THROW(write_mesh(dir / "sub.obj", s.soup), InputError);
  EXPECT_THROW(write_mesh(dir / "missing" / "mesh.obj", s.soup), InputError);
  entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) ++entries, (void)e;
  EXPECT_EQ(entries, 2u);  // mesh.ply and sub.obj/
}

TEST(Export, RefusesBadArguments) {
  const fs::path dir = test::scratch_dir("export-bad");
  const Sample s = sample();
  auto expect_message = [](auto&& call, const std::string& word, bool usage) {
    try {
      call();
      ADD_FAILURE() << "accepted";
    } catch (const UsageError& e) {
      EXPECT_TRUE(usage) << e.what();
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    } catch (const InputError& e) {
      EXPECT_FALSE(usage) << e.what();
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  expect_message([&] { write_mesh(dir / "a.stl", s.soup); }, "unknown output format", true);
  expect_message([&] { write_mesh(dir / "a", s.soup); }, "no extension", true);
  VertexAttributes a = s.attributes;
  a.scalars[1].values.push_back(1.0);
  expect_message([&] { write_mesh(dir / "a.vtk", s.soup, a); }, "has 5 values for 4 vertices", false);
  a = s.attributes;
  a.scalars[0].name = "two words";
  expect_message([&] { write_mesh(dir / "a.ply", s.soup, a); }, "not a plain identifier", false);
  a = s.attributes;
  a.scalars[1].name = "x";
  expect_message([&] { write_mesh(dir / "a.ply", s.soup, a); }, "reserved", false);
  a = s.attributes;
  a.colors.pop_back();
  expect_message([&] { write_mesh(dir / "a.ply", s.soup, a); }, "3 colours for 4 vertices", false);
  TriangleSoup broken = s.soup;
  broken.triangles[2][1] = 9;
  expect_message([&] { write_mesh(dir / "a.obj", broken); }, "face 2 refers to vertex 9", false);
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(Export, DivergingColourIsSymmetricMonotoneAndClamped) {
  using C = std::array<std::uint8_t, 3>;
  for (double range : {1e-9, 0.5, 1.0, 3e7}) {
    EXPECT_EQ(diverging_color(0.0, range), (C{255, 255, 255}));
    EXPECT_EQ(diverging_color(range, range), (C{255, 0, 0}));
    EXPECT_EQ(diverging_color(-range, range), (C{0, 0, 255}));
    EXPECT_EQ(diverging_color(10 * range, range), (C{255, 0, 0}));
    EXPECT_EQ(diverging_color(-std::numeric_limits<double>::infinity(), range), (C{0, 0, 255}));
    C previous = diverging_color(0.0, range);
    for (int k = 1; k <= 400; ++k) {
      const double v = range * k / 300.0;  // runs past the range: clamped
      const C up = diverging_color(v, range), down = diverging_color(-v, range);
      EXPECT_EQ(down, (C{up[2], up[1], up[0]})) << v;  // mirror symmetry
      EXPECT_EQ(up[0], 255);
      EXPECT_EQ(up[1], up[2]);
      EXPECT_LE(up[1], previous[1]) << v;  // fades monotonically towards red
      previous = up;
    }
  }
  EXPECT_EQ(diverging_color(std::nan(""), 1.0), (C{128, 128, 128}));
  EXPECT_EQ(diverging_color(2.0, 0.0), (C{255, 0, 0}));
  EXPECT_EQ(diverging_color(-2.0, 0.0), (C{0, 0, 255}));
  EXPECT_EQ(diverging_color(0.0, 0.0), (C{255, 255, 255}));
}

}  // namespace
}  // namespace gg
