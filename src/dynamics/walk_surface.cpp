// WalkSurface::build: the walk's packed per-face records in their locality order
// (docs/performance.md, "The walk's memory"). Kept apart from the walk loop (walk.cpp).
#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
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

// Pass 1 writes each record whole, in the mesh's order, to slots scattered over memory no
// core has read: stored through the caches, each record's two lines would first be read
// from memory (and those pages were just zeroed by the kernel) only to be overwritten.
// Streaming stores skip that read: the set-up 0.86-0.93 of the time (docs/performance.md,
// "Eighth pass"). The same bytes land either way; stream_fence() makes them visible to the
// other threads before the block's task ends.
inline void stream_record(PackedWalkFace* to, const PackedWalkFace& from) {
#if defined(__SSE2__)
  const __m128i* src = reinterpret_cast<const __m128i*>(&from);
  __m128i* dst = reinterpret_cast<__m128i*>(to);
  for (int k = 0; k < int(sizeof(PackedWalkFace) / sizeof(__m128i)); ++k) _mm_stream_si128(dst + k, _mm_load_si128(src + k));
#else
  *to = from;
#endif
}
inline void stream_fence() {
#if defined(__SSE2__)
  _mm_sfence();
#endif
}

template <class T>
void resize_huge(Uninit<T>& v, std::size_t n) {
  v.reserve(n);
  advise_huge_pages(v.data(), v.capacity() * sizeof(T));
  v.resize(n);  // no fill
}

// The locality order of the walk's arrays (docs/performance.md, "The walk's memory"): faces
// sorted by the Morton code of their centroids in the bounding box, ties by the mesh's
// index. A path's next face is then usually a few records away, on the same huge page.
// Each face is one 64-bit word, its Morton code above its mesh index: sorting the words
// sorts by code, then index. The index takes the bits F - 1 needs (21 at 1.31M faces, 24 at
// 10M), the code the rest, in whole bits per axis (b = 14 at 1.31M faces, 13 at 10M, at most
// 21, at least 11 for the walk's 715M faces): cells 1/2^b of the box wide, smaller than a
// face of any mesh with fewer than about (2^b)^2 faces spread over its box (about 30 cells
// per edge on the 1.31M-face ellipsoid of the benchmarks, 6 on the 10.24M-face torus). A
// least-significant-digit radix sort of the code's bits in three or four digits of at most
// 14 bits (16,384 buckets: the counts and the write front stay in the core's caches). The result is the only order of distinct words, whatever the
// schedule or the number of chunks. (Until the eighth pass: 21 bits per axis, the code and
// the index in separate arrays, four passes of 16 bits; the whole set-up takes 0.94 of its
// time with this sort, and the wander's slots are as near each other as they were:
// docs/performance.md, "Eighth pass".)
// slot[f]: the slot of face f. scratch: room for 2 F words, which the sort overwrites (the
// records' storage, not yet written: so the sort takes no memory of its own, and the pages
// it touches first are the records', not 21 MB more at 1.31M faces that the kernel would
// clear and the heap then give back).
using ScratchWord [[gnu::may_alias]] = std::uint64_t;
Slots morton_slots(const HalfedgeMesh& mesh, ScratchWord* scratch) {
  const Index nf = mesh.num_faces();
  const auto pos = mesh.positions();
  const auto tris = mesh.triangles();
  constexpr double inf = std::numeric_limits<double>::infinity();
  Vec3 lo{inf, inf, inf}, hi{-inf, -inf, -inf};
  for (const Vec3& p : pos) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const int index_bits = std::max(1, int(std::bit_width(std::uint64_t(nf > 0 ? nf - 1 : 0))));
  const int axis_bits = std::min(21, (64 - index_bits) / 3);
  const std::uint64_t axis_max = (std::uint64_t(1) << axis_bits) - 1;
  const double extent = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
  const double scale = extent > 0 && std::isfinite(extent) ? double(axis_max) / (3.0 * extent) : 0.0;
  auto spread = [](std::uint64_t x) {  // up to 21 bits -> every third bit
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
    return std::uint64_t(q > 0 ? std::min(q, double(axis_max)) : 0.0);
  };
  const int code_bits = 3 * axis_bits;
  const int digits = (code_bits + 13) / 14;
  const int digit_bits = (code_bits + digits - 1) / digits;
  const Index buckets = Index(1) << digit_bits;
  const std::uint64_t digit_mask = buckets - 1;
  const std::uint64_t index_mask = (std::uint64_t(1) << index_bits) - 1;
  Slots slot;
  resize_huge(slot, nf);
  ScratchWord* w0 = scratch;
  ScratchWord* w1 = scratch + nf;
  for_blocks(nf, [&](Index begin, Index end) {
    for (Index f = begin; f < end; ++f) {
      const Triangle& t = tris[f];
      const Vec3 c = pos[t[0]] + pos[t[1]] + pos[t[2]];
      const std::uint64_t code =
          spread(quantize(c.x, lo.x)) | spread(quantize(c.y, lo.y)) << 1 | spread(quantize(c.z, lo.z)) << 2;
      w0[f] = code << index_bits | f;
    }
  });
  // scatter moves positions [begin, end) of w0 by digit d to w1, c holding where each
  // bucket's next one goes; the last digit writes each face's slot instead of moving it.
  Index* const out = slot.data();
  auto scatter = [&](int d, Index begin, Index end, Index* const c) {
    const int shift = index_bits + d * digit_bits;
    const ScratchWord* const from = w0;
    ScratchWord* const to = w1;
    if (d == digits - 1) {
      for (Index i = begin; i < end; ++i) out[from[i] & index_mask] = c[(from[i] >> shift) & digit_mask]++;
    } else {
      for (Index i = begin; i < end; ++i) to[c[(from[i] >> shift) & digit_mask]++] = from[i];
    }
  };
  const int chunks = nf >= 4 * buckets ? std::max(1, tbb::this_task_arena::max_concurrency()) : 1;
  if (chunks == 1) {
    // One thread: every digit's histogram from one read of the words.
    std::vector<Index> count(std::size_t(digits) * buckets, 0);
    for (Index f = 0; f < nf; ++f) {
      const std::uint64_t k = w0[f] >> index_bits;
      for (int d = 0; d < digits; ++d) ++count[std::size_t(d) * buckets + ((k >> (d * digit_bits)) & digit_mask)];
    }
    for (int d = 0; d < digits; ++d) {
      Index sum = 0;
      for (Index* c = count.data() + std::size_t(d) * buckets, *e = c + buckets; c != e; ++c) {
        const Index n = *c;
        *c = sum;
        sum += n;
      }
      scatter(d, 0, nf, count.data() + std::size_t(d) * buckets);
      std::swap(w0, w1);
    }
  } else {
    // Several: each pass histograms and scatters contiguous chunks of positions in
    // parallel, chunk c's elements of a bucket placed after those of chunks before it (so
    // the pass is as stable as the serial one, and the result the same).
    std::vector<Index> count(std::size_t(chunks) * buckets);
    auto chunk_begin = [&](int c) { return Index(std::uint64_t(nf) * unsigned(c) / unsigned(chunks)); };
    for (int d = 0; d < digits; ++d) {
      const int shift = index_bits + d * digit_bits;
      tbb::parallel_for(0, chunks, [&](int c) {
        Index* const n = count.data() + std::size_t(c) * buckets;
        std::fill(n, n + buckets, Index(0));
        for (Index i = chunk_begin(c), e = chunk_begin(c + 1); i < e; ++i) ++n[(w0[i] >> shift) & digit_mask];
      });
      Index sum = 0;
      for (Index bucket = 0; bucket < buckets; ++bucket)
        for (int c = 0; c < chunks; ++c) {
          Index& x = count[std::size_t(c) * buckets + bucket];
          const Index n = x;
          x = sum;
          sum += n;
        }
      tbb::parallel_for(0, chunks, [&](int c) {
        scatter(d, chunk_begin(c), chunk_begin(c + 1), count.data() + std::size_t(c) * buckets);
      });
      std::swap(w0, w1);
    }
  }
  return slot;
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
// becomes the lookahead's storage once the records hold every omega (after pass 1); the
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
  static_assert(sizeof(PackedWalkFace) >= 2 * sizeof(std::uint64_t));
  s.frames_ = FaceFrames::without_axes(mesh, morton_slots(mesh, reinterpret_cast<ScratchWord*>(s.packed_.data() + 1)));
  // The heap's free pages back to the kernel before the records are written (for a big
  // build: release_freed_memory's threshold, with the sort's 16 bytes per face as the
  // measure of size): the sort frees little now, but what the caller freed since its last
  // trim stays resident otherwise (`simulate` on 1.31M faces peaked 0.3-1.8 MB higher).
  release_freed_memory(std::size_t(nf) * 16);
  PackedWalkFace* const packed = s.packed_.data() + 1;
  Index* const face_of_slot = s.face_of_slot_.data();
  Complex* const acceleration = s.acceleration_.data();
  double* const gravity_origin = s.gravity_origin_.data();
  const Index* const slot = s.frames_.slots().data();
  const auto pos = mesh.positions();
  const auto tris = mesh.triangles();
  // Between passes 1 and 2 each interior halfedge carries the shared edge's vector in its
  // face's frame (FaceFrames::vector_to_2d of the edge's lower halfedge in the mesh's
  // numbering, head minus tail), in bytes of the record that get their final values only
  // later: x in half[i], y's high 32 bits in angle_half[i], its low 32 bits in the words of
  // the edge directions (d2x: edges 0 and 1, d2y: edge 2), which also keep the lengths of
  // edges 1 and 2 (d1x, d1y) until the directions are divided out of them (finish_record).
  // So no frame axes are kept (48 bytes per face) and pass 2 reads no positions. Pass 1
  // writes every other field's final value (omega and face_of_slot_ among them), so the
  // field is read no more after it: a consumed field's values then hold the lookahead
  // (8 bytes per face less at the peak), which pass 2 fills beside the transports.
  auto put_edge = [&](PackedWalkFace& w, int i, Complex d) {
    std::uint64_t y;
    const double im = d.imag();
    std::memcpy(&y, &im, sizeof y);
    w.half[i] = d.real();
    w.angle_half[i] = std::uint32_t(y >> 32);
    const std::uint32_t low = std::uint32_t(y);
    double& word = i == 2 ? w.d2y : w.d2x;
    std::uint64_t both;
    std::memcpy(&both, &word, sizeof both);
    both = i == 1 ? (both & std::uint64_t(0xffffffffu)) | (std::uint64_t(low) << 32)
                  : (both & ~std::uint64_t(0xffffffffu)) | low;
    std::memcpy(&word, &both, sizeof both);
  };
  auto edge_of = [&](Index ws, int i) {
    const PackedWalkFace& w = packed[ws];
    std::uint64_t both;
    std::memcpy(&both, i == 2 ? &w.d2y : &w.d2x, sizeof both);
    const std::uint32_t low = std::uint32_t(i == 1 ? both >> 32 : both);
    const std::uint64_t y = (std::uint64_t(w.angle_half[i]) << 32) | low;
    double im;
    std::memcpy(&im, &y, sizeof im);
    return Complex(w.half[i], im);
  };
  // The edge directions, once the record's edges have been read: edge i's vector from the
  // stored corners (the subtraction pass 1's frame corners made: corner 0 is (+0, +0),
  // corner 1 (c1x, +0)) over its length, as pass 1 would have divided it.
  auto finish_record = [&](Index ws) {
    PackedWalkFace& w = packed[ws];
    const double len[2] = {w.d1x, w.d1y};
    const Complex e[2] = {Complex(w.c2x, w.c2y) - Complex(w.c1x, 0.0), Complex(0.0, 0.0) - Complex(w.c2x, w.c2y)};
    Complex dir[2];
    for (int k = 0; k < 2; ++k) dir[k] = len[k] > 0 ? e[k] / len[k] : Complex(0, 0);
    w.d1x = dir[0].real(), w.d1y = dir[0].imag();
    w.d2x = dir[1].real(), w.d2y = dir[1].imag();
  };
  // Pass 1, in the mesh's order (its arrays read in sequence, measured faster than the
  // slots' order): the frame and the face's own geometry (corners, edge lengths, gravity),
  // omega and the mesh face of the slot, the twins in slot numbering, the edges for pass
  // 2, and the largest grazing band (a max: any order, the same).
  std::atomic<std::uint64_t> max_band_bits{0};  // of a non-negative double: ordered as its bits
  for_blocks(nf, [&](Index begin, Index end) {
    double block_band = 0;
    for (Index f = begin; f < end; ++f) {
      const Index ws = slot[f];
      const Triangle& t = tris[f];
      const FaceFrame fr = face_frame(pos[t[0]], pos[t[1]], pos[t[2]]);
      PackedWalkFace w{};  // built here, then streamed to its slot (stream_record)
      const Complex* corner = fr.corner;
      w.c1x = corner[1].real();
      w.c2x = corner[2].real();
      w.c2y = corner[2].imag();
      double diameter = 0, inv_len[3], len[3];
      for (int i = 0; i < 3; ++i) {
        const Complex e = corner[(i + 1) % 3] - corner[i];
        // Edge 0 is (|e0|, +0): hypot(x, +-0) = |x| exactly (C Annex F), so no call.
        len[i] = i == 0 ? e.real() : std::abs(e);
        inv_len[i] = 1.0 / len[i];
        diameter = std::max(diameter, len[i]);
      }
      w.inv_len1 = inv_len[1], w.inv_len2 = inv_len[2];
      w.d1x = len[1], w.d1y = len[2];  // until finish_record
      for (int i = 0; i < 3; ++i) {
        const double band = std::max(1e-12, kEdgeDirectionNoise * diameter * inv_len[i]);
        if (band > block_band) block_band = band;  // NaN (a zero-length edge): left out
      }
      // omega = L B_f / m (docs/model.md section 4); the face mean for linear / galerkin
      // too, where it is only used as a scale.
      w.omega = disk.spin_momentum * field.face_mean(f) / disk.mass;
      // An orbit radius beyond 1e290 |v| is a straight line to every digit; flushing such
      // omega to 0 keeps 1/omega finite where it is used.
      if (std::abs(w.omega) < 1e-290) w.omega = 0;
      face_of_slot[ws] = f;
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
        w.twin[i] = 3 * slot[tw / 3] + tw % 3;
        // The edge vector the transport takes for both faces, head minus tail of the
        // edge's lower halfedge (halfedge 3f + i runs from corner i to corner i + 1: the
        // same positions, subtracted in the same order), in this face's frame.
        const Vec3& a = pos[t[i]];
        const Vec3& b = pos[t[(i + 1) % 3]];
        const Vec3 edge = h < tw ? b - a : a - b;
        put_edge(w, i, {dot(edge, fr.x_axis), dot(edge, fr.y_axis)});
      }
      stream_record(packed + ws, w);
    }
    stream_fence();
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
  // The field is read no more: a consumed one's values (F doubles, on huge pages) hold
  // the lookahead from here on.
  if (consume != nullptr) {
    s.ahead_ = consume->take_values();
    s.ahead_.resize(nf);
  } else {
    resize_huge(s.ahead_, nf);
  }
  double* const ahead = s.ahead_.data();
  // Pass 2, in slot order (the neighbours' records are near): the crossings, the
  // transport rotation of docs/model.md section 5 computed as FaceTransport::build
  // computes it (same expressions, same bits): each interior edge once, from the two edge
  // vectors pass 1 left, with the roles FaceTransport gives the faces (f: the face of the
  // edge's lower halfedge in the mesh's numbering). Its two halves (PackedWalkFace) go to
  // both records, over those vectors. Each edge is done at its lower slot halfedge, so a
  // record's vectors are all read once its slot is done and those of its neighbours in
  // lower slots are: then its directions are finished (finish_record) in the same sweep,
  // unless a neighbour lies outside the block (another thread may still read its vectors,
  // or, a slot lower, have read them not yet): those few wait for the blocks' end. The
  // lookahead word of each slot too (the twins are final since pass 1). Each field has one
  // reader-writer; any thread count, the same bits.
  constexpr Index kAheadSlots = 16;
  const Index nblocks = (nf + kBlock - 1) / kBlock;
  // The slots that wait, one bit each (a block's 8192 slots own whole words).
  static_assert(kBlock % 64 == 0);
  std::vector<std::uint64_t> waiting((std::size_t(nf) + 63) / 64, 0);
  tbb::parallel_for(tbb::blocked_range<Index>(0, nblocks, 1), [&](const tbb::blocked_range<Index>& r) {
    for (Index b = r.begin(); b < r.end(); ++b) {
      const Index begin = b * kBlock, end = std::min(nf, begin + kBlock);
      for (Index ws = begin; ws < end; ++ws) {
        // The neighbours in higher slots a few records on (the edges done there): in the
        // Morton order most are near, but a few are far ahead, not yet read by anyone,
        // and waiting for them was a third of this pass (perf). 16 records on (8 and 32
        // measured the same): the set-up 0.93 of the time (docs/performance.md, "Eighth
        // pass"). A hint only.
        if (ws + kAheadSlots < nf) {
          const PackedWalkFace& a = packed[ws + kAheadSlots];
          for (int i = 0; i < 3; ++i) {
            const Index tw = a.twin[i];
            if (tw == kInvalidIndex || tw / 3 <= ws + kAheadSlots) continue;
            const char* q = reinterpret_cast<const char*>(packed + tw / 3);
            __builtin_prefetch(q, 1);
            __builtin_prefetch(q + 64, 1);
          }
        }
        bool inside = true;
        for (int i = 0; i < 3; ++i) {
          const Index tw = packed[ws].twin[i];
          if (tw == kInvalidIndex) continue;
          const Index wg = tw / 3;
          const int j = int(tw % 3);
          inside &= wg >= begin && wg < end;
          if (3 * ws + Index(i) > tw) continue;  // done at the twin's slot
          // f: the face of the mesh's lower halfedge of the two (FaceTransport's).
          const bool mesh_lower = 3 * face_of_slot[ws] + Index(i) < 3 * face_of_slot[wg] + Index(j);
          const Complex d_ws = edge_of(ws, i), d_wg = edge_of(wg, j);
          const Complex d_f = mesh_lower ? d_ws : d_wg, d_g = mesh_lower ? d_wg : d_ws;
          Complex rho = d_g * std::conj(d_f);
          const double r = std::abs(rho);
          rho = r > 0 ? rho / r : Complex{1.0, 0.0};
          const Complex back = std::conj(rho);
          const double angle = principal_angle(rho);
          // Stored for the lower slot halfedge's direction (this one): rho (and its
          // angle) if f is this face, else conj(rho) and conjugate_angle (walk.h).
          const Complex canon = mesh_lower ? rho : back;
          const double canon_angle = mesh_lower ? angle : conjugate_angle(angle, back);
          std::uint64_t bits;
          std::memcpy(&bits, &canon_angle, sizeof bits);
          PackedWalkFace& L = packed[ws];
          PackedWalkFace& H = packed[wg];
          L.half[i] = canon.real(), L.angle_half[i] = std::uint32_t(bits >> 32);
          H.half[j] = canon.imag(), H.angle_half[j] = std::uint32_t(bits);
        }
        ahead[ws] = std::bit_cast<double>(lookahead_word(packed, ws));
        if (inside) finish_record(ws);
        else waiting[ws / 64] |= std::uint64_t(1) << (ws % 64);
      }
    }
  });
  tbb::parallel_for(std::size_t(0), waiting.size(), [&](std::size_t k) {
    for (std::uint64_t bits = waiting[k]; bits != 0; bits &= bits - 1)
      finish_record(Index(64 * k) + Index(std::countr_zero(bits)));
  });
  return s;
}

}  // namespace gg
