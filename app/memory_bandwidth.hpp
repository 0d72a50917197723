// `granseg bench memory`: the bandwidth one core gets from the memory
// system, by array size, so that a benchmark's cost per particle-step can be
// read beside the state of the host it ran on. The 70,416-bead incline's
// arrays (some 30 MB a step) need the 32 MiB L3 that this machine shares
// with the host's other machines, the thin incline's (about 3.5 MB) a tenth
// of it: on 2026-12-24 the larger bed's cost per particle-step over the
// thinner's went from 1.20 (13:44) to 1.4 (15:46) and 2-3 (16:12), while
// this triad over 19 MB fell from 104 to 43 GB/s and over 480 MB from 38
// to 16 GB/s (15:40 to 16:14; bench/HISTORY.md).
//
// And what a new 4 KiB page costs once the pages a step touches outnumber
// the TLB's entries: a chase through one line a page, against the same
// lines packed together (so the caches hold both alike), at a number of
// pages that any TLB holds and one beyond this host's 4,096 entries, with
// the memory mapped in 4 KiB pages and advised for huge pages. On this
// host's virtual machines the huge pages, though granted, change nothing
// (2026-12-25: 55 ns a page either way at 8,192 pages, 6 ns at 2,048): the
// guest's huge pages lie on the host's 4 KiB ones. The larger beds' 30-45
// MB span 7,300-11,000 pages, the thin incline's 3.5 MB fewer than 1,000.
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

struct PageChase {
  std::size_t pages = 0;
  double packed_ns = 0.0;       // a step of the chase through as many lines packed together
  double small_pages_ns = 0.0;  // one line a page, the memory in 4 KiB pages (MADV_NOHUGEPAGE)
  double huge_advised_ns = 0.0; // the same advised for transparent huge pages (MADV_HUGEPAGE)
};

// A dependent chase through `pages` lines in a fixed random cycle, `steps`
// steps after one untimed lap, for each of the three layouts.
PageChase measure_page_chase(std::size_t pages, std::size_t steps);

}  // namespace granseg
