#include "geometry/curvature.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.h"
#include "geometry/compensated_sum.h"
#include "geometry/face_geometry.h"
#include "geometry/vertex_angle_accumulator.h"
#include "io/huge_pages.h"
#include "mesh/mesh_info.h"
#include "surfaces/surface.h"

namespace gg {

namespace {

// Multiplies the three corner rotations d_i + i c (c = |n_f|, the same sine part for the
// three corners, docs/model.md section 9) of one face into its vertices' products and adds
// A_f / 3 to their areas. No normalisation: it would cost a division per face and two
// roundings per corner, and the argument does not need it.
inline void scatter_face(const Triangle& t, const FaceGeometry& g, VertexAccumulator* acc) {
  const double c = g.twice_area;
  const double third = c / 6.0;
  for (int i = 0; i < 3; ++i) {
    VertexAccumulator& a = acc[t[i]];
    a.area += third;
    // A corner with a zero-length side has no angle; count it as 0 (factor 1).
    if (std::abs(g.dot[i]) + c > 0) [[likely]]
      a.multiply(g.dot[i], c);
  }
}

}  // namespace

VertexAreaKind parse_vertex_area_kind(const std::string& name) {
  if (name == "barycentric") return VertexAreaKind::barycentric;
  if (name == "voronoi") return VertexAreaKind::voronoi;
  throw UsageError("unknown vertex area '" + name + "' (expected barycentric or voronoi)");
}

const char* to_string(VertexAreaKind kind) {
  return kind == VertexAreaKind::voronoi ? "voronoi" : "barycentric";
}

std::vector<double> corner_angles(const HalfedgeMesh& mesh) {
  const Index nf = mesh.num_faces();
  std::vector<double> angles(3 * std::size_t(nf));
  const auto pos = mesh.positions();
  const auto tris = mesh.triangles();
  for (Index f = 0; f < nf; ++f) {
    const Triangle& t = tris[f];
    FaceGeometry g;
    face_geometry(pos[t[0]], pos[t[1]], pos[t[2]], g);
    for (int i = 0; i < 3; ++i) angles[3 * std::size_t(f) + i] = std::atan2(g.twice_area, g.dot[i]);
  }
  return angles;
}

void compute_angle_defect_and_area(const HalfedgeMesh& mesh, AngleDefectAndArea& out) {
  const Index nv = mesh.num_vertices(), nf = mesh.num_faces();
  const auto pos = mesh.positions();
  const auto tris = mesh.triangles();
  // Freed on return. It was a thread_local kept for the next call (no allocation in a
  // loop), but then it stayed for the process's life: 32 bytes per vertex, 164 MB beside a
  // 10.24M-face walk (issue 16, fifth pass). A loop's next call gets the freed block back
  // from the heap (glibc reuses it), so a steady loop stays free of page faults.
  std::vector<VertexAccumulator> acc;
  reserve_huge(acc, nv);
  acc.assign(nv, VertexAccumulator{});
  out.face_area.resize(nf);
  // The corners' positions and accumulators are scattered reads that miss the cache on
  // big meshes: prefetch those of the face kPrefetch ahead (no effect on the arithmetic;
  // 0-5% on the 1.31M-face benchmark, within the noise of a shared machine).
  constexpr Index kPrefetch = 24;
  const Index nf_ahead = nf > kPrefetch ? nf - kPrefetch : 0;
  VertexAccumulator* const a = acc.data();
  for (Index f = 0; f < nf; ++f) {
    const Triangle& t = tris[f];
    if (f < nf_ahead) [[likely]] {
      const Triangle& ahead = tris[f + kPrefetch];
      for (int i = 0; i < 3; ++i) {
        __builtin_prefetch(pos.data() + ahead[i]);
        __builtin_prefetch(a + ahead[i], 1);
      }
    }
    FaceGeometry g;
    face_geometry(pos[t[0]], pos[t[1]], pos[t[2]], g);
    out.face_area[f] = 0.5 * g.twice_area;
    scatter_face(t, g, a);
  }
  // Boundary vertices from the boundary halfedges (few, sequential), not per vertex.
  out.boundary.assign(nv, 0);
  for (Index h = mesh.num_interior_halfedges(); h < mesh.num_halfedges(); ++h) out.boundary[mesh.tail(h)] = 1;
  out.angle_sum.resize(nv);
  out.angle_defect.resize(nv);
  out.boundary_turning.resize(nv);
  out.barycentric_area.resize(nv);
  for (Index v = 0; v < nv; ++v) {
    const VertexAccumulator& z = acc[v];
    out.barycentric_area[v] = z.area;
    if (mesh.is_isolated_vertex(v)) {
      out.angle_sum[v] = out.angle_defect[v] = out.boundary_turning[v] = 0;
      continue;
    }
    const VertexAngles r = finish_vertex_angles(z, out.boundary[v] != 0);
    out.angle_sum[v] = r.angle_sum;
    out.angle_defect[v] = r.angle_defect;
    out.boundary_turning[v] = r.boundary_turning;
  }
}

std::vector<double> mixed_voronoi_areas(const HalfedgeMesh& mesh) {
  const Index nv = mesh.num_vertices(), nf = mesh.num_faces();
  const auto pos = mesh.positions();
  const auto tris = mesh.triangles();
  std::vector<double> area(nv, 0.0);
  for (Index f = 0; f < nf; ++f) {
    const Triangle& t = tris[f];
    FaceGeometry g;
    face_geometry(pos[t[0]], pos[t[1]], pos[t[2]], g);
    const double af = 0.5 * g.twice_area;
    if (!(g.twice_area > 0)) continue;  // degenerate face: no area to hand out
    int obtuse = -1;
    for (int i = 0; i < 3; ++i)
      if (g.dot[i] < 0) obtuse = i;
    if (obtuse >= 0) {
      for (int i = 0; i < 3; ++i) area[t[i]] += i == obtuse ? af / 2 : af / 4;
      continue;
    }
    // Edge k = (corner k -> corner k+1) of squared length len2[k] is opposite corner k+2.
    const double cot0 = g.dot[0] / g.twice_area, cot1 = g.dot[1] / g.twice_area,
                 cot2 = g.dot[2] / g.twice_area;
    area[t[0]] += (g.len2[0] * cot2 + g.len2[2] * cot1) / 8;
    area[t[1]] += (g.len2[0] * cot2 + g.len2[1] * cot0) / 8;
    area[t[2]] += (g.len2[1] * cot0 + g.len2[2] * cot1) / 8;
  }
  return area;
}

std::vector<double> curvature_density(const HalfedgeMesh& mesh, const std::vector<std::uint8_t>& boundary,
                                      const std::vector<double>& angle_defect,
                                      const std::vector<double>& vertex_area) {
  const Index nv = mesh.num_vertices();
  std::vector<double> k(nv, 0.0);
  bool any_boundary = false;
  for (Index v = 0; v < nv; ++v) {
    any_boundary |= boundary[v] != 0;
    if (!boundary[v] && vertex_area[v] > 0) k[v] = angle_defect[v] / vertex_area[v];
  }
  // A closed mesh is done: what follows writes boundary vertices only (and its two V
  // arrays and edge pass were a quarter of FieldModel::build on a closed 1.31M-face mesh).
  if (!any_boundary) return k;
  // Boundary vertices: sum Theta_u / sum A_u over interior neighbours u, each edge once.
  std::vector<double> num(nv, 0.0), den(nv, 0.0);
  // In edge order (each vertex's sums in that order): the mesh's edge index, built here
  // on first use.
  for (const Index h : mesh.edge_index().edge_halfedge) {
    const Index a = mesh.tail(h), b = mesh.head(h);
    if (boundary[a] && !boundary[b]) { num[a] += angle_defect[b]; den[a] += vertex_area[b]; }
    if (boundary[b] && !boundary[a]) { num[b] += angle_defect[a]; den[b] += vertex_area[a]; }
  }
  for (Index v = 0; v < nv; ++v)
    if (boundary[v]) k[v] = den[v] > 0 ? num[v] / den[v] : 0.0;
  return k;
}

Curvature compute_curvature(const HalfedgeMesh& mesh, const CurvatureOptions& options) {
  AngleDefectAndArea base;
  compute_angle_defect_and_area(mesh, base);
  Curvature c;
  c.area_kind = options.area;
  c.boundary = std::move(base.boundary);
  c.angle_sum = std::move(base.angle_sum);
  c.angle_defect = std::move(base.angle_defect);
  c.boundary_turning = std::move(base.boundary_turning);
  c.face_area = std::move(base.face_area);
  c.vertex_area = options.area == VertexAreaKind::voronoi ? mixed_voronoi_areas(mesh)
                                                          : std::move(base.barycentric_area);
  c.curvature_density = curvature_density(mesh, c.boundary, c.angle_defect, c.vertex_area);

  // Gauss-Bonnet per face component, chi_c = V_c - E_c + F_c.
  const Index nv = mesh.num_vertices(), nf = mesh.num_faces();
  const FaceComponents comps = face_components(mesh);
  std::vector<long> chi(comps.count, 0);
  std::vector<CompensatedSum> defect(comps.count), turning(comps.count);
  for (Index f = 0; f < nf; ++f) ++chi[comps.component[f]];
  mesh.for_each_edge_halfedge([&](Index h) { --chi[comps.component[h / 3]]; });  // a count: any order
  c.vertex_component.assign(nv, kInvalidIndex);
  CompensatedSum total_defect, total_turning;
  for (Index v = 0; v < nv; ++v) {
    if (mesh.is_isolated_vertex(v)) continue;
    const Index k = comps.component[mesh.vertex_halfedge(v) / 3];
    c.vertex_component[v] = k;
    ++chi[k];
    defect[k].add(c.angle_defect[v]);
    turning[k].add(c.boundary_turning[v]);
    total_defect.add(c.angle_defect[v]);
    total_turning.add(c.boundary_turning[v]);
  }
  auto finish = [](double d, double t, long x) {
    GaussBonnet gb;
    gb.sum_angle_defect = d;
    gb.sum_boundary_turning = t;
    gb.euler_characteristic = x;
    gb.two_pi_chi = 2 * std::numbers::pi * double(x);
    // residual = d + t - 2 pi chi, with 2 pi as double-double.
    gb.residual = ((d + t) - kTwoPiHi * double(x)) - kTwoPiLo * double(x);
    return gb;
  };
  long total_chi = 0;
  c.components.resize(comps.count);
  for (Index k = 0; k < comps.count; ++k) {
    c.components[k] = finish(defect[k].value(), turning[k].value(), chi[k]);
    total_chi += chi[k];
  }
  c.total = finish(total_defect.value(), total_turning.value(), total_chi);
  return c;
}

CurvatureError compare_with_surface(const HalfedgeMesh& mesh, const Curvature& curvature,
                                    const Surface& surface) {
  const Index nv = mesh.num_vertices();
  CurvatureError r;
  r.exact.assign(nv, 0.0);
  r.error.assign(nv, 0.0);
  CompensatedSum weighted, weight;
  for (Index v = 0; v < nv; ++v) {
    if (mesh.is_isolated_vertex(v)) continue;
    const Vec3 q = surface.closest_point(mesh.position(v));
    r.exact[v] = surface.gaussian_curvature(q);
    r.error[v] = curvature.curvature_density[v] - r.exact[v];
    r.max = std::max(r.max, std::abs(r.error[v]));
    weighted.add(curvature.vertex_area[v] * r.error[v] * r.error[v]);
    weight.add(curvature.vertex_area[v]);
  }
  r.l2 = weight.value() > 0 ? std::sqrt(weighted.value() / weight.value()) : 0.0;
  return r;
}

}  // namespace gg
