#include "mesh/edge_table.h"

#include <algorithm>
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
  std::vector<Index> bucket(nh);
  {
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for (std::size_t h = 0; h < nh; ++h) {
      const Index a = corner_tail(soup, Index(h)), b = corner_head(soup, Index(h));
      bucket[fill[std::min(a, b)]++] = Index(h);
    }
  }

  EdgeTable t;
  t.corner_edge.assign(nh, kInvalidIndex);
  t.corners.reserve(nh);
  t.offsets.reserve(nh / 2 + 2);
  t.ends.reserve(nh / 2 + 1);
  auto other = [&](Index h) {
    return std::max(corner_tail(soup, h), corner_head(soup, h));
  };
  for (std::size_t v = 0; v < nv; ++v) {
    Index* first = bucket.data() + start[v];
    Index* last = bucket.data() + start[v + 1];
    // Buckets hold about six halfedges: an insertion sort by the other endpoint, with
    // the halfedge index as tie-break so the corner order is deterministic.
    for (Index* i = first + 1; i < last; ++i) {
      const Index x = *i;
      const Index kx = other(x);
      Index* j = i;
      while (j > first && (other(*(j - 1)) > kx || (other(*(j - 1)) == kx && *(j - 1) > x))) {
        *j = *(j - 1);
        --j;
      }
      *j = x;
    }
    for (Index* i = first; i < last;) {
      const Index w = other(*i);
      const Index e = Index(t.ends.size());
      t.ends.push_back({Index(v), w});
      t.offsets.push_back(Index(t.corners.size()));
      for (; i < last && other(*i) == w; ++i) {
        t.corners.push_back(*i);
        t.corner_edge[*i] = e;
      }
    }
  }
  t.offsets.push_back(Index(t.corners.size()));
  return t;
}

}  // namespace gg
