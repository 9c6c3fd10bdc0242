// The command line of the reconstruction (docs/model.md, "The reconstructed surface"):
// curvature --method jet, simulate and top --geometry smooth, the jet and exact fields,
// compare and converge on mesh files, and each bad input with its exit code and a message
// naming the problem.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace gg {
namespace {

using test::run_cli;
namespace fs = std::filesystem;

std::string generate(const std::string& spec, int resolution, bool irregular, const std::string& name) {
  const auto dir = test::scratch_dir("cli_reconstruction_" + name);
  const std::string path = (dir / (name + ".obj")).string();
  std::vector<std::string> args = {"generate", spec, "--resolution", std::to_string(resolution), "-o", path};
  if (irregular) args.push_back("--irregular");
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return path;
}

std::string write_file(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path p = dir / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

TEST(CliReconstruction, CurvatureJetColumnsJsonAndError) {
  const std::string torus = generate("torus:a=2,b=1", 48, true, "torus");
  const std::string csv = (test::scratch_dir("cli_reconstruction_csv") / "k.csv").string();
  const auto jet = run_cli({"curvature", torus, "--method", "jet", "--reference", "torus:a=2,b=1", "-o", csv, "--json"});
  ASSERT_EQ(jet.exit_code, 0) << jet.err;
  const auto defect = run_cli({"curvature", torus, "--reference", "torus:a=2,b=1", "--json"});
  ASSERT_EQ(defect.exit_code, 0) << defect.err;
  const auto j = nlohmann::json::parse(jet.out), d = nlohmann::json::parse(defect.out);
  EXPECT_EQ(j["method"], "jet");
  EXPECT_EQ(d["method"], "defect");
  for (const char* k : {"degree", "fallbacks", "max_rings", "max_condition", "sum_K_area_minus_two_pi_chi"})
    EXPECT_TRUE(j["jet"].contains(k)) << k;
  // The jets' pointwise error is far below the angle defect's on a jittered torus
  // (measured 0.03 against 0.5 at this resolution).
  EXPECT_LT(j["error"]["max"].get<double>(), 0.2 * d["error"]["max"].get<double>());
  // Gauss-Bonnet stays the angle defect's, exact.
  EXPECT_LT(std::abs(j["gauss_bonnet"]["residual"].get<double>()), 1e-10);
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "vertex,x,y,z,boundary,angle_defect,area,K,H,k1,k2");
  std::string row;
  std::getline(in, row);
  EXPECT_EQ(std::count(row.begin(), row.end(), ','), 10) << row;
}

TEST(CliReconstruction, BadJetInputsAndOptions) {
  const fs::path dir = test::scratch_dir("cli_reconstruction_files");
  const std::string triangle = write_file(dir, "triangle.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const std::string tetra =
      write_file(dir, "tetra.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  for (const std::string& mesh : {triangle, tetra}) {
    const auto r = run_cli({"curvature", mesh, "--method", "jet"});
    EXPECT_EQ(r.exit_code, 1) << mesh << ": " << r.err;
    EXPECT_NE(r.err.find("vertex 0"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("no well-posed jet"), std::string::npos) << r.err;
    const auto s = run_cli({"simulate", mesh, "--position", "0.2,0.2,0", "--velocity", "1,0,0", "--mass", "1",
                            "--spin-momentum", "1", "--time", "1", "--geometry", "smooth"});
    EXPECT_EQ(s.exit_code, 1) << s.err;
    EXPECT_NE(s.err.find("vertex 0"), std::string::npos) << s.err;
  }
  // Defect needs no jets: the lone triangle is fine there.
  EXPECT_EQ(run_cli({"curvature", triangle}).exit_code, 0);
  const std::string sphere = generate("sphere:R=1", 2, false, "sphere2");
  struct Usage {
    std::vector<std::string> args;
    const char* names;
  };
  const std::vector<std::string> sim = {"simulate", sphere, "--position", "1,0.1,0.1", "--velocity", "0,1,0",
                                        "--mass", "1", "--spin-momentum", "1"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = sim;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  const std::vector<Usage> usage = {
      {{"curvature", sphere, "--method", "jets"}, "--method"},
      {{"curvature", sphere, "--method", "jet", "--jet-degree", "5"}, "--jet-degree"},
      {{"curvature", sphere, "--method", "jet", "--jet-rings", "0"}, "--jet-rings"},
      {with({"--time", "1", "--field", "exact"}), "--reference"},
      {with({"--crossings", "10", "--geometry", "smooth"}), "--time"},
      {with({"--time", "1", "--geometry", "smooth", "--boundary", "reflect"}), "reflect"},
      {with({"--time", "1", "--geometry", "round"}), "--geometry"},
      {{"compare", sphere, "--resolution", "2"}, "--resolution"},
      {{"compare", sphere, "--field", "exact"}, "exact"},
      {{"converge", sphere, "--levels", "2", "--irregular"}, "--irregular"},
  };
  for (const Usage& u : usage) {
    const auto r = run_cli(u.args);
    EXPECT_EQ(r.exit_code, 2) << u.names << ": " << r.err;
    EXPECT_NE(r.err.find(u.names), std::string::npos) << r.err;
  }
}

// simulate --geometry smooth: the same JSON fields as the mesh walk, and the closed-form
// small circle on the unit sphere (cot alpha = L / (m v R)) to the reconstruction's
// accuracy (level 4: ~1e-5 after one period; asserted 1e-4).
TEST(CliReconstruction, SimulateSmoothGeometry) {
  const std::string sphere = generate("sphere:R=1", 4, true, "sphere4");
  const std::string csv = (test::scratch_dir("cli_reconstruction_smooth") / "path.csv").string();
  const double L = 1, m = 1, v = 1;
  const double alpha = std::atan2(m * v, L), period = 2 * M_PI * std::sin(alpha) / v;
  const auto r = run_cli({"simulate", sphere, "--position", "1,0,0", "--velocity", "0,1,0", "--mass", "1",
                          "--spin-momentum", "1", "--time", std::to_string(period), "--geometry", "smooth", "-o", csv,
                          "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"final", "crossings", "vertex_events", "boundary_events", "stop_reason", "energy_initial",
                        "energy_final", "max_relative_energy_error"})
    EXPECT_TRUE(j.contains(k)) << k;
  for (const char* k : {"t", "position", "velocity", "face", "psi"}) EXPECT_TRUE(j["final"].contains(k)) << k;
  EXPECT_EQ(j["geometry"], "smooth");
  EXPECT_EQ(j["stop_reason"], "time_limit");
  EXPECT_GT(j["crossings"].get<int>(), 10);
  const auto& p = j["final"]["position"];
  // After one period the circle closes: back at the start (1, 0, 0) (its closest point on S_h).
  EXPECT_LT(std::hypot(p[0].get<double>() - 1, p[1].get<double>(), p[2].get<double>()), 1e-4) << r.out;
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,x,y,z,face,vx,vy,vz,psi,energy");
  // The field models jet and exact run the mesh walk.
  for (const std::vector<std::string> extra :
       {std::vector<std::string>{"--field", "jet"}, {"--field", "exact", "--reference", "sphere:R=1"}}) {
    std::vector<std::string> a = {"simulate", sphere, "--position", "1,0,0", "--velocity", "0,1,0", "--mass", "1",
                                  "--spin-momentum", "1", "--time", "1", "--json"};
    a.insert(a.end(), extra.begin(), extra.end());
    const auto s = run_cli(a);
    ASSERT_EQ(s.exit_code, 0) << s.err;
    EXPECT_EQ(nlohmann::json::parse(s.out)["field"], extra[1]);
  }
}

// A mesh with boundary: the smooth walk stops where S_h ends.
TEST(CliReconstruction, SmoothWalkStopsAtTheBoundary) {
  const std::string plane = generate("saddle:c=0.5,size=1", 24, false, "saddle");
  const auto r = run_cli({"simulate", plane, "--position", "0,0,0", "--velocity", "1,0.2,0", "--mass", "1",
                          "--spin-momentum", "0.1", "--time", "10", "--geometry", "smooth", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["stop_reason"], "boundary");
  EXPECT_EQ(j["boundary_events"], 1);
  const auto& p = j["final"]["position"];
  // The patch is [-1, 1]^2: the path ends on its edge x = 1 (within the reconstruction's
  // and the bisection's accuracy).
  EXPECT_NEAR(std::max(std::abs(p[0].get<double>()), std::abs(p[1].get<double>())), 1.0, 1e-6) << r.out;
  EXPECT_LT(j["final"]["t"].get<double>(), 10.0);
}

TEST(CliReconstruction, TopSmoothGeometry) {
  const auto r = run_cli({"top", "--I1", "1", "--I3", "0.5", "--mass", "1", "--length", "1", "--gravity", "9.81",
                          "--omega3", "60", "--theta0", "0.8", "--phidot0", "0.2", "--thetadot0", "0.5", "--time",
                          "1.5", "--resolution", "4", "--geometry", "smooth", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mesh"]["geometry"], "smooth");
  EXPECT_NEAR(j["mesh"]["theta_max"].get<double>(), j["quadrature"]["theta_max"].get<double>(), 1e-4);
}

// compare and converge on the shared scans: they run, write their tables and plots.
TEST(CliReconstruction, CompareAndConvergeOnSharedMeshes) {
  GG_REQUIRE_SHARED_MESHES();
  const fs::path dir = test::scratch_dir("cli_reconstruction_shared");
  for (const std::string name : {"spot.obj", "bunny.ply"}) {
    const std::string mesh = (test::shared_meshes_dir() / name).string();
    const std::string png = (dir / (name + ".compare.png")).string();
    const auto r = run_cli({"compare", mesh, "--field", "face,jet", "--time", "0.05", "--speed", "0.2",
                            "--spin-momentum", "0.5", "--plot", png, "--json"});
    ASSERT_EQ(r.exit_code, 0) << name << ": " << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["mesh_file"], mesh);
    ASSERT_EQ(j["fields"].size(), 2u);
    for (const auto& f : j["fields"]) EXPECT_TRUE(std::isfinite(f["trajectory"]["distance_at_end"].get<double>()));
    EXPECT_TRUE(fs::exists(png)) << png;
  }
  const std::string spot = (test::shared_meshes_dir() / "spot.obj").string();
  const std::string png = (dir / "spot.converge.png").string();
  const auto c = run_cli({"converge", spot, "--levels", "2", "--field", "face", "--time", "0.05", "--speed", "0.2",
                          "--spin-momentum", "0.5", "--plot", png, "--json"});
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const auto j = nlohmann::json::parse(c.out);
  ASSERT_EQ(j["levels"].size(), 2u);
  EXPECT_EQ(j["levels"][0]["faces"], 4 * 5856);
  EXPECT_EQ(j["levels"][1]["faces"], 16 * 5856);
  EXPECT_TRUE(fs::exists(png));
}

}  // namespace
}  // namespace gg
