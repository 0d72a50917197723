#include "core_latency.hpp"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace granseg {
namespace {

bool pin_to(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

// One round: the counter goes from thread to thread 2 * round_trips times.
double one_way_ns(int a, int b, std::uint64_t round_trips) {
  if (!pin_to(a)) throw std::runtime_error("core-latency: cannot pin a thread to processor " + std::to_string(a));
  alignas(128) std::atomic<std::uint64_t> turn{0};
  const std::uint64_t passes = 2 * round_trips;
  std::atomic<bool> other_pinned{true};
  std::thread other([&] {
    // A thread that cannot be pinned still answers, so the first never waits forever; the round is then refused.
    other_pinned = pin_to(b);
    for (std::uint64_t k = 1; k < passes; k += 2) {
      while (turn.load(std::memory_order_acquire) != k) {
      }
      turn.store(k + 1, std::memory_order_release);
    }
  });
  const auto start = std::chrono::steady_clock::now();
  for (std::uint64_t k = 0; k < passes; k += 2) {
    while (turn.load(std::memory_order_acquire) != k) {
    }
    turn.store(k + 1, std::memory_order_release);
  }
  other.join();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!other_pinned) throw std::runtime_error("core-latency: cannot pin a thread to processor " + std::to_string(b));
  return seconds / double(passes) * 1e9;
}

}  // namespace

CoreLatency measure_core_latency(std::uint64_t round_trips, int rounds) {
  if (round_trips == 0 || rounds < 1) throw std::invalid_argument("core-latency: needs at least one round trip and one round");
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) throw std::runtime_error("core-latency: sched_getaffinity failed");
  std::vector<int> cpus;
  for (int c = 0; c < CPU_SETSIZE && cpus.size() < 2; ++c)
    if (CPU_ISSET(c, &allowed)) cpus.push_back(c);
  if (cpus.size() < 2) throw std::runtime_error("core-latency: needs two processors, this process may use one");
  CoreLatency r;
  r.first_cpu = cpus[0], r.second_cpu = cpus[1];
  r.round_trips = round_trips, r.rounds = rounds;
  std::vector<double> ns;
  for (int k = 0; k < rounds; ++k) ns.push_back(one_way_ns(cpus[0], cpus[1], round_trips));
  std::sort(ns.begin(), ns.end());
  r.one_way_ns_min = ns.front(), r.one_way_ns_max = ns.back();
  r.one_way_ns_median = rounds % 2 ? ns[rounds / 2] : 0.5 * (ns[rounds / 2 - 1] + ns[rounds / 2]);
  // The caller's thread stays pinned to the first processor: restore its mask.
  sched_setaffinity(0, sizeof allowed, &allowed);
  return r;
}

}  // namespace granseg
