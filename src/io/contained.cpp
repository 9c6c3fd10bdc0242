// run_contained (io/contained.h): fork, import in the child, hand the result back
// through a pipe, check it on the parent side.
//
// The wire format, all integers uint64 in native byte order (parent and child are the
// same binary), every string as length + bytes, padded with zeros to a multiple of 8:
//   "GGIMP001"  status (0 result, 1 InputError, 2 bad_alloc, 3 other exception)
//   status != 0: message
//   status == 0: format, meshes_merged, polygons_triangulated, warning count, warnings,
//                position count P, triangle count T, P * 24 bytes of positions, T * 12
//                bytes of triangles (padded)
//   "GGEND001"  and the total length so far, as the last 16 bytes.
// A pipe rather than a memfd: the parent reads the arrays straight into its vectors
// while the child writes them, so the soup's bytes are touched once on each side. A
// memfd (tried first) costs a fresh tmpfs page per 4 KB plus the mapping's faults, and on
// this project's VMs first-touching memory is the expensive part (io/huge_pages.h): 220
// ms to hand back a 1.3M-face soup, against about 60 ms for a plain copy of it. The
// parent reads to the end, closing its end first if it has to stop early (the child then
// dies of SIGPIPE instead of blocking), and only then waits for the child; the exit
// status decides before anything read does.
#include "io/contained.h"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <new>
#include <string>
#include <string_view>
#include <type_traits>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io/huge_pages.h"

namespace gg {
namespace {

constexpr char kMagic[8] = {'G', 'G', 'I', 'M', 'P', '0', '0', '1'};
constexpr char kEndMagic[8] = {'G', 'G', 'E', 'N', 'D', '0', '0', '1'};
enum Status : std::uint64_t { kResult = 0, kInputError = 1, kBadAlloc = 2, kOtherError = 3 };
// The child's exit code when it could not write its result (tmpfs full, ...).
constexpr int kWriteFailedExit = 125;

static_assert(sizeof(Vec3) == 24 && std::is_trivially_copyable_v<Vec3>);
static_assert(sizeof(Triangle) == 12 && std::is_trivially_copyable_v<Triangle>);

// ---- child side ----

// write(2) until done; EINTR and short writes retried. False on any other error.
bool write_all(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, std::min<std::size_t>(size, std::size_t(1) << 30));
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    size -= std::size_t(n);
  }
  return true;
}

class Writer {
 public:
  explicit Writer(int fd) : fd_(fd) {}
  void u64(std::uint64_t v) { small_.append(reinterpret_cast<const char*>(&v), 8); }
  void raw8(const char (&m)[8]) { small_.append(m, 8); }
  void str(std::string_view s) {
    u64(s.size());
    small_.append(s);
    pad();
  }
  // A large block, written directly from its memory.
  void block(const void* data, std::size_t size) {
    flush();
    ok_ = ok_ && write_all(fd_, data, size);
    total_ += size;
    pad();
  }
  bool finish() {
    raw8(kEndMagic);
    u64(total_ + small_.size() + 8);
    flush();
    return ok_;
  }

 private:
  void pad() {
    const std::size_t at = total_ + small_.size();
    if (at % 8 != 0) small_.append(8 - at % 8, '\0');
  }
  void flush() {
    ok_ = ok_ && write_all(fd_, small_.data(), small_.size());
    total_ += small_.size();
    small_.clear();
  }
  int fd_;
  std::string small_;
  std::uint64_t total_ = 0;
  bool ok_ = true;
};

[[noreturn]] void child_main(int fd, const std::function<ImportResult()>& import) {
  // Crashes are to be seen by the parent as what they are: the default action for the
  // fatal signals (a sanitizer or a caller may have installed handlers).
  // SIGPIPE too: if the parent stops reading, the child is to end, not to block or go on.
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTRAP, SIGSYS, SIGPIPE}) std::signal(sig, SIG_DFL);
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (null_fd >= 0) ::dup2(null_fd, STDIN_FILENO);
  ::dup2(STDERR_FILENO, STDOUT_FILENO);

  Writer w(fd);
  w.raw8(kMagic);
  try {
    const ImportResult r = import();
    w.u64(kResult);
    w.str(r.format);
    w.u64(r.meshes_merged);
    w.u64(r.polygons_triangulated);
    w.u64(r.warnings.size());
    for (const std::string& s : r.warnings) w.str(s);
    w.u64(r.soup.positions.size());
    w.u64(r.soup.triangles.size());
    w.block(r.soup.positions.data(), r.soup.positions.size() * sizeof(Vec3));
    w.block(r.soup.triangles.data(), r.soup.triangles.size() * sizeof(Triangle));
  } catch (const InputError& e) {
    w.u64(kInputError);
    w.str(e.what());
  } catch (const std::bad_alloc&) {
    w.u64(kBadAlloc);
    w.str("out of memory while reading");
  } catch (const std::exception& e) {
    w.u64(kOtherError);
    w.str(e.what());
  } catch (...) {
    w.u64(kOtherError);
    w.str("unknown exception");
  }
  ::_exit(w.finish() ? 0 : kWriteFailedExit);
}

// ---- parent side ----

// read(2) until `size` bytes or the end of the pipe; EINTR retried. False at the end
// (or on an error) before `size` bytes.
bool read_all(int fd, void* data, std::size_t size) {
  char* p = static_cast<char*>(data);
  while (size > 0) {
    const ssize_t n = ::read(fd, p, std::min<std::size_t>(size, std::size_t(1) << 30));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    size -= std::size_t(n);
  }
  return true;
}

struct Malformed {
  std::string what;
};

class Reader {
 public:
  explicit Reader(int fd) : fd_(fd) {}
  std::uint64_t u64() {
    std::uint64_t v;
    bytes(&v, 8);
    return v;
  }
  void magic(const char (&m)[8]) {
    char got[8];
    bytes(got, 8);
    if (std::memcmp(got, m, 8) != 0) throw Malformed{"bad magic"};
  }
  std::string str() {
    const std::uint64_t n = u64();
    if (n > (std::uint64_t(1) << 32)) throw Malformed{"string too long"};
    std::string s(std::size_t(n), '\0');
    bytes(s.data(), s.size());
    pad();
    return s;
  }
  template <class T>
  void array(std::vector<T>& v, std::uint64_t count) {
    if (count > (std::uint64_t(1) << 40) / sizeof(T)) throw Malformed{"array too long"};
    reserve_huge(v, std::size_t(count));
    v.resize(std::size_t(count));
    bytes(v.data(), v.size() * sizeof(T));
    pad();
  }
  std::uint64_t total() const { return total_; }

 private:
  void bytes(void* p, std::size_t n) {
    if (!read_all(fd_, p, n)) throw Malformed{"truncated"};
    total_ += n;
  }
  void pad() {
    char zeros[8];
    if (total_ % 8 != 0) bytes(zeros, 8 - total_ % 8);
  }
  int fd_;
  std::uint64_t total_ = 0;
};

// What the parent read: a result, an error from the child, or nothing usable.
struct Received {
  ImportResult result;
  std::uint64_t status = kResult;
  std::string message;
  std::string malformed;  // non-empty: the stream was not a complete result
};

Received receive(int fd) {
  Received got;
  Reader r(fd);
  try {
    r.magic(kMagic);
    got.status = r.u64();
    if (got.status != kResult) {
      got.message = r.str();
      if (got.status > kOtherError) throw Malformed{"bad status"};
    } else {
      ImportResult& out = got.result;
      out.format = r.str();
      out.meshes_merged = std::size_t(r.u64());
      out.polygons_triangulated = std::size_t(r.u64());
      const std::uint64_t warnings = r.u64();
      if (warnings > (std::uint64_t(1) << 24)) throw Malformed{"bad warning count"};
      for (std::uint64_t i = 0; i < warnings; ++i) out.warnings.push_back(r.str());
      const std::uint64_t positions = r.u64(), triangles = r.u64();
      r.array(out.soup.positions, positions);
      r.array(out.soup.triangles, triangles);
    }
    const std::uint64_t length = r.total() + 16;
    r.magic(kEndMagic);
    if (r.u64() != length) throw Malformed{"bad length"};
    char extra;
    if (read_all(fd, &extra, 1)) throw Malformed{"trailing data"};
  } catch (const Malformed& m) {
    got.malformed = m.what;
  } catch (const std::bad_alloc&) {
    got.malformed = "out of memory";
  } catch (const std::length_error&) {
    got.malformed = "out of memory";
  }
  return got;
}

std::string signal_name(int sig) {
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 32))
  if (const char* abbrev = ::sigabbrev_np(sig)) return std::string("SIG") + abbrev;
#endif
  const char* s = ::strsignal(sig);
  return s != nullptr ? s : "unknown";
}

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

ImportResult run_contained(const std::string& name, const std::function<ImportResult()>& import) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw InputError(std::string("cannot start the importer: pipe: ") + std::strerror(errno));
  Fd read_end, write_end;
  read_end.fd = fds[0];
  write_end.fd = fds[1];
  // Fewer, larger transfers for big soups (a hint: the default 64 KB works too).
  ::fcntl(write_end.fd, F_SETPIPE_SZ, 1 << 20);
  // Nothing buffered in stdio may be copied into the child (it exits with _exit, so it
  // would not be written twice anyway; this keeps the order of output obvious).
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw InputError(std::string("cannot start the importer process: ") + std::strerror(errno));
  if (pid == 0) {
    ::close(read_end.fd);
    child_main(write_end.fd, import);
  }
  ::close(write_end.fd);
  write_end.fd = -1;

  Received got = receive(read_end.fd);
  // Stopped early: the child may still be writing; closing makes its writes fail.
  ::close(read_end.fd);
  read_end.fd = -1;

  int status = 0;
  for (;;) {
    const pid_t waited = ::waitpid(pid, &status, 0);
    if (waited == pid) break;
    if (waited < 0 && errno == EINTR) continue;
    throw InputError(std::string("lost the importer process: waitpid: ") + std::strerror(errno));
  }
  if (got.malformed == "out of memory") throw InputError("out of memory while reading the importer's result");
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    if (sig == SIGPIPE && !got.malformed.empty())  // we stopped reading, not a crash
      throw InputError("the importer sent back a malformed result (" + got.malformed + ")");
    throw ImporterCrash("the importer crashed on " + name + " (signal " + std::to_string(sig) + ": " +
                        signal_name(sig) + ")");
  }
  if (!WIFEXITED(status)) throw ImporterCrash("the importer crashed on " + name + " (unknown wait status)");
  if (WEXITSTATUS(status) == kWriteFailedExit)
    throw InputError("the importer could not pass back its result");
  if (WEXITSTATUS(status) != 0)
    throw ImporterCrash("the importer crashed on " + name + " (exit status " + std::to_string(WEXITSTATUS(status)) +
                        ")");
  if (!got.malformed.empty()) throw InputError("the importer sent back a malformed result (" + got.malformed + ")");
  if (got.status == kInputError || got.status == kBadAlloc) throw InputError(got.message);
  if (got.status == kOtherError) throw InputError("the importer failed: " + got.message);
  return std::move(got.result);
}

}  // namespace gg
