// Verlet pair list with a skin, built on a cell grid of the small-bead size.
//
// Beads much larger than the median (tracers) are searched separately: each
// large bead visits the grid cells within its own reach, so one big tracer
// never coarsens the grid for everybody (cf. LAMMPS "neighbor multi"). Pairs of
// two wall beads are never listed.
//
// Each pair carries a per-contact State (overlap and force of the last step,
// the tangential displacement when friction is on). The pairs of a block are
// kept sorted by (i, j), so a rebuild carries every surviving pair's State
// across by a linear merge (only pairs with a State other than the default
// one need carrying, so the others are dropped first: drop_stateless).
// Indices must not change between two builds: whoever reorders beads
// renumbers the list (renumber, which keeps the history) or clears it.
//
// Periodic images: at build time each pair records which image of j is
// nearest (a code into a table of shifts), and positions are only wrapped at
// builds, so the shift stays valid until the next build.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "core/box.hpp"
#include "core/huge_page_allocator.hpp"
#include "core/particles.hpp"

namespace granseg {

template <int D>
struct ImageShifts {
  using Vec = typename Dim<D>::Vec;
  static constexpr int count = D == 2 ? 9 : 27;
  Vec shift[count];
  static constexpr std::uint32_t none = count / 2;  // code of (0, 0[, 0])

  void set(const Box<D>& box) {
    for (int c = 0; c < count; ++c) {
      int rest = c;
      for (int k = 0; k < D; ++k) {
        const int s = rest % 3 - 1;
        rest /= 3;
        shift[c][k] = s * (box.periodic[k] ? box.length(k) : 0.0);
      }
    }
  }
  static std::uint32_t code(const std::array<int, D>& s) {
    std::uint32_t c = 0, m = 1;
    for (int k = 0; k < D; ++k, m *= 3) c += static_cast<std::uint32_t>(s[k] + 1) * m;
    return c;
  }
  static std::uint32_t opposite(std::uint32_t c) { return count - 1 - c; }
};

template <class State>
struct PairBlock {
  struct Pair {
    std::uint32_t i, j;    // i < j
    std::uint32_t image;   // separation is x_i - (x_j + shift[image])
  };
  // Remade at every build, and the force loop's largest arrays.
  template <class T>
  using Array = std::vector<T, HugePageAllocator<T>>;
  Array<Pair> pairs;
  Array<State> state;

  void clear() { pairs.clear(); state.clear(); }

  template <class Self, class Ar>
  static void archive_fields(Self& s, Ar& ar) { ar(s.pairs, s.state); }

  // After beads were permuted (new index of old bead b is new_index[b]):
  // renumbers the pairs, keeping i < j and the (i, j) order, and their state.
  // A pair whose beads swap roles has its state seen from the other bead.
  void renumber(const std::vector<std::uint32_t>& new_index, std::uint32_t image_count) {
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      auto& pr = pairs[k];
      std::uint32_t a = new_index[pr.i], b = new_index[pr.j];
      if (a > b) {
        std::swap(a, b);
        pr.image = image_count - 1 - pr.image;
        state[k].swap_beads();
      }
      pr.i = a, pr.j = b;
    }
    std::vector<std::uint32_t> order(pairs.size());
    for (std::uint32_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) {
      return pairs[x].i != pairs[y].i ? pairs[x].i < pairs[y].i : pairs[x].j < pairs[y].j;
    });
    Array<Pair> p2(pairs.size());
    Array<State> s2(state.size());
    for (std::size_t k = 0; k < order.size(); ++k) p2[k] = pairs[order[k]], s2[k] = state[order[k]];
    pairs.swap(p2);
    state.swap(s2);
  }

  // Drops the pairs whose State is the default one, bit for bit: the next
  // build gives a new pair that State anyway, so what it carries across is
  // unchanged. Done before a rebuild (and before the renumbering of a
  // reorder), so that the rebuild holds the contacts and one full list, not
  // two (measured: peak RSS of the 70,416-bead incline 51.1 -> 44.6 MB).
  void drop_stateless() {
    std::size_t kept = 0;
    for (std::size_t k = 0; k < pairs.size(); ++k)
      if (!state[k].is_default()) pairs[kept] = pairs[k], state[kept] = state[k], ++kept;
    pairs.resize(kept), state.resize(kept);
    pairs.shrink_to_fit(), state.shrink_to_fit();
  }

  // Copies the state of pairs present in both `old` and this block.
  void carry_state_from(const PairBlock& old) {
    state.assign(pairs.size(), State{});
    std::size_t a = 0;
    for (std::size_t b = 0; b < pairs.size() && a < old.pairs.size(); ++b) {
      const auto key = [](const Pair& p) { return (std::uint64_t(p.i) << 32) | p.j; };
      const std::uint64_t kb = key(pairs[b]);
      while (a < old.pairs.size() && key(old.pairs[a]) < kb) ++a;
      if (a < old.pairs.size() && key(old.pairs[a]) == kb && old.pairs[a].image == pairs[b].image)
        state[b] = old.state[a];
    }
  }
};

template <int D, class State>
class PairList {
 public:
  using Vec = typename Dim<D>::Vec;
  using Block = PairBlock<State>;
  using PairArray = typename Block::template Array<typename Block::Pair>;

  Block small;   // pairs of two grid-sized beads
  Block large;   // pairs with at least one large bead
  ImageShifts<D> images;

  double skin = 0.0;
  double large_radius_threshold = 0.0;  // beads above are searched separately
  std::size_t builds = 0;

  void renumber(const std::vector<std::uint32_t>& new_index) {
    small.renumber(new_index, ImageShifts<D>::count);
    large.renumber(new_index, ImageShifts<D>::count);
  }

  // What survives between builds: the pairs with their states and the
  // build parameters. The cell grid is rebuilt from scratch at every build,
  // and the image shifts follow from the box (images.set).
  template <class Self, class Ar>
  static void archive_fields(Self& s, Ar& ar) {
    std::uint64_t builds = s.builds;
    ar(s.small, s.large, s.skin, s.large_radius_threshold, builds);
    if constexpr (!std::is_const_v<Self>) {
      s.builds = static_cast<std::size_t>(builds);
      s.small_listed_ = s.small.pairs.size();
    }
  }

  // Before build() (which calls it too): see PairBlock::drop_stateless.
  void drop_stateless() {
    small.drop_stateless();
    large.drop_stateless();
  }

  void clear_state() {
    for (auto* b : {&small, &large}) b->state.assign(b->pairs.size(), State{});
  }

  void build(const Particles<D>& p, const Box<D>& box) {
    begin_build(p, box, 1);
    list_small_part(p, box, 0);
    finish_build(p, box);
  }

  // A build in parts, for a team of threads: begin_build (one thread), then
  // list_small_part for part = 0 .. parts-1 (a thread each, at once: part k
  // lists the small pairs led by the k-th of `parts` equal bead ranges,
  // `parts` as begin_build was given),
  // then finish_build (one thread, once every part is listed), which joins
  // the parts in order and so makes exactly the list build() makes. Part 0
  // is listed into the new list itself, reserved for the whole, and the
  // others are appended to it; their buffers are kept for the next build
  // (fresh memory costs a page fault per 4 KiB).
  void begin_build(const Particles<D>& p, const Box<D>& box, int parts) {
    images.set(box);
    classify(p);
    drop_stateless();
    build_grid(p, box);
    parts_.resize(std::size_t(parts));
  }
  void list_small_part(const Particles<D>& p, const Box<D>& box, int part) {
    const std::size_t n = p.size(), parts = parts_.size(), k = std::size_t(part);
    auto& out = parts_[k];
    out.clear();
    const std::size_t expected = small_listed_ + small_listed_ / 8 + 16;
    out.reserve(k == 0 ? expected : expected / parts);
    build_small_pairs(p, box, n * k / parts, n * (k + 1) / parts, out);
  }
  void finish_build(const Particles<D>& p, const Box<D>& box) {
    Block new_small, new_large;
    new_small.pairs = std::move(parts_[0]);
    for (std::size_t k = 1; k < parts_.size(); ++k)
      new_small.pairs.insert(new_small.pairs.end(), parts_[k].begin(), parts_[k].end());
    build_large_pairs(p, box, new_large);
    new_small.carry_state_from(small);
    new_large.carry_state_from(large);
    small = std::move(new_small);
    large = std::move(new_large);
    small_listed_ = small.pairs.size();
    ++builds;
  }

 private:
  std::size_t small_listed_ = 0;  // small pairs listed at the last build: the next one reserves as many
  double cell_size_ = 0.0;
  double small_radius_max_ = 0.0;
  std::array<int, D> ncell_{};
  Vec grid_lo_ = Vec::Zero();
  Vec cell_len_ = Vec::Zero();
  std::vector<std::uint32_t> cell_start_, cell_members_, large_ids_;
  std::vector<char> is_large_;
  std::vector<PairArray> parts_;  // of a build in parts

  void classify(const Particles<D>& p) {
    std::vector<double> r(p.radius);
    if (r.empty()) return;
    std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
    large_radius_threshold = 1.5 * r[r.size() / 2];
    small_radius_max_ = 0.0;
    is_large_.assign(p.size(), 0);
    large_ids_.clear();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.radius[i] > large_radius_threshold) {
        is_large_[i] = 1;
        large_ids_.push_back(static_cast<std::uint32_t>(i));
      } else {
        small_radius_max_ = std::max(small_radius_max_, p.radius[i]);
      }
    }
    cell_size_ = 2.0 * small_radius_max_ + skin;
  }

  int cell_coord(const Vec& x, int k) const {
    int c = static_cast<int>(std::floor((x[k] - grid_lo_[k]) / cell_len_[k]));
    return std::clamp(c, 0, ncell_[k] - 1);
  }
  std::size_t cell_index(const std::array<int, D>& c) const {
    std::size_t idx = 0;
    for (int k = D - 1; k >= 0; --k) idx = idx * ncell_[k] + c[k];
    return idx;
  }

  void build_grid(const Particles<D>& p, const Box<D>& box) {
    for (int k = 0; k < D; ++k) {
      if (box.periodic[k]) {
        grid_lo_[k] = box.lo[k];
        ncell_[k] = static_cast<int>(std::floor(box.length(k) / cell_size_));
        if (ncell_[k] < 3)
          throw std::runtime_error("periodic extent " + std::to_string(box.length(k)) + " m along axis " +
                                   std::to_string(k) + " is shorter than 3 neighbour cells (" +
                                   std::to_string(3 * cell_size_) + " m)");
        cell_len_[k] = box.length(k) / ncell_[k];
      } else {
        double lo = 1e300, hi = -1e300;
        for (const auto& x : p.x) lo = std::min(lo, x[k]), hi = std::max(hi, x[k]);
        if (p.size() == 0) lo = hi = 0.0;
        grid_lo_[k] = lo;
        ncell_[k] = std::max(1, static_cast<int>(std::floor((hi - lo) / cell_size_)) + 1);
        ncell_[k] = std::min(ncell_[k], 1 << 20);
        cell_len_[k] = std::max(cell_size_, (hi - lo) / ncell_[k] * (1.0 + 1e-12));
      }
    }
    std::size_t ncells = 1;
    for (int k = 0; k < D; ++k) ncells *= static_cast<std::size_t>(ncell_[k]);
    cell_start_.assign(ncells + 1, 0);
    cell_members_.resize(p.size());
    std::vector<std::uint32_t> cell_of(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (is_large_[i]) continue;
      std::array<int, D> c;
      for (int k = 0; k < D; ++k) c[k] = cell_coord(p.x[i], k);
      cell_of[i] = static_cast<std::uint32_t>(cell_index(c));
      ++cell_start_[cell_of[i] + 1];
    }
    for (std::size_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!is_large_[i]) cell_members_[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  }

  static bool listable(const Particles<D>& p, std::size_t i, std::size_t j) {
    return !(p.is_wall(i) && p.is_wall(j));
  }

  // The small pairs led by beads [begin, end), appended to out.
  void build_small_pairs(const Particles<D>& p, const Box<D>& box, std::size_t begin, std::size_t end,
                         PairArray& out) const {
    constexpr int nstencil = D == 2 ? 9 : 27;
    // The cell-index offsets of the 3^D neighbours of a cell that has them
    // all inside the grid, unwrapped (most cells): cell_index strides.
    std::array<std::ptrdiff_t, nstencil> interior_offset;
    for (int s = 0; s < nstencil; ++s) {
      std::ptrdiff_t offset = 0, stride = 1;
      for (int k = 0, rest = s; k < D; ++k, rest /= 3) {
        offset += (rest % 3 - 1) * stride;
        stride *= ncell_[k];
      }
      interior_offset[s] = offset;
    }
    const std::uint32_t unshifted = ImageShifts<D>::code(std::array<int, D>{});
    for (std::size_t i = begin; i < end; ++i) {
      if (is_large_[i]) continue;
      const std::size_t first = out.size();
      const bool wall_i = p.is_wall(i);
      const Vec xi = p.x[i];
      const double ri = p.radius[i];
      // The j > i of cell c, its image `image`: a cell's members are in
      // ascending order (build_grid), so they are walked from the last down
      // to the first at or below i; the sort below puts bead i's pairs back
      // in order of j.
      const auto scan = [&](std::size_t c, std::uint32_t image) {
        const Vec shift = images.shift[image];
        const std::uint32_t* const first_member = cell_members_.data() + cell_start_[c];
        for (const std::uint32_t* m = cell_members_.data() + cell_start_[c + 1]; m > first_member && m[-1] > i;) {
          const std::uint32_t j = *--m;
          if (wall_i && p.is_wall(j)) continue;  // listable()
          const Vec dx = xi - (p.x[j] + shift);
          const double cut = ri + p.radius[j] + skin;
          if (dx.squaredNorm() < cut * cut) out.push_back({static_cast<std::uint32_t>(i), j, image});
        }
      };
      std::array<int, D> ci;
      bool interior = true;
      for (int k = 0; k < D; ++k) {
        ci[k] = cell_coord(xi, k);
        interior = interior && ci[k] >= 1 && ci[k] <= ncell_[k] - 2;
      }
      if (interior) {
        const std::ptrdiff_t c = std::ptrdiff_t(cell_index(ci));
        for (int s = 0; s < nstencil; ++s) scan(std::size_t(c + interior_offset[s]), unshifted);
      } else {
        for (int s = 0; s < nstencil; ++s) {
          std::array<int, D> cj, wrap{};
          bool inside = true;
          int rest = s;
          for (int k = 0; k < D; ++k) {
            cj[k] = ci[k] + rest % 3 - 1;
            rest /= 3;
            if (cj[k] < 0 || cj[k] >= ncell_[k]) {
              if (!box.periodic[k]) { inside = false; break; }
              wrap[k] = cj[k] < 0 ? -1 : 1;  // j's image lies one period below/above
              cj[k] -= wrap[k] * ncell_[k];
            }
          }
          if (inside) scan(cell_index(cj), ImageShifts<D>::code(wrap));
        }
      }
      std::sort(out.begin() + first, out.end(), [](const auto& a, const auto& b) { return a.j < b.j; });
    }
  }

  // Adds the pair (a, b) with separation x_a - x_b + s, stored with i < j.
  void add_pair(const Particles<D>& p, const Box<D>& box, std::uint32_t a, std::uint32_t b, Block& out) const {
    if (!listable(p, a, b)) return;
    const Vec raw = p.x[a] - p.x[b];
    const Vec s = box.minimum_image_shift(raw);  // x_a - x_b + s is the nearest separation
    const Vec dx = raw + s;
    const double cut = p.radius[a] + p.radius[b] + skin;
    for (int k = 0; k < D; ++k)  // beyond half a period two images of b could be within reach of a
      if (box.periodic[k] && 2.0 * cut >= box.length(k))
        throw std::runtime_error("beads " + std::to_string(p.id[a]) + " and " + std::to_string(p.id[b]) +
                                 " are too large for the periodic extent: their radii plus the skin reach past "
                                 "half of it");
    if (dx.squaredNorm() >= cut * cut) return;
    std::array<int, D> w{};
    for (int k = 0; k < D; ++k)
      if (box.periodic[k]) w[k] = static_cast<int>(std::lround(-s[k] / box.length(k)));
    std::uint32_t code = ImageShifts<D>::code(w);  // x_a - (x_b + shift[code])
    if (a < b) out.pairs.push_back({a, b, code});
    else out.pairs.push_back({b, a, ImageShifts<D>::opposite(code)});
  }

  void build_large_pairs(const Particles<D>& p, const Box<D>& box, Block& out) const {
    for (std::size_t n = 0; n < large_ids_.size(); ++n) {
      const std::uint32_t i = large_ids_[n];
      const double reach = p.radius[i] + small_radius_max_ + skin;
      // Distinct cell coordinates within reach, per axis.
      std::array<std::vector<int>, D> range;
      for (int k = 0; k < D; ++k) {
        const int c0 = static_cast<int>(std::floor((p.x[i][k] - reach - grid_lo_[k]) / cell_len_[k]));
        const int c1 = static_cast<int>(std::floor((p.x[i][k] + reach - grid_lo_[k]) / cell_len_[k]));
        if (box.periodic[k] && c1 - c0 + 1 >= ncell_[k]) {
          for (int c = 0; c < ncell_[k]; ++c) range[k].push_back(c);
        } else {
          for (int c = c0; c <= c1; ++c) {
            int cw = c;
            if (box.periodic[k]) cw = ((c % ncell_[k]) + ncell_[k]) % ncell_[k];
            else if (c < 0 || c >= ncell_[k]) continue;
            range[k].push_back(cw);
          }
        }
      }
      std::array<std::size_t, D> at{};
      while (true) {
        bool empty = false;
        std::array<int, D> c;
        for (int k = 0; k < D; ++k) {
          if (range[k].empty()) { empty = true; break; }
          c[k] = range[k][at[k]];
        }
        if (empty) break;
        const std::size_t ci = cell_index(c);
        for (std::uint32_t m = cell_start_[ci]; m < cell_start_[ci + 1]; ++m)
          add_pair(p, box, i, cell_members_[m], out);
        int k = 0;
        for (; k < D; ++k) {
          if (++at[k] < range[k].size()) break;
          at[k] = 0;
        }
        if (k == D) break;
      }
      for (std::size_t m = n + 1; m < large_ids_.size(); ++m) add_pair(p, box, i, large_ids_[m], out);
    }
    std::sort(out.pairs.begin(), out.pairs.end(),
              [](const auto& a, const auto& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
  }
};

}  // namespace granseg
