// Large buffers backed by transparent huge pages. On this project's machines (and many
// VMs) first-touching fresh memory costs more than everything else an import does:
// filling the 94 MB position array of a 1.3M-face STL took 0.5-1.1 s page by page and
// 0.05-0.1 s with MADV_HUGEPAGE (THP is in "madvise" mode there). So the big arrays of
// import and weld are reserved first, advised, and only then written.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace gg {

// Asks for huge pages on the whole 2 MB pages inside [p, p + bytes). A hint only:
// errors are ignored, small ranges left alone.
inline void advise_huge_pages([[maybe_unused]] const void* p, [[maybe_unused]] std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  if (bytes < 2 * kHuge) return;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kHuge - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
}

// v.reserve(n), with the new (still untouched) storage advised for huge pages.
template <class T>
void reserve_huge(std::vector<T>& v, std::size_t n) {
  if (n <= v.capacity()) return;
  v.reserve(n);
  advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

// Keeps freed large blocks in the process's heap for the next allocation instead of
// giving them back to the kernel. A load allocates and frees its temporaries one after
// the other (file bytes, weld table, edge table, union-finds, the mesh's arrays), each
// 2-30 MB: by default glibc maps each with mmap and unmaps it on free, and the kernel
// zeroes every fresh page again (clear_page was 18% of `info` on a 1.31M-face PLY).
// With this, `info` takes 12-20% less CPU time for about 5 MB more peak resident
// (tools/bench/import_vs_assimp.sh). Process-wide: called by the command line (not by
// the library, whose users may want their allocator left alone). glibc only; elsewhere
// nothing.
inline void keep_freed_memory_for_reuse() {
#if defined(__GLIBC__)
  ::mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's maximum: blocks below 32 MB from the heap
  ::mallopt(M_TRIM_THRESHOLD, 1 << 30);   // never shrink the heap below the top 1 GB
#endif
}

// Gives the heap's free pages back to the kernel (glibc's malloc_trim) after a build has
// freed `freed_bytes` of temporaries and before it writes large new arrays. Without it the
// freed pages stay resident beside the new ones, adding to the peak: the heap keeps them
// for reuse (keep_freed_memory_for_reuse), and blocks above 32 MB, the walk's records
// among them, are always mapped afresh, never taken from them. `simulate` on 1.31M faces
// peaked 35 MB higher so (docs/performance.md, "Third pass"). Below 16 MB of
// temporaries, nothing (the trim walks the heap's free blocks: not worth it for small
// builds repeated in a loop).
inline void release_freed_memory([[maybe_unused]] std::size_t freed_bytes) {
#if defined(__GLIBC__)
  if (freed_bytes >= (std::size_t(16) << 20)) ::malloc_trim(0);
#endif
}

}  // namespace gg
