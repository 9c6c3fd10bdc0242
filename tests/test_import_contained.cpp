// Containment of imports in a child process (io/contained.h): a child that dies by a
// signal or exits without a result becomes InputError "the importer crashed on NAME
// (...)"; an InputError in the child comes back with its message intact, bad_alloc as
// "out of memory while reading"; a large soup comes back bit-exact; the child's memory
// is its own; no file descriptor is left behind. Then the glTF path of import_mesh,
// which runs contained: results equal to the in-process import_mesh_bytes, external
// buffers beside the file, and (through the program) a crashing importer reported as
// "error: the importer crashed on FILE (...)" with exit status 1.
#include <gtest/gtest.h>

#include <unistd.h>

#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <new>
#include <random>
#include <stdexcept>
#include <string>

#include "core/error.h"
#include "io/contained.h"
#include "io/import.h"
#include "mesh/load.h"
#include "support/test_support.h"

#if defined(__SANITIZE_ADDRESS__)
#define GG_TEST_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GG_TEST_UNDER_ASAN 1
#endif
#endif
#ifndef GG_TEST_UNDER_ASAN
#define GG_TEST_UNDER_ASAN 0
#endif

namespace gg {
namespace {

namespace fs = std::filesystem;

ImportResult tiny_result() {
  ImportResult r;
  r.format = "test";
  r.soup.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  r.soup.triangles = {{0, 1, 2}};
  return r;
}

// The message of the InputError that run_contained throws for `import` (and whether it
// was an ImporterCrash); fails the test if it returns normally.
std::pair<std::string, bool> contained_error(const std::function<ImportResult()>& import) {
  try {
    run_contained("some/file.glb", import);
  } catch (const ImporterCrash& e) {
    return {e.what(), true};
  } catch (const InputError& e) {
    return {e.what(), false};
  }
  ADD_FAILURE() << "run_contained returned normally";
  return {"", false};
}

TEST(Contained, AbortBecomesInputErrorNamingTheSignal) {
  const auto [message, crash] = contained_error([]() -> ImportResult { std::abort(); });
  EXPECT_TRUE(crash);
  EXPECT_EQ(message, "the importer crashed on some/file.glb (signal " + std::to_string(SIGABRT) + ": SIGABRT)");
}

TEST(Contained, SegfaultBecomesInputErrorNamingTheSignal) {
  const auto [message, crash] = contained_error([]() -> ImportResult {
    std::raise(SIGSEGV);
    return tiny_result();  // not reached: SIGSEGV's default action ends the child
  });
  EXPECT_TRUE(crash);
  EXPECT_EQ(message, "the importer crashed on some/file.glb (signal " + std::to_string(SIGSEGV) + ": SIGSEGV)");
}

TEST(Contained, ExitWithoutResultBecomesInputError) {
  const auto [message, crash] = contained_error([]() -> ImportResult { ::_exit(3); });
  EXPECT_TRUE(crash);
  EXPECT_EQ(message, "the importer crashed on some/file.glb (exit status 3)");
}

TEST(Contained, InputErrorMessageSurvivesIntact) {
  const std::string text = "line 17: bad vertex coordinate 'x\xff' \n(with a newline and UTF-8 \xc3\xa9)";
  const auto [message, crash] = contained_error([&]() -> ImportResult { throw InputError(text); });
  EXPECT_FALSE(crash);
  EXPECT_EQ(message, text);
}

TEST(Contained, BadAllocAndOtherExceptions) {
  auto [message, crash] = contained_error([]() -> ImportResult { throw std::bad_alloc(); });
  EXPECT_FALSE(crash);
  EXPECT_EQ(message, "out of memory while reading");
#if !GG_TEST_UNDER_ASAN
  // A real allocation failure in the child: far more than any machine has. (Not under
  // ASan, whose allocator reports such a request and aborts instead of throwing.)
  std::tie(message, crash) = contained_error([]() -> ImportResult {
    ImportResult r;
    r.soup.positions.reserve(std::size_t(1) << 55);
    return r;
  });
  EXPECT_EQ(message, "out of memory while reading");
#endif
  std::tie(message, crash) = contained_error([]() -> ImportResult { throw std::runtime_error("boom"); });
  EXPECT_FALSE(crash);
  EXPECT_EQ(message, "the importer failed: boom");
}

TEST(Contained, ResultSurvivesBitExact) {
  // 2^22 positions of random bits (NaN payloads, -0, subnormals, infinities included)
  // and as many random triangles: 150 MB through the memfd.
  constexpr std::size_t kN = std::size_t(1) << 22;
  ImportResult in;
  in.format = "stl-binary";
  in.meshes_merged = 7;
  in.polygons_triangulated = 123456789012ull;
  in.warnings = {"first warning", "", std::string("with\0nul", 8), std::string(1000, 'w')};
  std::mt19937_64 rng(20261217);
  in.soup.positions.resize(kN);
  for (Vec3& p : in.soup.positions)
    for (int c = 0; c < 3; ++c) {
      const std::uint64_t bits = rng();
      std::memcpy(&p[c], &bits, 8);
    }
  in.soup.triangles.resize(kN + 1);  // odd count: the block is padded
  for (Triangle& t : in.soup.triangles) t = {Index(rng()), Index(rng()), Index(rng())};

  const ImportResult out = run_contained("big", [&] { return in; });
  EXPECT_EQ(out.format, in.format);
  EXPECT_EQ(out.meshes_merged, in.meshes_merged);
  EXPECT_EQ(out.polygons_triangulated, in.polygons_triangulated);
  EXPECT_EQ(out.warnings, in.warnings);
  ASSERT_EQ(out.soup.positions.size(), in.soup.positions.size());
  ASSERT_EQ(out.soup.triangles.size(), in.soup.triangles.size());
  EXPECT_EQ(std::memcmp(out.soup.positions.data(), in.soup.positions.data(), kN * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(out.soup.triangles.data(), in.soup.triangles.data(), (kN + 1) * sizeof(Triangle)), 0);
}

TEST(Contained, EmptyResultAndChildMemoryIsItsOwn) {
  static int touched = 0;
  const ImportResult out = run_contained("x", [] {
    touched = 1;  // in the child's copy of the memory only
    return ImportResult{};
  });
  EXPECT_EQ(touched, 0);
  EXPECT_TRUE(out.soup.positions.empty());
  EXPECT_TRUE(out.soup.triangles.empty());
  EXPECT_TRUE(out.warnings.empty());
}

std::size_t open_descriptors() {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator("/proc/self/fd")) ++n;
  return n;
}

TEST(Contained, NoDescriptorOrChildLeftBehind) {
  const std::size_t before = open_descriptors();
  for (int i = 0; i < 40; ++i) {
    if (i % 2 == 0) {
      EXPECT_EQ(run_contained("x", tiny_result).soup.triangles.size(), 1u);
    } else {
      EXPECT_THROW(run_contained("x", []() -> ImportResult { ::_exit(1); }), ImporterCrash);
    }
  }
  EXPECT_EQ(open_descriptors(), before);
}

// ---- the glTF path of import_mesh ----------------------------------------------------

void write_file(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  ASSERT_TRUE(out.good()) << path;
}

std::string u32(std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); }

// A tetrahedron: 4 float positions then 12 uint16 indices (padded to 4 bytes).
std::string tetra_buffer() {
  const float p[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::uint16_t idx[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  return std::string(reinterpret_cast<const char*>(p), 48) + std::string(reinterpret_cast<const char*>(idx), 24);
}

std::string tetra_json(const std::string& buffer) {
  return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
 "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],
 "buffers":[)" + buffer + R"(],
 "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":48},{"buffer":0,"byteOffset":48,"byteLength":24}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":4,"type":"VEC3","min":[0,0,0],"max":[1,1,1]},
              {"bufferView":1,"componentType":5123,"count":12,"type":"SCALAR"}]})";
}

std::string tetra_glb() {
  std::string json = tetra_json(R"({"byteLength":72})");
  while (json.size() % 4 != 0) json += ' ';
  const std::string bin = tetra_buffer();
  std::string glb = "glTF" + u32(2) + u32(std::uint32_t(12 + 8 + json.size() + 8 + bin.size()));
  glb += u32(std::uint32_t(json.size())) + "JSON" + json;
  glb += u32(std::uint32_t(bin.size())) + std::string("BIN\0", 4) + bin;
  return glb;
}

void expect_same(const ImportResult& a, const ImportResult& b) {
  EXPECT_EQ(a.format, b.format);
  EXPECT_EQ(a.meshes_merged, b.meshes_merged);
  EXPECT_EQ(a.warnings, b.warnings);
  EXPECT_EQ(a.soup.positions, b.soup.positions);
  EXPECT_EQ(a.soup.triangles, b.soup.triangles);
}

TEST(ContainedImport, GlbFromFileEqualsInProcessBytes) {
  const fs::path path = test::scratch_dir("contained-glb") / "tetra.glb";
  write_file(path, tetra_glb());
  const ImportResult file = import_mesh(path);
  const ImportResult bytes = import_mesh_bytes(tetra_glb(), "GLB");
  EXPECT_EQ(file.soup.triangles.size(), 4u);
  expect_same(file, bytes);
  // And through the whole load pipeline: a closed tetrahedron.
  EXPECT_EQ(load_mesh(path).mesh.num_faces(), 4u);
}

TEST(ContainedImport, ExternalBufferBesideTheFile) {
  const fs::path dir = test::scratch_dir("contained-gltf-external");
  write_file(dir / "tetra.bin", tetra_buffer());
  const std::string json = tetra_json(R"({"byteLength":72,"uri":"tetra.bin"})");
  write_file(dir / "tetra.gltf", json);
  const ImportResult r = import_mesh(dir / "tetra.gltf");
  EXPECT_EQ(r.soup.triangles.size(), 4u);
  EXPECT_EQ(r.soup.positions.size(), 4u);
  // From memory there is no "beside": the external buffer is refused.
  EXPECT_THROW(import_mesh_bytes(json, ".gltf"), InputError);
}

TEST(ContainedImport, ErrorsNameTheFileOnce) {
  const fs::path path = test::scratch_dir("contained-errors") / "note.glb";
  write_file(path, "not a glb at all\n");
  try {
    import_mesh(path);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path.string() + ": cannot read glTF", 0), 0u) << message;
    EXPECT_EQ(message.find("$$$"), std::string::npos) << message;  // no assimp placeholder name
  }
}

// ---- files assimp 5.2 crashes on ----------------------------------------------------

// Found while fuzzing glTF (tools/fuzz/fuzz_gltf.cpp), after the fuzzer reported
// SEGVs inside libassimp: a skinned mesh whose JOINTS_0 / WEIGHTS_0 are a SCALAR
// accessor and whose skin has no inverseBindMatrices. assimp 5.2.5 dereferences a
// null pointer in its glTF 2 importer (ASan: "SEGV on unknown address 0x000000000000",
// frames in libassimp.so.5 under Importer::ReadFile). Nothing of ours runs before the
// crash, so only containment helps.
const char* kAssimpSegfaultGltf =
    R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0,"skin":0},{}],)"
    R"("meshes":[{"primitives":[{"attributes":{"POSITION":0,"JOINTS_0":1,"WEIGHTS_0":1},"indices":1}]}],)"
    R"("skins":[{"joints":[1]}],"buffers":[{"byteLength":48,"uri":"data:application/octet-stream;base64,)"
    R"(AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAAAAAEAAAACAAAA"}],)"
    R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":12}],)"
    R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},)"
    R"({"bufferView":1,"componentType":5125,"count":3,"type":"SCALAR"}]})";

// fuzz_gltf, 41 bytes: assimp reads one byte past a buffer of its own (ASan
// heap-buffer-overflow in strncmp called from libassimp); without ASan it refuses the
// file ("A node of the scene-graph is nullptr").
std::string assimp_overread_glb() {
  const unsigned char bytes[] = {0x67, 0x6c, 0x54, 0x46, 0x02, 0x00, 0x00, 0x67, 0x65, 0x6f, 0x6d, 0x65, 0x74, 0x72,
                                 0x79, 0x6e, 0x6f, 0x64, 0x65, 0x4e, 0x7b, 0x22, 0x61, 0x73, 0x73, 0x65, 0x72, 0x61,
                                 0x74, 0x6f, 0x72, 0x22, 0x3a, 0x22, 0x6d, 0x61, 0x6b, 0x69, 0x73, 0x76, 0x65};
  return std::string(reinterpret_cast<const char*>(bytes), sizeof bytes);
}

TEST(ContainedImport, AssimpSegfaultBecomesInputError) {
  const fs::path path = test::scratch_dir("contained-assimp-crash") / "skin.gltf";
  write_file(path, kAssimpSegfaultGltf);
  try {
    const ImportResult r = import_mesh(path);
    GTEST_SKIP() << "this assimp does not crash on the file any more (" << r.soup.triangles.size() << " triangles)";
  } catch (const ImporterCrash& e) {
    EXPECT_EQ(std::string(e.what()),
              "the importer crashed on " + path.string() + " (signal " + std::to_string(SIGSEGV) + ": SIGSEGV)");
  } catch (const InputError& e) {
    GTEST_SKIP() << "this assimp refuses the file without crashing: " << e.what();
  }
  // And through the whole load pipeline: the same error, the process alive.
  EXPECT_THROW(load_mesh(path), ImporterCrash);
}

TEST(ContainedImport, AssimpOverreadFileIsRefusedOrContained) {
  const fs::path path = test::scratch_dir("contained-assimp-overread") / "overread.glb";
  write_file(path, assimp_overread_glb());
  EXPECT_THROW(import_mesh(path), InputError);
}

TEST(ContainedImport, ProgramReportsTheCrashAndExitsOne) {
  if (!fs::exists(GG_CLI_PATH)) GTEST_SKIP() << "gyrogauss is not built (" << GG_CLI_PATH << ")";
  const fs::path path = test::scratch_dir("contained-assimp-cli") / "skin.gltf";
  write_file(path, kAssimpSegfaultGltf);
  const test::CliResult r = test::run_cli({"info", path.string()});
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  if (r.err.find("crashed") == std::string::npos)
    GTEST_SKIP() << "this assimp does not crash on the file: " << r.err;
  EXPECT_EQ(r.err, "error: the importer crashed on " + path.string() + " (signal " + std::to_string(SIGSEGV) +
                       ": SIGSEGV)\n");
  EXPECT_TRUE(r.out.empty()) << r.out;
}

}  // namespace
}  // namespace gg
