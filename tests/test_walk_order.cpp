// The walk's locality order (docs/performance.md, "The walk's memory") is invisible at the
// API: WalkSurface's unpacked faces and crossings equal what FaceFrames and FaceTransport
// compute independently, the slots are a permutation, and a walk on a copy of the mesh
// with its faces shuffled (a different file numbering, the same geometry and field) gives
// the same trajectory, bit for bit, with the faces renamed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <numbers>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <tbb/task_arena.h>

#include "dynamics/walk.h"
#include "geometry/field_model.h"
#include "geometry/transport.h"
#include "mesh/halfedge_mesh.h"
#include "surfaces/surface.h"

namespace gg {
namespace {

std::vector<TriangleSoup> meshes() {
  std::vector<TriangleSoup> out;
  out.push_back(unit_icosphere(3));
  GenerateOptions o;
  o.resolution = 24;
  o.irregular = true;
  o.seed = 5;
  out.push_back(generate_mesh(*parse_surface("saddle"), o));  // open: boundary edges
  out.push_back(generate_mesh(*parse_surface("torus:a=2,b=0.7"), o));
  o.resolution = 3;
  o.irregular = false;
  out.push_back(generate_mesh(*parse_surface("ellipsoid:a=1,b=1.5,c=2"), o));
  return out;
}

// The prefetch lookahead (WalkSurface::packed_ahead, a hint that changes no result): every
// offset it holds names a face two crossings on, through the face across that edge, and
// it holds most of them (the offsets are 10 bits: faces farther away in the locality
// order are left out). Read here by its layout in walk.h, independently of walk.cpp.
TEST(WalkOrder, LookaheadNamesTheFacesTwoCrossingsOn) {
  for (const TriangleSoup& soup : meshes()) {
    const HalfedgeMesh mesh = HalfedgeMesh::build(soup);
    const FieldModel field = FieldModel::build(mesh, FieldModelKind::face);
    const WalkSurface S = WalkSurface::build(mesh, field, {1.0, 0.4, 1.0}, {});
    const PackedWalkFace* rec = S.packed();
    const Index nf = mesh.num_faces();
    std::size_t possible = 0, held = 0;
    for (Index w = 0; w < nf; ++w)
      for (int e = 0; e < 3; ++e) {
        const Index t = rec[w].twin[e];
        std::vector<long long> onward;  // the faces beyond the one across e
        if (t != kInvalidIndex)
          for (int k = 1; k <= 2; ++k) {
            const Index u = rec[t / 3].twin[(t % 3 + k) % 3];
            if (u != kInvalidIndex) onward.push_back(u / 3);
          }
        possible += onward.size();
        for (int k = 0; k < 2; ++k) {
          long long d = static_cast<long long>((S.ahead(w) >> (10 * (2 * e + k))) & 1023u);
          if (d >= 512) d -= 1024;
          if (d == -512) continue;
          ASSERT_NE(t, kInvalidIndex) << "a lookahead across a boundary edge";
          const long long g = t / 3;
          EXPECT_NE(std::find(onward.begin(), onward.end(), g + d), onward.end()) << "slot " << w << " edge " << e;
          ++held;
        }
      }
    EXPECT_GT(double(held), 0.8 * double(possible)) << held << " of " << possible;
  }
}

// The slots are the Morton order of the face centroids (docs/performance.md, "The walk's
// memory"), recomputed here independently of walk_surface.cpp's radix sort: the code
// interleaved bit by bit, the pairs (code, face) by std::sort. Meshes from 20 to 81,920
// faces (three to five digits of the radix sort; the largest also sorted in parallel
// chunks, at 2 threads).
TEST(WalkOrder, SlotsAreTheMortonOrderOfTheCentroids) {
  std::vector<TriangleSoup> soups = meshes();
  for (int level : {0, 1, 6}) soups.push_back(unit_icosphere(level));
  for (const TriangleSoup& soup : soups) {
    const HalfedgeMesh mesh = HalfedgeMesh::build(soup);
    const FieldModel field = FieldModel::build(mesh, FieldModelKind::face);
    const Index nf = mesh.num_faces();
    int index_bits = 1;
    while ((std::uint64_t(1) << index_bits) < std::uint64_t(nf)) ++index_bits;
    const int axis_bits = std::min(21, (64 - index_bits) / 3);
    const double axis_max = double((std::uint64_t(1) << axis_bits) - 1);
    Vec3 lo = mesh.positions()[0], hi = lo;
    for (const Vec3& p : mesh.positions()) {
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    const double extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
    std::vector<std::pair<std::uint64_t, Index>> order(nf);
    for (Index f = 0; f < nf; ++f) {
      const Triangle& t = mesh.triangles()[f];
      const Vec3 c = mesh.positions()[t[0]] + mesh.positions()[t[1]] + mesh.positions()[t[2]];
      const double cs[3] = {c.x - 3.0 * lo.x, c.y - 3.0 * lo.y, c.z - 3.0 * lo.z};
      std::uint64_t code = 0;
      for (int axis = 0; axis < 3; ++axis) {
        const double q = cs[axis] * (axis_max / (3.0 * extent));
        const std::uint64_t cell = std::uint64_t(q > 0 ? std::min(q, axis_max) : 0.0);
        for (int bit = 0; bit < axis_bits; ++bit) code |= ((cell >> bit) & 1) << (3 * bit + axis);
      }
      order[f] = {code, f};
    }
    std::sort(order.begin(), order.end());
    for (int threads : {1, 2}) {
      tbb::task_arena arena(threads);
      arena.execute([&] {
        const WalkSurface S = WalkSurface::build(mesh, field, {1.0, 0.4, 1.0}, {});
        for (Index w = 0; w < nf; ++w) ASSERT_EQ(S.slot_of_face(order[w].second), w) << nf << " faces, " << threads << " threads";
      });
    }
  }
}

TEST(WalkOrder, UnpackedValuesEqualTheIndependentFramesAndTransport) {
  for (const TriangleSoup& soup : meshes()) {
    const HalfedgeMesh mesh = HalfedgeMesh::build(soup);
    const FieldModel field = FieldModel::build(mesh, FieldModelKind::face);
    const WalkSurface S = WalkSurface::build(mesh, field, {1.0, 0.4, 1.0}, {});
    const FaceFrames fr = FaceFrames::build(mesh);
    const FaceTransport tr = FaceTransport::build(mesh, fr);
    const Index nf = mesh.num_faces();
    std::vector<char> seen(nf, 0);
    for (Index f = 0; f < nf; ++f) {
      const Index w = S.slot_of_face(f);
      ASSERT_LT(w, nf);
      EXPECT_FALSE(seen[w]) << "slot " << w << " taken twice";
      seen[w] = 1;
      EXPECT_EQ(S.face_of_slot(w), f);
      const WalkFace F = S.face(f);
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(F.corner[i], fr.corner(f, i)) << "face " << f;
        const Complex e = fr.corner(f, (i + 1) % 3) - fr.corner(f, i);
        EXPECT_EQ(F.edge_len[i], std::abs(e));
        EXPECT_EQ(F.inv_edge_len[i], 1.0 / std::abs(e));
        EXPECT_EQ(F.edge_dir[i], e / std::abs(e));
        const Index h = 3 * f + Index(i);
        const WalkCrossing c = S.crossing(h);
        if (mesh.is_boundary_halfedge(mesh.twin(h))) {
          EXPECT_EQ(c.twin, kInvalidIndex);
          continue;
        }
        EXPECT_EQ(c.twin, mesh.twin(h));
        EXPECT_EQ(c.rotation, tr.rotation(h));
        EXPECT_EQ(c.angle, tr.rotation_angle(h));
      }
      EXPECT_EQ(F.cyclotron_frequency, 0.4 * field.face_mean(f));
      // The walk's frames store no axes (48 bytes per face): each call recomputes them,
      // the bits the independent frames stored.
      EXPECT_FALSE(S.frames().stores_axes());
      EXPECT_EQ(S.frames().x_axis(f), fr.x_axis(f));
      EXPECT_EQ(S.frames().y_axis(f), fr.y_axis(f));
    }
    // The angle sum at a vertex against an independent sum of the corner angles (the
    // frames' corners, any order): equal to rounding.
    for (Index v = 0; v < mesh.num_vertices(); ++v) {
      double sum = 0;
      mesh.for_each_outgoing(v, [&](Index h) { sum += S.corner_angle(h); });
      EXPECT_NEAR(S.vertex_angle_sum(v), sum, 1e-14);
    }
  }
}

// Records every sample.
struct Recorder final : WalkSampleSink {
  std::vector<WalkSample> samples;
  void on_sample(const WalkSample& s) override { samples.push_back(s); }
};

// A start at the centroid of a random face of S, in a random direction.
WalkState random_centroid_start(const WalkSurface& S, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  WalkState st;
  st.face = Index(u(rng) * double(S.mesh().num_faces() - 1));
  const WalkFace F = S.face(st.face);
  st.position = (F.corner[0] + F.corner[1] + F.corner[2]) / 3.0;
  st.velocity = std::polar(1.0, 2 * std::numbers::pi * u(rng));
  return st;
}

// A walk reflected at the boundary until max_time, sampled every 0.25.
WalkResult recorded_walk(const WalkSurface& S, const WalkState& start, double max_time, Recorder& r) {
  WalkLimits lim;
  lim.max_time = max_time;
  WalkOptions opt;
  opt.boundary = BoundaryPolicy::reflect;
  opt.sample_dt = 0.25;
  return walk(S, start, lim, opt, &r);
}

// The samples of two walks agree bit for bit, a face f of A's being face_in_b(f) of B's.
template <class FaceMap>
void expect_same_samples(const WalkSurface& A, const Recorder& ra, const WalkSurface& B, const Recorder& rb,
                         FaceMap&& face_in_b) {
  ASSERT_EQ(ra.samples.size(), rb.samples.size());
  for (std::size_t k = 0; k < ra.samples.size(); ++k) {
    const WalkState &x = ra.samples[k].state, &y = rb.samples[k].state;
    ASSERT_EQ(face_in_b(x.face), y.face) << "sample " << k;
    EXPECT_EQ(x.position, y.position);
    EXPECT_EQ(x.velocity, y.velocity);
    EXPECT_EQ(x.psi, y.psi);
    EXPECT_EQ(x.t, y.t);
    EXPECT_EQ(A.energy(x), B.energy(y));
  }
}

TEST(WalkOrder, ShuffledFaceNumberingGivesTheSameTrajectory) {
  std::mt19937_64 rng(16);
  for (const TriangleSoup& soup : meshes()) {
    TriangleSoup shuffled = soup;
    std::vector<Index> perm(soup.triangles.size());  // new face k is old face perm[k]
    std::iota(perm.begin(), perm.end(), Index(0));
    std::shuffle(perm.begin(), perm.end(), rng);
    for (std::size_t k = 0; k < perm.size(); ++k) shuffled.triangles[k] = soup.triangles[perm[k]];
    std::vector<Index> new_of_old(perm.size());
    for (std::size_t k = 0; k < perm.size(); ++k) new_of_old[perm[k]] = Index(k);
    const HalfedgeMesh a = HalfedgeMesh::build(soup), b = HalfedgeMesh::build(shuffled);
    for (const double L : {0.0, 0.9}) {
      // The same field on both (the face model's vertex curvature is accumulated in face
      // order, so building it on each mesh would differ in the last bits: that is the
      // field's summation order, not the walk's numbering).
      const FieldModel f0 = FieldModel::build(a, FieldModelKind::face);
      std::vector<double> flux_b(perm.size());
      for (std::size_t k = 0; k < perm.size(); ++k) flux_b[k] = f0.flux(perm[k]);
      const FieldModel fa = FieldModel::from_face_flux(a, FieldModelKind::face, {f0.face_flux().begin(), f0.face_flux().end()});
      const FieldModel fb = FieldModel::from_face_flux(b, FieldModelKind::face, flux_b);
      const WalkSurface Sa = WalkSurface::build(a, fa, {1.0, L, 1.0}, {0, 0, L > 0 ? -0.3 : 0.0});
      const WalkSurface Sb = WalkSurface::build(b, fb, {1.0, L, 1.0}, {0, 0, L > 0 ? -0.3 : 0.0});
      for (int s = 0; s < 20; ++s) {
        const WalkState st = random_centroid_start(Sa, rng);
        WalkState stb = st;
        stb.face = new_of_old[st.face];
        Recorder ra, rb;
        const WalkResult wa = recorded_walk(Sa, st, 8.0, ra), wb = recorded_walk(Sb, stb, 8.0, rb);
        ASSERT_EQ(ra.samples.size(), rb.samples.size());
        // A vertex pass sums the vertex's corner angles in the mesh's face order (for the
        // same bits as before the reordering): across two numberings that is rounding.
        if (wa.vertex_events > 0) continue;
        EXPECT_GT(wa.crossings, 0u);
        expect_same_samples(Sa, ra, Sb, rb, [&](Index f) { return new_of_old[f]; });
        EXPECT_EQ(wa.crossings, wb.crossings);
        EXPECT_EQ(wa.vertex_events, wb.vertex_events);
        EXPECT_EQ(wa.stop_reason, wb.stop_reason);
      }
    }
  }
}

// WalkSurface::build taking the field: the records (their bytes), the lookahead and every
// walk are those of the surface built by reference, for each model, with and without
// gravity; a constant field is not kept (field() refuses), a varying one is (and outlives
// the caller's object).
TEST(WalkOrder, SurfaceTakingTheFieldWalksAsOneBuiltByReference) {
  std::mt19937_64 rng(17);
  for (const TriangleSoup& soup : meshes()) {
    const HalfedgeMesh mesh = HalfedgeMesh::build(soup);
    for (FieldModelKind kind : {FieldModelKind::face, FieldModelKind::vertex, FieldModelKind::linear}) {
      SCOPED_TRACE(to_string(kind));
      for (const Vec3 g : {Vec3{0, 0, 0}, Vec3{0, 0, -0.3}}) {
        const DiskParameters disk{1.0, 0.7, 1.0};
        const FieldModel field = FieldModel::build(mesh, kind);
        const WalkSurface R = WalkSurface::build(mesh, field, disk, g);
        std::optional<WalkSurface> taken;
        {
          FieldModel own = FieldModel::build(mesh, kind, FieldArrays::values);
          taken.emplace(WalkSurface::build(mesh, std::move(own), disk, g));
        }  // the caller's object is gone
        const WalkSurface& T = *taken;
        const Index nf = mesh.num_faces();
        ASSERT_EQ(T.constant_field(), field.constant_in_face());
        if (field.constant_in_face()) {
          EXPECT_THROW(T.field(), std::logic_error);
        } else {
          ASSERT_NO_THROW(T.field());
          EXPECT_EQ(T.field().face_corners(nf - 1), field.face_corners(nf - 1));
        }
        EXPECT_EQ(std::memcmp(R.packed(), T.packed(), sizeof(PackedWalkFace) * nf), 0);
        for (Index w = 0; w < nf; ++w) ASSERT_EQ(R.ahead(w), T.ahead(w)) << "slot " << w;
        for (int s = 0; s < 8; ++s) {
          const WalkState st = random_centroid_start(R, rng);
          Recorder ra, rb;
          const WalkResult a = recorded_walk(R, st, 4.0, ra), b = recorded_walk(T, st, 4.0, rb);
          expect_same_samples(R, ra, T, rb, [](Index f) { return f; });
          EXPECT_EQ(a.crossings, b.crossings);
          EXPECT_EQ(a.stop_reason, b.stop_reason);
        }
      }
    }
  }
}

}  // namespace
}  // namespace gg
