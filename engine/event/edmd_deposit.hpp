// Event-driven deposition: hard disks (2D) or spheres (3D) falling under a
// vertical gravity g (along -z, z = Dim<D>::vertical), open upwards.
//  - The incline (DepositSettings::sticky_floor, the default): a sticky floor
//    at z = 0, x (and y) periodic. A bead that reaches z = its radius freezes
//    there: it becomes a static bead (at rest, infinite mass, no more flight),
//    as the DEM incline's sticky plane makes its rough base.
//  - The tumbler (sticky_floor = false): no floor, open downwards too; a
//    horizontal axis may be non-periodic (the box's `periodic` flags: the
//    drum's x, and z; y periodic in 3D). The beads are held by static beads
//    (the drum's wall), which they bounce off with e and never freeze on.
// Beads given with inv_mass 0 start static. Writes no files.
//
// The scheme is EdmdSystem's (event/edmd_system.hpp: one scheduled event per
// bead, lazy states, collision counters, TC model), with three additions:
//  - the floor event of a bead in the bottom cell layer, a quadratic in time
//    solved like a cell crossing (flight::first_exit_time); none without the
//    sticky floor;
//  - contacts of a falling bead with a static one: the relative motion is a
//    parabola, |r + u s + a s^2|^2 = sigma^2 is a quartic in s, solved by
//    isolating its monotone pieces (event/poly_roots.hpp) within the window
//    where the vertical separation allows a contact at all;
//  - a static bead has no events of its own, so the bead that freezes tells
//    its falling neighbours of their contacts with it (a contact is otherwise
//    known to whichever bead of the pair last changed course; a static bead
//    never does again).
// Static beads keep their collision counter from the moment they froze, so a
// neighbour's prediction made against the bead still falling is found stale.
// The TC model counts only the falling bead's last collision against a static
// one: an infinite mass passes nothing on, so its other contacts do not make
// this one part of a lasting contact.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "core/box.hpp"
#include "core/dim.hpp"
#include "core/particles.hpp"
#include "event/calendar.hpp"
#include "event/cell_grid.hpp"
#include "event/event_loop.hpp"
#include "event/flight.hpp"
#include "event/poly_roots.hpp"

namespace granseg {

namespace flight {

// Roots of A s^2 + B s + C (A > 0) without cancellation; false when none.
inline bool quadratic_roots(double A, double B, double C, double& s1, double& s2) {
  const double disc = B * B - 4 * A * C;
  if (disc < 0) return false;
  const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
  if (q == 0) {
    s1 = s2 = 0;
    return true;
  }
  s1 = q / A, s2 = C / q;
  if (s1 > s2) std::swap(s1, s2);
  return true;
}

// Time s in [0, s_max] until a bead on a parabola comes to distance sigma of
// a fixed point; never when it does not. Relative position (point minus bead)
// r(s) = r + u s + a s^2 (u = -v, a = -g/2, a != 0). A bead touching the point
// collides now if approaching, and is otherwise looked at from then on (it may
// fall back onto it).
template <class Vec>
double static_contact_time(const Vec& r, const Vec& u, const Vec& a, double sigma, double s_max) {
  // Contact needs |r . n| <= sigma along n = a / |a|: a window [lo, hi] of two
  // quadratics, as the separation along n grows as |a| s^2 eventually.
  const double A = a.norm();
  const Vec n = a / A;
  const double rn = r.dot(n), un = u.dot(n);
  double s1, s2;
  // r . n - sigma <= 0 only between the roots (none: the bead stays more than
  // sigma below the point).
  if (!quadratic_roots(A, un, rn - sigma, s1, s2)) return never;
  const double hi = std::min(s_max, s2);
  double lo = rn - sigma > 0 ? std::max(0.0, s1) : 0.0;
  if (rn + sigma < 0) {  // more than sigma above the point: from when it comes down to it
    if (!quadratic_roots(A, un, rn + sigma, s1, s2)) return never;
    lo = std::max(lo, s2);
  }
  if (!(lo <= hi) || hi < 0) return never;
  // Across n the motion is straight: its closest approach in the window.
  const Vec rp = r - rn * n, up = u - un * n;
  const double uu = up.squaredNorm();
  const double sc = uu > 0 ? std::clamp(-rp.dot(up) / uu, lo, hi) : lo;
  if ((rp + up * sc).squaredNorm() > sigma * sigma) return never;
  std::array<double, 5> c{r.squaredNorm() - sigma * sigma, 2 * r.dot(u), u.squaredNorm() + 2 * a.dot(r),
                          2 * a.dot(u), a.squaredNorm()};
  if (c[0] <= 0) {
    if (c[1] < 0) return 0.0;  // overlapping by round-off and approaching
    c[0] = 0;                  // touching and separating: the next fall counts
  }
  if (lo > 0 && poly::eval<4>(c, lo) <= 0) return lo;  // round-off at the window's edge
  return poly::first_fall<4>(c, lo, hi, never);
}

}  // namespace flight

struct DepositSettings {
  double restitution = 1.0;   // normal restitution e, 0 < e <= 1
  double contact_time = 0.0;  // t_c of the TC model; 0 switches it off
  double gravity = 9.81;      // along -z [m/s^2], > 0
  // A sticky floor at z = 0 that freezes the beads reaching it (the
  // incline); false: no floor at all (the tumbler, held by its wall beads).
  bool sticky_floor = true;
};

// Running totals since construction.
struct DepositCounters {
  std::uint64_t collisions = 0;
  std::uint64_t static_collisions = 0;  // of those, against a static bead
  std::uint64_t tc_elastic = 0;         // made elastic by the TC model (only counted when e < 1)
  std::uint64_t frozen = 0;             // beads frozen on the floor
  std::uint64_t cell_crossings = 0;
  std::uint64_t stale = 0;
  double dissipated = 0.0;      // kinetic energy lost in collisions
  double frozen_energy = 0.0;   // kinetic energy of beads when they froze
};

template <int D>
class EdmdDeposit : EventLoop<EdmdDeposit<D>> {
  friend EventLoop<EdmdDeposit>;

 public:
  using Vec = typename Dim<D>::Vec;
  static constexpr int dimension = D;
  static constexpr int vz = Dim<D>::vertical;

  // z not periodic; x (and y) periodic or not (box.periodic); beads not
  // overlapping, and with the sticky floor above z = their radius. The cell
  // grid: along a periodic axis over the box; along z from the floor up to
  // the highest bead (sticky floor), otherwise over the beads' bounding box.
  // Beads that leave the grid along a non-periodic axis stay in its edge
  // cell layer (correct, only slower).
  EdmdDeposit(const Particles<D>& p, const Box<D>& box, DepositSettings settings)
      : box_(box), settings_(settings), floor_(settings.sticky_floor) {
    if (box.periodic[vz]) throw std::invalid_argument("EdmdDeposit: z must not be periodic");
    if (!(settings.restitution > 0 && settings.restitution <= 1) || settings.contact_time < 0 ||
        !(settings.gravity > 0))
      throw std::invalid_argument("EdmdDeposit: need 0 < restitution <= 1, contact_time >= 0, gravity > 0");
    for (int k = 0; k < D; ++k) {
      periodic_[k] = box.periodic[k];
      bounded_across_ = bounded_across_ || (k != vz && !box.periodic[k]);
    }
    g_ = Vec::Zero();
    g_[vz] = -settings.gravity;
    const std::size_t n = p.size();
    beads_.resize(n);
    mass_ = p.mass;
    image_ = p.image;
    fixed_.assign(n, 0);
    reset_events(n);
    last_collision_.assign(n, -std::numeric_limits<double>::infinity());
    double r_max = 0, top = 0;
    std::array<double, D> span_lo, span_hi;  // the beads' bounding box
    span_lo.fill(std::numeric_limits<double>::infinity());
    span_hi.fill(-std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < n; ++i) {
      Bead& b = beads_[i];
      b.x = p.x[i];
      b.v = p.v[i];
      b.t = 0;
      b.r = p.radius[i];
      fixed_[i] = p.inv_mass[i] == 0;
      if (fixed_[i]) b.v.setZero();
      r_max = std::max(r_max, b.r);
      top = std::max(top, b.x[vz] + b.r);
      for (int k = 0; k < D; ++k) {
        span_lo[k] = std::min(span_lo[k], b.x[k] - b.r);
        span_hi[k] = std::max(span_hi[k], b.x[k] + b.r);
        if (!periodic_[k]) continue;
        const double L = box.length(k);
        const double s = std::floor((b.x[k] - box.lo[k]) / L);
        b.x[k] -= s * L;
        image_[i][k] += static_cast<int>(s);
      }
    }
    const double reach = 2 * r_max * (1 + 1e-9);
    Cell nc;
    for (int k = 0; k < D; ++k) {
      if (k == vz && floor_) {
        w_[k] = reach;
        nc[k] = std::max(1, static_cast<int>(std::ceil(top / reach)));
        lo_[k] = 0;
        continue;
      }
      if (!periodic_[k]) {  // over the bounding box, cells at least `reach` wide
        const double span = n ? span_hi[k] - span_lo[k] : 0.0;
        nc[k] = span >= reach ? static_cast<int>(std::floor(span / reach)) : 1;
        w_[k] = span > 0 ? span / nc[k] : 1.0;
        lo_[k] = n ? span_lo[k] : 0.0;
        continue;
      }
      const double fit = std::floor(box.length(k) / reach);
      if (!(fit >= 3)) throw std::invalid_argument("EdmdDeposit: x (y) must span at least 3 largest diameters");
      nc[k] = static_cast<int>(fit);
      w_[k] = box.length(k) / nc[k];
      lo_[k] = box.lo[k];
    }
    lists_.reset(nc, n);
    for (std::size_t i = 0; i < n; ++i) {
      Cell c;
      for (int k = 0; k < D; ++k) c[k] = std::clamp(static_cast<int>((beads_[i].x[k] - lo_[k]) / w_[k]), 0, nc[k] - 1);
      lists_.insert(static_cast<std::int32_t>(i), c);
    }
    for (std::uint32_t i = 0; i < n; ++i)
      if (!fixed_[i]) predict(i);
  }

  std::size_t size() const { return beads_.size(); }
  double time() const { return now_; }
  const DepositCounters& counters() const { return counters_; }
  bool is_static(std::size_t i) const { return fixed_[i]; }
  std::size_t static_count() const { return std::count(fixed_.begin(), fixed_.end(), char(1)); }

  void run_until(double t_end) { this->run_events_until(t_end); }
  // One event (collision, crossing, freeze or stale prediction); false when none is left.
  bool step_event() {
    if (calendar_.next_time() == EventCalendar::never) return false;
    step();
    return true;
  }
  double next_event_time() const { return calendar_.next_time(); }

  Vec position(std::size_t i) const {
    const Bead& b = beads_[i];
    if (fixed_[i]) return b.x;
    const double dt = now_ - b.t;
    return b.x + b.v * dt + 0.5 * dt * dt * g_;
  }
  Vec velocity(std::size_t i) const { return fixed_[i] ? Vec::Zero() : Vec(beads_[i].v + (now_ - beads_[i].t) * g_); }

  double kinetic_energy() const {
    double e = 0;
    for (std::size_t i = 0; i < size(); ++i)
      if (!fixed_[i]) e += 0.5 * mass_[i] * velocity(i).squaredNorm();
    return e;
  }
  double potential_energy() const {  // of every bead, from z = 0 (static ones keep theirs)
    double e = 0;
    for (std::size_t i = 0; i < size(); ++i) e += mass_[i] * settings_.gravity * position(i)[vz];
    return e;
  }
  Vec momentum() const {
    Vec m = Vec::Zero();
    for (std::size_t i = 0; i < size(); ++i)
      if (!fixed_[i]) m += mass_[i] * velocity(i);
    return m;
  }

  // Smallest surface gap over all pairs at the present time (< 0: overlap),
  // and the lowest bead's gap to the sticky floor. Pairs of static beads do
  // not count: they never meet (the tumbler's wall beads, on a circle at an
  // arc spacing of about d, overlap by up to ~1e-4 d).
  double min_gap() const {
    double gap = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < size(); ++i) {
      const Vec xi = position(i);
      if (floor_) gap = std::min(gap, xi[vz] - beads_[i].r);
      for_cells(lists_.cell(i), -1, 0, [&](std::int32_t j, const Vec& shift) {
        if (static_cast<std::size_t>(j) <= i || (fixed_[i] && fixed_[j])) return;
        gap = std::min(gap, (position(j) + shift - xi).norm() - beads_[i].r - beads_[j].r);
      });
    }
    return gap;
  }

  // The present state into p (same beads, same order): positions with their
  // periodic images, velocities exactly as flown; static beads frozen
  // (Particles::freeze: wall beads at rest).
  void write_to(Particles<D>& p) const {
    for (std::size_t i = 0; i < size(); ++i) {
      p.x[i] = position(i);
      p.v[i] = velocity(i);
      p.image[i] = image_[i];
      if (fixed_[i] && !p.is_wall(i)) p.freeze(i);
    }
  }

 private:
  struct alignas(D == 3 ? 64 : 16) Bead {
    Vec x, v;
    double t, r;
  };
  // The event loop's (event/event_loop.hpp); a crossing with axis -1 is
  // the bead's landing on the floor.
  using Loop = EventLoop<EdmdDeposit>;
  using typename Loop::Prediction;
  using Loop::now_, Loop::counter_, Loop::pred_, Loop::calendar_;
  using Loop::reset_events, Loop::schedule, Loop::predict, Loop::step, Loop::earliest_in_hand, Loop::keep_earliest;
  using Cell = std::array<int, D>;

  Box<D> box_;
  DepositSettings settings_;
  bool floor_ = true;               // settings_.sticky_floor
  std::array<bool, D> periodic_{};  // box_.periodic
  bool bounded_across_ = false;     // some horizontal axis is not periodic
  Vec g_;
  std::vector<Bead> beads_;
  std::vector<double> mass_;
  std::vector<std::array<int, D>> image_;
  std::vector<char> fixed_;
  std::vector<double> last_collision_;
  DepositCounters counters_;
  // The cell grid: periodic across, or bounded with open edge layers (each
  // holds everything beyond it); along z bounded by the floor below (or open)
  // and open above (the top layer holds everything higher).
  CellLists<D> lists_;
  std::array<double, D> w_{}, lo_{};

  // f(j, shift) for the beads of the cells around c (as CellGrid::for_cells);
  // no cells below the bottom layer, above the top layer or beyond the edge
  // layers of a non-periodic axis.
  template <class F>
  void for_cells(const Cell& c, int fixed, int layer, F&& f) const {
    Cell lo, hi;
    for (int k = 0; k < D; ++k) lo[k] = -1, hi[k] = 1;
    if (fixed >= 0) lo[fixed] = hi[fixed] = layer;
    lo[vz] = std::max(lo[vz], -c[vz]);
    hi[vz] = std::min(hi[vz], lists_.count(vz) - 1 - c[vz]);
    if (lo[vz] > hi[vz]) return;
    if (bounded_across_)
      for (int k = 0; k < D; ++k) {
        if (k == vz || periodic_[k]) continue;
        lo[k] = std::max(lo[k], -c[k]);
        hi[k] = std::min(hi[k], lists_.count(k) - 1 - c[k]);
        if (lo[k] > hi[k]) return;
      }
    Cell o = lo;
    for (;;) {
      Cell n;
      Vec shift = Vec::Zero();
      for (int k = 0; k < D; ++k) {
        n[k] = c[k] + o[k];
        if (k == vz) continue;
        if (n[k] < 0) n[k] += lists_.count(k), shift[k] = -box_.length(k);
        else if (n[k] >= lists_.count(k)) n[k] -= lists_.count(k), shift[k] = box_.length(k);
      }
      lists_.for_cell(n, [&](std::int32_t j) { f(j, shift); });
      int k = 0;
      while (k < D && o[k] == hi[k]) o[k] = lo[k], ++k;
      if (k == D) break;
      ++o[k];
    }
  }

  void advance(std::uint32_t i) {
    Bead& b = beads_[i];
    const double dt = now_ - b.t;
    b.x += b.v * dt + 0.5 * dt * dt * g_;
    b.v += dt * g_;
    b.t = now_;
  }

  double floor_time(const Bead& b) const {
    return flight::first_exit_time(-0.5 * g_[vz], -b.v[vz], b.r - b.x[vz]);
  }

  // Earliest contact of falling bead i (at the present) with the beads of the
  // given cells, improving on pred_[i].collision.
  void search(std::uint32_t i, int fixed, int layer) {
    const Bead& bi = beads_[i];
    EarliestContact earliest = earliest_in_hand(i);
    // It freezes on the floor then: nothing later counts.
    const double t_floor = floor_ ? floor_time(bi) : EventCalendar::never;
    const Vec a = -0.5 * g_;
    for_cells(lists_.cell(i), fixed, layer, [&](std::int32_t j, const Vec& shift) {
      if (static_cast<std::uint32_t>(j) == i) return;
      const Bead& bj = beads_[j];
      double s;
      if (fixed_[j]) {
        s = flight::static_contact_time(Vec(bj.x + shift - bi.x), Vec(-bi.v), a, bi.r + bj.r,
                                        std::min(earliest.best, t_floor));
      } else {
        const double dt = now_ - bj.t;
        const Vec r = bj.x + bj.v * dt + 0.5 * dt * dt * g_ + shift - bi.x;
        const Vec u = bj.v + dt * g_ - bi.v;
        s = flight::contact_time(r, u, bi.r + bj.r);
      }
      earliest.offer(s, j);
    });
    keep_earliest(i, earliest);
  }

  void predict_crossing(std::uint32_t i) {
    const Bead& b = beads_[i];
    Prediction& P = pred_[i];
    double best = EventCalendar::never;
    const Cell& ci = lists_.cell(i);
    for (int k = 0; k < D; ++k) {
      const double lo = lo_[k] + ci[k] * w_[k], hi = lo + w_[k];
      double up, down;
      int down_axis = k;
      if (k == vz) {
        up = ci[k] + 1 < lists_.count(k) ? flight::first_exit_time(0.5 * g_[k], b.v[k], b.x[k] - hi)
                                         : EventCalendar::never;
        if (ci[k] > 0) {
          down = flight::first_exit_time(-0.5 * g_[k], -b.v[k], lo - b.x[k]);
        } else if (floor_) {
          down = floor_time(b);
          down_axis = -1;
        } else {
          down = EventCalendar::never;  // the open bottom layer
        }
      } else {
        // A non-periodic axis's edge layers are open: no crossing out of them.
        const bool wraps = periodic_[k];
        up = wraps || ci[k] + 1 < lists_.count(k) ? flight::straight_exit_time(b.x[k], b.v[k], hi, 1)
                                                  : EventCalendar::never;
        down = wraps || ci[k] > 0 ? flight::straight_exit_time(b.x[k], b.v[k], lo, -1) : EventCalendar::never;
      }
      if (up < best) best = up, P.axis = k, P.dir = 1;
      if (down < best) best = down, P.axis = down_axis, P.dir = -1;
    }
    P.crossing = now_ + best;
  }

  void cross(std::uint32_t i) {
    if (pred_[i].axis < 0) return freeze(i);
    advance(i);
    Prediction& P = pred_[i];
    const int k = P.axis, dir = P.dir;
    int c = lists_.cell(i)[k] + dir;
    if (periodic_[k]) {
      if (c < 0) c = lists_.count(k) - 1, beads_[i].x[k] += box_.length(k), --image_[i][k];
      else if (c >= lists_.count(k)) c = 0, beads_[i].x[k] -= box_.length(k), ++image_[i][k];
    }
    lists_.set_axis(static_cast<std::int32_t>(i), k, c);
    ++counters_.cell_crossings;
    this->search_after_crossing(i, k, dir);
    predict_crossing(i);
    schedule(i);
  }

  void freeze(std::uint32_t i) {
    advance(i);
    Bead& b = beads_[i];
    counters_.frozen_energy += 0.5 * mass_[i] * b.v.squaredNorm();
    ++counters_.frozen;
    b.v.setZero();
    fixed_[i] = 1;
    ++counter_[i];  // predictions against it while falling are stale now
    pred_[i] = Prediction{};
    calendar_.schedule(i, EventCalendar::never);
    // Its falling neighbours learn of their contacts with it now.
    const Vec a = -0.5 * g_;
    for_cells(lists_.cell(i), -1, 0, [&](std::int32_t j, const Vec& shift) {
      if (fixed_[j]) return;
      const Bead& bj = beads_[j];
      const auto falling = static_cast<std::uint32_t>(j);
      EarliestContact earliest = earliest_in_hand(falling);
      const double dt = now_ - bj.t;
      const Vec xj = bj.x + bj.v * dt + 0.5 * dt * dt * g_;
      const Vec vj = bj.v + dt * g_;
      earliest.offer(flight::static_contact_time(Vec(b.x - shift - xj), Vec(-vj), a, b.r + bj.r, earliest.best), i);
      if (earliest.found) keep_earliest(falling, earliest), schedule(falling);
    });
  }

  void collide(std::uint32_t i, std::uint32_t j) {
    const bool wall = fixed_[j];
    advance(i);
    if (!wall) advance(j);
    Bead& bi = beads_[i];
    Bead& bj = beads_[j];
    Vec r = bj.x - bi.x;
    r += box_.minimum_image_shift(r);
    const double dist = r.norm();
    const Vec n = r / dist;
    const Vec vj = wall ? Vec(Vec::Zero()) : bj.v;
    const double un = (vj - bi.v).dot(n);
    const double wi = 1 / mass_[i], wj = wall ? 0.0 : 1 / mass_[j];
    const bool recent = now_ - last_collision_[i] < settings_.contact_time ||
                        (!wall && now_ - last_collision_[j] < settings_.contact_time);
    const double e = recent ? 1.0 : settings_.restitution;
    if (recent && settings_.restitution < 1) ++counters_.tc_elastic;
    const double J = (1 + e) * un / (wi + wj);
    bi.v += J * wi * n;
    counters_.dissipated += 0.5 * (1 - e * e) * un * un / (wi + wj);
    ++counters_.collisions;
    ++counter_[i];
    last_collision_[i] = now_;
    if (wall) {
      ++counters_.static_collisions;
    } else {
      bj.v -= J * wj * n;
      ++counter_[j];
      last_collision_[j] = now_;
    }
    predict(i);
    if (!wall) predict(j);
  }
};

}  // namespace granseg
