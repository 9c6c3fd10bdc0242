// gyrogauss simulate (CLI.md): the JSON fields and CSV header others rely on, numbers
// that agree with closed forms (a flat mesh's straight line, the sphere's conserved
// speed), and each bad parameter with its exit code and a message naming it.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace gg {
namespace {

using test::run_cli;

std::string generate(const std::string& spec, int resolution, const std::string& name) {
  const auto dir = test::scratch_dir("cli_simulate_" + name);
  const std::string path = (dir / (name + ".obj")).string();
  const auto r = run_cli({"generate", spec, "--resolution", std::to_string(resolution), "-o", path});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return path;
}

TEST(CliSimulate, JsonFieldsCsvHeaderAndNumbers) {
  const std::string sphere = generate("sphere:R=1", 3, "sphere");
  const std::string csv = (test::scratch_dir("cli_simulate_csv") / "traj.csv").string();
  for (const std::string field : {"face", "vertex", "linear", "galerkin"}) {
    for (bool gravity : {false, true}) {
      std::vector<std::string> args = {"simulate", sphere, "--position", "0.2,0.3,0.93", "--velocity", "1,0,0",
                                       "--mass", "2", "--spin-momentum", "1.5", "--field", field,
                                       "--time", "3", "--sample-dt", "0.25", "-o", csv, "--json"};
      if (gravity) args.insert(args.end(), {"--gravity", "0,0,-1"});
      const auto r = run_cli(args);
      ASSERT_EQ(r.exit_code, 0) << field << ": " << r.err;
      const auto j = nlohmann::json::parse(r.out);
      for (const char* k : {"final", "crossings", "vertex_events", "boundary_events", "stop_reason",
                            "energy_initial", "energy_final", "max_relative_energy_error"})
        EXPECT_TRUE(j.contains(k)) << k;
      for (const char* k : {"t", "position", "velocity", "face", "psi"}) EXPECT_TRUE(j["final"].contains(k)) << k;
      EXPECT_EQ(j["stop_reason"], "time_limit");
      EXPECT_DOUBLE_EQ(j["final"]["t"].get<double>(), 3.0);
      EXPECT_GT(j["crossings"].get<long>(), 5);
      // Energy: closed forms are exact to rounding (1e-12); the numerical models to the
      // integrator's tolerance 1e-12 per face, a few hundred faces (1e-8).
      const double tol = (field == "face" || field == "vertex") ? 1e-12 : 1e-8;
      EXPECT_LT(j["max_relative_energy_error"].get<double>(), tol) << field;
      const double e0 = j["energy_initial"], e1 = j["energy_final"];
      EXPECT_NEAR(e0, e1, tol * std::abs(e0) + tol);
      std::ifstream in(csv);
      std::string header;
      std::getline(in, header);
      EXPECT_EQ(header, "t,x,y,z,face,vx,vy,vz,psi,energy");
      std::string line;
      int rows = 0;
      while (std::getline(in, line)) ++rows;
      // Start, end, 11 interval samples (0.25 .. 2.75) and one row per crossing.
      EXPECT_EQ(rows, 2 + 11 + j["crossings"].get<int>() + j["boundary_events"].get<int>());
    }
  }
}

// Without -o the walk makes no rows (SimulateObserver::wants_rows: their 3D states cost
// cache misses on big meshes); the report is the same to the byte as with them, for every
// field model, with and without gravity, samples and a boundary.
TEST(CliSimulate, TheJsonIsTheSameWithAndWithoutThePathFile) {
  const std::string sphere = generate("sphere:R=1", 3, "sphere_rows");
  const std::string saddle = generate("saddle:c=1,size=1", 12, "saddle_rows");
  const std::string csv = (test::scratch_dir("cli_simulate_rows") / "traj.csv").string();
  int cases = 0;
  for (const std::string field : {"face", "vertex", "linear", "galerkin"})
    for (bool gravity : {false, true})
      for (bool open : {false, true}) {
        std::vector<std::string> args = {"simulate", open ? saddle : sphere, "--position",
                                         open ? "0.1,0.2,0" : "0.2,0.3,0.93", "--velocity", "1,0.3,0",
                                         "--mass", "1.5", "--spin-momentum", "0.7", "--field", field, "--time", "4",
                                         "--json"};
        if (gravity) args.insert(args.end(), {"--gravity", "0,0.2,-1"});
        if (open) args.insert(args.end(), {"--boundary", "reflect", "--sample-dt", "0.1"});
        const auto without = run_cli(args);
        args.insert(args.end(), {"-o", csv});
        const auto with = run_cli(args);
        ASSERT_EQ(without.exit_code, 0) << without.err;
        ASSERT_EQ(with.exit_code, 0) << with.err;
        EXPECT_EQ(without.out, with.out) << field << (gravity ? " gravity" : "") << (open ? " saddle" : " sphere");
        EXPECT_GT(nlohmann::json::parse(with.out)["crossings"].get<long>(), 3);
        ++cases;
      }
  EXPECT_EQ(cases, 16);
}

TEST(CliSimulate, FlatMeshStraightLineStopsAtTheBoundary) {
  const std::string plane = generate("plane:size=1", 10, "plane");
  const auto r = run_cli({"simulate", plane, "--position", "0.1,-0.2,0.5", "--velocity", "1,1,3", "--mass", "1",
                          "--spin-momentum", "2", "--crossings", "100000", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["stop_reason"], "boundary");
  EXPECT_EQ(j["boundary_events"], 1);
  // Projected velocity (1,1,0) rescaled to |(1,1,3)| = sqrt(11): it hits y = 1 ... x = 1
  // first (x from 0.1 needs 0.9, y from -0.2 needs 1.2): t = 0.9 / (sqrt(11/2)).
  const double vx = std::sqrt(11.0 / 2.0);
  EXPECT_NEAR(j["final"]["t"].get<double>(), 0.9 / vx, 1e-12);
  EXPECT_NEAR(j["final"]["position"][0].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(j["final"]["position"][1].get<double>(), 0.7, 1e-12);
  EXPECT_NEAR(j["final"]["position"][2].get<double>(), 0.0, 1e-12);
}

TEST(CliSimulate, BadParametersGiveTheirExitCodeAndMessage) {
  const std::string sphere = generate("sphere:R=1", 2, "sphere_bad");
  const std::vector<std::string> base = {"simulate", sphere, "--position", "0,0,1", "--velocity", "1,0,0",
                                         "--spin-momentum", "1"};
  struct Case {
    std::vector<std::string> extra;
    int code;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"--mass", "0", "--time", "1"}, 1, "--mass"},
      {{"--mass", "-2", "--time", "1"}, 1, "--mass"},
      {{"--mass", "1", "--time", "-1"}, 1, "--time"},
      {{"--mass", "1"}, 2, "--time"},                                // neither
      {{"--mass", "1", "--time", "1", "--crossings", "3"}, 2, "--time"},  // both
      {{"--mass", "1", "--time", "1", "--sample-dt", "0"}, 1, "--sample-dt"},
      {{"--mass", "1", "--time", "1", "--sample-dt", "-1"}, 1, "--sample-dt"},
      {{"--mass", "1", "--time", "1", "--axial-inertia", "0"}, 1, "--axial-inertia"},
      {{"--mass", "1", "--time", "1", "--gravity", "0,nan,1"}, 2, "--gravity"},
      {{"--mass", "1", "--time", "1", "--field", "magic"}, 2, "magic"},
      {{"--mass", "1", "--time", "1", "--boundary", "bounce"}, 2, "bounce"},
      {{"--mass", "1", "--crossings", "-4"}, 1, "--crossings"},
      // Derived scales that overflow, and runs nobody means (they would never end).
      {{"--mass", "1e-320", "--time", "1"}, 1, "overflow"},  // L/m = 1e320
      {{"--mass", "1", "--time", "1", "--gravity", "0,0,1e300"}, 1, "overflow"},
      {{"--mass", "1", "--time", "1", "--sample-dt", "1e-300"}, 1, "samples"},
      {{"--mass", "1", "--time", "1e300"}, 1, "face crossings"},
      {{"--mass", "1", "--time", "1", "--gravity", "0,0,1e30"}, 1, "face crossings"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = base;
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, c.code) << c.message << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  // Velocity problems and the start far from the mesh (10 bounding-box diagonals).
  auto run = [&](const std::string& pos, const std::string& vel) {
    return run_cli({"simulate", sphere, "--position", pos, "--velocity", vel, "--mass", "1", "--spin-momentum", "1",
                    "--time", "1", "--json"});
  };
  auto zero = run("0,0,1", "0,0,0");
  EXPECT_EQ(zero.exit_code, 1);
  EXPECT_NE(zero.err.find("zero"), std::string::npos) << zero.err;
  auto nan = run("0,0,1", "nan,0,0");
  EXPECT_EQ(nan.exit_code, 2);
  EXPECT_NE(nan.err.find("--velocity"), std::string::npos) << nan.err;
  auto far = run("0,0,100", "1,0,0");
  EXPECT_EQ(far.exit_code, 1);
  EXPECT_NE(far.err.find("diagonals"), std::string::npos) << far.err;
  const std::string plane = generate("plane:size=1", 3, "plane_bad");
  auto normal = run_cli({"simulate", plane, "--position", "0.1,0.2,0", "--velocity", "0,0,1", "--mass", "1",
                         "--spin-momentum", "1", "--time", "1"});
  EXPECT_EQ(normal.exit_code, 1);
  EXPECT_NE(normal.err.find("normal"), std::string::npos) << normal.err;
  auto missing = run_cli({"simulate", "/nonexistent/mesh.obj", "--position", "0,0,1", "--velocity", "1,0,0",
                          "--mass", "1", "--spin-momentum", "1", "--time", "1"});
  EXPECT_EQ(missing.exit_code, 1);
}

}  // namespace
}  // namespace gg
