#include "mesh/edge_table.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

#include "io/huge_pages.h"

namespace gg {

EdgeTable EdgeTable::build(const TriangleSoup& soup) {
  const std::size_t nv = soup.positions.size();
  const std::size_t nh = soup.triangles.size() * 3;
  if (nh >= kInvalidIndex) throw std::length_error("too many faces for 32-bit indices");

  // Bucket corner halfedges by their smaller endpoint (counting sort), straight into
  // `corners`: start[v] counts, then (shifted) is where bucket v begins. Within a bucket
  // the halfedges are sorted by (other endpoint, halfedge index), which makes the
  // corners of each edge contiguous, in a deterministic order. (The other endpoint is
  // looked up again from the triangles rather than stored beside each halfedge: that
  // 8-byte-per-halfedge array cost more in first-touched memory than the lookups,
  // which go to faces around one vertex, near each other in any file with locality.)
  EdgeTable t;
  std::vector<Index> start;
  reserve_huge(start, nv + 2);
  start.assign(nv + 2, 0);
  const Triangle* tri = soup.triangles.data();
  const std::size_t nf = soup.triangles.size();
  for (std::size_t f = 0; f < nf; ++f) {
    const Index a = tri[f][0], b = tri[f][1], c = tri[f][2];
    ++start[std::min(a, b) + 2];
    ++start[std::min(b, c) + 2];
    ++start[std::min(c, a) + 2];
  }
  for (std::size_t v = 0; v < nv; ++v) start[v + 2] += start[v + 1];
  // Now start[v + 1] is where bucket v begins; filling advances it to where it ends,
  // which leaves start[v] = begin of bucket v.
  reserve_huge(t.corners, nh);
  t.corners.resize(nh);
  for (std::size_t f = 0; f < nf; ++f) {
    const Index a = tri[f][0], b = tri[f][1], c = tri[f][2];
    const Index h = Index(3 * f);
    t.corners[start[std::min(a, b) + 1]++] = h;
    t.corners[start[std::min(b, c) + 1]++] = h + 1;
    t.corners[start[std::min(c, a) + 1]++] = h + 2;
  }

  reserve_huge(t.corner_edge, nh);
  t.corner_edge.resize(nh);
  t.offsets.reserve(nh / 2 + 2);
  advise_huge_pages(t.offsets.data(), t.offsets.capacity() * sizeof(Index));
  auto other_end = [&](Index h, Index v) {
    const Index x = corner_tail(soup, h), y = corner_head(soup, h);
    return x == v ? y : x;
  };
  std::uint64_t keys[64];
  std::vector<std::uint64_t> big_keys;  // buckets of more than 64 halfedges (rare)
  for (std::size_t v = 0; v < nv; ++v) {
    const std::size_t first = start[v], last = start[v + 1];
    if (first == last) continue;
    const std::size_t m = last - first;
    std::uint64_t* key = keys;
    if (m > 64) {
      big_keys.resize(m);
      key = big_keys.data();
    }
    // (other endpoint, halfedge) packed into one 64-bit key per halfedge.
    for (std::size_t i = 0; i < m; ++i) {
      const Index h = t.corners[first + i];
      key[i] = (std::uint64_t(other_end(h, Index(v))) << 32) | h;
    }
    if (m <= 64) {
      // Buckets hold about six entries: insertion sort.
      for (std::size_t i = 1; i < m; ++i) {
        const std::uint64_t x = key[i];
        std::size_t j = i;
        while (j > 0 && key[j - 1] > x) {
          key[j] = key[j - 1];
          --j;
        }
        key[j] = x;
      }
    } else {
      std::sort(key, key + m);
    }
    for (std::size_t i = 0; i < m;) {
      const Index w = Index(key[i] >> 32);
      const Index e = Index(t.offsets.size());
      t.offsets.push_back(Index(first + i));
      for (; i < m && Index(key[i] >> 32) == w; ++i) {
        const Index h = Index(key[i] & 0xFFFFFFFFu);
        t.corners[first + i] = h;
        t.corner_edge[h] = e;
      }
    }
  }
  t.offsets.push_back(Index(nh));
  return t;
}

}  // namespace gg
