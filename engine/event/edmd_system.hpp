// Event-driven molecular dynamics of hard disks (2D) and spheres (3D) in a
// periodic box, or one periodic across and bounded along the vertical by two
// hard flat walls: beads fly freely between instantaneous binary collisions
// (and collisions with the walls). Writes no files; observers read its state
// between calls.
//
// Template parameters choose what a scene pays for:
//   D        2 (disks) or 3 (spheres)
//   Gravity  false: straight flight. true: parabolic flight under a uniform g;
//            a pair still moves in a straight line relative to itself, so only
//            cell crossings along g need a quadratic (event/flight.hpp).
//   Spin     false: smooth beads, no angular velocity stored. true: rough
//            beads with spin (a 3-vector in 3D, the scalar normal to the plane
//            in 2D, as core/dim.hpp) and Walton's frictional collision rule.
//            Spin is constant in flight (no torque), so it is never advanced
//            and the neighbour search reads nothing more than without it.
//   Walls    false: every box direction periodic. true: the vertical axis
//            z = Dim<D>::vertical is not periodic (box.periodic[z] false, the
//            others true) and is bounded by two hard flat walls of infinite
//            mass at z = box.lo[z] and z = box.hi[z]. A compile-time switch,
//            so the periodic instantiation runs exactly the code it ran before
//            walls existed (same trajectory bit for bit, same cost).
//
// Scheme: one scheduled event per bead (Smallenburg, Eur. Phys. J. E 45, 22
// (2022)): the earlier of its next collision (over the beads in its own and
// the adjacent cells) and its next cell crossing, in an indexed heap
// (event/calendar.hpp). A bead's state is stored at its own last event time
// (lazy update); a collision bumps both beads' counters, so a prediction
// whose partner has changed course since is found stale when due and the bead
// is predicted afresh. On a cell crossing only the newly adjacent layer of
// cells is searched; the prediction in hand stays valid if its partner has not
// changed course. The one-prediction-per-bead invariant that makes this exact:
// a pair's next contact is known to whichever of the two last changed
// velocity or cell, and that bead is due no later than the contact.
//
// Collisions: normal restitution e, impulse J = (1 + e) m_ij u_n along the
// line of centres (m_ij the reduced mass; inv_mass 0 gives a bead of infinite
// mass). TC model against inelastic collapse (Luding & McNamara, Granular
// Matter 1, 113 (1998)): a collision in which either bead had collided less
// than contact_time before is elastic; with the constant-collision-time
// contact law every pair has the same t_c, so one number serves. With Spin
// such a collision is also smooth (beta = -1, no tangential impulse), i.e.
// e = 1, beta = -1: the frictionless elastic collision, which neither
// dissipates nor moves energy between translation and rotation. This is our
// choice, not one read in the TC paper; beta = +1 (perfectly rough) would
// conserve energy too but keep exchanging it with the spins.
//
// Walton's rule (O. R. Walton, Mech. Mater. 16, 239 (1993); the form used by
// Luding, Huthmann, McNamara & Zippelius, PRE 58, 3416 (1998)): with g_n, g_t the
// normal and tangential parts of the relative velocity of the contact points,
// g_n' = -e g_n and g_t' = -beta g_t, where
//   beta = min(beta0, -1 + mu (1 + e) (1 + 1/q) |g_n| / |g_t|),
// q = I / (m a^2) = 4 I / (m d^2) (2/5 spheres, 1/2 disks): beta0 while the
// contact sticks, the Coulomb limit |P_t| = mu |P_n| when it slides. The
// derivation for unequal beads and an infinite-mass partner is at
// tangential_impulse().
//
// Cells: a uniform grid no finer than the largest diameter, so the 3^D cells
// around a bead hold every bead it can touch. With one large tracer among
// small beads every cell is the tracer's size and holds ~ (D_large/d)^D small
// beads, and each prediction tests all of them: correct but slow. The
// LargeBeads variant below is the two-level treatment for that case.
//
// LargeBeads (template switch, false by default: the other instantiations
// compile none of it and run the code they ran before). Beads of diameter
// above EdmdSettings::large_diameter (0: twice the smallest diameter) are
// "large" and kept out of the grid, which is sized on the largest small
// diameter. Periodic box, no gravity, no walls (static_assert). Searches:
//   large bead L, at every prediction (after a collision, or a stale one) and
//     at a horizon event, i.e. once it has moved `margin` = half a cell since
//     its last search: the small beads in the block B(L) of cells that meet
//     the cube of half side rho = R_L + r_small_max + margin around its
//     present (wrapped) centre X, each cell with its periodic image shift,
//     and every other large bead (minimum image). B(L) is kept until L's
//     next search. A horizon search bumps no counter (L keeps its course).
//   small bead S, at every prediction and at every cell crossing: its cells
//     as before, and each large bead L whose block B(L) holds S's cell (with
//     the image shift of that cell in B(L)).
// Invariant (why every contact is found). Let S touch L at t*. L is within
// margin of X (its centre at its last search, which is at most one margin of
// flight old), so S's centre is within rho of X along every axis and S's cell
// at t* is in B(L). Take the later of (a) L's last search and (b) S's last
// prediction or crossing, before t*. If (a): S was already in its t* cell, in
// B(L), on its t* course, so L tested it. If (b): L was on its t* course with
// its t* block, and S's cell was in it, so S tested L. Either way the one that
// acted last holds the contact and is due no later than t*; a partner that
// changes course since bumps its counter and the holder finds it stale, as
// between small beads. Large pairs: at the later of the two last searches
// both centres are within margin of their contact positions, so the pair is
// within R_a + R_b + 2 margin along every axis, less than half the box (the
// constructor checks), and the minimum image is the touching one. B(L) must
// not wrap onto itself (at most cells(k) cells along each axis: checked).
// Positions are compared to cell faces with the grid's own hair of slack, and
// rho carries a relative 1e-9 more.
//
// Walls (Walls = true): a bead of radius r meets the bottom wall when
// z - r = lo, the top one when z + r = hi; its normal velocity becomes
// -e_w times itself (EdmdSettings::wall_restitution), so the wall takes the
// momentum m (1 + e_w) |v_z| (EdmdCounters::wall_momentum, for the pressure).
// The TC model applies with the bead's own last collision time (bead or
// wall): a wall collision within contact_time of it is elastic (and smooth).
// With Spin and friction > 0 Walton's rule acts against the wall as against a
// flat partner of infinite mass and inertia, at rest: the tangential code
// below with w_j = k_j = 0 (K / W = 1 + 1/q as for an infinite-mass bead).
// The cell grid is bounded along z (no wrap; every axis still needs 3 cells,
// so the box must be at least 3 largest diameters high); only a bead in the
// bottom (top) cell layer can reach the bottom (top) wall, as a cell is wider
// than a diameter, so the wall event replaces that layer's crossing out of
// the grid in the bead's single prediction (the earliest of collision, cell
// crossing and wall), timed by the same roots as a crossing (a quadratic under
// gravity, flight::first_exit_time). A wall collision bumps the bead's
// counter, so its partners' predictions are found stale as after a collision.
// Under gravity with e_w < 1 and no TC model a bead coming to rest on the
// floor collapses inelastically (bounces ever closer in time, then a zero-time
// event loop when it is at rest on it): use contact_time > 0 there.
//
// Time is kept absolute (no moving origin): over 1e4 time units the lazy
// positions x + v (t - t_i) lose ~1e-12 of a diameter, far below what any
// observable here resolves.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/dim.hpp"
#include "core/particles.hpp"
#include "event/calendar.hpp"
#include "event/cell_grid.hpp"
#include "event/event_loop.hpp"
#include "event/flight.hpp"

namespace granseg {

struct EdmdSettings {
  double restitution = 1.0;   // normal restitution e, 0 < e <= 1
  double contact_time = 0.0;  // t_c of the TC model; 0 switches it off
  // Walton's rule, only with Spin (a frictionless system refuses friction > 0):
  double friction = 0.0;                // Coulomb mu >= 0 (infinity: always sticking, beta = beta0); 0: smooth
  double tangential_restitution = 1.0;  // beta0 in [-1, 1] of a sticking contact (-1 smooth, 1 perfectly rough)
  double wall_restitution = 1.0;        // normal restitution e_w against the hard walls (Walls only), 0 < e_w <= 1
  double large_diameter = 0.0;          // LargeBeads only: beads wider than this are large (0: twice the smallest diameter)
};

// Running totals since construction.
struct EdmdCounters {
  std::uint64_t collisions = 0;
  std::uint64_t cell_crossings = 0;
  std::uint64_t stale = 0;  // predictions whose partner had changed course when due
  double virial = 0.0;      // sum over collisions of r_ij . dp_i (pressure: W / (D V t))
  double dissipated = 0.0;  // kinetic energy (translational and rotational) lost in collisions
  std::uint64_t sliding = 0;  // Spin: collisions at the Coulomb limit (beta < beta0), wall ones included
  // Walls only (bead-wall collisions are not in `collisions` nor `virial`):
  std::uint64_t wall_collisions = 0;
  std::array<double, 2> wall_momentum{};  // normal momentum given to the bottom [0] and top [1] wall
  std::uint64_t horizon_searches = 0;      // LargeBeads only: re-searches of a large bead that moved a margin
};

template <int D, bool Gravity = false, bool Spin = false, bool Walls = false, bool LargeBeads = false>
class EdmdSystem : EventLoop<EdmdSystem<D, Gravity, Spin, Walls, LargeBeads>> {
  friend EventLoop<EdmdSystem>;
  static_assert(!LargeBeads || (!Gravity && !Walls), "EdmdSystem: LargeBeads is done for periodic boxes without gravity");

 public:
  using Vec = typename Dim<D>::Vec;
  using AngVec = typename Dim<D>::AngVec;
  static constexpr int dimension = D;
  static constexpr bool has_gravity = Gravity;
  static constexpr bool has_spin = Spin;
  static constexpr bool has_walls = Walls;

  // Every direction of the box must be periodic, or with Walls every one but
  // the vertical, which must not be (then every bead must lie between the
  // walls: lo + r <= z <= hi - r); the beads must not overlap. gravity is
  // ignored unless Gravity. With Spin
  // the angular velocities are p.w and the inertia 1 / p.inv_inertia (0 for
  // a bead that never turns, as a wall bead).
  EdmdSystem(const Particles<D>& p, const Box<D>& box, EdmdSettings settings, const Vec& gravity = Vec::Zero())
      : box_(box), settings_(settings), g_(Gravity ? gravity : Vec::Zero()) {
    for (int k = 0; k < D; ++k)
      if (Walls && k == vz) {
        if (box.periodic[k]) throw std::invalid_argument("EdmdSystem: with walls the vertical must not be periodic");
      } else if (!box.periodic[k]) {
        throw std::invalid_argument(Walls ? "EdmdSystem: with walls every direction but the vertical must be periodic"
                                          : "EdmdSystem: every direction must be periodic");
      }
    if (Walls && !(settings.wall_restitution > 0 && settings.wall_restitution <= 1))
      throw std::invalid_argument("EdmdSystem: need 0 < wall_restitution <= 1");
    // Inelastic bounces on a floor under gravity shrink geometrically to a
    // bead at rest making zero-time events forever; the TC model stops that.
    if (Walls && Gravity && settings.wall_restitution < 1 && settings.contact_time == 0)
      throw std::invalid_argument("EdmdSystem: an inelastic wall under gravity needs the TC model (contact_time > 0)");
    if (!(settings.restitution > 0 && settings.restitution <= 1) || settings.contact_time < 0)
      throw std::invalid_argument("EdmdSystem: need 0 < restitution <= 1 and contact_time >= 0");
    if (!(settings.friction >= 0) || !(settings.tangential_restitution >= -1 && settings.tangential_restitution <= 1))
      throw std::invalid_argument("EdmdSystem: need friction >= 0 and -1 <= tangential_restitution <= 1");
    if (!Spin && settings.friction != 0)
      throw std::invalid_argument("EdmdSystem: friction needs the Spin variant (EdmdSystem<D, Gravity, true>)");
    // Infinite mass: a bead the collisions never move. Two of them must not
    // meet (the impulse would be 0 / 0), so they stay at rest; under gravity
    // they would fall (static beads under gravity: event/edmd_deposit.hpp).
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.inv_mass[i] == 0) {
        if (Gravity && gravity != Vec::Zero())
          throw std::invalid_argument("EdmdSystem: bead " + std::to_string(i) +
                                      " has infinite mass (inv_mass 0) and would fall under gravity; "
                                      "static beads under gravity are EdmdDeposit's");
        if (p.v[i] != Vec::Zero())
          throw std::invalid_argument("EdmdSystem: bead " + std::to_string(i) +
                                      " has infinite mass (inv_mass 0) and moves: such beads must be at rest, "
                                      "so that no two of them meet");
      }
    const std::size_t n = p.size();
    beads_.resize(n);
    inv_mass_ = p.inv_mass;
    mass_ = p.mass;
    image_ = p.image;
    if constexpr (Spin) {
      w_ = p.w;
      inv_inertia_ = p.inv_inertia;
    }
    reset_events(n);
    last_collision_.assign(n, -std::numeric_limits<double>::infinity());
    double r_max = 0;
    for (std::size_t i = 0; i < n; ++i) {
      Bead& b = beads_[i];
      b.x = p.x[i];
      b.v = p.v[i];
      b.t = 0;
      b.r = p.radius[i];
      r_max = std::max(r_max, b.r);
      if constexpr (Walls)
        if (!(b.x[vz] - b.r >= box.lo[vz] && b.x[vz] + b.r <= box.hi[vz]))
          throw std::invalid_argument("EdmdSystem: a bead lies beyond a wall");
      for (int k = 0; k < D; ++k) {  // wrap into [lo, hi)
        if (Walls && k == vz) continue;
        const double L = box.length(k);
        const double s = std::floor((b.x[k] - box.lo[k]) / L);
        b.x[k] -= s * L;
        image_[i][k] += static_cast<int>(s);
      }
    }
    if constexpr (LargeBeads) {
      setup_large(settings.large_diameter);
    } else {
      // Cells no narrower than the largest diameter (event/cell_grid.hpp).
      if (!grid_.layout(box, 2 * r_max, n))
        throw std::invalid_argument("EdmdSystem: the box must span at least 3 largest diameters");
      for (std::size_t i = 0; i < n; ++i) grid_.insert(static_cast<std::int32_t>(i), beads_[i].x);
    }
    for (std::uint32_t i = 0; i < n; ++i) predict(i);
  }

  std::size_t size() const { return beads_.size(); }
  double time() const { return now_; }
  const Box<D>& box() const { return box_; }
  const EdmdCounters& counters() const { return counters_; }
  double radius(std::size_t i) const { return beads_[i].r; }
  // Time of bead i's last collision (with a bead or a wall); -infinity before the first.
  double last_collision_time(std::size_t i) const { return last_collision_[i]; }
  double mass(std::size_t i) const { return mass_[i]; }
  // LargeBeads: how many beads are kept out of the grid (0 otherwise).
  std::size_t large_count() const { return large_.size(); }

  // Processes every event due up to t_end; the system is then at t_end.
  void run_until(double t_end) { this->run_events_until(t_end); }
  // Processes events until n more bead-bead collisions have happened, or
  // until none is coming: no event left, or 1000 events per bead in a row
  // without one (a lone bead between walls, beads whose paths never meet; a
  // gas makes a few events per collision).
  void run_collisions(std::uint64_t n) {
    const std::uint64_t target = counters_.collisions + n;
    const std::uint64_t patience = 1000 * (size() + 1);
    std::uint64_t last = counters_.collisions, without = 0;
    while (counters_.collisions < target && calendar_.next_time() < EventCalendar::never && without < patience) {
      step();
      if (counters_.collisions != last) last = counters_.collisions, without = 0;
      else ++without;
    }
  }

  // Position (wrapped into the box) and velocity at the present time.
  Vec position(std::size_t i) const {
    const Bead& b = beads_[i];
    const double dt = now_ - b.t;
    if constexpr (Gravity) return b.x + b.v * dt + 0.5 * dt * dt * g_;
    else return b.x + b.v * dt;
  }
  Vec velocity(std::size_t i) const {
    if constexpr (Gravity) return beads_[i].v + (now_ - beads_[i].t) * g_;
    else return beads_[i].v;
  }

  // Angular velocity (constant between collisions); zero without Spin.
  AngVec angular_velocity(std::size_t i) const {
    if constexpr (Spin) return w_[i];
    else return Dim<D>::ang_zero();
  }

  // Translational kinetic energy of the finite-mass beads.
  double kinetic_energy() const {
    double e = 0;
    for (std::size_t i = 0; i < size(); ++i)
      if (inv_mass_[i] > 0) e += 0.5 * mass_[i] * velocity(i).squaredNorm();
    return e;
  }
  // Rotational kinetic energy, sum of I w^2 / 2 over the beads that turn; 0 without Spin.
  double rotational_energy() const {
    double e = 0;
    if constexpr (Spin)
      for (std::size_t i = 0; i < size(); ++i)
        if (inv_inertia_[i] > 0) e += 0.5 * Dim<D>::ang_norm2(w_[i]) / inv_inertia_[i];
    return e;
  }
  Vec momentum() const {
    Vec m = Vec::Zero();
    for (std::size_t i = 0; i < size(); ++i)
      if (inv_mass_[i] > 0) m += mass_[i] * velocity(i);
    return m;
  }

  // Smallest surface gap (distance minus contact distance) over all pairs at
  // the present time, and with Walls over the bead-wall gaps too; negative
  // means an overlap.
  double min_gap() const {
    double gap = std::numeric_limits<double>::infinity();
    if constexpr (LargeBeads)
      for (std::uint32_t L : large_) {  // every pair with a large bead, minimum image
        const Vec xl = position(L);
        for (std::size_t j = 0; j < size(); ++j) {
          if (j == L || (large_slot_[j] >= 0 && j < L)) continue;
          Vec r = position(j) - xl;
          r += box_.minimum_image_shift(r);
          gap = std::min(gap, r.norm() - beads_[L].r - beads_[j].r);
        }
      }
    for (std::size_t i = 0; i < size(); ++i) {
      if constexpr (LargeBeads)
        if (large_slot_[i] >= 0) continue;
      const Vec xi = position(i);
      if constexpr (Walls)
        gap = std::min({gap, xi[vz] - beads_[i].r - box_.lo[vz], box_.hi[vz] - xi[vz] - beads_[i].r});
      grid_.template for_cells<Walls>(grid_.cell(i), -1, 0, [&](std::int32_t j, const Vec& shift) {
        if (static_cast<std::size_t>(j) <= i) return;
        gap = std::min(gap, (position(j) + shift - xi).norm() - beads_[i].r - beads_[j].r);
      });
    }
    return gap;
  }

  // The present state into p (same beads, same order): positions wrapped
  // into the box with their periodic images, velocities.
  void write_to(Particles<D>& p) const {
    for (std::size_t i = 0; i < size(); ++i) {
      p.x[i] = position(i);
      p.v[i] = velocity(i);
      p.image[i] = image_[i];
      if constexpr (Spin) p.w[i] = w_[i];
    }
  }

 private:
  // What the neighbour search reads, kept to one cache line in 3D.
  struct alignas(D == 3 ? 64 : 16) Bead {
    Vec x;        // position at time t
    Vec v;        // velocity at time t
    double t;     // time of this bead's last update
    double r;     // radius
  };
  static constexpr int vz = Dim<D>::vertical;
  // The event loop's (event/event_loop.hpp); a crossing with axis -1 is a
  // wall collision, dir -1 the bottom wall, +1 the top.
  using Loop = EventLoop<EdmdSystem>;
  using typename Loop::Prediction;
  using Loop::now_, Loop::counter_, Loop::pred_, Loop::calendar_;
  using Loop::reset_events, Loop::schedule, Loop::step;
  using Loop::contact_holds, Loop::earliest_in_hand, Loop::keep_earliest;

  Box<D> box_;
  EdmdSettings settings_;
  Vec g_;
  std::vector<Bead> beads_;
  std::vector<double> inv_mass_, mass_;
  std::vector<AngVec> w_;            // Spin only (empty otherwise): angular velocities
  std::vector<double> inv_inertia_;  // Spin only
  std::vector<std::array<int, D>> image_;
  std::vector<double> last_collision_;
  CellGrid<D> grid_;
  EdmdCounters counters_;
  // LargeBeads only (empty otherwise).
  struct Block {                      // B(L): cells lo[k] .. lo[k] + count[k] - 1, unwrapped (may leave 0..cells-1)
    std::array<int, D> lo{}, count{};
  };
  std::vector<std::uint32_t> large_;  // the large beads
  std::vector<int> large_slot_;       // bead -> its index in large_, -1 for a small bead
  std::vector<Block> block_;          // per large bead, its block at its last search
  double margin_ = 0;                 // flight of a large bead between its searches
  double r_small_max_ = 0;

  void setup_large(double large_diameter) {
    const std::size_t n = beads_.size();
    double r_min = std::numeric_limits<double>::infinity();
    for (const Bead& b : beads_) r_min = std::min(r_min, b.r);
    const double cut = large_diameter > 0 ? large_diameter : 4 * r_min;
    large_slot_.assign(n, -1);
    r_small_max_ = 0;
    double r_large_max = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (2 * beads_[i].r > cut) {
        large_slot_[i] = static_cast<int>(large_.size());
        large_.push_back(static_cast<std::uint32_t>(i));
        r_large_max = std::max(r_large_max, beads_[i].r);
      } else {
        r_small_max_ = std::max(r_small_max_, beads_[i].r);
      }
    if (r_small_max_ == 0) throw std::invalid_argument("EdmdSystem: LargeBeads needs small beads");
    if (!grid_.layout(box_, 2 * r_small_max_, n))
      throw std::invalid_argument("EdmdSystem: the box must span at least 3 small diameters");
    for (std::size_t i = 0; i < n; ++i)
      if (large_slot_[i] < 0) grid_.insert(static_cast<std::int32_t>(i), beads_[i].x);
    margin_ = 0.5 * grid_.narrowest();
    for (int k = 0; k < D; ++k) {
      const double rho = (r_large_max + r_small_max_ + margin_) * (1 + 1e-9);
      if (2 * rho / grid_.width(k) + 2 > grid_.cells(k))
        throw std::invalid_argument("EdmdSystem: the box is too small for the largest bead's search block");
      if (2 * (2 * r_large_max + 2 * margin_) >= box_.length(k) && large_.size() > 1)
        throw std::invalid_argument("EdmdSystem: the box is too small for two large beads");
    }
    block_.resize(large_.size());
  }

  // Small bead i (at the present) against every large bead whose block holds
  // its cell, improving on pred_[i].collision.
  void search_large_partners(std::uint32_t i) {
    const Bead& bi = beads_[i];
    const auto& c = grid_.cell(i);
    EarliestContact earliest = earliest_in_hand(i);
    for (std::size_t s = 0; s < large_.size(); ++s) {
      const Block& B = block_[s];
      Vec shift = Vec::Zero();  // L's image offset relative to i
      bool inside = true;
      for (int k = 0; k < D; ++k) {
        const int nc = grid_.cells(k);
        int off = (c[k] - B.lo[k]) % nc;
        if (off < 0) off += nc;
        if (off >= B.count[k]) {
          inside = false;
          break;
        }
        const int u = B.lo[k] + off;  // i's cell, unwrapped as in B
        shift[k] = -((u - c[k]) / nc) * box_.length(k);
      }
      if (!inside) continue;
      const std::uint32_t L = large_[s];
      const Bead& bl = beads_[L];
      const Vec r = bl.x + bl.v * (now_ - bl.t) + shift - bi.x;
      earliest.offer(flight::contact_time(r, Vec(bl.v - bi.v), bi.r + bl.r), L);
    }
    keep_earliest(i, earliest);
  }

  // Large bead i (advanced to the present): wraps it into the box, lays out
  // its block and tests the small beads there and the other large beads,
  // improving on pred_[i].collision; its next horizon search in P.crossing.
  void search_large(std::uint32_t i) {
    Bead& bi = beads_[i];
    for (int k = 0; k < D; ++k) {
      const double Lk = box_.length(k);
      const double s = std::floor((bi.x[k] - box_.lo[k]) / Lk);
      if (s != 0) bi.x[k] -= s * Lk, image_[i][k] += static_cast<int>(s);
    }
    EarliestContact earliest = earliest_in_hand(i);
    const double rho = (bi.r + r_small_max_ + margin_) * (1 + 1e-9);
    Block& B = block_[large_slot_[i]];
    for (int k = 0; k < D; ++k) {
      const double w = grid_.width(k);
      const int a = static_cast<int>(std::floor((bi.x[k] - rho - box_.lo[k]) / w));
      const int b = static_cast<int>(std::floor((bi.x[k] + rho - box_.lo[k]) / w));
      B.lo[k] = a;
      B.count[k] = b - a + 1;
    }
    std::array<int, D> o{};
    for (;;) {
      std::array<int, D> n;
      Vec shift = Vec::Zero();
      for (int k = 0; k < D; ++k) {
        const int nc = grid_.cells(k);
        const int u = B.lo[k] + o[k];
        const int m = u >= 0 ? u / nc : -((-u + nc - 1) / nc);  // floor(u / nc)
        n[k] = u - m * nc;
        shift[k] = m * box_.length(k);
      }
      grid_.for_cell(n, [&](std::int32_t j) {
        const Bead& bj = beads_[j];
        const Vec r = bj.x + bj.v * (now_ - bj.t) + shift - bi.x;
        earliest.offer(flight::contact_time(r, Vec(bj.v - bi.v), bi.r + bj.r), j);
      });
      int k = 0;
      while (k < D && o[k] == B.count[k] - 1) o[k] = 0, ++k;
      if (k == D) break;
      ++o[k];
    }
    for (std::uint32_t j : large_) {
      if (j == i) continue;
      const Bead& bj = beads_[j];
      Vec r = bj.x + bj.v * (now_ - bj.t) - bi.x;
      r += box_.minimum_image_shift(r);
      earliest.offer(flight::contact_time(r, Vec(bj.v - bi.v), bi.r + bj.r), j);
    }
    keep_earliest(i, earliest);
    Prediction& P = pred_[i];
    const double speed = bi.v.norm();
    P.crossing = speed > 0 ? now_ + margin_ / speed : EventCalendar::never;
    P.axis = 0, P.dir = 0;
  }
  bool is_large(std::uint32_t i) const {
    if constexpr (LargeBeads) return large_slot_[i] >= 0;
    else return false;
  }

  // Brings bead i's stored state to the present.
  void advance(std::uint32_t i) {
    Bead& b = beads_[i];
    const double dt = now_ - b.t;
    if constexpr (Gravity) {
      b.x += b.v * dt + 0.5 * dt * dt * g_;
      b.v += dt * g_;
    } else {
      b.x += b.v * dt;
    }
    b.t = now_;
  }

  // Earliest contact of bead i (at the present) with the beads of the given
  // cells, improving on pred_[i].collision. Bead i meets itself with r = u = 0,
  // which never collides, so it needs no test of its own.
  void search(std::uint32_t i, int fixed, int layer) {
    const Bead& bi = beads_[i];
    EarliestContact earliest = earliest_in_hand(i);
    grid_.template for_cells<Walls>(grid_.cell(i), fixed, layer, [&](std::int32_t j, const Vec& shift) {
      const Bead& bj = beads_[j];
      const double dt = now_ - bj.t;
      Vec r = bj.x + bj.v * dt + shift - bi.x;
      Vec u = bj.v - bi.v;
      if constexpr (Gravity) r += 0.5 * dt * dt * g_, u += dt * g_;
      earliest.offer(flight::contact_time(r, u, bi.r + bj.r), j);
    });
    keep_earliest(i, earliest);
  }

  // Next cell crossing of bead i (at the present).
  void predict_crossing(std::uint32_t i) {
    const Bead& b = beads_[i];
    Prediction& P = pred_[i];
    double best = EventCalendar::never;
    for (int k = 0; k < D; ++k) {
      if constexpr (Walls)
        if (k == vz) {  // the bottom (top) layer: its bead meets the wall, it never leaves the grid
          const int c = grid_.cell(i)[vz];
          const double lo = grid_.lower_face(i, k), hi = lo + grid_.width(k);
          const double up = c + 1 < grid_.cells(k) ? exit_time(b, k, hi, 1) : exit_time(b, k, box_.hi[k] - b.r, 1);
          const double down = c > 0 ? exit_time(b, k, lo, -1) : exit_time(b, k, box_.lo[k] + b.r, -1);
          if (up < best) best = up, P.axis = c + 1 < grid_.cells(k) ? k : -1, P.dir = 1;
          if (down < best) best = down, P.axis = c > 0 ? k : -1, P.dir = -1;
          continue;
        }
      const double lo = grid_.lower_face(i, k), hi = lo + grid_.width(k);
      const double up = exit_time(b, k, hi, 1), down = exit_time(b, k, lo, -1);
      if (up < best) best = up, P.axis = k, P.dir = 1;
      if (down < best) best = down, P.axis = k, P.dir = -1;
    }
    P.crossing = now_ + best;
  }

  // Time until bead b (at the present) reaches `face` along axis k moving
  // up (dir 1) or down (dir -1): a cell face, or with Walls a wall.
  double exit_time(const Bead& b, int k, double face, int dir) const {
    if (Gravity && g_[k] != 0) {
      return dir > 0 ? flight::first_exit_time(0.5 * g_[k], b.v[k], b.x[k] - face)
                     : flight::first_exit_time(-0.5 * g_[k], -b.v[k], face - b.x[k]);
    }
    return flight::straight_exit_time(b.x[k], b.v[k], face, dir);
  }

  // Everything afresh for bead i, already advanced to the present (the
  // event loop's predict, with the large beads' searches).
  void predict(std::uint32_t i) {
    pred_[i].collision = EventCalendar::never;
    if constexpr (LargeBeads)
      if (is_large(i)) {
        search_large(i);
        schedule(i);
        return;
      }
    search(i, -1, 0);
    if constexpr (LargeBeads) search_large_partners(i);
    predict_crossing(i);
    schedule(i);
  }

  void cross(std::uint32_t i) {
    if constexpr (Walls)
      if (pred_[i].axis < 0) return hit_wall(i);
    if constexpr (LargeBeads)
      if (is_large(i)) {  // horizon: it has flown a margin since its last search
        advance(i);
        Prediction& P = pred_[i];
        if (!contact_holds(P)) P.collision = EventCalendar::never;
        ++counters_.horizon_searches;
        search_large(i);
        schedule(i);
        return;
      }
    advance(i);
    Prediction& P = pred_[i];
    const int k = P.axis, dir = P.dir;
    if (const int wrapped = grid_.move(static_cast<std::int32_t>(i), k, dir)) {
      beads_[i].x[k] -= wrapped * box_.length(k);
      image_[i][k] += wrapped;
    }
    ++counters_.cell_crossings;
    this->search_after_crossing(i, k, dir);
    if constexpr (LargeBeads) search_large_partners(i);
    predict_crossing(i);
    schedule(i);
  }

  void collide(std::uint32_t i, std::uint32_t j) {
    advance(i);
    advance(j);
    Bead& bi = beads_[i];
    Bead& bj = beads_[j];
    Vec r = bj.x - bi.x;
    r += box_.minimum_image_shift(r);
    const double dist = r.norm();
    const Vec n = r / dist;
    const double un = (bj.v - bi.v).dot(n);  // < 0: approaching
    const double wi = inv_mass_[i], wj = inv_mass_[j];
    const bool recent = now_ - last_collision_[i] < settings_.contact_time ||
                        now_ - last_collision_[j] < settings_.contact_time;
    const double e = recent ? 1.0 : settings_.restitution;
    const double J = (1 + e) * un / (wi + wj);  // impulse on i along n (<= 0)
    bi.v += J * wi * n;
    bj.v -= J * wj * n;
    counters_.virial -= dist * J;
    counters_.dissipated += 0.5 * (1 - e * e) * un * un / (wi + wj);
    if constexpr (Spin)
      if (!recent) tangential_impulse(i, j, n, un, e);
    ++counters_.collisions;
    ++counter_[i];
    ++counter_[j];
    last_collision_[i] = last_collision_[j] = now_;
    predict(i);
    predict(j);
  }

  // Bead i meets the bottom (dir -1) or top (dir 1) wall: a collision with a
  // flat partner of infinite mass at rest, unit normal n = dir e_z from the
  // bead to the wall.
  void hit_wall(std::uint32_t i) {
    advance(i);
    Bead& b = beads_[i];
    const int dir = pred_[i].dir;
    // Pin the bead onto the wall against round-off in the flight.
    b.x[vz] = dir > 0 ? std::min(b.x[vz], box_.hi[vz] - b.r) : std::max(b.x[vz], box_.lo[vz] + b.r);
    const double un = -dir * b.v[vz];  // (v_wall - v_i) . n, < 0: approaching
    const bool recent = now_ - last_collision_[i] < settings_.contact_time;
    const double e = recent ? 1.0 : settings_.wall_restitution;
    if (un < 0) {  // (a bead touching the wall while leaving it is left alone)
      b.v[vz] = -e * b.v[vz];
      counters_.wall_momentum[dir > 0] += (1 + e) * mass_[i] * -un;
      counters_.dissipated += 0.5 * (1 - e * e) * mass_[i] * un * un;
      if constexpr (Spin)
        if (!recent) {
          Vec n = Vec::Zero();
          n[vz] = dir;
          const Vec g = -b.v - Dim<D>::cross(b.r * w_[i], n);  // partner at rest, not turning
          const double wi = inv_mass_[i], ki = inv_inertia_[i] * b.r;
          Vec Pt;
          if (walton(g, n, un, e, wi, wi + ki * b.r, Pt)) {
            b.v += wi * Pt;
            w_[i] += ki * Dim<D>::cross(n, Pt);
          }
        }
    }
    ++counters_.wall_collisions;
    ++counter_[i];
    last_collision_[i] = now_;
    predict(i);
  }

  // Walton's tangential impulse, after the normal one (they are independent:
  // the normal impulse leaves g_t as it was, P_t leaves g_n). Derivation, for beads i, j of radii a,
  // inverse masses w, inverse inertias k (both 0 for a bead of infinite
  // mass), angular velocities o, n the unit vector from i to j, P the impulse
  // on i (-P on j), both at the contact point x_i + a_i n = x_j - a_j n:
  //   contact-point velocities  c_i = v_i + o_i x (a_i n), c_j = v_j - o_j x (a_j n),
  //   g = c_j - c_i = u - (a_i o_i + a_j o_j) x n,   u = v_j - v_i;
  //   dv_i = w_i P, dv_j = -w_j P, do_i = k_i a_i n x P, do_j = k_j a_j n x P
  //   (torque (a_i n) x P on i, (-a_j n) x (-P) on j; in 2D x of two vectors
  //   is the scalar normal to the plane, core/dim.hpp);
  //   (n x P) x n = P_t, so dg = -(w_i + w_j) P - (k_i a_i^2 + k_j a_j^2) P_t:
  //   dg_n = -W P_n, W = w_i + w_j;  dg_t = -K P_t, K = W + k_i a_i^2 + k_j a_j^2.
  // g_t' = -beta g_t needs P_t = (1 + beta) g_t / K. The Coulomb limit
  // |P_t| <= mu |P_n| with |P_n| = (1 + e) |g_n| / W caps 1 + beta at
  // mu (1 + e) (K / W) |g_n| / |g_t|. For homogeneous beads k a^2 = w / q, so
  // K / W = 1 + 1/q whatever the masses and radii when both have the same q,
  // and against an infinite-mass bead (w_j = k_j = 0) as well: Walton's
  // (1 + 1/q). Energy: the change is -P.(g + g')/2 (g, g' before and after),
  // so the loss is (1 - e^2) g_n^2 / (2 W) + (1 - beta^2) |g_t|^2 / (2 K) >= 0.
  void tangential_impulse(std::uint32_t i, std::uint32_t j, const Vec& n, double gn, double e) {
    Bead& bi = beads_[i];
    Bead& bj = beads_[j];
    const double wi = inv_mass_[i], wj = inv_mass_[j];
    const double ki = inv_inertia_[i] * bi.r, kj = inv_inertia_[j] * bj.r;  // k a
    const Vec g = bj.v - bi.v - Dim<D>::cross(bi.r * w_[i] + bj.r * w_[j], n);
    Vec Pt;  // on i
    if (!walton(g, n, gn, e, wi + wj, wi + wj + ki * bi.r + kj * bj.r, Pt)) return;
    bi.v += wi * Pt;
    bj.v -= wj * Pt;
    const AngVec torque = Dim<D>::cross(n, Pt);  // n x P_t, times a for the torque
    w_[i] += ki * torque;
    w_[j] += kj * torque;
  }
  // The impulse P_t on i from the relative contact velocity g, W and K as
  // above (a wall: w_j = k_j = 0); false when there is none (smooth, or
  // g_t = 0). Counts the sliding collisions and the energy lost.
  bool walton(const Vec& g, const Vec& n, double gn, double e, double W, double K, Vec& Pt) {
    const double mu = settings_.friction, beta0 = settings_.tangential_restitution;
    if (mu == 0 || beta0 == -1) return false;  // smooth: no tangential impulse, the frictionless collision exactly
    const Vec gt = g - g.dot(n) * n;
    const double gt2 = gt.squaredNorm();
    if (gt2 == 0) return false;
    double beta = beta0;
    if (mu < std::numeric_limits<double>::infinity()) {
      const double limit = -1 + mu * (1 + e) * (K / W) * std::abs(gn) / std::sqrt(gt2);
      if (limit < beta0) beta = limit, ++counters_.sliding;
    }
    Pt = ((1 + beta) / K) * gt;
    counters_.dissipated += 0.5 * (1 - beta * beta) * gt2 / K;
    return true;
  }
};

}  // namespace granseg
