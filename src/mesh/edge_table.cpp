#include "mesh/edge_table.h"

#include <algorithm>
#include <cstdint>
#include <stdexcept>

namespace gg {

EdgeTable EdgeTable::build(const TriangleSoup& soup) {
  const std::size_t nv = soup.positions.size();
  const std::size_t nh = soup.triangles.size() * 3;
  if (nh >= kInvalidIndex) throw std::length_error("too many faces for 32-bit indices");

  // Bucket corner halfedges by their smaller endpoint (counting sort).
  std::vector<Index> start(nv + 1, 0);
  for (std::size_t h = 0; h < nh; ++h) {
    const Index a = corner_tail(soup, Index(h)), b = corner_head(soup, Index(h));
    ++start[std::min(a, b) + 1];
  }
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  // Each entry packs (other endpoint, halfedge) into one 64-bit key, so sorting a
  // bucket compares plain integers in contiguous memory, and ties break by halfedge
  // index (a deterministic corner order).
  std::vector<std::uint64_t> bucket(nh);
  {
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for (std::size_t h = 0; h < nh; ++h) {
      const Index a = corner_tail(soup, Index(h)), b = corner_head(soup, Index(h));
      bucket[fill[std::min(a, b)]++] = (std::uint64_t(std::max(a, b)) << 32) | std::uint64_t(h);
    }
  }

  EdgeTable t;
  t.corner_edge.resize(nh);
  t.corners.resize(nh);
  t.offsets.reserve(nh / 2 + 2);
  t.ends.reserve(nh / 2 + 1);
  std::size_t k = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    std::uint64_t* first = bucket.data() + start[v];
    std::uint64_t* last = bucket.data() + start[v + 1];
    // (Empty buckets skipped: `first + 1` would point past the end, or offset a null
    // data() when there are no faces at all; UBSan, fuzz_ply.)
    if (first == last) continue;
    // Buckets hold about six entries: insertion sort.
    for (std::uint64_t* i = first + 1; i < last; ++i) {
      const std::uint64_t x = *i;
      std::uint64_t* j = i;
      while (j > first && *(j - 1) > x) {
        *j = *(j - 1);
        --j;
      }
      *j = x;
    }
    for (std::uint64_t* i = first; i < last;) {
      const Index w = Index(*i >> 32);
      const Index e = Index(t.ends.size());
      t.ends.push_back({Index(v), w});
      t.offsets.push_back(Index(k));
      for (; i < last && Index(*i >> 32) == w; ++i) {
        const Index h = Index(*i & 0xFFFFFFFFu);
        t.corners[k++] = h;
        t.corner_edge[h] = e;
      }
    }
  }
  t.offsets.push_back(Index(k));
  return t;
}

}  // namespace gg
