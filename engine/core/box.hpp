// The simulation box: which directions are periodic and their extents.
// Non-periodic directions are unbounded (beads may go anywhere).
#pragma once

#include <array>
#include <cmath>

#include "core/dim.hpp"

namespace granseg {

template <int D>
struct Box {
  using Vec = typename Dim<D>::Vec;
  Vec lo = Vec::Zero();
  Vec hi = Vec::Zero();
  std::array<bool, D> periodic{};

  double length(int k) const { return hi[k] - lo[k]; }

  template <class Self, class Ar>
  static void archive_fields(Self& s, Ar& ar) { ar(s.lo, s.hi, s.periodic); }

  // Shift that brings a separation to its minimum image.
  Vec minimum_image_shift(const Vec& dx) const {
    Vec s = Vec::Zero();
    for (int k = 0; k < D; ++k)
      if (periodic[k]) s[k] = -length(k) * std::round(dx[k] / length(k));
    return s;
  }
};

}  // namespace granseg
