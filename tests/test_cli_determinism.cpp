// Determinism of the program: the same input and seed give bit-identical output across
// runs. Each command is run twice in fresh processes and its stdout (the JSON, whose
// numbers nlohmann prints as the shortest decimal that reads back to the same double, so
// equal text is equal bits) and any file it writes are compared byte for byte. Covers
// simulate (every field model, with and without gravity, --sample-dt, the trajectory
// CSV), curvature (JSON and CSV), holonomy (vertex and loop), compare (--irregular
// --seed, random samples), converge (2 levels), top (icosphere level 2, a few nutation
// periods) and generate --irregular --seed S; and that another seed gives another mesh.
// Small meshes and short times: the whole file runs in a few seconds.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace {

using gg::test::run_cli;
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Runs args twice; expects exit 0 both times, non-empty and identical stdout, and
// identical contents of every file in `outputs` (paths the command writes). Returns the
// parsed JSON of the first run (null if the output is not JSON).
nlohmann::json expect_deterministic(const std::vector<std::string>& args, const std::vector<fs::path>& outputs = {}) {
  nlohmann::json parsed;
  [&] {
  std::string joined;
  for (const auto& a : args) joined += a + " ";
  std::vector<std::string> first_files;
  gg::test::CliResult first;
  for (int run = 0; run < 2; ++run) {
    for (const auto& p : outputs) fs::remove(p);
    const gg::test::CliResult r = run_cli(args);
    ASSERT_EQ(r.exit_code, 0) << joined << "\n" << r.err;
    ASSERT_FALSE(r.out.empty()) << joined;
    std::vector<std::string> files;
    for (const auto& p : outputs) {
      ASSERT_TRUE(fs::exists(p)) << joined << ": " << p << " not written";
      files.push_back(slurp(p));
      ASSERT_FALSE(files.back().empty()) << p;
    }
    if (run == 0) {
      first = r;
      first_files = files;
      continue;
    }
    EXPECT_EQ(r.out, first.out) << joined << ": stdout differs between two runs";
    for (std::size_t i = 0; i < outputs.size(); ++i)
      EXPECT_TRUE(files[i] == first_files[i]) << joined << ": " << outputs[i] << " differs between two runs";
  }
  parsed = nlohmann::json::parse(first.out, nullptr, false);
  }();
  return parsed.is_discarded() ? nlohmann::json() : parsed;
}

// A run that does something: the walk crossed at least `n` faces (so equal output is
// not the equality of two empty runs).
void expect_crossings_at_least(const nlohmann::json& j, double n, const std::string& what) {
  ASSERT_TRUE(j.contains("crossings")) << what << ": " << j.dump();
  EXPECT_GE(j["crossings"].get<double>(), n) << what;
}

std::string generate(const fs::path& dir, const std::string& surface, int resolution, const std::string& seed,
                     const std::string& name) {
  const fs::path out = dir / name;
  std::vector<std::string> args = {"generate", surface, "--resolution", std::to_string(resolution)};
  if (!seed.empty()) args.insert(args.end(), {"--irregular", "--seed", seed});
  args.insert(args.end(), {"-o", out.string()});
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return out.string();
}

TEST(CliDeterminism, GenerateIrregularIsReproducibleAndSeeded) {
  const fs::path dir = gg::test::scratch_dir("determinism_generate");
  for (const char* surface : {"sphere", "torus:a=2,b=0.7", "plane:size=1"}) {
    const int res = std::string(surface) == "sphere" ? 3 : 24;
    for (const char* ext : {".obj", ".ply"}) {
      const std::string a = generate(dir, surface, res, "11", std::string("a") + ext);
      const std::string b = generate(dir, surface, res, "11", std::string("b") + ext);
      const std::string c = generate(dir, surface, res, "12", std::string("c") + ext);
      const std::string regular = generate(dir, surface, res, "", std::string("r") + ext);
      const std::string sa = slurp(a), sb = slurp(b), sc = slurp(c), sr = slurp(regular);
      ASSERT_FALSE(sa.empty()) << surface;
      EXPECT_TRUE(sa == sb) << surface << ext << ": seed 11 twice gives different files";
      EXPECT_FALSE(sa == sc) << surface << ext << ": seeds 11 and 12 give the same mesh";
      EXPECT_FALSE(sa == sr) << surface << ext << ": --irregular changed nothing";
    }
  }
}

class CliDeterminismOnMesh : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = gg::test::scratch_dir("determinism_mesh");
    // Irregular meshes: vertex positions with all their bits in play.
    sphere_ = generate(dir_, "sphere", 3, "5", "sphere.obj");
    plane_ = generate(dir_, "saddle:c=0.5,size=1", 16, "5", "saddle.ply");
  }
  static fs::path dir_;
  static std::string sphere_, plane_;
};
fs::path CliDeterminismOnMesh::dir_;
std::string CliDeterminismOnMesh::sphere_, CliDeterminismOnMesh::plane_;

TEST_F(CliDeterminismOnMesh, Simulate) {
  for (const char* field : {"face", "linear", "vertex", "galerkin"}) {
    for (const bool gravity : {false, true}) {
      std::vector<std::string> args = {"simulate", sphere_, "--position", "0.3,0.5,0.8", "--velocity", "1,-0.4,0.2",
                                       "--mass", "1.5", "--spin-momentum", "2.5", "--field", field,
                                       "--time", "8", "--json"};
      if (gravity) args.insert(args.end(), {"--gravity", "0.1,-0.3,-1"});
      const std::string what = std::string(field) + (gravity ? " with gravity" : "");
      SCOPED_TRACE(what);
      expect_crossings_at_least(expect_deterministic(args), 50, what);
    }
  }
  // The trajectory CSV with regular samples, and a boundary run that reflects.
  const fs::path csv = dir_ / "trajectory.csv";
  expect_deterministic({"simulate", plane_, "--position", "0.1,-0.2,0", "--velocity", "1,0.3,0", "--mass", "1",
                        "--spin-momentum", "3", "--field", "linear", "--boundary", "reflect", "--gravity", "0,0,-1",
                        "--time", "4", "--sample-dt", "0.05", "--json", "-o", csv.string()},
                       {csv});
  expect_crossings_at_least(
      expect_deterministic({"simulate", plane_, "--position", "0.1,-0.2,0", "--velocity", "1,0.3,0", "--mass", "1",
                            "--spin-momentum", "-2", "--crossings", "200", "--boundary", "reflect", "--json"}),
      200, "--crossings 200");
}

TEST_F(CliDeterminismOnMesh, CurvatureAndHolonomy) {
  for (const char* area : {"barycentric", "voronoi"}) {
    const fs::path csv = dir_ / (std::string("k_") + area + ".csv");
    expect_deterministic({"curvature", sphere_, "--area", area, "--reference", "sphere:R=1", "--json", "-o",
                          csv.string()},
                         {csv});
  }
  const fs::path ply = dir_ / "k.ply";
  expect_deterministic({"curvature", plane_, "--json", "-o", ply.string()}, {ply});
  expect_deterministic({"holonomy", sphere_, "--vertex", "17", "--json"});
  // A loop: the one-ring faces of vertex 17 as holonomy lists them.
  const auto ring = run_cli({"holonomy", sphere_, "--vertex", "17", "--json"});
  ASSERT_EQ(ring.exit_code, 0) << ring.err;
  const auto open = ring.out.find("\"faces\": [");
  ASSERT_NE(open, std::string::npos) << ring.out;
  const auto close = ring.out.find(']', open);
  std::string faces = ring.out.substr(open + 10, close - open - 10);
  for (char& ch : faces)
    if (ch == ',') ch = ' ';
  const fs::path loop = dir_ / "loop.txt";
  std::ofstream(loop) << faces << "\n";
  expect_deterministic({"holonomy", sphere_, "--loop", loop.string(), "--json"});
}

TEST(CliDeterminism, CompareIrregularSeeded) {
  expect_deterministic({"compare", "sphere", "--resolution", "2", "--irregular", "--seed", "9", "--field", "all",
                        "--time", "1", "--json"});
  expect_deterministic({"compare", "torus:a=2,b=0.8", "--resolution", "16", "--irregular", "--seed", "4",
                        "--samples", "random", "--time", "1", "--json"});
  // The seed reaches the mesh: another seed, another comparison.
  const auto a = run_cli({"compare", "sphere", "--resolution", "2", "--irregular", "--seed", "9", "--time", "1",
                          "--json"});
  const auto b = run_cli({"compare", "sphere", "--resolution", "2", "--irregular", "--seed", "10", "--time", "1",
                          "--json"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_NE(a.out, b.out);
}

TEST(CliDeterminism, ConvergeAndTop) {
  const fs::path dir = gg::test::scratch_dir("determinism_study");
  const fs::path csv = dir / "converge.csv";
  expect_deterministic({"converge", "sphere", "--levels", "2", "--start-level", "1", "--quantity", "trajectory",
                        "--field", "all", "--time", "1", "--json", "-o", csv.string()},
                       {csv});
  expect_deterministic({"converge", "torus", "--levels", "2", "--start-level", "8", "--irregular", "--seed", "3",
                        "--quantity", "pointwise", "--json"});
  const fs::path top_csv = dir / "top.csv";
  expect_deterministic({"top", "--I1", "1", "--I3", "0.6", "--mass", "1", "--length", "1", "--gravity", "9.81",
                        "--omega3", "15", "--theta0", "0.7", "--time", "3", "--resolution", "2", "--json", "-o",
                        top_csv.string()},
                       {top_csv});
}

}  // namespace
