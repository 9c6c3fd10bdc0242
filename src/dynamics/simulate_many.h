// Many disks at once (issue 14): one walk() per start, the starts spread over threads
// with TBB, one result per disk in input order.
//
//   - Each start is placed exactly as `gyrogauss simulate --position --velocity` places
//     its one start (dynamics/locate.h start_state): the closest point of the mesh, the
//     velocity projected onto that face's plane with its length kept. The closest points
//     are found with a spatial index (MeshLocator, a BVH over the faces), never by
//     scanning every face; the face is the one the scan would give (locate.h says how
//     far an exact query allows that).
//   - The result does not depend on the thread count, bit for bit: every disk is
//     independent (walk() reads the const WalkSurface only) and deterministic, and each
//     result goes to its own slot. Threads only change how fast, and so does the
//     interleaving of several walks in one thread (walk_many, ManyOptions::interleave).
//   - Bad starts (a non-finite position or velocity, a zero velocity, a velocity normal to
//     its start face, psi0 not finite): by default the whole call is refused before any
//     disk walks, with InputError naming the index of the first bad start and the reason
//     ("start 17: the start velocity is zero: ..."). With
//     ManyOptions::bad_starts = BadStarts::report the call goes on: each bad start gets
//     ok = false and its message in `error`, the others walk normally. An error thrown by
//     a walk itself (not expected after a valid start) is handled the same way.
//
// Only the public API of walk.h and locate.h is used; no third-party type appears here.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/vec.h"
#include "dynamics/locate.h"
#include "dynamics/walk.h"

namespace gg {

enum class BadStarts {
  refuse,  // throw InputError naming the first bad start (the default)
  report,  // mark the disk (ok = false, error = the message) and go on
};

struct ManyOptions {
  // Worker threads; 0 = all cores (TBB's default concurrency). 1 runs in the calling thread.
  int threads = 0;
  BadStarts bad_starts = BadStarts::refuse;
  // Walks interleaved per thread (walk_many in walk.h; 1 = one after the other). Only the
  // speed depends on it: out of cache, 4 walks in turn ran the 1.31M-face sphere's random
  // starts at about 1.4x (L = 0) and 1.05x (face model) the rate of one after the other
  // (docs/performance.md, "Second pass"); 8 and more gained no more.
  int interleave = kDefaultInterleave;
};

// One disk's outcome. For ok == false only `error` (and `index`) mean anything: the
// positions and velocities are NaN, the faces kInvalidIndex, the counts 0.
struct DiskResult {
  bool ok = false;
  std::string error;            // empty when ok
  Index start_face = kInvalidIndex;
  Vec3 start_position;          // 3D, the placed start (on the mesh)
  Vec3 start_velocity;          // 3D, the projected, rescaled start velocity
  Vec3 position;                // 3D, final
  Vec3 velocity;                // 3D, final
  Index face = kInvalidIndex;   // final face, in the mesh's own numbering
  double t = 0;                 // final time
  double psi = 0;               // final spin angle (unwrapped)
  double holonomy = 0;          // accumulated transport rotation (WalkState::holonomy)
  double energy = 0;            // final energy m|v|^2/2 - m g.x
  std::uint64_t crossings = 0;
  std::uint64_t vertex_events = 0;
  std::uint64_t boundary_events = 0;
  StopReason stop_reason = StopReason::time_limit;  // meaningless when !ok
};

// Walks one disk from each (positions[i], velocities[i]) with spin angle psi0[i] (psi0
// empty: all 0), on `surface` under `limits` and `options`. positions and velocities
// must have the same length (psi0 that length or empty), else InputError. An empty
// input gives an empty result. `locator` must have been built from surface.mesh() and
// surface.frames(); the overload without it builds one (O(F log F), ~0.3 s per 1e6 faces).
std::vector<DiskResult> simulate_many(const WalkSurface& surface, const MeshLocator& locator,
                                      std::span<const Vec3> positions, std::span<const Vec3> velocities,
                                      const WalkLimits& limits, const WalkOptions& options,
                                      const ManyOptions& many = {}, std::span<const double> psi0 = {});
std::vector<DiskResult> simulate_many(const WalkSurface& surface, std::span<const Vec3> positions,
                                      std::span<const Vec3> velocities, const WalkLimits& limits,
                                      const WalkOptions& options, const ManyOptions& many = {},
                                      std::span<const double> psi0 = {});

// The start states alone (what simulate_many walks from), in input order, located in
// parallel with the same rules; a bad start under BadStarts::report gets face =
// kInvalidIndex and its message in errors[i] (errors has one entry per start, empty when
// fine). Under BadStarts::refuse the first bad start throws InputError as above.
struct LocatedStarts {
  std::vector<WalkState> states;
  std::vector<std::string> errors;
};
LocatedStarts start_states(const WalkSurface& surface, const MeshLocator& locator, std::span<const Vec3> positions,
                           std::span<const Vec3> velocities, const ManyOptions& many = {},
                           std::span<const double> psi0 = {});

// The number of threads `threads` means here (0 -> all cores), for reports.
int resolve_thread_count(int threads);

}  // namespace gg
