// The cell grid of the event-driven engines: a uniform grid over a
// periodic box (optionally bounded along the vertical, for_cells<true>) with a doubly linked list of beads per cell. Cells are at least
// as wide as the longest contact distance, so the 3^D cells around a bead hold
// every bead it can touch; a bead changes cell only at its own crossing event,
// one face at a time, so a move is an unlink and a link (no allocation).
#pragma once

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "core/dim.hpp"

namespace granseg {

// One doubly linked list of beads per cell of a D-dimensional grid: the
// storage both event-driven grids share (CellGrid below, and the deposition's
// grid with open edge layers, event/edmd_deposit.hpp). A bead is in exactly
// one cell once inserted; moving it is an unlink and a link.
template <int D>
class CellLists {
 public:
  using Cell = std::array<int, D>;

  // nc[k] cells along axis k, room for `beads` beads, all unlinked.
  void reset(const Cell& nc, std::size_t beads) {
    nc_ = nc;
    std::size_t cells = 1;
    for (int k = 0; k < D; ++k) cells *= nc_[k];
    head_.assign(cells, -1);
    next_.assign(beads, -1);
    prev_.assign(beads, -1);
    cell_.resize(beads);
  }

  int count(int k) const { return nc_[k]; }
  const Cell& cell(std::size_t i) const { return cell_[i]; }

  // Puts the unlinked bead i into cell c.
  void insert(std::int32_t i, const Cell& c) {
    cell_[i] = c;
    link(i);
  }
  // Moves bead i to index c along axis k (0 <= c < count(k)).
  void set_axis(std::int32_t i, int k, int c) {
    unlink(i);
    cell_[i][k] = c;
    link(i);
  }

  // f(j) for every bead j in cell n (0 <= n[k] < count(k)), latest inserted first.
  template <class F>
  void for_cell(const Cell& n, F&& f) const {
    for (std::int32_t j = head_[index(n)]; j >= 0; j = next_[j]) f(j);
  }

 private:
  Cell nc_{};
  std::vector<std::int32_t> head_, next_, prev_;
  std::vector<Cell> cell_;

  std::size_t index(const Cell& c) const {
    std::size_t idx = c[D - 1];
    for (int k = D - 2; k >= 0; --k) idx = idx * nc_[k] + c[k];
    return idx;
  }
  void link(std::int32_t i) {
    const std::size_t c = index(cell_[i]);
    prev_[i] = -1;
    next_[i] = head_[c];
    if (head_[c] >= 0) prev_[head_[c]] = i;
    head_[c] = i;
  }
  void unlink(std::int32_t i) {
    if (prev_[i] >= 0) next_[prev_[i]] = next_[i];
    else head_[index(cell_[i])] = next_[i];
    if (next_[i] >= 0) prev_[next_[i]] = prev_[i];
  }
};

template <int D>
class CellGrid {
 public:
  using Vec = typename Dim<D>::Vec;
  using Cell = std::array<int, D>;

  // Lays out cells a hair wider than `reach` (so round-off in positions cannot
  // hide a touching pair two cells apart), at most max_per_axis per axis, for
  // `beads` beads, all unlinked. False when an axis would get fewer than 3
  // cells: the 3 offsets around a cell would then visit one cell twice.
  bool layout(const Box<D>& box, double reach, std::size_t beads, int max_per_axis = INT_MAX) {
    Cell nc;
    for (int k = 0; k < D; ++k) {
      const double L = box.length(k);
      const double fit = std::min(std::floor(L / (reach * (1 + 1e-9))), double(max_per_axis));
      if (!(fit >= 3)) return false;
      nc[k] = static_cast<int>(fit);
      w_[k] = L / nc[k];
      lo_[k] = box.lo[k];
      length_[k] = L;
    }
    lists_.reset(nc, beads);
    return true;
  }

  int cells(int k) const { return lists_.count(k); }
  double width(int k) const { return w_[k]; }
  double narrowest() const { return *std::min_element(w_.begin(), w_.end()); }
  const Cell& cell(std::size_t i) const { return lists_.cell(i); }
  double lower_face(std::size_t i, int k) const { return lo_[k] + cell(i)[k] * w_[k]; }

  // Puts bead i, at x inside the box, into its cell.
  void insert(std::int32_t i, const Vec& x) {
    Cell c;
    for (int k = 0; k < D; ++k) c[k] = std::clamp(static_cast<int>((x[k] - lo_[k]) / w_[k]), 0, cells(k) - 1);
    lists_.insert(i, c);
  }

  // Moves bead i one cell along axis k (dir = +1 or -1). Returns +1 when it
  // left through the upper end of the box (its position must drop by the box
  // length and its image count rise), -1 through the lower end, 0 otherwise.
  int move(std::int32_t i, int k, int dir) {
    int c = cell(i)[k] + dir, wrapped = 0;
    if (c < 0) c = cells(k) - 1, wrapped = -1;
    else if (c >= cells(k)) c = 0, wrapped = 1;
    lists_.set_axis(i, k, c);
    return wrapped;
  }

  // Calls f(j) for every bead j in cell n (0 <= n[k] < cells(k)); the
  // large-bead search of EdmdSystem<..., LargeBeads = true> walks its own
  // block of cells with it.
  template <class F>
  void for_cell(const Cell& n, F&& f) const {
    lists_.for_cell(n, f);
  }

  // Calls f(j, shift) for every bead j in the cells around c (offsets -1..1
  // on every axis, or only offset `layer` on axis `fixed` when fixed >= 0);
  // shift is the periodic image offset to add to j's position. Kept out of
  // line, as it was inside EdmdSystem: inlined into the full search it made
  // `granseg bench edmd-hs` 2 % slower (same instruction count, measured).
  // BoundedVertical: the vertical axis (Dim<D>::vertical) does not wrap, so
  // there are no cells below the bottom layer or above the top one (the walled
  // EdmdSystem); the default instantiation is the fully periodic one, as before.
  template <bool BoundedVertical = false, class F>
  [[gnu::noinline]] void for_cells(const Cell& c, int fixed, int layer, F&& f) const {
    Cell lo, hi;
    for (int k = 0; k < D; ++k) lo[k] = -1, hi[k] = 1;
    if (fixed >= 0) lo[fixed] = hi[fixed] = layer;
    constexpr int vz = Dim<D>::vertical;
    if constexpr (BoundedVertical) {
      lo[vz] = std::max(lo[vz], -c[vz]);
      hi[vz] = std::min(hi[vz], cells(vz) - 1 - c[vz]);
      if (lo[vz] > hi[vz]) return;
    }
    Cell o = lo;
    for (;;) {
      Cell n;
      Vec shift = Vec::Zero();
      for (int k = 0; k < D; ++k) {
        n[k] = c[k] + o[k];
        if (BoundedVertical && k == vz) continue;
        if (n[k] < 0) n[k] += cells(k), shift[k] = -length_[k];
        else if (n[k] >= cells(k)) n[k] -= cells(k), shift[k] = length_[k];
      }
      lists_.for_cell(n, [&](std::int32_t j) { f(j, shift); });
      int k = 0;  // next offset, odometer-wise
      while (k < D && o[k] == hi[k]) o[k] = lo[k], ++k;
      if (k == D) break;
      ++o[k];
    }
  }

 private:
  CellLists<D> lists_;
  std::array<double, D> w_{}, lo_{}, length_{};
};

}  // namespace granseg
