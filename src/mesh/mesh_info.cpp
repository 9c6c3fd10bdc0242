#include "mesh/mesh_info.h"

#include <algorithm>
#include <limits>

namespace gg {

FaceComponents face_components(const HalfedgeMesh& mesh) {
  const Index nf = mesh.num_faces();
  FaceComponents c;
  c.component.assign(nf, kInvalidIndex);
  std::vector<Index> stack;
  for (Index seed = 0; seed < nf; ++seed) {
    if (c.component[seed] != kInvalidIndex) continue;
    const Index id = c.count++;
    c.component[seed] = id;
    stack.push_back(seed);
    while (!stack.empty()) {
      const Index f = stack.back();
      stack.pop_back();
      for (int i = 0; i < 3; ++i) {
        const Index g = mesh.face(mesh.twin(HalfedgeMesh::halfedge(f, i)));
        if (g != kInvalidIndex && c.component[g] == kInvalidIndex) {
          c.component[g] = id;
          stack.push_back(g);
        }
      }
    }
  }
  return c;
}

std::vector<std::vector<Index>> boundary_loops(const HalfedgeMesh& mesh) {
  std::vector<std::vector<Index>> loops;
  const Index first = mesh.num_interior_halfedges();
  std::vector<char> seen(mesh.num_boundary_halfedges(), 0);
  for (Index b = first; b < mesh.num_halfedges(); ++b) {
    if (seen[b - first]) continue;
    auto& loop = loops.emplace_back();
    Index h = b;
    do {
      seen[h - first] = 1;
      loop.push_back(h);
      h = mesh.next(h);
    } while (h != b);
  }
  return loops;
}

namespace {

// The edge pass (lengths: sum, min, max, in edge order) and the vertex pass (the bounding
// box of the used vertices, in vertex order) of mesh_info and mesh_extent, one loop each;
// on_edge(h) and on_vertex(v) add what the caller counts per edge and per used vertex.
// in_edge_order: the sum in the mesh's edge numbering (mesh_info: `info` has always reported
// that mean; it builds the mesh's edge index); else in halfedge order (mesh_extent: the
// same min and max, the mean rounded another way, no edge index built).
template <class OnEdge, class OnVertex>
MeshExtent extent_passes(const HalfedgeMesh& mesh, bool in_edge_order, Index& isolated, OnEdge&& on_edge,
                         OnVertex&& on_vertex) {
  MeshExtent x;
  double sum = 0, lo = std::numeric_limits<double>::infinity(), hi = 0;
  auto edge = [&](Index h) {
    on_edge(h);
    const double len = norm(mesh.position(mesh.head(h)) - mesh.position(mesh.tail(h)));
    sum += len;
    lo = std::min(lo, len);
    hi = std::max(hi, len);
  };
  if (in_edge_order) {
    for (const Index h : mesh.edge_index().edge_halfedge) edge(h);
  } else {
    mesh.for_each_edge_halfedge(edge);
  }
  bool first = true;
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    if (mesh.is_isolated_vertex(v)) {
      ++isolated;
      continue;
    }
    on_vertex(v);
    const Vec3& p = mesh.position(v);
    if (first) {
      x.bbox_min = x.bbox_max = p;
      first = false;
    }
    for (int k = 0; k < 3; ++k) {
      x.bbox_min[k] = std::min(x.bbox_min[k], p[k]);
      x.bbox_max[k] = std::max(x.bbox_max[k], p[k]);
    }
  }
  if (mesh.num_edges() > 0) {
    x.min_edge_length = lo;
    x.max_edge_length = hi;
    x.mean_edge_length = sum / mesh.num_edges();
  }
  return x;
}

}  // namespace

MeshExtent mesh_extent(const HalfedgeMesh& mesh) {
  Index isolated = 0;
  return extent_passes(mesh, false, isolated, [](Index) {}, [](Index) {});
}

MeshInfo mesh_info(const HalfedgeMesh& mesh) {
  MeshInfo info;
  info.vertices = mesh.num_vertices();
  info.faces = mesh.num_faces();
  info.edges = mesh.num_edges();
  info.boundary_edges = mesh.num_boundary_halfedges();

  const FaceComponents fc = face_components(mesh);
  info.components.resize(fc.count);
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    auto& c = info.components[fc.component[f]];
    ++c.faces;
    const Triangle& t = mesh.triangle(f);
    const Vec3 &a = mesh.position(t[0]), &b = mesh.position(t[1]), &p = mesh.position(t[2]);
    const double area = 0.5 * norm(cross(b - a, p - a));
    c.area += area;
  }
  // Per edge and per vertex: the component counts, with the lengths and the bounding box
  // (extent_passes). With one component (the common case) the counts need no lookup.
  const bool single = fc.count == 1;
  const MeshExtent x = extent_passes(
      mesh, true, info.isolated_vertices,
      [&](Index h) {
        if (!single) ++info.components[fc.component[mesh.face(h)]].edges;
      },
      [&](Index v) {
        if (!single) ++info.components[fc.component[mesh.face(mesh.vertex_halfedge(v))]].vertices;
        else ++info.components[0].vertices;
      });
  if (single) info.components[0].edges = mesh.num_edges();
  info.bbox_min = x.bbox_min;
  info.bbox_max = x.bbox_max;
  info.min_edge_length = x.min_edge_length;
  info.mean_edge_length = x.mean_edge_length;
  info.max_edge_length = x.max_edge_length;
  for (const auto& loop : boundary_loops(mesh))
    ++info.components[fc.component[mesh.face(mesh.twin(loop.front()))]].boundary_loops;

  info.boundary_loops = 0;
  for (auto& c : info.components) {
    c.euler_characteristic = long(c.vertices) - long(c.edges) + long(c.faces);
    c.genus = (2 - c.euler_characteristic - long(c.boundary_loops)) / 2;
    c.closed = c.boundary_loops == 0;
    info.euler_characteristic += c.euler_characteristic;
    info.genus += c.genus;
    info.boundary_loops += c.boundary_loops;
    info.area += c.area;
  }
  info.closed = info.boundary_edges == 0 && info.faces > 0;
  return info;
}

}  // namespace gg
