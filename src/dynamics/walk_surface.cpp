// WalkSurface::build: the walk's packed per-face records in their locality order
// (docs/performance.md, "The walk's memory"). Kept apart from the walk loop (walk.cpp).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/error.h"
#include "dynamics/walk.h"
#include "io/huge_pages.h"

namespace gg {

namespace {

using Slots = FaceFrames::SlotVector;  // F indices, resized without a zero fill
template <class T>
using Uninit = std::vector<T, UninitAllocator<T>>;

// Blocks of faces (or slots) handed to the threads: 8192 records are 1.5 MB of the walk's
// array, enough to amortise a task and to keep each thread on its own huge pages.
constexpr Index kBlock = 8192;
template <class Body>
void for_blocks(Index n, Body&& body) {
  tbb::parallel_for(tbb::blocked_range<Index>(0, n, kBlock),
                    [&](const tbb::blocked_range<Index>& r) { body(r.begin(), r.end()); });
}

template <class T>
void resize_huge(Uninit<T>& v, std::size_t n) {
  v.reserve(n);
  advise_huge_pages(v.data(), v.capacity() * sizeof(T));
  v.resize(n);  // no fill
}

// The locality order of the walk's arrays (docs/performance.md, "The walk's memory"): faces
// sorted by the Morton code of their centroids (21 bits per axis in the bounding box),
// ties by the mesh's index, by a least-significant-digit radix sort (16-bit digits). A
// path's next face is then usually a few records away, on the same huge page.
// slot[f]: the slot of face f.
Slots morton_slots(const HalfedgeMesh& mesh) {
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
  // The keys (in parallel blocks), then a stable sort of the (key, face) pairs by key,
  // least significant digit first, kDigits digits of kBits bits: the result is the only
  // stable order, whatever the schedule or the number of chunks.
  constexpr int kBits = 16;  // 8, 11 and 13 measured no faster
  constexpr int kDigits = (63 + kBits - 1) / kBits;
  constexpr Index kBuckets = Index(1) << kBits;
  constexpr std::uint64_t kMask = kBuckets - 1;
  Uninit<std::uint64_t> key, key2;
  resize_huge(key, nf);
  resize_huge(key2, nf);
  Slots a, b;
  resize_huge(a, nf);
  resize_huge(b, nf);
  std::uint64_t* k0 = key.data();
  std::uint64_t* k1 = key2.data();
  for_blocks(nf, [&](Index begin, Index end) {
    for (Index f = begin; f < end; ++f) {
      const Triangle& t = tris[f];
      const Vec3 c = pos[t[0]] + pos[t[1]] + pos[t[2]];
      k0[f] = spread(quantize(c.x, lo.x)) | spread(quantize(c.y, lo.y)) << 1 | spread(quantize(c.z, lo.z)) << 2;
    }
  });
  // Ping-pong between (k0, faces in a) and (k1, b); the first pass reads the faces in
  // order (no array), the last writes each face's slot instead of moving it. scatter moves
  // positions [begin, end) by digit d, c holding where each bucket's next one goes.
  Index* o0 = a.data();
  Index* o1 = b.data();
  auto scatter = [&](int d, Index begin, Index end, Index* const c) {
    const int shift = d * kBits;
    const std::uint64_t* const from = k0;
    std::uint64_t* const to = k1;
    const Index* const faces = o0;
    Index* const out = o1;
    if (d == kDigits - 1) {
      for (Index i = begin; i < end; ++i) out[faces[i]] = c[(from[i] >> shift) & kMask]++;
    } else if (d == 0) {
      for (Index f = begin; f < end; ++f) {
        const std::uint64_t k = from[f];
        const Index w = c[k & kMask]++;
        to[w] = k;
        out[w] = f;
      }
    } else {
      for (Index i = begin; i < end; ++i) {
        const std::uint64_t k = from[i];
        const Index w = c[(k >> shift) & kMask]++;
        to[w] = k;
        out[w] = faces[i];
      }
    }
  };
  auto next_pass = [&] {
    std::swap(k0, k1);
    std::swap(o0, o1);
  };
  const int chunks = nf >= 4 * kBuckets ? std::max(1, tbb::this_task_arena::max_concurrency()) : 1;
  if (chunks == 1) {
    // One thread: every digit's histogram from one read of the keys.
    std::vector<Index> count(std::size_t(kDigits) * kBuckets, 0);
    for (Index f = 0; f < nf; ++f) {
      const std::uint64_t k = k0[f];
      for (int d = 0; d < kDigits; ++d) ++count[std::size_t(d) * kBuckets + ((k >> (d * kBits)) & kMask)];
    }
    for (int d = 0; d < kDigits; ++d) {
      Index sum = 0;
      for (Index* c = count.data() + std::size_t(d) * kBuckets, *e = c + kBuckets; c != e; ++c) {
        const Index n = *c;
        *c = sum;
        sum += n;
      }
      scatter(d, 0, nf, count.data() + std::size_t(d) * kBuckets);
      next_pass();
    }
  } else {
    // Several: each pass histograms and scatters contiguous chunks of positions in
    // parallel, chunk c's elements of a bucket placed after those of chunks before it (so
    // the pass is as stable as the serial one, and the result the same).
    std::vector<Index> count(std::size_t(chunks) * kBuckets);
    auto chunk_begin = [&](int c) { return Index(std::uint64_t(nf) * unsigned(c) / unsigned(chunks)); };
    for (int d = 0; d < kDigits; ++d) {
      const int shift = d * kBits;
      tbb::parallel_for(0, chunks, [&](int c) {
        Index* const n = count.data() + std::size_t(c) * kBuckets;
        std::fill(n, n + kBuckets, Index(0));
        for (Index i = chunk_begin(c), e = chunk_begin(c + 1); i < e; ++i) ++n[(k0[i] >> shift) & kMask];
      });
      Index sum = 0;
      for (Index bucket = 0; bucket < kBuckets; ++bucket)
        for (int c = 0; c < chunks; ++c) {
          Index& x = count[std::size_t(c) * kBuckets + bucket];
          const Index n = x;
          x = sum;
          sum += n;
        }
      tbb::parallel_for(0, chunks, [&](int c) {
        scatter(d, chunk_begin(c), chunk_begin(c + 1), count.data() + std::size_t(c) * kBuckets);
      });
      next_pass();
    }
  }
  return o0 == a.data() ? std::move(a) : std::move(b);
}

}  // namespace

WalkSurface WalkSurface::build(const HalfedgeMesh& mesh, const FieldModel& field, const DiskParameters& disk,
                               const Vec3& gravity) {
  return build_impl(mesh, field, disk, gravity, nullptr);
}

WalkSurface WalkSurface::build(const HalfedgeMesh& mesh, FieldModel&& field, const DiskParameters& disk,
                               const Vec3& gravity) {
  if (!field.constant_in_face()) {
    auto owned = std::make_shared<const FieldModel>(std::move(field));
    WalkSurface s = build_impl(mesh, *owned, disk, gravity, nullptr);
    s.owned_field_ = std::move(owned);
    return s;
  }
  return build_impl(mesh, field, disk, gravity, &field);
}

// consume: the caller's field (== &field), constant in each face, whose value array
// becomes the lookahead's storage once the records hold every omega (after pass 3); the
// surface then keeps no field.
WalkSurface WalkSurface::build_impl(const HalfedgeMesh& mesh, const FieldModel& field, const DiskParameters& disk,
                                    const Vec3& gravity, FieldModel* consume) {
  if (!(disk.mass > 0) || !std::isfinite(disk.mass)) throw InputError("the mass must be positive and finite");
  if (!std::isfinite(disk.spin_momentum)) throw InputError("the spin momentum must be finite");
  if (!(disk.axial_inertia > 0) || !std::isfinite(disk.axial_inertia))
    throw InputError("the axial inertia must be positive and finite");
  if (!is_finite(gravity)) throw InputError("the gravity vector must be finite");
  WalkSurface s;
  s.mesh_ = &mesh;
  s.field_ = consume ? nullptr : &field;
  s.constant_field_ = field.constant_in_face();
  s.disk_ = disk;
  s.gravity_ = gravity;
  s.has_gravity_ = norm2(gravity) > 0;
  const Index nf = mesh.num_faces();
  // Slot halfedges 3w + j, and one bit above them while building (pass 1).
  if (nf > (Index(1) << 31) / 3) throw InputError("the walk numbers at most 715,827,882 faces");
  s.packed_.reserve(std::size_t(nf) + 2);
  advise_huge_pages(s.packed_.data(), s.packed_.capacity() * sizeof(PackedWalkFace));
  s.packed_.resize(std::size_t(nf) + 2);  // default-initialised: every field is written below
  std::memset(static_cast<void*>(&s.packed_.front()), 0, sizeof(PackedWalkFace));  // the two pads
  std::memset(static_cast<void*>(&s.packed_.back()), 0, sizeof(PackedWalkFace));
  resize_huge(s.face_of_slot_, nf);
  const bool any_gravity = gravity.x != 0 || gravity.y != 0 || gravity.z != 0;
  if (any_gravity) {
    reserve_huge(s.acceleration_, nf);
    s.acceleration_.resize(nf);  // a zero fill (std::vector<Complex>), on huge pages at least
    resize_huge(s.gravity_origin_, nf);
  }
  s.frames_ = FaceFrames::without_axes(mesh, morton_slots(mesh));
  release_freed_memory(std::size_t(nf) * 20);  // the sort's two key arrays and its other index array
  PackedWalkFace* const packed = s.packed_.data() + 1;
  Index* const face_of_slot = s.face_of_slot_.data();
  Complex* const acceleration = s.acceleration_.data();
  double* const gravity_origin = s.gravity_origin_.data();
  const Index* const slot = s.frames_.slots().data();
  const auto pos = mesh.positions();
  const auto tris = mesh.triangles();
  // Between passes 1 and 2 each interior halfedge carries the shared edge's vector in its
  // face's frame (FaceFrames::vector_to_2d of the edge's lower halfedge, head minus tail),
  // in the bytes that will hold its final values and two that are written later: x in
  // half[i], y's high 32 bits in angle_half[i], its low 32 bits in the record's omega
  // (halfedges 0, 1) or face_of_slot_ (halfedge 2); and in its twin's top bit whether it
  // is the lower halfedge of the two in the mesh's numbering (the side that computes the
  // transport, as FaceTransport::build does). So no frame axes are kept (48 bytes per face)
  // and pass 2 reads no positions. Pass 3 writes omega and face_of_slot_ and clears the
  // bits; the lookahead array is made only then (fill_lookahead), so that it can take
  // over a consumed field's values (8 bytes per face less at the peak).
  constexpr Index kMeshLower = Index(1) << 31;
  auto put_edge = [&](Index ws, int i, Complex d) {
    PackedWalkFace& w = packed[ws];
    std::uint64_t y;
    const double im = d.imag();
    std::memcpy(&y, &im, sizeof y);
    w.half[i] = d.real();
    w.angle_half[i] = std::uint32_t(y >> 32);
    const std::uint32_t low = std::uint32_t(y);
    if (i == 2) {
      face_of_slot[ws] = low;
      return;
    }
    std::uint64_t both;
    std::memcpy(&both, &w.omega, sizeof both);
    both = i == 0 ? (both & ~std::uint64_t(0xffffffffu)) | low
                  : (both & std::uint64_t(0xffffffffu)) | (std::uint64_t(low) << 32);
    std::memcpy(&w.omega, &both, sizeof both);
  };
  auto edge_of = [&](Index ws, int i) {
    const PackedWalkFace& w = packed[ws];
    std::uint64_t both;
    std::memcpy(&both, &w.omega, sizeof both);
    const std::uint32_t low = i == 2 ? face_of_slot[ws] : std::uint32_t(i == 0 ? both : both >> 32);
    const std::uint64_t y = (std::uint64_t(w.angle_half[i]) << 32) | low;
    double im;
    std::memcpy(&im, &y, sizeof im);
    return Complex(w.half[i], im);
  };
  // Pass 1, in the mesh's order (its arrays read in sequence, measured faster than the
  // slots' order): the frame and the face's own geometry (corners, edges, gravity),
  // the twins in slot numbering, the edges for pass 2, and the largest grazing band (a
  // max: any order, the same).
  std::atomic<std::uint64_t> max_band_bits{0};  // of a non-negative double: ordered as its bits
  for_blocks(nf, [&](Index begin, Index end) {
    double block_band = 0;
    for (Index f = begin; f < end; ++f) {
      const Index ws = slot[f];
      const Triangle& t = tris[f];
      const FaceFrame fr = face_frame(pos[t[0]], pos[t[1]], pos[t[2]]);
      PackedWalkFace& w = packed[ws];
      const Complex* corner = fr.corner;
      w.c1x = corner[1].real();
      w.c2x = corner[2].real();
      w.c2y = corner[2].imag();
      double diameter = 0, inv_len[3];
      Complex dir[3];  // dir[0] is (1, 0) and not stored
      for (int i = 0; i < 3; ++i) {
        const Complex e = corner[(i + 1) % 3] - corner[i];
        // Edge 0 is (|e0|, +0): hypot(x, +-0) = |x| exactly (C Annex F), so no call.
        const double len = i == 0 ? e.real() : std::abs(e);
        inv_len[i] = 1.0 / len;
        if (i > 0) dir[i] = len > 0 ? e / len : Complex(0, 0);
        diameter = std::max(diameter, len);
      }
      w.inv_len1 = inv_len[1], w.inv_len2 = inv_len[2];
      w.d1x = dir[1].real(), w.d1y = dir[1].imag();
      w.d2x = dir[2].real(), w.d2y = dir[2].imag();
      for (int i = 0; i < 3; ++i) {
        const double band = std::max(1e-12, kEdgeDirectionNoise * diameter * inv_len[i]);
        if (band > block_band) block_band = band;  // NaN (a zero-length edge): left out
      }
      if (any_gravity) {
        acceleration[ws] = {dot(gravity, fr.x_axis), dot(gravity, fr.y_axis)};
        gravity_origin[ws] = dot(gravity, pos[t[0]]);
      }
      for (int i = 0; i < 3; ++i) {
        const Index h = 3 * f + Index(i);
        const Index tw = mesh.twin(h);
        if (mesh.is_boundary_halfedge(tw)) {
          w.half[i] = 0, w.angle_half[i] = 0, w.twin[i] = kInvalidIndex;
          continue;
        }
        w.twin[i] = (3 * slot[tw / 3] + tw % 3) | (h < tw ? kMeshLower : 0);
        // The edge vector the transport takes for both faces, head minus tail of the
        // edge's lower halfedge (halfedge 3f + i runs from corner i to corner i + 1: the
        // same positions, subtracted in the same order), in this face's frame.
        const Vec3& a = pos[t[i]];
        const Vec3& b = pos[t[(i + 1) % 3]];
        const Vec3 edge = h < tw ? b - a : a - b;
        put_edge(ws, i, {dot(edge, fr.x_axis), dot(edge, fr.y_axis)});
      }
    }
    std::uint64_t bits;
    std::memcpy(&bits, &block_band, sizeof bits);
    std::uint64_t seen = max_band_bits.load();
    while (bits > seen && !max_band_bits.compare_exchange_weak(seen, bits)) {
    }
  });
  {
    const std::uint64_t bits = max_band_bits.load();
    std::memcpy(&s.max_band_, &bits, sizeof bits);
  }
  // Pass 2, in slot order (the neighbours' records are near): the crossings, the
  // transport rotation of docs/model.md section 5 computed as FaceTransport::build
  // computes it (same expressions, same bits): each interior edge once, by the face of its
  // lower halfedge in the mesh's numbering, from the two edge vectors pass 1 left. Its two
  // halves (PackedWalkFace) go to both records, over those vectors (each field has one
  // reader-writer).
  for_blocks(nf, [&](Index begin, Index end) {
    for (Index ws = begin; ws < end; ++ws) {
      for (int i = 0; i < 3; ++i) {
        const Index tw_bits = packed[ws].twin[i];
        if (tw_bits == kInvalidIndex || !(tw_bits & kMeshLower)) continue;  // boundary, or done by the twin
        const Index tw = tw_bits & ~kMeshLower;
        const Index wg = tw / 3;
        const int j = int(tw % 3);
        const Complex d_f = edge_of(ws, i), d_g = edge_of(wg, j);
        Complex rho = d_g * std::conj(d_f);
        const double r = std::abs(rho);
        rho = r > 0 ? rho / r : Complex{1.0, 0.0};
        const Complex back = std::conj(rho);
        const double angle = principal_angle(rho);
        // Stored for the lower slot halfedge's direction: rho (and its angle) if that is
        // this face's, else the twin's, conj(rho) and conjugate_angle (walk.h).
        const bool lower = 3 * ws + Index(i) < tw;
        const Complex canon = lower ? rho : back;
        const double canon_angle = lower ? angle : conjugate_angle(angle, back);
        std::uint64_t bits;
        std::memcpy(&bits, &canon_angle, sizeof bits);
        PackedWalkFace& L = packed[lower ? ws : wg];
        PackedWalkFace& H = packed[lower ? wg : ws];
        const int il = lower ? i : j, ih = lower ? j : i;
        L.half[il] = canon.real(), L.angle_half[il] = std::uint32_t(bits >> 32);
        H.half[ih] = canon.imag(), H.angle_half[ih] = std::uint32_t(bits);
      }
    }
  });
  // Pass 3, in the mesh's order: omega, the mesh face of each slot, and the twins without
  // the bit.
  for_blocks(nf, [&](Index begin, Index end) {
    for (Index f = begin; f < end; ++f) {
      const Index ws = slot[f];
      PackedWalkFace& w = packed[ws];
      // omega = L B_f / m (docs/model.md section 4); the face mean for linear / galerkin
      // too, where it is only used as a scale.
      w.omega = disk.spin_momentum * field.face_mean(f) / disk.mass;
      // An orbit radius beyond 1e290 |v| is a straight line to every digit; flushing such
      // omega to 0 keeps 1/omega finite where it is used.
      if (std::abs(w.omega) < 1e-290) w.omega = 0;
      face_of_slot[ws] = f;
      for (Index& tw : w.twin)
        if (tw != kInvalidIndex) tw &= ~kMeshLower;
    }
  });
  // The field is read no more: a consumed one's values (F doubles, on huge pages) hold
  // the lookahead from here on.
  if (consume != nullptr) {
    s.ahead_ = consume->take_values();
    s.ahead_.resize(nf);
  } else {
    resize_huge(s.ahead_, nf);
  }
  s.fill_lookahead();
  return s;
}

}  // namespace gg
