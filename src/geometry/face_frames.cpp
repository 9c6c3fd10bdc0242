#include "geometry/face_frames.h"

#include "geometry/face_geometry.h"  // cross_accurate

namespace gg {

FaceFrames FaceFrames::build(const HalfedgeMesh& mesh) {
  const Index nf = mesh.num_faces();
  FaceFrames fr;
  fr.corners_.resize(3 * std::size_t(nf));
  fr.origin_.resize(nf);
  fr.x_axis_.resize(nf);
  fr.y_axis_.resize(nf);
  fr.normal_.resize(nf);
  fr.area_.resize(nf);
  for (Index f = 0; f < nf; ++f) {
    const Triangle& t = mesh.triangle(f);
    const Vec3& p0 = mesh.position(t[0]);
    const Vec3 e0 = mesh.position(t[1]) - p0;
    const Vec3 e2 = mesh.position(t[2]) - p0;
    // (p1 - p0) x (p2 - p0) to a few ulps per component: for a needle the plain cross
    // product loses eps / angle in direction, which would tilt the normal off e_x and
    // the frame off orthonormal.
    const Vec3 c = cross_accurate(p0, mesh.position(t[1]), mesh.position(t[2]));
    const double len0 = norm(e0);
    const double twice_area = norm(c);
    const Vec3 ex = len0 > 0 ? e0 / len0 : Vec3{};
    const Vec3 n = twice_area > 0 ? c / twice_area : Vec3{};
    fr.origin_[f] = p0;
    fr.x_axis_[f] = ex;
    fr.normal_[f] = n;
    fr.y_axis_[f] = cross(n, ex);
    fr.area_[f] = 0.5 * twice_area;
    // Corner 2 from invariants of the two edge vectors (dot and |cross|), not from the
    // rounded axes: x2 = e0.e2 / |e0|, y2 = |e0 x e2| / |e0| >= 0.
    Complex* cf = fr.corners_.data() + 3 * std::size_t(f);
    cf[0] = {0.0, 0.0};
    cf[1] = {len0, 0.0};
    cf[2] = len0 > 0 ? Complex{dot(e0, e2) / len0, twice_area / len0} : Complex{norm(e2), 0.0};
  }
  return fr;
}

}  // namespace gg
