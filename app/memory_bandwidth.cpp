#include "memory_bandwidth.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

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

}  // namespace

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
