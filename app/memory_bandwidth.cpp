#include "memory_bandwidth.hpp"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <new>
#include <numeric>
#include <random>
#include <stdexcept>

#include <sys/mman.h>

#include "core/huge_page_allocator.hpp"

namespace granseg {
namespace {

// Cloned for AVX2 so that at the smaller sizes it is the cache that is
// timed, not the arithmetic (the baseline SSE2 loop gave 60 GB/s over
// 3 MiB here, the AVX2 clone 78). Not inlined: each call writes memory
// the compiler cannot see read, so no pass is merged or dropped.
[[gnu::target_clones("avx2", "default"), gnu::noinline]] void triad_pass(double* a, const double* b, const double* c,
                                                                          double s, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
}

// Nanoseconds a step of a chase through n lines, line k at base + k * stride
// + (k % 64) * 64 (within a page, the lines spread over the cache's sets),
// in one random cycle (Sattolo's shuffle, a fixed seed: no prefetcher
// predicts it and every run visits the same cycle).
double chase_ns(char* base, std::size_t n, std::size_t stride, std::size_t steps) {
  const auto line = [&](std::size_t k) { return base + k * stride + (stride > 64 ? (k % 64) * 64 : 0); };
  std::vector<std::uint32_t> cycle(n);
  std::iota(cycle.begin(), cycle.end(), 0u);
  std::mt19937 rng(12345);
  for (std::size_t k = n - 1; k > 0; --k) std::swap(cycle[k], cycle[std::uniform_int_distribution<std::size_t>(0, k - 1)(rng)]);
  for (std::size_t k = 0; k < n; ++k) *reinterpret_cast<char**>(line(k)) = line(cycle[k]);
  char* at = line(0);
  for (std::size_t k = 0; k < n; ++k) at = *reinterpret_cast<char**>(at);
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < steps; ++k) at = *reinterpret_cast<char**>(at);
  const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
  char* volatile last = at;  // the chase's end is read: the loop stays
  (void)last;
  return ns / double(steps);
}

// `bytes` mapped and advised as asked, unmapped when it goes.
struct Mapping {
  char* base = nullptr;
  std::size_t bytes = 0;
  bool huge = false;
  Mapping(std::size_t size, bool advise_huge) : bytes(size), huge(advise_huge) {
    if (huge) {
      base = static_cast<char*>(huge_pages::map(bytes));
    } else {
      void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (p == MAP_FAILED) throw std::bad_alloc();
      base = static_cast<char*>(p);
      madvise(base, bytes, MADV_NOHUGEPAGE);
    }
  }
  ~Mapping() { munmap(base, huge ? huge_pages::mapped_bytes(bytes) : bytes); }
  Mapping(const Mapping&) = delete;
  Mapping& operator=(const Mapping&) = delete;
};

}  // namespace

PageChase measure_page_chase(std::size_t pages, std::size_t steps) {
  if (pages < 2 || steps < 1) throw std::invalid_argument("memory: the page chase needs two pages and one step");
  constexpr std::size_t page = 4096, line = 64;
  PageChase r;
  r.pages = pages;
  {
    Mapping m(pages * line, false);
    r.packed_ns = chase_ns(m.base, pages, line, steps);
  }
  {
    Mapping m(pages * page, false);
    r.small_pages_ns = chase_ns(m.base, pages, page, steps);
  }
  {
    Mapping m(pages * page, true);
    r.huge_advised_ns = chase_ns(m.base, pages, page, steps);
  }
  return r;
}

TriadBandwidth measure_triad(std::size_t bytes, int rounds, std::size_t bytes_per_round) {
  const std::size_t n = bytes / (3 * sizeof(double));
  if (n == 0 || rounds < 1) throw std::invalid_argument("memory: needs at least one element of each array and one round");
  std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
  const double s = 0.5;
  const auto pass = [&] { triad_pass(a.data(), b.data(), c.data(), s, n); };
  pass();
  const std::size_t moved = 3 * n * sizeof(double);
  const std::size_t repeats = std::max<std::size_t>(1, bytes_per_round / moved);
  std::vector<double> rates;
  for (int r = 0; r < rounds; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t k = 0; k < repeats; ++k) pass();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rates.push_back(double(moved) * double(repeats) / seconds / 1e9);
  }
  std::sort(rates.begin(), rates.end());
  TriadBandwidth t;
  t.bytes = moved;
  t.rounds = rounds;
  t.gb_per_s_min = rates.front();
  t.gb_per_s_max = rates.back();
  t.gb_per_s_median = rounds % 2 ? rates[rounds / 2] : 0.5 * (rates[rounds / 2 - 1] + rates[rounds / 2]);
  volatile double last = a[n / 2];  // the arrays' result is read
  (void)last;
  return t;
}

}  // namespace granseg
