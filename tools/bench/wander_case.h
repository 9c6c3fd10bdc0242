// The wander that bench_walk and bench_walk_oracle time (docs/performance.md, issue 16): one
// definition, so that the oracle's figures are read against the walk bench_walk reports.
// A disk from (0.6, 0.7, 1.1) heading (0.3, 0.9, -0.2) over the ellipsoid a=1, b=1.5, c=2,
// 2e6 crossings per walk; level 3 (1,280 faces) is the cached mesh, level 8 (1.31M) the big one.
#pragma once

#include <cstdint>
#include <vector>

#include "core/vec.h"
#include "dynamics/walk.h"
#include "mesh/halfedge_mesh.h"
#include "surfaces/surface.h"

namespace gg::bench {

inline constexpr std::uint64_t kWanderCrossings = 2000000;
inline const Vec3 kWanderStart{0.6, 0.7, 1.1};
inline const Vec3 kWanderVelocity{0.3, 0.9, -0.2};

inline HalfedgeMesh wander_mesh(int level) {
  GenerateOptions o;
  o.resolution = level;
  return HalfedgeMesh::build(generate_mesh(*parse_surface("ellipsoid:a=1,b=1.5,c=2"), o));
}

// The slot of every face a walk enters (its crossing and vertex samples), in order: the
// oracle's recorded future, and the wander's locality figures in bench_walk.
class SlotRecorder : public WalkSampleSink {
 public:
  explicit SlotRecorder(std::vector<Index>& slots) : slots_(slots) {}
  void on_sample(const WalkSample& s) override {
    if (s.kind == SampleKind::crossing || s.kind == SampleKind::vertex) slots_.push_back(s.slot);
  }

 private:
  std::vector<Index>& slots_;
};

}  // namespace gg::bench
