// gyrogauss holonomy (CLI.md): --vertex and --loop with JSON, and every bad loop file or
// vertex refused with exit 1 and a message naming the problem.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace gg {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
}

// Icosahedron, outward; every vertex has five corners of pi/3: defect pi/3. The faces
// around vertex 0, counter-clockwise from outside, are 0 1 2 3 4.
std::string icosahedron_obj() {
  const double t = (1 + std::sqrt(5.0)) / 2;
  const double v[12][3] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  const int f[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                        {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                        {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  std::string s;
  char buf[128];
  for (const auto& p : v) {
    std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g\n", p[0], p[1], p[2]);
    s += buf;
  }
  for (const auto& q : f) s += "f " + std::to_string(q[0] + 1) + " " + std::to_string(q[1] + 1) + " " + std::to_string(q[2] + 1) + "\n";
  return s;
}

// Open cylinder, m segments, one row of quads: faces 2k = (k, k+1, m+k+1) and
// 2k+1 = (k, m+k+1, m+k). The waist loop is 1 0 3 2 5 4 ...
std::string cylinder_obj(int m) {
  std::string s;
  char buf[128];
  for (int r = 0; r < 2; ++r)
    for (int k = 0; k < m; ++k) {
      std::snprintf(buf, sizeof buf, "v %.17g %.17g %d\n", std::cos(2 * kPi * k / m), std::sin(2 * kPi * k / m), r);
      s += buf;
    }
  for (int k = 0; k < m; ++k) {
    const int a = k + 1, b = (k + 1) % m + 1, c = m + (k + 1) % m + 1, d = m + k + 1;
    s += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n";
    s += "f " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(d) + "\n";
  }
  return s;
}

class HolonomyCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = test::scratch_dir("holonomy-cli");
    ico = (dir / "ico.obj").string();
    write_file(ico, icosahedron_obj());
    cyl = (dir / "cyl.obj").string();
    write_file(cyl, cylinder_obj(8));
  }
  std::string loop_file(const std::string& name, const std::string& text) {
    const fs::path p = dir / name;
    write_file(p, text);
    return p.string();
  }
  // Runs, expects exit 1 and every fragment in stderr.
  void expect_input_error(const std::vector<std::string>& args, const std::vector<std::string>& fragments) {
    const auto r = test::run_cli(args);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    for (const auto& f : fragments) EXPECT_NE(r.err.find(f), std::string::npos) << "'" << f << "' not in: " << r.err;
  }
  fs::path dir;
  std::string ico, cyl;
};

TEST_F(HolonomyCli, VertexJsonGivesTheAngleDefect) {
  for (int v = 0; v < 12; ++v) {
    const auto r = test::run_cli({"holonomy", ico, "--vertex", std::to_string(v), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);  // stdout is one JSON object, nothing else
    // pi/3 exactly in exact arithmetic; 1e-13 for the file's 17-digit coordinates.
    EXPECT_NEAR(j.at("holonomy").get<double>(), kPi / 3, 1e-13);
    EXPECT_NEAR(j.at("enclosed_angle_defect").get<double>(), kPi / 3, 1e-13);
    EXPECT_EQ(j.at("faces").size(), 5u);
    EXPECT_EQ(j.at("vertex").get<int>(), v);
  }
}

TEST_F(HolonomyCli, LoopJsonAndHumanSummary) {
  // Around vertex 0 counter-clockwise: +pi/3; clockwise: -pi/3, and the enclosed side
  // is then the other 11 vertices: 11 pi/3.
  for (const auto& [text, hol, enclosed] :
       {std::tuple{"0 1 2 3 4\n", kPi / 3, kPi / 3}, std::tuple{"  4\n3\t2 1 0  ", -kPi / 3, 11 * kPi / 3},
        std::tuple{"0 1 2 3 4 0", kPi / 3, kPi / 3}}) {  // a closing repeat of the first face is accepted
    const std::string f = loop_file("ring.txt", text);
    const auto r = test::run_cli({"holonomy", ico, "--loop", f, "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_NEAR(j.at("holonomy").get<double>(), hol, 1e-13) << text;
    EXPECT_NEAR(j.at("enclosed_angle_defect").get<double>(), enclosed, 1e-13) << text;
    EXPECT_EQ(j.at("faces").size(), 5u);
  }
  const auto r = test::run_cli({"holonomy", ico, "--vertex", "3"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("holonomy"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1.0471975511966"), std::string::npos) << r.out;
}

TEST_F(HolonomyCli, LoopNotBoundingADiskHasNullEnclosedDefect) {
  // The waist of an open cylinder: no holonomy (developable), and the left side reaches
  // the boundary.
  std::string text;
  for (int k = 0; k < 8; ++k) text += std::to_string(2 * k + 1) + " " + std::to_string(2 * k) + " ";
  const auto r = test::run_cli({"holonomy", cyl, "--loop", loop_file("waist.txt", text), "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j.at("holonomy").get<double>(), 0.0, 1e-13);
  EXPECT_TRUE(j.at("enclosed_angle_defect").is_null());
  EXPECT_FALSE(j.at("encloses_disk").get<bool>());
  EXPECT_NE(j.at("region_note").get<std::string>().find("boundary"), std::string::npos);
}

TEST_F(HolonomyCli, BadLoopFilesAreInputErrors) {
  expect_input_error({"holonomy", ico, "--loop", loop_file("gap.txt", "0 1 3 4")},
                     {"gap.txt", "not adjacent", "position 2"});
  expect_input_error({"holonomy", ico, "--loop", loop_file("open.txt", "0 1 2")},
                     {"open.txt", "not adjacent", "position 3"});  // last -> first
  expect_input_error({"holonomy", ico, "--loop", loop_file("range.txt", "0 1 20 3 4")},
                     {"range.txt", "out of range", "position 3"});
  expect_input_error({"holonomy", ico, "--loop", loop_file("huge.txt", "0 1 99999999999999999999")},
                     {"huge.txt", "out of range", "position 3"});
  expect_input_error({"holonomy", ico, "--loop", loop_file("word.txt", "0 x1 2")},
                     {"word.txt", "not a face index", "position 2"});
  expect_input_error({"holonomy", ico, "--loop", loop_file("neg.txt", "0 -1 2")},
                     {"neg.txt", "not a face index", "position 2"});
  expect_input_error({"holonomy", ico, "--loop", loop_file("frac.txt", "0 1.5 2")},
                     {"frac.txt", "not a face index", "position 2"});
  expect_input_error({"holonomy", ico, "--loop", loop_file("two.txt", "0 1")}, {"two.txt", "at least 3 faces"});
  expect_input_error({"holonomy", ico, "--loop", loop_file("empty.txt", "")}, {"empty.txt", "no faces"});
  expect_input_error({"holonomy", ico, "--loop", loop_file("blank.txt", " \n\t\n")}, {"blank.txt", "no faces"});
  expect_input_error({"holonomy", ico, "--loop", loop_file("rep.txt", "0 1 1 2 3 4")}, {"rep.txt", "repeats"});
  expect_input_error({"holonomy", ico, "--loop", (dir / "missing.txt").string()}, {"missing.txt", "no such"});
  expect_input_error({"holonomy", ico, "--loop", dir.string()}, {"directory"});
}

TEST_F(HolonomyCli, BadVerticesAreInputErrors) {
  expect_input_error({"holonomy", ico, "--vertex", "12"}, {"--vertex 12", "out of range"});
  expect_input_error({"holonomy", ico, "--vertex", "-1"}, {"--vertex -1", "out of range"});
  expect_input_error({"holonomy", cyl, "--vertex", "0"}, {"vertex 0", "boundary"});
  expect_input_error({"holonomy", (dir / "nope.obj").string(), "--vertex", "0"}, {"nope.obj"});
}

TEST_F(HolonomyCli, UsageErrors) {
  for (const auto& args : std::vector<std::vector<std::string>>{
           {"holonomy", ico},
           {"holonomy", ico, "--vertex", "0", "--loop", "x.txt"},
           {"holonomy", ico, "--vertex", "zero"},
           {"holonomy", "--vertex", "0"}}) {
    const auto r = test::run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << args.size() << " " << r.err;
    EXPECT_FALSE(r.err.empty());
  }
  const auto h = test::run_cli({"holonomy", "--help"});
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("--loop"), std::string::npos);
}

}  // namespace
}  // namespace gg
