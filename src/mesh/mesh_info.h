// Topology and size facts of a halfedge mesh: components, boundary loops, Euler
// characteristic and genus (per component and in total), area, edge lengths, bounds.
#pragma once

#include <cstddef>
#include <vector>

#include "mesh/halfedge_mesh.h"

namespace gg {

struct ComponentInfo {
  Index vertices = 0, edges = 0, faces = 0;
  Index boundary_loops = 0;
  long euler_characteristic = 0;  // V - E + F of the component
  // Orientable genus from chi = 2 - 2g - b; for a component with boundary this counts
  // handles, b being the number of boundary loops.
  long genus = 0;
  bool closed = false;
  double area = 0;
};

struct MeshInfo {
  Index vertices = 0, faces = 0, edges = 0;
  Index isolated_vertices = 0;  // referenced by no face (kept by build, not in components)
  Index boundary_edges = 0, boundary_loops = 0;
  long euler_characteristic = 0;  // over referenced vertices
  long genus = 0;                 // sum over components
  bool closed = false;
  double area = 0;
  double min_edge_length = 0, mean_edge_length = 0, max_edge_length = 0;
  Vec3 bbox_min, bbox_max;
  std::vector<ComponentInfo> components;
};

// Connected components of faces (through shared edges; a manifold mesh has no other
// connection). component[f] in [0, count), numbered by smallest face index.
struct FaceComponents {
  std::vector<Index> component;
  Index count = 0;
};
FaceComponents face_components(const HalfedgeMesh& mesh);

// Each boundary loop as its boundary halfedges in order.
std::vector<std::vector<Index>> boundary_loops(const HalfedgeMesh& mesh);

MeshInfo mesh_info(const HalfedgeMesh& mesh);

// The size facts alone, without the components, areas and boundary loops: for a caller
// that needs only the scale of a mesh (simulate's start and crossing guards).
struct MeshExtent {
  double min_edge_length = 0, mean_edge_length = 0, max_edge_length = 0;
  Vec3 bbox_min, bbox_max;
};
// The edges in halfedge order: min and max as mesh_info's, the mean rounded another way
// (the sum's order), and the mesh's edge index is not built (18 bytes per face).
MeshExtent mesh_extent(const HalfedgeMesh& mesh);

}  // namespace gg
