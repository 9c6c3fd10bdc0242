#include "geometry/vertex_connection.h"

#include <cmath>
#include <numbers>

#include "geometry/curvature.h"
#include "geometry/transport.h"

namespace gg {

namespace {
constexpr double kPi = std::numbers::pi;

// Angle reduced to (-pi, pi].
double wrap_angle(double a) {
  a = std::remainder(a, 2.0 * kPi);  // [-pi, pi]
  return a <= -kPi ? a + 2.0 * kPi : a;
}
}  // namespace

VertexConnection VertexConnection::build(const HalfedgeMesh& mesh) {
  const Index nv = mesh.num_vertices(), nf = mesh.num_faces(), nh = mesh.num_halfedges();
  VertexConnection c;
  c.angle_scale_.assign(nv, 1.0);
  c.halfedge_angle_.assign(nh, 0.0);
  const std::vector<double> corner = corner_angles(mesh);  // at tail(h) for h = 3f + i

  for (Index v = 0; v < nv; ++v) {
    if (mesh.is_isolated_vertex(v)) continue;
    double sum = 0.0;
    mesh.for_each_outgoing(v, [&](Index h) { sum += corner[h]; });
    const double full = mesh.is_boundary_vertex(v) ? kPi : 2.0 * kPi;
    const double s = sum > 0 ? full / sum : 1.0;
    c.angle_scale_[v] = s;
    // Counter-clockwise from the reference: each outgoing halfedge's angle is the
    // rescaled sum of the corners before it. A boundary vertex's fan ends with its
    // outgoing boundary halfedge at the angle pi.
    double acc = 0.0;
    Index last = kInvalidIndex;
    mesh.for_each_outgoing(v, [&](Index h) {
      c.halfedge_angle_[h] = s * acc;
      acc += corner[h];
      last = h;
    });
    if (mesh.is_boundary_vertex(v)) c.halfedge_angle_[mesh.ccw_next_outgoing(last)] = kPi;
  }

  c.transport_angle_.resize(nh);
  c.transport_rotation_.resize(nh);
  for (Index h = 0; h < nh; ++h) {
    const double rho = wrap_angle(c.halfedge_angle_[mesh.twin(h)] + kPi - c.halfedge_angle_[h]);
    c.transport_angle_[h] = rho;
    c.transport_rotation_[h] = std::polar(1.0, rho);
  }

  c.face_curvature_.resize(nf);
  for (Index f = 0; f < nf; ++f) {
    double k = -kPi;
    for (int i = 0; i < 3; ++i) {
      const Index h = HalfedgeMesh::halfedge(f, i);
      k += c.angle_scale_[mesh.tail(h)] * corner[h];
    }
    c.face_curvature_[f] = k;
  }
  return c;
}

std::complex<double> VertexConnection::face_rotation(Index f) const {
  std::complex<double> r{1.0, 0.0};
  for (int i = 0; i < 3; ++i) r = transport_rotation_[HalfedgeMesh::halfedge(f, i)] * r;
  return r;
}

double VertexConnection::face_holonomy(Index f) const { return principal_angle(face_rotation(f)); }

}  // namespace gg
