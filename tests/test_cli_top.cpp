// gyrogauss top (CLI.md): JSON fields, the CSV of the three tracks, the plot, and each bad
// parameter with its exit code and a message naming it.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace gg {
namespace {

using test::run_cli;

std::vector<std::string> cusp_top() {
  return {"top", "--I1", "1", "--I3", "0.6", "--mass", "1", "--length", "1", "--gravity", "9.81",
          "--omega3", "15", "--theta0", "0.7", "--time", "3", "--resolution", "4"};
}

TEST(CliTop, JsonFieldsAndCsv) {
  const auto dir = test::scratch_dir("cli_top");
  const std::string csv = (dir / "top.csv").string();
  auto args = cusp_top();
  args.insert(args.end(), {"-o", csv, "--json"});
  const auto r = run_cli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* part : {"mesh", "rigid_body", "quadrature"})
    for (const char* k : {"theta_min", "theta_max", "nutation_period", "mean_precession_rate"}) {
      ASSERT_TRUE(j[part].contains(k)) << part << "." << k;
      EXPECT_TRUE(j[part][k].is_number()) << part << "." << k;
    }
  ASSERT_TRUE(j["mesh"].contains("final_position"));
  EXPECT_EQ(j["mesh"]["final_position"].size(), 3u);
  // a level-4 icosphere already puts the mesh within 1e-2 rad / 1 % (test_top_study.cpp
  // has the finer levels); rigid body and quadrature agree to ~1e-12
  EXPECT_NEAR(j["mesh"]["theta_max"].get<double>(), j["quadrature"]["theta_max"].get<double>(), 1e-2);
  EXPECT_NEAR(j["rigid_body"]["theta_max"].get<double>(), j["quadrature"]["theta_max"].get<double>(), 1e-8);
  // theta_max alone is the same for omega3 and -omega3 on a cusped top: the precession
  // rate's sign and value tell them apart (a flipped L precesses the other way).
  const double rate = j["mesh"]["mean_precession_rate"].get<double>();
  const double rate_q = j["quadrature"]["mean_precession_rate"].get<double>();
  EXPECT_GT(rate * rate_q, 0.0);
  EXPECT_NEAR(rate, rate_q, 1e-2 * std::abs(rate_q));
  EXPECT_GT(rate_q, 0.0);  // omega3 > 0 with gravity down: the cusped top precesses counter-clockwise

  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "source,t,theta,phi");
  std::set<std::string> sources;
  while (std::getline(in, line)) sources.insert(line.substr(0, line.find(',')));
  EXPECT_EQ(sources, (std::set<std::string>{"mesh", "rigid_body", "quadrature"}));

  // the table
  const auto table = run_cli(cusp_top());
  ASSERT_EQ(table.exit_code, 0) << table.err;
  for (const char* word : {"mesh walk", "rigid body", "quadrature", "theta_min", "mean_precession_rate"})
    EXPECT_NE(table.out.find(word), std::string::npos) << word;
}

TEST(CliTop, Plot) {
  if (std::system("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") != 0)
    GTEST_SKIP() << "no /usr/bin/python3 with matplotlib";
  const std::string png = (test::scratch_dir("cli_top_plot") / "top.png").string();
  auto args = cusp_top();
  args.insert(args.end(), {"--plot", png});
  const auto r = run_cli(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
}

TEST(CliTop, BadInputs) {
  auto with = [](const std::string& option, const std::string& value) {
    auto args = cusp_top();
    for (std::size_t i = 0; i + 1 < args.size(); ++i)
      if (args[i] == option) args[i + 1] = value;
    return args;
  };
  struct Bad {
    std::vector<std::string> args;
    int code;
    std::string word;
  };
  std::vector<Bad> bad = {
      {with("--I1", "0"), 1, "I1"},
      {with("--I3", "-1"), 1, "I3"},
      {with("--mass", "nan"), 1, "mass"},
      {with("--length", "0"), 1, "length"},
      {with("--gravity", "-1"), 1, "gravity"},
      {with("--theta0", "0"), 1, "theta0"},
      {with("--time", "0"), 1, "time"},
      {with("--time", "0.3"), 1, "two nutation periods"},
      {with("--resolution", "99"), 2, ""},
      {{"top", "--I1", "1"}, 2, ""},
  };
  auto field = cusp_top();
  field.insert(field.end(), {"--field", "bogus"});
  bad.push_back({field, 2, "bogus"});
  for (const auto& b : bad) {
    const auto r = run_cli(b.args);
    EXPECT_EQ(r.exit_code, b.code) << b.word << ": " << r.err;
    EXPECT_NE(r.err.find(b.word), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty() || b.code != 1) << r.out;
  }
}

}  // namespace
}  // namespace gg
