// `granseg bench core-latency`: how long a cache line takes to travel from
// one core to another and back, measured by two threads passing a counter
// between them. Two threads of a step exchange the beads on either side of
// their ranges' cut and the forces spilled across it every step
// (DemSystem::step), so this figure bounds what a second thread can give: on
// the host of 2026-12-22 the same two processors measured 60-263 ns one way
// from one hour to the next, and bench/run_all.sh records it with the machine.
#pragma once

#include <cstdint>

namespace granseg {

struct CoreLatency {
  int first_cpu = -1, second_cpu = -1;  // the processors the threads ran on
  std::uint64_t round_trips = 0;        // of each round
  double one_way_ns_median = 0.0;       // over the rounds
  double one_way_ns_min = 0.0, one_way_ns_max = 0.0;
  int rounds = 0;
};

// Pins the threads to the process's first two allowed processors (throws if
// there are fewer than two) and times `rounds` rounds of `round_trips`.
CoreLatency measure_core_latency(std::uint64_t round_trips, int rounds);

}  // namespace granseg
