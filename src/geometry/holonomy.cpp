#include "geometry/holonomy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "core/error.h"

namespace gg {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Sum of the corner angles at vertex v (docs/model.md section 3, atan2 form). Kept local so
// that this module does not depend on geometry/curvature.h.
double vertex_angle_sum(const HalfedgeMesh& mesh, Index v) {
  double sum = 0.0;
  const Vec3& p = mesh.position(v);
  mesh.for_each_outgoing(v, [&](Index h) {
    const Vec3 a = mesh.position(mesh.head(h)) - p;
    const Vec3 b = mesh.position(mesh.tail(mesh.prev(h))) - p;
    sum += angle_between(a, b);
  });
  return sum;
}

Complex halfedge_midpoint(const FaceFrames& frames, Index h) {
  const Index f = h / 3;
  const int i = int(h % 3);
  return 0.5 * (frames.corner(f, i) + frames.corner(f, (i + 1) % 3));
}

// Total turning of the curve through the midpoints of the crossed edges, straight
// inside each face (docs/model.md section 5; used to unwrap). Requires entry != exit edge in
// every face, true for a loop of distinct faces.
double midpoint_curve_turning(const FaceFrames& frames, const FaceTransport& transport,
                              const std::vector<Index>& crossings, const HalfedgeMesh& mesh) {
  const std::size_t n = crossings.size();
  auto segment = [&](std::size_t k) {  // in face k's frame, entry midpoint -> exit midpoint
    const Index entry = mesh.twin(crossings[(k + n - 1) % n]);
    return halfedge_midpoint(frames, crossings[k]) - halfedge_midpoint(frames, entry);
  };
  double turning = 0.0;
  Complex s = segment(0);
  for (std::size_t k = 0; k < n; ++k) {
    const Complex s_next = segment((k + 1) % n);
    const Complex s_here = transport.map_vector(crossings[k], s);  // into face k+1's frame
    turning += std::atan2((s_next * std::conj(s_here)).imag(), (s_next * std::conj(s_here)).real());
    s = s_next;
  }
  return turning;
}

void fill_enclosed_region(const HalfedgeMesh& mesh, const FaceFrames& frames, const FaceTransport& transport,
                          LoopHolonomy& r) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.encloses_disk = false;
  r.enclosed_angle_defect = r.total_turning = r.unwrapped = nan;
  {
    std::vector<Index> sorted = r.faces;
    std::sort(sorted.begin(), sorted.end());
    const auto dup = std::adjacent_find(sorted.begin(), sorted.end());
    if (dup != sorted.end()) {
      r.region_note = "face " + std::to_string(*dup) + " occurs twice: the loop is not simple";
      return;
    }
  }
  r.total_turning = midpoint_curve_turning(frames, transport, r.crossings, mesh);

  const Index nv = mesh.num_vertices();
  std::vector<char> crossed(mesh.num_edges(), 0);
  for (Index h : r.crossings) crossed[mesh.edge(h)] = 1;
  // 0 unvisited, 1 left (enclosed), 2 right seed.
  std::vector<char> side(nv, 0);
  for (Index h : r.crossings) side[mesh.tail(h)] = 2;
  for (Index h : r.crossings)
    if (side[mesh.head(h)] == 2) {
      r.region_note = "vertex " + std::to_string(mesh.head(h)) + " lies on both sides of the loop";
      return;
    }
  std::vector<Index> stack{mesh.head(r.crossings[0])};
  side[stack[0]] = 1;
  std::vector<Index> left;
  bool reaches_right = false, reaches_boundary = false;
  while (!stack.empty()) {
    const Index v = stack.back();
    stack.pop_back();
    left.push_back(v);
    if (mesh.is_boundary_vertex(v)) reaches_boundary = true;
    auto visit = [&](Index e, Index w) {
      if (crossed[e]) return;
      if (side[w] == 2) reaches_right = true;
      if (side[w] != 0) return;
      side[w] = 1;
      stack.push_back(w);
    };
    // Every edge at v: the outgoing edge of each fan face and its incoming edge.
    mesh.for_each_outgoing(v, [&](Index h) {
      visit(mesh.edge(h), mesh.head(h));
      const Index hp = mesh.prev(h);
      visit(mesh.edge(hp), mesh.tail(hp));
    });
  }
  if (reaches_right) {
    r.region_note = "the loop does not separate the surface (its left side reaches its right side)";
    return;
  }
  for (Index h : r.crossings)
    if (side[mesh.head(h)] != 1) {
      r.region_note = "the left side of the loop is not connected";
      return;
    }
  if (reaches_boundary) {
    r.region_note = "the left side of the loop reaches the mesh boundary";
    return;
  }
  // Euler characteristic of the subcomplex spanned by the left vertices, onto which
  // the left region retracts.
  long long e_left = 0, f_left = 0;
  mesh.for_each_edge_halfedge([&](Index h) {  // a count: any order
    if (side[mesh.tail(h)] == 1 && side[mesh.head(h)] == 1) ++e_left;
  });
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const Triangle& t = mesh.triangle(f);
    if (side[t[0]] == 1 && side[t[1]] == 1 && side[t[2]] == 1) ++f_left;
  }
  const long long chi = (long long)left.size() - e_left + f_left;
  if (chi != 1) {
    r.region_note = "the left side of the loop is not a disk (Euler characteristic " + std::to_string(chi) + ")";
    return;
  }
  std::sort(left.begin(), left.end());
  double defect = 0.0;
  for (Index v : left) defect += kTwoPi - vertex_angle_sum(mesh, v);
  r.encloses_disk = true;
  r.enclosed_vertices = std::move(left);
  r.enclosed_angle_defect = defect;
  r.unwrapped = r.holonomy + kTwoPi * std::round((kTwoPi - r.total_turning - r.holonomy) / kTwoPi);
}

}  // namespace

namespace {
LoopHolonomy compose_loop(const HalfedgeMesh& mesh, const FaceFrames& frames, const FaceTransport& transport,
                          std::span<const Index> faces, bool with_region) {
  LoopHolonomy r;
  r.faces.assign(faces.begin(), faces.end());
  // One face: never left it, nothing crossed (path_crossings still checks the index).
  r.crossings = path_crossings(mesh, faces, faces.size() > 1);
  Complex rot{1.0, 0.0};
  for (Index h : r.crossings) rot = transport.rotation(h) * rot;
  r.rotation = rot / std::abs(rot);
  r.holonomy = principal_angle(r.rotation);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.enclosed_angle_defect = r.total_turning = r.unwrapped = nan;
  if (!with_region)
    r.region_note = "not computed";
  else if (faces.size() < 3)
    r.region_note = "fewer than 3 faces enclose nothing";
  else
    fill_enclosed_region(mesh, frames, transport, r);
  return r;
}
}  // namespace

LoopHolonomy loop_holonomy(const HalfedgeMesh& mesh, const FaceFrames& frames, const FaceTransport& transport,
                           std::span<const Index> faces, bool with_region) {
  if (faces.size() < 3)
    throw InputError("a loop needs at least 3 faces, got " + std::to_string(faces.size()));
  return compose_loop(mesh, frames, transport, faces, with_region);
}

std::vector<Index> vertex_ring_faces(const HalfedgeMesh& mesh, Index v) {
  if (v >= mesh.num_vertices())
    throw InputError("vertex " + std::to_string(v) + " is out of range (the mesh has " +
                     std::to_string(mesh.num_vertices()) + " vertices)");
  if (mesh.is_isolated_vertex(v)) throw InputError("vertex " + std::to_string(v) + " belongs to no face");
  if (mesh.is_boundary_vertex(v))
    throw InputError("vertex " + std::to_string(v) +
                     " is on the boundary: its faces do not close into a loop (no angle defect there)");
  std::vector<Index> ring;
  mesh.for_each_outgoing(v, [&](Index h) { ring.push_back(mesh.face(h)); });
  return ring;
}

LoopHolonomy vertex_ring_holonomy(const HalfedgeMesh& mesh, const FaceFrames& frames,
                                  const FaceTransport& transport, Index v, bool with_region) {
  const std::vector<Index> ring = vertex_ring_faces(mesh, v);
  return loop_holonomy(mesh, frames, transport, ring, with_region);
}

LoopHolonomy trajectory_holonomy(const HalfedgeMesh& mesh, const FaceFrames& frames,
                                 const FaceTransport& transport, std::span<const Index> visited,
                                 bool with_region) {
  std::vector<Index> ring;
  ring.reserve(visited.size());
  for (Index f : visited)
    if (ring.empty() || ring.back() != f) ring.push_back(f);
  if (ring.empty()) throw InputError("the trajectory visits no face");
  if (ring.back() != ring.front())
    throw InputError("the trajectory does not return to its first face " + std::to_string(ring.front()));
  if (ring.size() > 1) ring.pop_back();  // else it never left its face
  return compose_loop(mesh, frames, transport, ring, with_region);
}

}  // namespace gg
