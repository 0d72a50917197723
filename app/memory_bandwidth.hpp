// `granseg bench memory`: the bandwidth one core gets from the memory
// system, by array size, so that a benchmark's cost per particle-step can be
// read beside the state of the host it ran on. The 70,416-bead incline's
// arrays (some 30 MB a step) need the 32 MiB L3 that this machine shares
// with the host's other machines, the thin incline's (about 3.5 MB) a tenth
// of it: on 2026-12-24 the larger bed's cost per particle-step over the
// thinner's went from 1.20 (13:44) to 1.4 (15:46) and 2-3 (16:12), while
// this triad over 19 MB fell from 104 to 43 GB/s and over 480 MB from 38
// to 16 GB/s (15:40 to 16:14; bench/HISTORY.md).
#pragma once

#include <cstddef>
#include <vector>

namespace granseg {

struct TriadBandwidth {
  std::size_t bytes = 0;      // of the three arrays together
  double gb_per_s_median = 0.0;  // over the rounds; 10^9 bytes a second,
  double gb_per_s_min = 0.0;     // counting each array's bytes once (reads
  double gb_per_s_max = 0.0;     // of two, the write of the third)
  int rounds = 0;
};

// a[i] = b[i] + s c[i] over arrays of `bytes` in all, each round repeated
// until it has moved at least `bytes_per_round` (and once at least), after
// one untimed pass that maps the pages.
TriadBandwidth measure_triad(std::size_t bytes, int rounds, std::size_t bytes_per_round);

}  // namespace granseg
