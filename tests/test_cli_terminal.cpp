// The program on a terminal (a pseudo-terminal from forkpty): simulate's set-up stage line
// ("reading PATH...", "setting up the walk on N faces...") is written and then erased
// ("\r" + erase-line) before anything else appears, so the results, a warning or an
// error message start on a clean line; off a terminal nothing of it is written (the other
// CLI tests read stderr through pipes and match it whole).
#include <gtest/gtest.h>

#include <poll.h>
#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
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

// Each stage is written at the start of the line ("\r" + text + erase-rest) and erased
// next, with nothing written in between (the terminal turns "\n" into "\r\n", so any
// other line in between would show as a "\r").
void expect_stages_erased(const std::string& text, const std::vector<std::string>& stages) {
  for (const std::string& s : stages) {
    const std::size_t at = text.find("\r" + s);
    ASSERT_NE(at, std::string::npos) << "no stage line '" << s << "' in: " << text;
    const std::size_t erased = text.find(kErase, at + 1);
    ASSERT_NE(erased, std::string::npos) << "stage '" << s << "' not erased";
    const std::string shown = text.substr(at, erased - at);
    EXPECT_EQ(shown.find_first_of("\r\n", 1), std::string::npos) << "written before the erasure: " << shown;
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
