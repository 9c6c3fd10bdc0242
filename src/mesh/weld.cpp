// Welding of duplicated vertices: exact (bit-identical) or within a tolerance.
// Both passes are linear in the number of vertices: a flat open-addressing hash table
// keyed on the coordinates' bit patterns (exact) or on grid cells of size `tolerance`
// (tolerance mode, checking the 27 neighbouring cells). std::unordered_map would cost
// one allocation per vertex; at 3.9M STL corners that is most of the load time.
#include "mesh/weld.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/huge_pages.h"

namespace gg {
namespace {

inline std::uint64_t mix64(std::uint64_t h) {
  // splitmix64 finaliser: a good avalanche for bit patterns of doubles.
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebULL;
  h ^= h >> 31;
  return h;
}

inline std::uint64_t hash3(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  std::uint64_t h = mix64(a + 0x9e3779b97f4a7c15ULL);
  h = mix64(h ^ (b + 0x632be59bd9b4e019ULL));
  h = mix64(h ^ (c + 0x85ebca6b27d4eb4fULL));
  return h;
}

// A cheaper hash of three coordinates' bits for the exact pass (its table is looked up
// once per vertex, the full hash3 cost a third of the pass): three multiplications by
// odd constants, then one splitmix-style fold. Slots are taken from the low bits.
inline std::uint64_t hash_bits3(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  std::uint64_t h = a * 0x9e3779b97f4a7c15ULL;
  h ^= (b * 0xc2b2ae3d27d4eb4fULL) >> 7;
  h ^= (c * 0x165667b19e3779f9ULL) >> 13;
  h ^= h >> 31;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 29;
  return h;
}

// Bit pattern of a coordinate with -0.0 folded onto +0.0 (x + 0.0 does exactly that).
inline std::uint64_t coordinate_bits(double x) { return std::bit_cast<std::uint64_t>(x + 0.0); }

std::size_t table_size_for(std::size_t n) {
  std::size_t size = 16;
  while (size < 2 * n) size <<= 1;
  return size;
}

void remap_triangles(TriangleSoup& soup, const std::vector<Index>& new_index) {
  const std::size_t n = new_index.size();
  for (Triangle& t : soup.triangles)
    for (Index& i : t)
      if (i < n) i = new_index[i];  // out-of-range indices stay out of range for validation
}

// One pass: vertex v either matches an earlier kept vertex (same bits) or is kept as
// new vertex `kept`, written in place to positions[kept] (kept <= v, so only vertices
// already visited are overwritten). The table stores new indices and grows by doubling
// at load 1/2, so its size follows the number of distinct positions, not of corners
// (650k, not 3.9M, for a 1.3M-face STL: 8 MB instead of 32 MB of random access).
// Returns new_index[old vertex].
std::vector<Index> weld_exact_pass(std::vector<Vec3>& positions) {
  const std::size_t n = positions.size();
  std::vector<Index> new_index;
  reserve_huge(new_index, n);
  new_index.resize(n);
  // Sized for every vertex being distinct (OBJ, PLY, OFF: no growth) up to 2M vertices;
  // beyond, for a closed mesh's share of distinct corners (n / 6), growing from there.
  std::size_t size = table_size_for(n <= (std::size_t(1) << 21) ? n : n / 6);
  std::vector<Index> table;
  reserve_huge(table, table_size_for(n));  // address space only: growing never reallocates
  table.resize(size, kInvalidIndex);
  // A small direct-mapped cache of recently seen positions in front of the table: an
  // STL repeats a corner in neighbouring triangles, so most lookups hit this L2-sized
  // array instead of missing the cache on the big table.
  struct RecentEntry {
    std::uint64_t hash = 0;
    Index index = kInvalidIndex;
  };
  constexpr std::size_t kRecent = std::size_t(1) << 14;
  std::vector<RecentEntry> recent(kRecent);
  auto key_hash = [](const Vec3& p) {
    return hash_bits3(coordinate_bits(p.x), coordinate_bits(p.y), coordinate_bits(p.z));
  };
  std::size_t kept = 0;
  for (std::size_t v = 0; v < n; ++v) {
    const Vec3 p = positions[v];
    if (!is_finite(p)) {  // NaN / Inf never merged, never entered in the table
      positions[kept] = p;
      new_index[v] = Index(kept++);
      continue;
    }
    const std::uint64_t bx = coordinate_bits(p.x), by = coordinate_bits(p.y), bz = coordinate_bits(p.z);
    const std::uint64_t h = hash_bits3(bx, by, bz);
    auto same = [&](Index u) {
      const Vec3& q = positions[u];
      return coordinate_bits(q.x) == bx && coordinate_bits(q.y) == by && coordinate_bits(q.z) == bz;
    };
    RecentEntry& recent_entry = recent[(h >> 40) & (kRecent - 1)];
    if (recent_entry.index != kInvalidIndex && recent_entry.hash == h && same(recent_entry.index)) {
      new_index[v] = recent_entry.index;
      continue;
    }
    std::size_t mask = size - 1;
    std::size_t slot = h & mask;
    bool found = false;
    for (Index u; (u = table[slot]) != kInvalidIndex; slot = (slot + 1) & mask) {
      if (same(u)) {
        new_index[v] = u;
        found = true;
        break;
      }
    }
    if (found) {
      recent_entry = {h, new_index[v]};
      continue;
    }
    positions[kept] = p;
    table[slot] = Index(kept);
    recent_entry = {h, Index(kept)};
    new_index[v] = Index(kept++);
    if (2 * kept > size) {  // grow: re-insert the finite kept vertices
      size *= 2;
      mask = size - 1;
      std::fill(table.begin(), table.end(), kInvalidIndex);
      table.resize(size, kInvalidIndex);
      for (std::size_t k = 0; k < kept; ++k) {
        if (!is_finite(positions[k])) continue;
        std::size_t s = key_hash(positions[k]) & mask;
        while (table[s] != kInvalidIndex) s = (s + 1) & mask;
        table[s] = Index(k);
      }
    }
  }
  positions.resize(kept);
  // Give back the merged vertices' storage (an unwelded STL's soup: 94 MB for 15.7 MB
  // kept at 1.31M faces); the copy costs less than keeping it resident.
  if (positions.capacity() > kept + kept / 4 + 1024) positions.shrink_to_fit();
  return new_index;
}

WeldResult weld_exact(TriangleSoup& soup) {
  WeldResult result;
  result.vertices_before = soup.positions.size();
  remap_triangles(soup, weld_exact_pass(soup.positions));
  result.vertices_after = soup.positions.size();
  return result;
}

// Grid cell of a coordinate, clamped so that absurd coordinates / tolerance ratios stay
// representable (clamped cells only get crowded; distances are still checked exactly).
inline std::int64_t cell_of(double x, double tolerance) {
  const double c = std::floor(x / tolerance);
  constexpr double kLimit = 4.0e18;
  if (c > kLimit) return std::int64_t(kLimit);
  if (c < -kLimit) return -std::int64_t(kLimit);
  return std::int64_t(c);
}

// The lower of the two cells per axis that the ball of radius cell/2 around x meets.
inline std::int64_t lower_neighbour(double x, double cell, std::int64_t c) {
  const double fraction = x / cell - double(c);  // in [0, 1) up to rounding (and clamping)
  return fraction < 0.5 ? c - 1 : c;
}

// |p - q| < tolerance, without squaring the tolerance (1e-300^2 underflows to 0) or the
// difference (1e300^2 overflows): every component is first compared, then scaled.
inline bool closer_than(const Vec3& p, const Vec3& q, double tolerance) {
  const Vec3 d = p - q;
  if (!(std::abs(d.x) < tolerance && std::abs(d.y) < tolerance && std::abs(d.z) < tolerance)) return false;
  return norm2(d / tolerance) < 1.0;
}

// Exact duplicates are collapsed first (same result: a later copy of a position has the
// same earliest representative within the tolerance as its first copy, because every
// representative created in between comes later in file order), so the 27-cell search
// runs over distinct positions only.
WeldResult weld_tolerance(TriangleSoup& soup, double tolerance) {
  WeldResult result;
  result.vertices_before = soup.positions.size();
  std::vector<Index> exact_index = weld_exact_pass(soup.positions);
  std::vector<Vec3>& positions = soup.positions;
  const std::size_t n = positions.size();
  // Cells hold the cluster representatives (vertices not merged into an earlier one),
  // chained through `next`, by their new index. Cell size = 2 tolerance, so every point
  // closer than `tolerance` to p lies in one of 8 cells (2 per axis) instead of the 27
  // a cell size of `tolerance` needs: the lookups are cache misses, so fewer is faster.
  const double cell = 2 * tolerance;
  struct Cell {
    std::int64_t i, j, k;
    Index head;  // kInvalidIndex: empty slot
  };
  const std::size_t size = table_size_for(n);
  const std::size_t mask = size - 1;
  std::vector<Cell> table;
  reserve_huge(table, size);
  table.resize(size, Cell{0, 0, 0, kInvalidIndex});
  std::vector<Index> next, new_index;
  reserve_huge(next, n);
  next.resize(n, kInvalidIndex);
  reserve_huge(new_index, n);
  new_index.resize(n);

  auto find_slot = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    std::size_t slot = hash3(std::uint64_t(i), std::uint64_t(j), std::uint64_t(k)) & mask;
    while (table[slot].head != kInvalidIndex &&
           !(table[slot].i == i && table[slot].j == j && table[slot].k == k))
      slot = (slot + 1) & mask;
    return slot;  // the cell's slot, or the empty slot where it would go
  };

  std::size_t kept = 0;
  for (std::size_t v = 0; v < n; ++v) {
    const Vec3 p = positions[v];
    if (!is_finite(p)) {
      positions[kept] = p;
      new_index[v] = Index(kept++);
      continue;
    }
    const std::int64_t ci = cell_of(p.x, cell), cj = cell_of(p.y, cell), ck = cell_of(p.z, cell);
    // The ball of radius tolerance = cell/2 around p meets two cells per axis: p's own
    // and the neighbour on the side of the nearer cell wall.
    const std::int64_t li = lower_neighbour(p.x, cell, ci), lj = lower_neighbour(p.y, cell, cj),
                       lk = lower_neighbour(p.z, cell, ck);
    Index best = kInvalidIndex;  // the earliest representative within the tolerance
    for (std::int64_t di = 0; di <= 1; ++di)
      for (std::int64_t dj = 0; dj <= 1; ++dj)
        for (std::int64_t dk = 0; dk <= 1; ++dk) {
          const std::size_t slot = find_slot(li + di, lj + dj, lk + dk);
          for (Index r = table[slot].head; r != kInvalidIndex; r = next[r])
            if (r < best && closer_than(positions[r], p, tolerance)) best = r;
        }
    if (best != kInvalidIndex) {
      new_index[v] = best;
      continue;
    }
    // Representatives are numbered in order, so "earliest" is "smallest new index".
    const Index r = Index(kept++);
    positions[r] = p;
    new_index[v] = r;
    const std::size_t slot = find_slot(ci, cj, ck);
    if (table[slot].head == kInvalidIndex) table[slot] = Cell{ci, cj, ck, kInvalidIndex};
    next[r] = table[slot].head;
    table[slot].head = r;
  }
  positions.resize(kept);
  for (Index& i : exact_index) i = new_index[i];
  remap_triangles(soup, exact_index);
  result.vertices_after = soup.positions.size();
  return result;
}

// Hash of a float32 triple's (folded) bits: two multiplications and a fold; the slot is
// taken from the low bits after the fold mixes the high ones down.
inline std::uint64_t hash_f32(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  std::uint64_t h = (std::uint64_t(x) | (std::uint64_t(y) << 32)) * 0x9e3779b97f4a7c15ULL;
  h ^= (std::uint64_t(z) + 0x632be59bd9b4e019ULL) * 0xc2b2ae3d27d4eb4fULL;
  h ^= h >> 29;
  h *= 0xbf58476d1ce4e5b9ULL;
  h ^= h >> 32;
  return h;
}

inline std::uint32_t load_u32_le(const char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  if constexpr (std::endian::native == std::endian::big) v = __builtin_bswap32(v);
  return v;
}

}  // namespace

WeldResult weld_float32_triangles(const char* first, std::size_t faces, std::size_t face_stride, TriangleSoup& out) {
  const std::size_t n = 3 * faces;
  if (out.positions.size() + n >= std::size_t(kInvalidIndex))
    throw InputError("too many vertices to weld: " + std::to_string(out.positions.size() + n));
  WeldResult result;
  result.vertices_before = n;
  std::vector<Vec3>& positions = out.positions;
  std::vector<Triangle>& triangles = out.triangles;
  const std::size_t base = positions.size();
  // A closed mesh has about F/2 vertices (n/6): reserved with a little slack so that a
  // sphere's F/2 + 2 does not double the array; soups grow by doubling.
  reserve_huge(positions, base + n / 6 + n / 64 + 64);
  reserve_huge(triangles, triangles.size() + faces);
  // The table holds the folded key beside the new index, so a probe compares in the
  // slot it lands on (one cache miss, not two). It grows by doubling at load 3/4 and
  // is rehashed from itself.
  struct Entry {
    std::uint32_t x, y, z;
    Index index;  // kInvalidIndex: empty
  };
  // Sized for a closed mesh's n / 6 distinct corners at load <= 3/4 (linear probing
  // stays short there, and most lookups end in `recent` first): 16 MB, not 32, for
  // 1.31M faces, while the file's bytes are still resident beside it.
  std::size_t size = 16;
  while (4 * (n / 6 + 64) > 3 * size && size < (std::size_t(1) << 30)) size <<= 1;
  std::vector<Entry> table;
  reserve_huge(table, size);
  table.assign(size, Entry{0, 0, 0, kInvalidIndex});
  std::size_t mask = size - 1;
  // Recently seen corners, direct-mapped (64 KB): an STL repeats a corner in the
  // neighbouring triangles, most lookups end here.
  constexpr std::size_t kRecent = std::size_t(1) << 12;
  std::vector<Entry> recent(kRecent, Entry{0, 0, 0, kInvalidIndex});
  std::size_t kept = 0;
  auto fold = [](std::uint32_t b) { return b == 0x80000000u ? 0u : b; };  // -0 -> +0
  auto widen = [](std::uint32_t b) { return double(std::bit_cast<float>(b)); };
  for (std::size_t f = 0; f < faces; ++f) {
    const char* c = first + f * face_stride;
    Triangle t;
    for (int k = 0; k < 3; ++k, c += 12) {
      const std::uint32_t bx = load_u32_le(c), by = load_u32_le(c + 4), bz = load_u32_le(c + 8);
      constexpr std::uint32_t kExponent = 0x7f800000u;
      if ((bx & kExponent) == kExponent || (by & kExponent) == kExponent || (bz & kExponent) == kExponent) {
        positions.push_back(Vec3{widen(bx), widen(by), widen(bz)});  // NaN / Inf: never merged
        t[k] = Index(base + kept++);
        continue;
      }
      const std::uint32_t x = fold(bx), y = fold(by), z = fold(bz);
      const std::uint64_t h = hash_f32(x, y, z);
      Entry& r = recent[(h >> 40) & (kRecent - 1)];
      if (r.index != kInvalidIndex && r.x == x && r.y == y && r.z == z) {
        t[k] = r.index;
        continue;
      }
      std::size_t slot = h & mask;
      while (table[slot].index != kInvalidIndex && !(table[slot].x == x && table[slot].y == y && table[slot].z == z))
        slot = (slot + 1) & mask;
      Index index = table[slot].index;
      if (index == kInvalidIndex) {
        index = Index(base + kept++);
        table[slot] = Entry{x, y, z, index};
        positions.push_back(Vec3{widen(bx), widen(by), widen(bz)});
        if (4 * kept > 3 * size) {  // grow at load 3/4: re-insert from the old table
          std::vector<Entry> old;
          old.swap(table);
          size *= 2;
          mask = size - 1;
          reserve_huge(table, size);
          table.assign(size, Entry{0, 0, 0, kInvalidIndex});
          for (const Entry& e : old) {
            if (e.index == kInvalidIndex) continue;
            std::size_t s = hash_f32(e.x, e.y, e.z) & mask;
            while (table[s].index != kInvalidIndex) s = (s + 1) & mask;
            table[s] = e;
          }
        }
      }
      r = Entry{x, y, z, index};
      t[k] = index;
    }
    triangles.push_back(t);
  }
  result.vertices_after = kept;
  return result;
}

WeldResult weld_vertices(TriangleSoup& soup, double tolerance) {
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance))
    throw InputError("weld tolerance must be a finite number >= 0, got " + std::to_string(tolerance));
  if (soup.positions.size() >= std::size_t(kInvalidIndex))
    throw InputError("too many vertices to weld: " + std::to_string(soup.positions.size()));
  return tolerance == 0.0 ? weld_exact(soup) : weld_tolerance(soup, tolerance);
}

}  // namespace gg
