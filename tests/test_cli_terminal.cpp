// The program on a terminal (a pseudo-terminal from forkpty): the stage lines of the
// commands that read a mesh ("reading PATH...", "setting up the walk on N faces...",
// "computing the curvature of N faces...", "writing PATH...") are written and then erased
// ("\r" + erase-line) before anything else appears, so the results, a warning or an
// error message start on a clean line; off a terminal nothing of it is written (the other
// CLI tests read stderr through pipes and match it whole).
#include <gtest/gtest.h>

#include <poll.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <string>
#include <vector>

#include "support/test_support.h"

namespace gg {
namespace {

struct TerminalRun {
  bool started = false;  // false: no pseudo-terminal could be opened here
  int exit_code = -1;
  std::string text;  // everything the program wrote to the terminal (stdout and stderr)
};

// Runs the program with args on a new pseudo-terminal and reads it to the end.
TerminalRun run_on_terminal(const std::vector<std::string>& args) {
  std::vector<std::string> argv_text{GG_CLI_PATH};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  int master = -1;
  const pid_t pid = forkpty(&master, nullptr, nullptr, nullptr);
  if (pid == 0) {
    execv(argv[0], argv.data());
    _exit(127);
  }
  TerminalRun r;
  if (pid < 0) return r;
  r.started = true;
  char buf[4096];
  for (;;) {
    const ssize_t n = read(master, buf, sizeof buf);
    if (n > 0) {
      r.text.append(buf, std::size_t(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    break;  // EIO once the program has exited and closed the terminal
  }
  close(master);
  int status = 0;
  waitpid(pid, &status, 0);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

const std::string kErase = "\r\033[K";

// Each stage is written at the start of the line ("\r" + text + erase-rest) and, with
// nothing written in between (the terminal turns "\n" into "\r\n", so any other line in
// between would show as a "\r"), either erased or written over by the next stage of the
// list (which starts with "\r" and erases what is left of the line after it).
void expect_stages_erased(const std::string& text, const std::vector<std::string>& stages) {
  for (std::size_t i = 0; i < stages.size(); ++i) {
    const std::string& s = stages[i];
    const std::size_t at = text.find("\r" + s);
    ASSERT_NE(at, std::string::npos) << "no stage line '" << s << "' in: " << text;
    const std::size_t next = text.find_first_of("\r\n", at + 1);
    ASSERT_NE(next, std::string::npos) << "stage '" << s << "' not erased";
    ASSERT_EQ(text[next], '\r') << "a new line after stage '" << s << "': " << text;
    const bool erased = text.compare(next, kErase.size(), kErase) == 0;
    const bool replaced = i + 1 < stages.size() && text.compare(next + 1, stages[i + 1].size(), stages[i + 1]) == 0;
    EXPECT_TRUE(erased || replaced) << "stage '" << s << "' followed by: " << text.substr(next, 60);
    EXPECT_EQ(text.find("\033[K", at), next - 3) << "stage '" << s << "' does not erase the rest of its line";
  }
}

TEST(CliTerminal, SimulateShowsItsSetUpStagesAndErasesThem) {
  const std::string mesh = (test::bundled_meshes_dir() / "sphere.obj").string();
  const TerminalRun r = run_on_terminal({"simulate", mesh, "--position", "1,0,0", "--velocity", "0,1,0.3",
                                         "--mass", "1", "--spin-momentum", "0.5", "--crossings", "2000"});
  if (!r.started) GTEST_SKIP() << "no pseudo-terminal here (forkpty failed)";
  ASSERT_EQ(r.exit_code, 0) << r.text;
  expect_stages_erased(r.text, {"reading " + mesh + "...", "setting up the walk on "});
  // The results come after the last erasure, on a clean line.
  const std::size_t last = r.text.rfind(kErase);
  const std::size_t result = r.text.find("stopped: ");
  ASSERT_NE(result, std::string::npos) << r.text;
  EXPECT_LT(last, result);
}

// `args` on a terminal exits 0 after showing each of `stages` and erasing it, and `result`
// comes after the last erasure, on a clean line.
void expect_stages_before(const std::vector<std::string>& args, const std::vector<std::string>& stages,
                          const std::string& result) {
  const TerminalRun r = run_on_terminal(args);
  if (!r.started) GTEST_SKIP() << "no pseudo-terminal here (forkpty failed)";
  ASSERT_EQ(r.exit_code, 0) << r.text;
  expect_stages_erased(r.text, stages);
  const std::size_t at = r.text.find(result);
  ASSERT_NE(at, std::string::npos) << r.text;
  EXPECT_LT(r.text.rfind(kErase), at) << r.text;
}

TEST(CliTerminal, CurvatureShowsItsStagesAndErasesThem) {
  const std::string mesh = (test::bundled_meshes_dir() / "sphere.obj").string();
  const std::string out = (std::filesystem::temp_directory_path() / "gg_terminal_curvature.ply").string();
  expect_stages_before({"curvature", mesh, "-o", out},
                       {"reading " + mesh + "...", "computing the curvature of ", "writing " + out + "..."},
                       "Gauss-Bonnet");
  expect_stages_before({"curvature", mesh, "--method", "jet", "--json"},
                       {"reading " + mesh + "...", "computing the curvature of ", "fitting the vertex jets of "},
                       "\"gauss_bonnet\"");
  std::filesystem::remove(out);
}

TEST(CliTerminal, InfoAndHolonomyShowTheirStagesAndEraseThem) {
  const std::string mesh = (test::bundled_meshes_dir() / "sphere.obj").string();
  expect_stages_before({"info", mesh}, {"reading " + mesh + "...", "counting the components and boundary loops of "},
                       "Euler characteristic");
  expect_stages_before({"holonomy", mesh, "--vertex", "0"},
                       {"reading " + mesh + "...", "building the frames and transport maps of "}, "holonomy");
}

// simulate MESH at --position POSITION refused (exit 1) with `error` right after an erasure.
void expect_error_on_a_cleared_line(const std::string& mesh, const std::string& position, const std::string& error) {
  const TerminalRun r = run_on_terminal({"simulate", mesh, "--position", position, "--velocity", "0,1,0", "--mass",
                                         "1", "--spin-momentum", "0", "--crossings", "10"});
  if (!r.started) GTEST_SKIP() << "no pseudo-terminal here (forkpty failed)";
  EXPECT_EQ(r.exit_code, 1) << r.text;
  const std::size_t at = r.text.find(error);
  ASSERT_NE(at, std::string::npos) << r.text;
  EXPECT_EQ(r.text.rfind(kErase, at) + kErase.size(), at) << "the error does not follow an erasure: " << r.text;
}

TEST(CliTerminal, AnErrorAfterTheSetUpStartsOnAClearedLine) {
  // A start 1e6 diagonals away: refused inside the set-up, after the mesh was read.
  expect_error_on_a_cleared_line((test::bundled_meshes_dir() / "sphere.obj").string(), "1e7,0,0", "error: --position");
}

TEST(CliTerminal, AnUnreadableMeshIsReportedOnAClearedLine) {
  expect_error_on_a_cleared_line("/nonexistent/mesh.obj", "1,0,0", "error: ");
}

}  // namespace
}  // namespace gg
