// `gyrogauss info` end to end: every bad input of the foundation issue gives its named
// message and exit code (never a signal), usage errors exit 2, good meshes exit 0 with
// the JSON fields of CLI.md.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <cstdint>
#include <cstring>
#include <fstream>

#include "support/test_support.h"

namespace gg {
namespace {

namespace fs = std::filesystem;

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

// An octahedron as OBJ text with a hook to alter one face line or one vertex line.
std::string octahedron_obj(const std::string& replace_face0 = "", const std::string& replace_v0 = "") {
  std::string s;
  s += replace_v0.empty() ? "v 1 0 0\n" : replace_v0 + "\n";
  s += "v -1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n";
  s += replace_face0.empty() ? "f 1 3 5\n" : replace_face0 + "\n";
  s += "f 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n";
  return s;
}

std::string binary_stl(std::uint32_t claimed, std::uint32_t written) {
  std::string s(80, '\0');
  s.append(reinterpret_cast<const char*>(&claimed), 4);
  for (std::uint32_t i = 0; i < written; ++i) {
    float rec[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
    rec[3] = float(i);
    s.append(reinterpret_cast<const char*>(rec), 48);
    s.append(2, '\0');
  }
  return s;
}

struct BadInput {
  std::string name;
  std::string file;      // written into the scratch dir ("" = do not create)
  std::string contents;
  int exit_code;
  std::vector<std::string> words;  // each must appear in stderr (case-sensitive)
};

std::vector<BadInput> bad_inputs() {
  return {
      {"missing path", "missing.obj", "", 1, {"missing.obj", "no such file"}},
      {"empty file", "empty.obj", "", 1, {"empty.obj", "empty"}},
      {"zero faces", "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", 1, {"no triangles"}},
      {"truncated binary STL", "trunc.stl", binary_stl(10, 7), 1, {"trunc.stl", "truncated"}},
      {"STL claims 2^31 faces", "huge.stl", binary_stl(0x80000000u, 3), 1, {"huge.stl", "2147483648"}},
      {"OBJ index 0", "zero.obj", octahedron_obj("f 0 3 5"), 1, {"zero.obj", "index 0"}},
      {"OBJ index out of range", "oor.obj", octahedron_obj("f 1 3 99"), 1, {"oor.obj", "99"}},
      {"OBJ negative index out of range", "neg.obj", octahedron_obj("f 1 3 -40"), 1, {"neg.obj", "-40"}},
      {"NaN coordinate", "nan.obj", octahedron_obj("", "v nan 0 0"), 1, {"non-finite"}},
      {"Inf coordinate", "inf.obj", octahedron_obj("", "v 1 inf 0"), 1, {"non-finite"}},
      {"coordinate beyond 1e150", "huge.obj", octahedron_obj("", "v 1e300 0 0"), 1, {"beyond 1e150"}},
      {"repeated face", "dup.obj", octahedron_obj() + "f 1 3 5\n", 1, {"duplicate face", "--repair"}},
      {"one flipped face", "flip.obj", octahedron_obj("f 1 5 3"), 1, {"orient", "--repair"}},
      {"edge with 3 faces", "fin.obj", octahedron_obj() + "v 0.5 0.5 3\nf 1 3 7\n", 1,
       {"non-manifold edge", "--repair"}},
      {"bow-tie vertex", "bowtie.obj",
       octahedron_obj() + "v 3 0 0\nv 3 1 0\nv 3 0 1\nv 3 0 -1\n"
                          "f 1 7 8\nf 1 9 7\nf 1 8 9\nf 7 9 8\n",
       1, {"non-manifold vertex", "--repair"}},
      {"unknown extension", "mesh.xyz", "v 0 0 0\n", 1, {"mesh.xyz", "unknown mesh format", ".obj"}},
      {"text file with a mesh extension", "notes.ply", "these are my notes, not a mesh\n", 1, {"notes.ply"}},
      {"binary STL renamed .obj", "stl.obj", binary_stl(2, 2), 1, {"stl.obj"}},
  };
}

TEST(CliInfo, EachBadInputIsRefusedWithItsNamedProblem) {
  const fs::path dir = test::scratch_dir("cli-info-bad");
  for (const auto& b : bad_inputs()) {
    SCOPED_TRACE(b.name);
    const fs::path p = dir / b.file;
    if (b.name != "missing path") write_text(p, b.contents);
    const auto r = test::run_cli({"info", p.string()});
    EXPECT_EQ(r.signal, 0) << "killed by signal " << r.signal;
    EXPECT_EQ(r.exit_code, b.exit_code) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << r.err;
    for (const auto& w : b.words) EXPECT_NE(r.err.find(w), std::string::npos) << "no '" << w << "' in: " << r.err;
    // --json must not change the verdict, nor print anything on stdout.
    const auto j = test::run_cli({"info", p.string(), "--json"});
    EXPECT_EQ(j.exit_code, b.exit_code);
    EXPECT_TRUE(j.out.empty()) << j.out;
  }
}

TEST(CliInfo, DirectoryIsRefused) {
  const fs::path dir = test::scratch_dir("cli-info-dir");
  const auto r = test::run_cli({"info", dir.string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("directory"), std::string::npos) << r.err;
}

TEST(CliInfo, RepairableDefectsAreRepairedOnRequest) {
  const fs::path dir = test::scratch_dir("cli-info-repair");
  for (const auto& b : bad_inputs()) {
    const bool repairable = b.name == "repeated face" || b.name == "one flipped face" ||
                            b.name == "edge with 3 faces" || b.name == "bow-tie vertex";
    if (!repairable) continue;
    SCOPED_TRACE(b.name);
    const fs::path p = dir / b.file;
    write_text(p, b.contents);
    const auto r = test::run_cli({"info", p.string(), "--repair", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("repair: "), std::string::npos) << "repair did not say what it changed: " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j["manifold"].get<bool>());
    EXPECT_FALSE(j["repairs"].empty());
  }
  // Non-finite coordinates are not repairable.
  write_text(dir / "nan.obj", octahedron_obj("", "v nan 0 0"));
  const auto r = test::run_cli({"info", (dir / "nan.obj").string(), "--repair"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("non-finite"), std::string::npos) << r.err;
}

TEST(CliInfo, UsageErrorsExit2) {
  EXPECT_EQ(test::run_cli({}).exit_code, 2);
  EXPECT_EQ(test::run_cli({"info"}).exit_code, 2);
  EXPECT_EQ(test::run_cli({"info", "a.obj", "--no-such-flag"}).exit_code, 2);
  EXPECT_EQ(test::run_cli({"info", "a.obj", "--weld-tolerance", "-1"}).exit_code, 2);
  EXPECT_EQ(test::run_cli({"info", "a.obj", "--weld-tolerance", "abc"}).exit_code, 2);
  EXPECT_EQ(test::run_cli({"no-such-command"}).exit_code, 2);
  const auto h = test::run_cli({"info", "--help"});
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("--repair"), std::string::npos);
}

TEST(CliInfo, JsonHasTheFieldsOfCliMd) {
  const fs::path dir = test::scratch_dir("cli-info-json");
  write_text(dir / "octa.obj", octahedron_obj());
  const auto r = test::run_cli({"info", (dir / "octa.obj").string(), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"vertices", "faces", "edges", "boundary_loops", "components", "euler_characteristic",
                        "genus", "closed", "manifold", "oriented", "degenerate_faces", "area", "mean_edge_length"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["vertices"], 6);
  EXPECT_EQ(j["faces"], 8);
  EXPECT_EQ(j["edges"], 12);
  EXPECT_EQ(j["euler_characteristic"], 2);
  EXPECT_EQ(j["genus"], 0);
  EXPECT_TRUE(j["closed"].get<bool>());
  // Octahedron with unit vertices: 8 equilateral faces of side sqrt 2.
  EXPECT_NEAR(j["area"].get<double>(), 8 * std::sqrt(3.0) / 4 * 2, 1e-14);
  EXPECT_NEAR(j["mean_edge_length"].get<double>(), std::sqrt(2.0), 1e-15);
}

}  // namespace
}  // namespace gg
