// WalkSurface::build: the walk's packed per-face records in their locality order
// (docs/performance.md, "The walk's memory"). Kept apart from the walk loop (walk.cpp).
#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "dynamics/walk.h"
#include "io/huge_pages.h"

namespace gg {

namespace {

// The locality order of the walk's arrays (docs/performance.md, "The walk's memory"): faces
// sorted by the Morton code of their centroids (21 bits per axis in the bounding box),
// ties by the mesh's index, by a least-significant-digit radix sort (16-bit digits). A
// path's next face is then usually a few records away, on the same huge page.
std::vector<Index> morton_slots(const HalfedgeMesh& mesh) {
  const Index nf = mesh.num_faces();
  const auto pos = mesh.positions();
  const auto tris = mesh.triangles();
  constexpr double inf = std::numeric_limits<double>::infinity();
  Vec3 lo{inf, inf, inf}, hi{-inf, -inf, -inf};
  for (const Vec3& p : pos) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const double extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  const double scale = extent > 0 && std::isfinite(extent) ? double((1u << 21) - 1) / (3.0 * extent) : 0.0;
  auto spread = [](std::uint64_t x) {  // 21 bits -> every third bit
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffULL;
    x = (x | x << 16) & 0x1f0000ff0000ffULL;
    x = (x | x << 8) & 0x100f00f00f00f00fULL;
    x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
    x = (x | x << 2) & 0x1249249249249249ULL;
    return x;
  };
  auto quantize = [&](double c, double l) {
    const double q = (c - 3.0 * l) * scale;
    return std::uint64_t(q > 0 ? std::min(q, double((1u << 21) - 1)) : 0.0);
  };
  std::vector<std::uint64_t> key(nf), key2(nf);
  std::vector<Index> order(nf), order2(nf);
  for (Index f = 0; f < nf; ++f) {
    const Triangle& t = tris[f];
    const Vec3 c = pos[t[0]] + pos[t[1]] + pos[t[2]];
    key[f] = spread(quantize(c.x, lo.x)) | spread(quantize(c.y, lo.y)) << 1 | spread(quantize(c.z, lo.z)) << 2;
    order[f] = f;
  }
  std::vector<Index> count(1u << 16);
  for (int shift = 0; shift < 64; shift += 16) {
    std::fill(count.begin(), count.end(), 0);
    for (Index f = 0; f < nf; ++f) ++count[(key[f] >> shift) & 0xffff];
    Index sum = 0;
    for (Index& c : count) { const Index n = c; c = sum; sum += n; }
    for (Index f = 0; f < nf; ++f) {
      const Index d = count[(key[f] >> shift) & 0xffff]++;
      key2[d] = key[f];
      order2[d] = order[f];
    }
    key.swap(key2);
    order.swap(order2);
  }
  std::vector<Index> slot(nf);  // reuse order2's storage would alias; one more F array
  for (Index w = 0; w < nf; ++w) slot[order[w]] = w;
  return slot;
}

}  // namespace

WalkSurface WalkSurface::build(const HalfedgeMesh& mesh, const FieldModel& field, const DiskParameters& disk,
                               const Vec3& gravity) {
  if (!(disk.mass > 0) || !std::isfinite(disk.mass)) throw InputError("the mass must be positive and finite");
  if (!std::isfinite(disk.spin_momentum)) throw InputError("the spin momentum must be finite");
  if (!(disk.axial_inertia > 0) || !std::isfinite(disk.axial_inertia))
    throw InputError("the axial inertia must be positive and finite");
  if (!is_finite(gravity)) throw InputError("the gravity vector must be finite");
  WalkSurface s;
  s.mesh_ = &mesh;
  s.field_ = &field;
  s.disk_ = disk;
  s.gravity_ = gravity;
  s.has_gravity_ = norm2(gravity) > 0;
  const Index nf = mesh.num_faces();
  const std::vector<Index> slot = morton_slots(mesh);
  s.packed_.reserve(nf);
  advise_huge_pages(s.packed_.data(), s.packed_.capacity() * sizeof(PackedWalkFace));
  s.packed_.resize(nf);  // default-initialised: every field is written below
  const bool any_gravity = gravity.x != 0 || gravity.y != 0 || gravity.z != 0;
  if (any_gravity) s.acceleration_.resize(nf);
  // Pass 1, with the frames: the face's own geometry (corners, edges, omega, gravity).
  s.frames_ = FaceFrames::build(mesh, slot, [&](Index f, const FaceFrame& fr) {
    PackedWalkFace& w = s.packed_[slot[f]];
    w.face = f;
    const Complex* corner = fr.corner;
    w.c1x = corner[1].real();
    w.c2x = corner[2].real();
    w.c2y = corner[2].imag();
    double diameter = 0;
    Complex dir[3];
    for (int i = 0; i < 3; ++i) {
      const Complex e = corner[(i + 1) % 3] - corner[i];
      const double len = std::abs(e);
      w.inv_len[i] = 1.0 / len;
      dir[i] = len > 0 ? e / len : Complex(0, 0);
      diameter = std::max(diameter, len);
    }
    w.d1x = dir[1].real(), w.d1y = dir[1].imag();
    w.d2x = dir[2].real(), w.d2y = dir[2].imag();
    w.diameter = diameter;
    // omega = L B_f / m (docs/model.md section 4); the face mean for linear / galerkin too,
    // where it is only used as a scale.
    w.omega = disk.spin_momentum * field.face_mean(f) / disk.mass;
    // An orbit radius beyond 1e290 |v| is a straight line to every digit; flushing such
    // omega to 0 keeps 1/omega finite where it is used.
    if (std::abs(w.omega) < 1e-290) w.omega = 0;
    w.inv_omega = 1.0 / w.omega;
    if (any_gravity) s.acceleration_[slot[f]] = {dot(gravity, fr.x_axis), dot(gravity, fr.y_axis)};
  });
  // Pass 2: the crossings, the transport rotation of docs/model.md section 5 computed as
  // FaceTransport::build computes it (same expressions, same bits), each interior edge
  // once for both of its halfedges.
  for (Index f = 0; f < nf; ++f) {
    PackedWalkFace& w = s.packed_[slot[f]];
    for (int i = 0; i < 3; ++i) {
      const Index h = 3 * f + Index(i);
      const Index t = mesh.twin(h);
      if (mesh.is_boundary_halfedge(t)) {
        w.rot[i][0] = 1.0, w.rot[i][1] = 0.0, w.angle[i] = 0.0, w.twin[i] = kInvalidIndex;
        continue;
      }
      const Index g = t / 3;
      const int j = int(t % 3);
      w.twin[i] = 3 * slot[g] + Index(j);
      if (t < h) continue;  // done from the twin's side
      const Vec3 edge = mesh.position(mesh.head(h)) - mesh.position(mesh.tail(h));
      const Complex d_f = s.frames_.vector_to_2d(f, edge), d_g = s.frames_.vector_to_2d(g, edge);
      Complex rho = d_g * std::conj(d_f);
      const double r = std::abs(rho);
      rho = r > 0 ? rho / r : Complex{1.0, 0.0};
      const Complex back = std::conj(rho);
      PackedWalkFace& u = s.packed_[slot[g]];
      w.rot[i][0] = rho.real(), w.rot[i][1] = rho.imag();
      w.angle[i] = principal_angle(rho);
      u.rot[j][0] = back.real(), u.rot[j][1] = back.imag();
      u.angle[j] = principal_angle(back);
    }
  }
  return s;
}

}  // namespace gg
