// Regressions from the importer fuzz targets (tools/fuzz): each input the fuzzers found
// a bug with, embedded as bytes, run through the same pipeline body as the fuzzers
// (tools/fuzz/fuzz_common.h: import -> weld -> validate -> repair -> build, every
// contract checked; here a broken contract throws std::logic_error instead of
// aborting). Plus the property the fuzzers test, on fixed inputs: every prefix and a
// fixed set of byte mutations of small valid files of every format give InputError or a
// usable (or repairable) mesh, never a crash or a broken contract.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#define GG_FUZZ_THROW_ON_BUG
#include "../tools/fuzz/fuzz_common.h"
#include "mesh/load.h"

namespace gg {
namespace {

void run(const std::string& bytes, const char* extension) {
  fuzz::run_pipeline(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size(), extension);
}

std::string b(std::initializer_list<unsigned> bytes) {
  std::string s;
  for (unsigned c : bytes) s.push_back(char(c));
  return s;
}

// ---- inputs the fuzzers found ---------------------------------------------------------

// (Each entry: what broke, where it was fixed.)
struct Regression {
  const char* name;
  const char* extension;
  std::string bytes;
};

std::vector<Regression> regressions() {
  return {
      // fuzz_ply, fuzz_gltf (15:15): repair() kept a face whose doubled area underflows
      // (corners ~1e-41 apart after a node rotation in the glTF; here 1e-90), which
      // validate() counts as zero-area, so `--repair` ended in "repair left 1 zero-area
      // face (please report this mesh)". Fixed: both use is_zero_area (mesh/validate.h).
      {"underflowing face kept by repair", ".obj",
       // (80 bytes: exact welding in run_pipeline, which picks the tolerance by size % 5)
       "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 1e-90 0 0\nv 0 1e-90 0\nf 1 2 3\nf 1 3 4\nf 1 5 6\n"},
      // fuzz_ply, fuzz_gltf (15:15): the same message from a needle: vertices 3 and 1
      // differ by 1 in x at 1e22..1e31, so from vertex 3 the doubled area of face
      // (0, 1, 3) cancels to exactly 0 while from vertex 0 it does not. validate() took
      // the face as it was given, repair() reoriented it to (3, 1, 0), and validate()
      // then called it zero-area. Fixed: is_zero_area computes the area from all three
      // corners (any zero is zero), so the verdict does not depend on corner order.
      {"needle whose area depends on the corner", ".obj",
       "v 0 0 0\nv 1 0 0\nv 1.802750182209335e+28 7.2643800579824989e+22 1.8615590189516027e+34\n"
       "v 1.7591671508158573e+22 1.8174015168949906e+31 1.7590422885161884e+22\n"
       "f 4 3 2\nf 1 2 4\nf 1 4 1\nf 2 3 4\n"},
      // fuzz_ply, fuzz_gltf (15:15), UBSan: EdgeTable::build did pointer arithmetic on
      // the null data() of an empty bucket array when every face has a repeated vertex
      // (validate() then builds the table over zero faces). Fixed in edge_table.cpp.
      {"edge table over zero faces", ".obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 1 2\n"},
      {"edge table over zero faces, binary PLY", ".ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n" +
           std::string(36, '\0') + b({3, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0})},
  };
}

TEST(FuzzRegressions, FoundInputs) {
  for (const Regression& r : regressions()) {
    SCOPED_TRACE(r.name);
    EXPECT_NO_THROW(run(r.bytes, r.extension));
  }
}

// fuzz_ply (15:25), UBSan: the message for a bad PLY index cast the value, read as a
// double, to long long; for NaN (or 1e300) that is undefined. Now the value is printed
// as read.
// fuzz_gltf (17:12, final run): a .gltf whose text is a number beyond double range.
// nlohmann::json::accept() refuses it, then parse() throws out_of_range (406), not
// parse_error, which escaped read_gltf_assimp. Now an InputError naming the number.
TEST(FuzzRegressions, GltfNumberBeyondDoubleIsRefusedNotThrownThrough) {
  for (const std::string bytes : {"15e42949672950", "3E5122C371", "15e512201\"5", "[1e999]", "{\"asset\": 7E695}"}) {
    SCOPED_TRACE(bytes);
    EXPECT_NO_THROW(run(bytes, ".gltf"));  // the pipeline treats InputError as the normal outcome
    try {
      import_mesh_bytes(bytes, ".gltf");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("cannot read glTF: ", 0), 0u) << e.what();
    }
  }
}

TEST(FuzzRegressions, PlyIndexThatIsNotAnIntegerIsNamedAsRead) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar float vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
  for (const auto& [index, shown] : std::vector<std::pair<std::string, std::string>>{
           {"nan", "vertex index nan out of range"},
           {"1e300", "vertex index 1.0000000000000001e+300 out of range"},
           {"2.5", "vertex index 2.5 out of range"},
           {"-inf", "vertex index -inf out of range"},
           {"7", "vertex index 7 out of range"}}) {
    try {
      import_mesh_bytes(head + "3 0 1 " + index + "\n", ".ply");
      ADD_FAILURE() << index << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(shown), std::string::npos) << e.what();
    }
    EXPECT_NO_THROW(run(head + "3 0 1 " + index + "\n", ".ply"));
  }
}

// fuzz_gltf (15:25), out of memory / timeouts: GLB files whose JSON chunk header
// claims 4.29e9 bytes made assimp allocate that much (and spend up to 26 s) before
// refusing them, and when its glTF importer refused a file assimp went on to try every
// other importer it has on the bytes (the MMD one claimed a file with "pmx" in it). Now
// the GLB container is checked first (io/import.cpp) and only the glTF importers are
// registered.
TEST(FuzzRegressions, GlbChunkLengthsAreCheckedBeforeAssimp) {
  auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const std::string json = R"({"asset":{"version":"2.0"}})";
  const std::string claims_4gb = "glTF" + u32(2) + u32(std::uint32_t(20 + json.size())) + u32(0xfffd024cu) + "JSON" + json;
  const std::string total_too_long = "glTF" + u32(2) + u32(1000000) + u32(std::uint32_t(json.size())) + "JSON" + json;
  const std::string version_7 = "glTF" + u32(7) + u32(std::uint32_t(20 + json.size())) + u32(std::uint32_t(json.size())) + "JSON" + json;
  for (const auto& [bytes, words] : std::vector<std::pair<std::string, std::string>>{
           {claims_4gb, "a chunk of 4294771276 bytes runs past the end"},
           {total_too_long, "the header says 1000000 bytes, the file has"},
           {version_7, "GLB version 7"},
           {"glTF", "truncated GLB"}}) {
    try {
      import_mesh_bytes(bytes, ".glb");
      ADD_FAILURE() << words << ": accepted";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(words), std::string::npos) << message;
      EXPECT_EQ(message.rfind("cannot read glTF: ", 0), 0u) << message;
    }
  }
  // A text file that has the glTF importer refuse it is not handed to other importers:
  // "pmx" is what assimp's MMD importer looks for.
  EXPECT_THROW(import_mesh_bytes(std::string("{\"asset\": pmx terragen ply solid OFF"), ".gltf"), InputError);
}

TEST(FuzzRegressions, ZeroAreaVerdictDoesNotDependOnCornerOrder) {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{1.7591671508158573e+22, 1.8174015168949906e+31, 1.7590422885161884e+22};
  // Every rotation and reflection of the needle: zero-area each time (some corner's
  // area is 0 in double precision).
  EXPECT_TRUE(is_zero_area(a, b, c));
  EXPECT_TRUE(is_zero_area(b, c, a));
  EXPECT_TRUE(is_zero_area(c, a, b));
  EXPECT_TRUE(is_zero_area(a, c, b));
  EXPECT_TRUE(is_zero_area(c, b, a));
  EXPECT_TRUE(is_zero_area(b, a, c));
  // And an ordinary small triangle is not.
  EXPECT_FALSE(is_zero_area({0, 0, 0}, {1e-20, 0, 0}, {0, 1e-20, 0}));
}

// The user-visible side of the first one: load with --repair used to refuse the mesh
// with "please report this mesh"; now the tiny face is removed like a collinear one.
TEST(FuzzRegressions, RepairRemovesUnderflowingFaces) {
  const std::string bytes = regressions()[0].bytes;
  ImportResult imported = import_mesh_bytes(bytes, ".obj");
  LoadOptions options;
  options.repair = true;
  const LoadedMesh loaded = load_soup(std::move(imported.soup), options, "tiny.obj");
  EXPECT_EQ(loaded.mesh.num_faces(), 2u);
  const Finding* zero = loaded.report.validation.find(Defect::ZeroAreaFace);
  ASSERT_NE(zero, nullptr);
  EXPECT_EQ(zero->count, 1u);
  ASSERT_FALSE(loaded.report.repair.changes.empty());
  EXPECT_EQ(loaded.report.repair.changes.front(), "removed 1 zero-area face");
}

// ---- the fuzz property on fixed inputs ------------------------------------------------

const char* kTetraObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
const char* kTetraOff = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
const char* kTetraPly =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
const char* kFinStl =
    "solid s\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
    "facet normal 0 0 0\nouter loop\nvertex 1 0 0\nvertex 0 0 0\nvertex 0 -1 0\nendloop\nendfacet\n"
    "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 0 1\nendloop\nendfacet\nendsolid s\n";

std::string binary_ply_tetra() {
  std::string s =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
      "property float z\nelement face 4\nproperty list uchar uint vertex_indices\nend_header\n";
  const float p[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  s.append(reinterpret_cast<const char*>(p), sizeof p);
  const std::uint32_t f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  for (const auto& t : f) {
    s.push_back(3);
    s.append(reinterpret_cast<const char*>(t), 12);
  }
  return s;
}

std::string binary_stl_octa() {
  const float v[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  const int f[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  std::string s(80, '\0');
  const std::uint32_t n = 8;
  s.append(reinterpret_cast<const char*>(&n), 4);
  for (const auto& t : f) {
    s.append(12, '\0');
    for (int c : t) s.append(reinterpret_cast<const char*>(v[c]), 12);
    s.append(2, '\0');
  }
  return s;
}

// Every prefix, and 300 mutations (random bytes set, inserted or deleted; fixed seed).
void check_prefixes_and_mutations(const std::string& file, const char* extension, std::uint64_t seed) {
  for (std::size_t n = 0; n <= file.size(); ++n) {
    SCOPED_TRACE(std::string(extension) + " prefix of " + std::to_string(n) + " bytes");
    ASSERT_NO_THROW(run(file.substr(0, n), extension));
  }
  std::mt19937_64 rng(seed);
  const char interesting[] = {'0', '1', '9', '-', ' ', '\n', '\0', '\xff', 'e', '.', '/', '#'};
  for (int m = 0; m < 300; ++m) {
    std::string s = file;
    for (int k = 0, edits = 1 + int(rng() % 4); k < edits && !s.empty(); ++k) {
      const std::size_t at = rng() % s.size();
      const char c = rng() % 2 ? interesting[rng() % sizeof interesting] : char(rng());
      switch (rng() % 3) {
        case 0: s[at] = c; break;
        case 1: s.insert(s.begin() + std::ptrdiff_t(at), c); break;
        default: s.erase(at, 1 + rng() % 8); break;
      }
    }
    SCOPED_TRACE(std::string(extension) + " mutation " + std::to_string(m));
    ASSERT_NO_THROW(run(s, extension));
  }
}

TEST(FuzzProperty, PrefixesAndMutationsOfEveryFormat) {
  check_prefixes_and_mutations(kTetraObj, ".obj", 1);
  check_prefixes_and_mutations(kTetraOff, ".off", 2);
  check_prefixes_and_mutations(kTetraPly, ".ply", 3);
  check_prefixes_and_mutations(binary_ply_tetra(), ".ply", 4);
  check_prefixes_and_mutations(kFinStl, ".stl", 5);
  check_prefixes_and_mutations(binary_stl_octa(), ".stl", 6);
}

}  // namespace
}  // namespace gg
