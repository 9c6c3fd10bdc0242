#include "dynamics/simulate_many.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <exception>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/error.h"

namespace gg {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// fn(i) for i in [0, n) on `threads` threads (already resolved, >= 1). fn must not throw.
// The order in which indices run is unspecified; each writes only its own slot, so the
// outcome is the same for any thread count.
template <class Fn>
void for_each_index(std::size_t n, int threads, Fn&& fn) {
  if (threads == 1 || n <= 1) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  // More threads than cores (to check the thread-count independence, or by request): TBB
  // caps its workers at the core count unless allowed more, for the time of this call. Where
  // several such calls overlap, TBB applies the smallest such limit to all of them; only the
  // speed depends on it.
  std::unique_ptr<tbb::global_control> allow;
  if (threads > tbb::info::default_concurrency())
    allow = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  tbb::task_arena arena(threads);
  arena.execute([&] {
    // Grain 1: a walk costs from microseconds to seconds, so let work stealing balance.
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) fn(i);
    });
  });
}

std::string start_message(std::size_t i, const char* what) { return "start " + std::to_string(i) + ": " + what; }

void check_inputs(const WalkSurface& surface, const MeshLocator& locator, std::span<const Vec3> positions,
                  std::span<const Vec3> velocities, std::span<const double> psi0) {
  if (positions.size() != velocities.size())
    throw InputError("simulate_many: " + std::to_string(positions.size()) + " positions but " +
                     std::to_string(velocities.size()) + " velocities (one of each per disk)");
  if (!psi0.empty() && psi0.size() != positions.size())
    throw InputError("simulate_many: " + std::to_string(psi0.size()) + " start spin angles for " +
                     std::to_string(positions.size()) + " disks (give one per disk, or none)");
  if (!locator.built_from(surface.mesh()))
    throw InputError("simulate_many: the locator was not built from the surface's mesh");
}

}  // namespace

int resolve_thread_count(int threads) {
  if (threads < 0)
    throw InputError("the thread count must be >= 0 (0 = all cores), got " + std::to_string(threads));
  return threads == 0 ? std::max(1, tbb::info::default_concurrency()) : threads;
}

LocatedStarts start_states(const WalkSurface& surface, const MeshLocator& locator, std::span<const Vec3> positions,
                           std::span<const Vec3> velocities, const ManyOptions& many, std::span<const double> psi0) {
  check_inputs(surface, locator, positions, velocities, psi0);
  const int threads = resolve_thread_count(many.threads);
  const std::size_t n = positions.size();
  LocatedStarts out;
  out.states.resize(n);
  out.errors.resize(n);
  for_each_index(n, threads, [&](std::size_t i) {
    try {
      const double a = psi0.empty() ? 0.0 : psi0[i];
      if (!std::isfinite(a)) throw InputError("the start spin angle psi0 must be finite");
      out.states[i] = start_state(surface, locator, positions[i], velocities[i], a);
    } catch (const std::exception& e) {
      out.states[i] = WalkState{};
      out.errors[i] = start_message(i, e.what());
    }
  });
  if (many.bad_starts == BadStarts::refuse)
    for (std::size_t i = 0; i < n; ++i)
      if (!out.errors[i].empty()) throw InputError(out.errors[i]);
  return out;
}

std::vector<DiskResult> simulate_many(const WalkSurface& surface, const MeshLocator& locator,
                                      std::span<const Vec3> positions, std::span<const Vec3> velocities,
                                      const WalkLimits& limits, const WalkOptions& options, const ManyOptions& many,
                                      std::span<const double> psi0) {
  // What walk() would refuse for every disk is refused once, without a start index.
  if (!(limits.max_time >= 0)) throw InputError("walk: the time limit must be non-negative");
  const int threads = resolve_thread_count(many.threads);
  const LocatedStarts starts = start_states(surface, locator, positions, velocities, many, psi0);
  const std::size_t n = positions.size();
  std::vector<DiskResult> results(n);
  // Per disk: an exception from its walk, to be rethrown (the lowest index first) under
  // BadStarts::refuse. InputError keeps its type; anything else is a runtime_error.
  std::vector<char> input_error(n, 0);
  std::vector<std::size_t> valid;  // the disks that walk
  valid.reserve(n);
  const Vec3 nan3{kNaN, kNaN, kNaN};
  for (std::size_t i = 0; i < n; ++i) {
    DiskResult& r = results[i];
    r.start_position = r.start_velocity = r.position = r.velocity = nan3;
    r.t = r.psi = r.holonomy = r.energy = kNaN;
    if (starts.errors[i].empty()) {
      valid.push_back(i);
    } else {
      r.error = starts.errors[i];
      input_error[i] = 1;
    }
  }
  // The disks go to the threads in chunks, and each chunk is walked by walk_many, which
  // interleaves up to many.interleave walks in its thread (walk.h): while one disk waits
  // for the record of its next face the others compute. A chunk is small enough that
  // every thread gets about four (few disks: one disk each, all in parallel), and at most
  // 64 disks. Neither the chunks nor the interleaving change a result (walk_many is walk()
  // bit for bit), only the speed.
  const std::size_t nv = valid.size();
  const std::size_t chunk = std::clamp<std::size_t>(nv / (4 * std::size_t(threads)), 1, 64);
  const std::size_t chunks = (nv + chunk - 1) / chunk;
  const int interleave = std::max(1, many.interleave);
  for_each_index(chunks, threads, [&](std::size_t c) {
    const std::size_t b = c * chunk, e = std::min(nv, b + chunk);
    std::vector<WalkState> s(e - b);
    std::vector<WalkResult> w(e - b);
    std::vector<std::exception_ptr> err(e - b);
    for (std::size_t k = b; k < e; ++k) s[k - b] = starts.states[valid[k]];
    walk_many(surface, s, limits, options, w, err, interleave);
    for (std::size_t k = b; k < e; ++k) {
      const std::size_t i = valid[k];
      DiskResult& r = results[i];
      try {
        if (err[k - b]) std::rethrow_exception(err[k - b]);
        const WalkResult& f = w[k - b];
        r.start_face = s[k - b].face;
        r.start_position = surface.position_3d(s[k - b]);
        r.start_velocity = surface.velocity_3d(s[k - b]);
        r.face = f.final.face;
        r.position = surface.position_3d(f.final);
        r.velocity = surface.velocity_3d(f.final);
        r.t = f.final.t;
        r.psi = f.final.psi;
        r.holonomy = f.final.holonomy;
        r.energy = surface.energy(f.final);
        r.crossings = f.crossings;
        r.vertex_events = f.vertex_events;
        r.boundary_events = f.boundary_events;
        r.stop_reason = f.stop_reason;
        r.ok = true;
      } catch (const InputError& x) {
        r.error = start_message(i, x.what());
        input_error[i] = 1;
      } catch (const std::exception& x) {
        r.error = start_message(i, x.what());
      }
    }
  });
  if (many.bad_starts == BadStarts::refuse)
    for (std::size_t i = 0; i < n; ++i)
      if (!results[i].ok) {
        if (input_error[i]) throw InputError(results[i].error);
        throw std::runtime_error(results[i].error);
      }
  return results;
}

std::vector<DiskResult> simulate_many(const WalkSurface& surface, std::span<const Vec3> positions,
                                      std::span<const Vec3> velocities, const WalkLimits& limits,
                                      const WalkOptions& options, const ManyOptions& many,
                                      std::span<const double> psi0) {
  const MeshLocator locator = MeshLocator::build(surface.mesh());
  return simulate_many(surface, locator, positions, velocities, limits, options, many, psi0);
}

}  // namespace gg
