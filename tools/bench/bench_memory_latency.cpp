// The floor under the walk out of cache (docs/performance.md, "Second pass"): the time of
// one dependent read into an array of 192-byte records (the walk's PackedWalkFace size
// when this was written; 128 since the third pass, a miss of the same kind), each naming
// the next at random, so that every read waits for the one before, as a
// crossing waits for the record of its next face. Records on transparent huge pages as
// the walk's are (io/huge_pages.h). Arguments: the number of records (1,280 and 20,480 fit
// the caches; 1,310,720 is the level-8 meshes' 252 MB).
//   ns_per_read   the latency of one dependent read at that size
// BM_PageWalk (issue 16's ninth pass): the same chain, but one 64-byte line per 4 KiB page,
// every read on another page, the pages in random order: the lines themselves (one per
// page: 2.7 MB at 168 MB) fit the caches, so what grows with the size is the address
// translation, once the pages outnumber the TLB's entries. Arguments: megabytes (16: 4096
// pages; 168: the 1.31M-face records' pages) and whether the array is advised for huge
// pages (1) or not (0). Where the host maps the guest's memory in 4 KiB pages (this
// project's VM), huge pages change nothing here, and a translation missed costs more than
// the line's own miss in memory (130 against 20 ns here, of a record's 175).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include "io/huge_pages.h"

namespace {

struct alignas(64) Record {
  std::uint32_t next;
  std::uint32_t pad[47];
};
static_assert(sizeof(Record) == 192);

// 0 .. n-1 in a random order (fixed seed): chained each to the next, one cycle through all,
// so that no element is read twice before every other has been.
std::vector<std::uint32_t> random_cycle(std::size_t n) {
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::shuffle(order.begin(), order.end(), std::mt19937_64(16));
  return order;
}

// Follows the chain (next(c): the element after c) for kReads reads per iteration and
// reports ns_per_read: (reads / 1e9) per second, inverted.
template <class Next>
void time_chain(benchmark::State& state, Next next) {
  constexpr std::uint64_t kReads = 1 << 22;
  std::uint32_t c = 0;
  for (auto _ : state) {
    for (std::uint64_t k = 0; k < kReads; ++k) c = next(c);
    benchmark::DoNotOptimize(c);
  }
  state.counters["ns_per_read"] = benchmark::Counter(double(state.iterations()) * double(kReads) * 1e-9,
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_DependentRead(benchmark::State& state) {
  const std::size_t n = std::size_t(state.range(0));
  std::vector<Record> r;
  gg::reserve_huge(r, n);
  r.resize(n);
  const std::vector<std::uint32_t> order = random_cycle(n);
  for (std::size_t i = 0; i < n; ++i) r[order[i]].next = order[(i + 1) % n];
  time_chain(state, [&](std::uint32_t c) { return r[c].next; });
}
BENCHMARK(BM_DependentRead)->Arg(1280)->Arg(20480)->Arg(81920)->Arg(1310720)->Unit(benchmark::kMillisecond);

void BM_PageWalk(benchmark::State& state) {
  constexpr std::size_t kPage = 4096;
  const std::size_t pages = std::size_t(state.range(0)) * (std::size_t(1) << 20) / kPage;
  const bool huge = state.range(1) != 0;
  std::vector<std::uint32_t> a;  // one chain link every 4 KiB: one on each page
  a.reserve(pages * kPage / sizeof(std::uint32_t));
  if (huge) gg::advise_huge_pages(a.data(), a.capacity() * sizeof(std::uint32_t));
#if defined(__linux__) && defined(MADV_NOHUGEPAGE)
  else ::madvise(reinterpret_cast<void*>((reinterpret_cast<std::uintptr_t>(a.data()) + kPage - 1) & ~(kPage - 1)),
                 a.capacity() * sizeof(std::uint32_t) / kPage * kPage - kPage, MADV_NOHUGEPAGE);
#endif
  a.resize(pages * kPage / sizeof(std::uint32_t));
  constexpr std::size_t kStride = kPage / sizeof(std::uint32_t);
  const std::vector<std::uint32_t> order = random_cycle(pages);
  for (std::size_t i = 0; i < pages; ++i) a[order[i] * kStride] = order[(i + 1) % pages];
  time_chain(state, [&](std::uint32_t c) { return a[std::size_t(c) * kStride]; });
}
BENCHMARK(BM_PageWalk)->ArgNames({"MB", "huge"})->Args({16, 1})->Args({168, 1})->Args({168, 0})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
