// Running an importer in a child process, so that a crash in third-party code (assimp)
// on an untrusted file becomes a clear error instead of taking the program down.
//
// run_contained(name, import) forks; the child runs `import` and sends the ImportResult
// back through a pipe in a checked format (magic, version, sizes, total length); the
// parent reads it straight into its vectors, then waits for the child. The exit status
// decides first; the parent throws:
//   - ImporterCrash "the importer crashed on NAME (signal 11: SIGSEGV)" when the child
//     dies by a signal (or "(exit status 3)" when it exits without a result);
//   - InputError with the child's message, intact, when `import` threw InputError;
//   - InputError "out of memory while reading" when it threw std::bad_alloc;
//   - InputError "the importer failed: WHAT" for any other exception in the child;
//   - InputError "the importer sent back a malformed result ..." if the child exited
//     normally but the format check fails (cannot happen unless the child's memory was
//     corrupted).
// The child never returns into the caller's stack: it ends with _exit (no atexit
// handlers, no stdio flush of the parent's buffers, no LeakSanitizer pass). Its stdin
// is /dev/null and its stdout is redirected to stderr, so that nothing it prints can
// mix into the parent's (possibly JSON) standard output.
//
// Limits: no timeout (a child that hangs hangs the parent, as an in-process import
// would); no memory limit of its own (the child has the parent's limits; an allocation
// failure there comes back as bad_alloc, an OOM kill as signal 9). Results larger than
// 2 GiB are fine (all reads and writes loop; sizes are 64-bit). Call it from a
// single-threaded point of the program (fork copies only the calling thread).
#pragma once

#include <functional>
#include <string>

#include "core/error.h"
#include "io/import.h"

namespace gg {

// The child died or exited without handing back a result. An InputError whose message
// already names the file (import_mesh does not prefix it again).
class ImporterCrash : public InputError {
 public:
  using InputError::InputError;
};

ImportResult run_contained(const std::string& name, const std::function<ImportResult()>& import);

}  // namespace gg
