// gyrogauss compare (CLI.md, docs/model.md section 8): the JSON fields, the CSV table, the
// PNG plot, the error falling under refinement through the CLI, and each bad parameter
// with its exit code and a message naming it.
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

TEST(CliCompare, JsonFields) {
  const auto r = run_cli({"compare", "sphere", "--resolution", "3", "--field", "all", "--time", "2", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"surface", "resolution", "irregular", "vertices", "faces", "mean_edge_length", "samples",
                        "mass", "spin_momentum", "time", "start", "exact_total_flux", "smooth_steps", "fields"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["surface"], "sphere:R=1");
  EXPECT_EQ(j["faces"].get<int>(), 1280);
  // all = the four mesh models, jet and exact (an analytic surface), in that order.
  ASSERT_EQ(j["fields"].size(), 6u);
  const char* names[] = {"face", "linear", "vertex", "galerkin", "jet", "exact"};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(j["fields"][i]["field"], names[i]);
  for (const auto& f : j["fields"]) {
    for (const char* k : {"field", "force", "flux", "trajectory"}) EXPECT_TRUE(f.contains(k)) << k;
    for (const char* k : {"max", "l2"}) EXPECT_TRUE(f["force"].contains(k)) << k;
    for (const char* k : {"max", "density_max", "density_l2"}) EXPECT_TRUE(f["flux"].contains(k)) << k;
    for (const char* k : {"end_time", "stop_reason", "crossings", "vertex_events", "distance_at_end", "max_distance",
                          "holonomy_mesh", "holonomy_smooth", "holonomy_difference", "integrated_turning",
                          "integrated_turning_mesh", "integrated_turning_smooth", "spin_direction_error"})
      EXPECT_TRUE(f["trajectory"].contains(k)) << k;
    EXPECT_EQ(f["trajectory"]["stop_reason"], "time_limit");
    EXPECT_DOUBLE_EQ(f["trajectory"]["end_time"].get<double>(), 2.0);
    // holonomy_difference is the old name of integrated_turning (an alias for one release).
    EXPECT_EQ(f["trajectory"]["holonomy_difference"], f["trajectory"]["integrated_turning"]);
  }
  // Gauss-Bonnet of the exact fluxes: 4 pi to the quadrature accuracy (~1e-10 here).
  EXPECT_NEAR(j["exact_total_flux"].get<double>(), 4 * M_PI, 1e-8);
  // vertex model: no field, so the force error is L |v| K = 1 everywhere.
  EXPECT_NEAR(j["fields"][2]["force"]["max"].get<double>(), 1.0, 1e-12);
  // exact puts the very flux the comparison measures against on each face (the same
  // quadrature): its flux error is zero; jet's K is the reconstruction's, far closer to
  // K = 1 than the angle defect's mean on a level-3 icosphere.
  EXPECT_EQ(j["fields"][5]["flux"]["max"].get<double>(), 0.0);
  EXPECT_LT(j["fields"][4]["force"]["max"].get<double>(), 0.2 * j["fields"][0]["force"]["max"].get<double>());
}

TEST(CliCompare, ErrorFallsUnderRefinement) {
  double previous_force = INFINITY, previous_distance = INFINITY;
  for (int level : {2, 4, 6}) {
    const auto r = run_cli({"compare", "sphere", "--resolution", std::to_string(level), "--time", "2",
                            "--samples", "random", "--seed", "4", "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto f = nlohmann::json::parse(r.out)["fields"][0];
    const double force = f["force"]["l2"], distance = f["trajectory"]["distance_at_end"];
    // Two halvings of h each: order 1 for the force gives a factor 4 (assert 2.5),
    // order >= 1 for the distance (measured ~2) a factor 4 (assert 2.5).
    EXPECT_LT(force, previous_force / 2.5) << level;
    EXPECT_LT(distance, previous_distance / 2.5) << level;
    previous_force = force;
    previous_distance = distance;
  }
}

TEST(CliCompare, TableCsvAndPlot) {
  const auto dir = test::scratch_dir("cli_compare");
  const std::string csv = (dir / "table.csv").string(), png = (dir / "plot.png").string();
  std::filesystem::remove(png);
  const auto r = run_cli({"compare", "torus", "--resolution", "24", "--irregular", "--field", "all", "--time", "1",
                          "-o", csv, "--plot", png});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("force_max"), std::string::npos);
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("field,faces,h,force_max,force_l2,flux_max", 0), 0u) << header;
  int rows = 0;
  while (std::getline(in, line)) ++rows;
  EXPECT_EQ(rows, 6);
  // matplotlib is a Debian package of the environment (python3-matplotlib).
  ASSERT_TRUE(std::filesystem::exists(png));
  std::ifstream p(png, std::ios::binary);
  char magic[8] = {};
  p.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
}

TEST(CliCompare, BadParameters) {
  struct Case {
    std::vector<std::string> args;
    int code;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{"compare", "klein-bottle", "--resolution", "3"}, 2, "klein-bottle"},
      {{"compare", "sphere", "--resolution", "11"}, 2, "level"},
      {{"compare", "sphere"}, 2, "--resolution"},
      {{"compare", "sphere", "--resolution", "2", "--field", "magic"}, 2, "magic"},
      {{"compare", "sphere", "--resolution", "2", "--samples", "everywhere"}, 2, "--samples"},
      {{"compare", "sphere", "--resolution", "2", "--mass", "-1"}, 1, "--mass"},
      {{"compare", "sphere", "--resolution", "2", "--time", "0"}, 1, "--time"},
      {{"compare", "sphere", "--resolution", "2", "--speed", "0"}, 1, "--speed"},
      {{"compare", "sphere", "--resolution", "2", "--spin-momentum", "nan"}, 1, "--spin-momentum"},
      {{"compare", "sphere", "--resolution", "2", "--position", "1,0,0"}, 2, "--velocity"},
      {{"compare", "sphere", "--resolution", "2", "--position", "1,0,0", "--velocity", "0,1"}, 2, "--velocity"},
      {{"compare", "sphere", "--resolution", "2", "--position", "1,0,0", "--velocity", "0,1,0", "--speed", "2"},
       2,
       "--speed"},
      {{"compare", "sphere", "--resolution", "2", "--position", "1,0,0", "--velocity", "3,0,0"}, 1, "--velocity"},
      {{"compare", "sphere", "--resolution", "2", "--position", "1,0,0", "--velocity", "0,0,0"}, 1, "--velocity"},
      {{"compare", "sphere", "--resolution", "2", "--flux-levels", "9"}, 1, "--flux-levels"},
      // The saddle's origin is a vertex of the even grid: a start there is refused.
      {{"compare", "saddle", "--resolution", "64", "--position", "0,0,0.3", "--velocity", "1,0.2,0"}, 1, "vertex"},
  };
  for (const Case& c : cases) {
    const auto r = run_cli(c.args);
    std::string joined;
    for (const auto& a : c.args) joined += a + " ";
    EXPECT_EQ(r.exit_code, c.code) << joined << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << joined << "\n" << r.err;
  }
}

}  // namespace
}  // namespace gg
