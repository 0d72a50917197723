// The soft-sphere DEM step: velocity Verlet for positions and momenta (and
// angular momenta when friction makes torques), the paper's contact law, a
// Verlet pair list. Writes no files; observers read its state between steps.
//
// Template parameters choose what a scene pays for:
//   D         2 (disks) or 3 (spheres)
//   Normal    ConstantCollisionTime or ConstantStiffness (contact/contact_law.hpp)
//   Friction  false: no tangential force, no contact history, no rotation.
//   Walls     how wall beads move (dem/wall_motion.hpp): StaticWalls (the
//             default, costs nothing) or RotatingWalls (the tumbler: exact
//             solid-body rotation set from the step count, its work on the
//             beads accumulated for the energy audit in walls.work).
//
// Integration (velocity Verlet with a velocity prediction for the dashpot):
//   v(n+1/2) = v(n) + dt/2 a(n);  x(n+1) = x(n) + dt v(n+1/2)
//   forces at n+1 use the predicted velocity v(n+1/2) + dt/2 a(n), so the
//   dashpot sees the velocity of time n+1 to O(dt^2), not the half-step one;
//   v(n+1) = v(n+1/2) + dt/2 a(n+1).
// Contact entry and exit: the dashpot makes the force jump at delta = 0, and
// plain Verlet then errs on the restitution by O(dt/t_c) depending on where in
// a step the contact began or ended (up to 5e-3 at 50 steps per contact). On
// the step where a pair's overlap changes sign the normal impulse over that
// step is corrected to the trapezoid over the part of the step in contact (the
// crossing time found by linear interpolation of the overlap). This makes the
// restitution error O(dt^2): below 1e-3 for 0.1 <= e <= 1 at 50 steps per
// contact (tests/test_binary_collision.cpp). Only the normal impulse is
// corrected; momentum is conserved exactly since it is applied to both beads.
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>  // sysconf: the L2 cache's size

#include "contact/contact_batch.hpp"
#include "contact/contact_law.hpp"
#include "core/archive.hpp"
#include "core/box.hpp"
#include "core/particles.hpp"
#include "dem/energy.hpp"
#include "dem/health_limits.hpp"
#include "dem/step_phases.hpp"
#include "dem/wall_motion.hpp"
#include "neighbours/pair_list.hpp"

namespace granseg {

// Bitwise +0.0, what a default State holds.
inline bool is_zero_bits(double x) { return std::bit_cast<std::uint64_t>(x) == 0; }

struct NormalState {
  double overlap = 0.0;  // > 0 while in contact (last step's overlap)
  double fn = 0.0;       // last step's normal force magnitude
  void swap_beads() {}   // symmetric in i and j
  bool is_default() const { return is_zero_bits(overlap) && is_zero_bits(fn); }
  template <class Self, class Ar>
  static void archive_fields(Self& s, Ar& ar) { ar(s.overlap, s.fn); }
};

template <int D>
struct FrictionState : NormalState {
  typename Dim<D>::Vec zeta = Dim<D>::Vec::Zero();  // tangential displacement of i relative to j
  void swap_beads() { zeta = -zeta; }
  bool is_default() const {
    bool zero = NormalState::is_default();
    for (int c = 0; c < D; ++c) zero = zero && is_zero_bits(zeta[c]);
    return zero;
  }
  template <class Self, class Ar>
  static void archive_fields(Self& s, Ar& ar) {
    NormalState::archive_fields(s, ar);
    ar(s.zeta);
  }
};

template <int D, class Normal, bool Friction, class Walls = StaticWalls<D>>
class DemSystem {
 public:
  using Vec = typename Dim<D>::Vec;
  using AngVec = typename Dim<D>::AngVec;
  using State = std::conditional_t<Friction, FrictionState<D>, NormalState>;
  static constexpr int dimension = D;
  static constexpr bool has_friction = Friction;
  static constexpr bool moving_walls = Walls::moves;
  using WallMotion = Walls;

  Particles<D> p;
  Box<D> box;
  Normal normal{};
  double stiffness_ratio = 2.0 / 7.0;  // k_s / k_n
  double friction = 0.0;               // mu
  double dt = 2e-6;
  Vec gravity = Vec::Zero();
  // The incline's sticky plane: a flowing bead touching z = 0 freezes.
  bool sticky_plane = false;
  int threads = 1;  // of the step; results differ between counts at round-off
  // Whether step() times its parts on each thread (phases): seven clock
  // reads a thread and step, for the benchmarks; results are unchanged.
  bool time_phases = false;
  // Whether, on several threads, a step that is known to need no list
  // rebuild lets each thread go on from its integration to the pairs among
  // its own beads without waiting for the others (see step()). Off: every
  // step waits at the barrier; results are bitwise the same either way.
  bool overlap_phases = true;
  std::uint64_t overlapped_steps = 0;  // steps taken that way, for tests and benchmarks
  // The wall motion's parameters and state (RotatingWalls: centre, omega, the
  // reference positions and the work done by the walls). The rotation angle
  // is omega * steps * dt: whoever starts the rotation sets steps = 0.
  Walls walls{};

  // Beads are reordered by cell, row by row (reorder()), every this many
  // list builds, so that neighbours in space are neighbours in memory (0:
  // never). Whoever follows beads by index re-finds them by id when
  // `reorders` changes.
  std::size_t sort_every_builds = 0;
  std::uint64_t reorders = 0;

  PairList<D, State> pairs;
  std::uint64_t steps = 0;
  double time = 0.0;

  void set_skin(double skin) { pairs.skin = skin; }

  // Another skin for a restored system (integration.skin may change on
  // resume): the list is rebuilt now with it, contact histories kept. The
  // contacts and their forces are the same for any skin; the list-build and
  // reordering schedule moves, so from here the run differs at round-off
  // from one that kept its skin.
  void change_skin(double skin) {
    if (skin == pairs.skin) return;
    pairs.skin = skin;
    rebuild();
    prediction_ = {};
  }

  // Call after beads are added, removed or reordered: wraps, rebuilds the
  // list from scratch (history lost) and evaluates forces.
  // Contacts present at a reset are taken as established: no entry correction.
  // Moving walls: the reference positions are taken from the beads' current
  // positions at the current angle, and wall beads get the solid-body
  // velocity and spin.
  void reset() {
    prediction_ = {};
    pairs.small.clear();
    pairs.large.clear();
    if constexpr (Walls::moves) {
      walls.capture(p, walls.angle(steps, dt));
      for (std::size_t i = 0; i < p.size(); ++i)
        if (p.inv_mass[i] == 0.0) {
          p.v[i] = walls.velocity(in_plane(p.x[i] - walls.centre));
          p.w[i] = walls.spin();
        }
    }
    rebuild();
    vp_ = p.v;
    compute_forces(false);
  }

  // One step. With several threads the whole step is one parallel region:
  // each thread integrates its beads and computes the forces of its pairs,
  // with two barriers: after the first half kick and drift (every position
  // is needed by the forces) and after the forces (forces another thread
  // computed for its beads are added before its second half kick). The list
  // rebuild (but for its pair search, which the threads share) and the large
  // beads' pairs when there are any are done by one thread behind a barrier
  // of their own. The sums of the threads are added in thread order, so a
  // run is reproducible for a given thread count.
  //
  // The first barrier is there for the rebuild decision and for the pairs
  // whose j another thread integrates (boundary pairs). The second half
  // kick already knows, to the bit, where each bead will be after the next
  // drift, so it decides the next step's rebuild (prediction_). When no
  // rebuild is due, a thread computes the pairs among its own beads first
  // and waits only for the others' integration before its boundary pairs:
  // the thread with the dense base, little to integrate and the most
  // contacts, no longer sits at the barrier while the other integrates.
  // Each thread takes its own pairs before its boundary ones on every
  // step, so both ways give the same sums.
  void step() { take_step(false); }

  // `n` steps with nothing read or changed between them: bitwise the same
  // as n calls to step(). With static walls, each step but the last ends
  // with the next step's half kick and drift in the same pass over the
  // beads as its own second half kick (kick_drift_ahead), one pass over
  // the bead arrays a step instead of two.
  void advance(std::uint64_t n) {
    for (std::uint64_t k = 0; k < n; ++k) take_step(k + 1 < n);
  }

 private:
  // One step; with `drift_next`, its second half kick followed, bead by
  // bead, by the next step's half kick and drift, which that step then
  // skips (drifted_ahead_). The state is a step's end only once a step
  // without it has been taken: advance() ends with one.
  void take_step(bool drift_next) {
    if constexpr (Walls::moves) drift_next = false;  // the wall beads' half kicks need each step's angle
    const int T = step_threads();
    if (sums_.size() < std::size_t(T)) sums_.resize(T);
    if (time_phases && phases_.size() < std::size_t(T)) phases_.resize(T);
    const Rotation rot = rotation();
    // Drifted by the last step's pass: its thread sums are in ahead_, and
    // the step goes straight to the barrier before the rebuild decision.
    // The thread count is the last step's: step_threads() reads the list,
    // which changes only in a rebuild, after the drift.
    const bool drifted = drifted_ahead_;
    drifted_ahead_ = false;
    if (drift_next && ahead_.size() < std::size_t(T)) ahead_.resize(T);
    const bool overlap =
        !drifted && T > 1 && overlap_phases && prediction_current() && !prediction_.rebuild && forces_prepared(T);
    const bool predict = T > 1 && !Walls::moves && !drift_next;  // moving walls: no prediction, every step waits
    drifted_.n.store(0, std::memory_order_relaxed);
    bool mispredicted = false;
#pragma omp parallel num_threads(T) if (T > 1)
    {
      const int t = T > 1 ? omp_get_thread_num() : 0;
      ThreadSums& mine = sums_[t];
      mine = drifted ? ahead_[t] : ThreadSums{};
      PhaseClock clock(time_phases);
      StepPhases lapped;  // on the thread's stack: its laps share no cache line with another thread's
      // Read before the barrier, as the single below changes it: every
      // thread must take the same branch.
      const bool prepared = forces_prepared(T);
      if (!drifted) kick_drift(t, T, rot, mine);
      clock.lap(lapped.integrate);
      if (overlap) {
        drifted_.n.fetch_add(1, std::memory_order_release);
        own_pair_forces(t, true);
        clock.lap(lapped.forces);
        while (drifted_.n.load(std::memory_order_acquire) < T) {
        }
        clock.lap(lapped.wait_positions);
        bool need_rebuild = false;
        for (int k = 0; k < T; ++k) need_rebuild = need_rebuild || sums_[k].need_rebuild;
        if (need_rebuild && t == 0) mispredicted = true;
        boundary_pair_forces(t, true);
        clock.lap(lapped.forces);
      } else {
        // Also when drifted: every thread must have read `prepared` and
        // set its sums before the single below changes the one and the
        // others read the other.
#pragma omp barrier
        clock.lap(lapped.wait_positions);
        bool need_rebuild = false;
        for (int k = 0; k < T; ++k) need_rebuild = need_rebuild || sums_[k].need_rebuild;
        if (need_rebuild || !prepared) {
          if (need_rebuild) rebuild(t, T);
#pragma omp single
          {
            for (int k = 0; k < T; ++k) dissipated_.frozen += sums_[k].frozen;  // beads freeze only with a rebuild
            prepare_forces(T);
          }
        }
        clock.lap(lapped.rebuild);
        thread_forces(t, T, true);
        clock.lap(lapped.forces);
      }
#pragma omp barrier
      clock.lap(lapped.wait_forces);
      if (pairs.large.pairs.empty()) {
        gather_forces(t, T);
      } else {
#pragma omp single
        finish_forces(T, true);
      }
      if (drift_next)
        kick_drift_ahead(t, T, ahead_[t] = {});
      else
        kick(t, T, rot, mine, predict);
      clock.lap(lapped.finish);
      if (time_phases) phases_[t] += lapped;
    }
    // The prediction is exact: only positions, velocities or forces changed
    // between steps without reset() (which forgets it) can defeat it, and
    // then the step just taken used a stale list.
    if (mispredicted)
      throw std::logic_error("DemSystem::step: a bead moved past the skin on a step predicted to need no list "
                             "rebuild; positions or velocities were changed between steps without reset()");
    overlapped_steps += overlap;
    drifted_ahead_ = drift_next;
    prediction_ = {predict, steps + 1, false, dt, gravity, pairs.skin, sticky_plane};
    for (int k = 0; k < T; ++k) prediction_.rebuild = prediction_.rebuild || sums_[k].rebuild_next;
    if constexpr (Walls::moves) {
      double wall_work = 0.0;
      for (int k = 0; k < T; ++k) wall_work += sums_[k].wall_work;
      for (int k = 0; k < T; ++k) wall_work += sums_[k].wall_work_kick;
      walls.work += wall_work;
    }
    ++steps;
    time += dt;
  }

 public:

  // The health check's limit on a contact's overlap, as a fraction of the
  // smaller radius (run.max_overlap; dem/health_limits.hpp says why a quarter).
  double max_overlap = default_max_overlap;

  struct Health {
    std::string problem;           // empty when healthy
    double largest_overlap = 0.0;  // largest overlap over the smaller radius, any pair
  };

  // The largest overlap, and a diagnostic naming the first bead whose state is
  // non-finite or else the pair overlapping most when above `max_overlap`.
  // Cheap enough for every sample.
  Health health_check() const {
    Health h;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!p.x[i].allFinite() || !p.v[i].allFinite()) {
        h.problem = "bead id " + std::to_string(p.id[i]) + " has a non-finite position or velocity";
        return h;
      }
    std::size_t worst_i = 0, worst_j = 0;
    for (const auto* block : {&pairs.small, &pairs.large})
      for (std::size_t m = 0; m < block->pairs.size(); ++m) {
        const auto& pr = block->pairs[m];
        const double fraction = block->state[m].overlap / std::min(p.radius[pr.i], p.radius[pr.j]);
        if (fraction > h.largest_overlap) h.largest_overlap = fraction, worst_i = pr.i, worst_j = pr.j;
      }
    if (h.largest_overlap > max_overlap)
      h.problem = fmt::format(
          "beads {} and {} overlap by {:.6g}% of the smaller radius (limit {:.6g}%, run.max_overlap): the "
          "contacts are too soft for this load or these impacts (shorten contact.collision_time, or raise "
          "run.max_overlap to keep the stiffness) or the run has gone unstable",
          describe_bead(worst_i), describe_bead(worst_j), 100.0 * h.largest_overlap, 100.0 * max_overlap);
    return h;
  }

  // "id 12 (wall, radius 5e-05 m, at (0.01, -0.02) m, speed 0.03 m/s)": enough
  // to tell from a diagnostic which kinds of bead met and where.
  std::string describe_bead(std::size_t i) const {
    const char* kind = p.type[i] == BeadType::wall ? "wall" : p.type[i] == BeadType::tracer ? "tracer" : "flowing";
    std::string at;
    for (int k = 0; k < D; ++k) at += fmt::format("{}{:.4g}", k ? ", " : "", p.x[i][k]);
    return fmt::format("id {} ({}, radius {:.4g} m, at ({}) m, speed {:.4g} m/s)", p.id[i], kind, p.radius[i], at,
                       p.v[i].norm());
  }

  double kinetic_energy() const {
    double e = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p.inv_mass[i] != 0.0) e += bead_kinetic_energy(i);
    return e;
  }

  // The energy the system holds now (dem/energy.hpp). Moving walls are driven
  // (infinite mass): their potential energy is not the flowing beads' and is
  // left out; their work on the beads is walls.work.
  EnergyState energy_state() const {
    EnergyState e;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (Walls::moves && p.inv_mass[i] == 0.0) continue;
      e.gravity_potential -= p.mass[i] * gravity.dot(unwrapped(i));
      if (p.inv_mass[i] == 0.0) continue;
      e.kinetic += 0.5 * p.mass[i] * p.v[i].squaredNorm();
      if constexpr (Friction) e.rotational += 0.5 / p.inv_inertia[i] * Dim<D>::ang_norm2(p.w[i]);
    }
    for (const auto* block : {&pairs.small, &pairs.large})
      for (std::size_t m = 0; m < block->pairs.size(); ++m) {
        const State& st = block->state[m];
        if (st.overlap <= 0.0) continue;
        const auto& pr = block->pairs[m];
        const double k = normal(1.0 / (p.inv_mass[pr.i] + p.inv_mass[pr.j])).k;
        e.elastic_normal += 0.5 * k * st.overlap * st.overlap;
        if constexpr (Friction) e.elastic_tangential += 0.5 * stiffness_ratio * k * st.zeta.squaredNorm();
      }
    return e;
  }

  // The energy dissipated since the system was made (dem/energy.hpp).
  const EnergyDissipated& energy_dissipated() const { return dissipated_; }

  // Unwrapped position (x plus the periodic images crossed).
  Vec unwrapped(std::size_t i) const {
    Vec u = p.x[i];
    for (int k = 0; k < D; ++k)
      if (box.periodic[k]) u[k] += p.image[i][k] * box.length(k);
    return u;
  }

  std::size_t rebuilds() const { return pairs.builds; }

  // The time each thread spent in the parts of step() since the last
  // clear_phases(), while time_phases was on (one entry a thread).
  const std::vector<StepPhases>& phases() const { return phases_; }
  void clear_phases() { phases_.clear(); }

  // Checkpoints: the whole state between two steps, private arrays included,
  // so that a system restored into a fresh DemSystem continues bitwise as
  // the saved one would have (same arrays, same pair order and history, same
  // list-build and reordering schedule). Costs nothing in step().
  void save(ArchiveWriter& ar) const {
    ar.section("DemSystem");
    ar(std::int32_t(D), std::int32_t(Friction), std::int32_t(normal_model_code()));
    fields(*this, ar);
  }

  // Throws ArchiveError for another dimension, model or friction flag, a
  // truncated buffer or arrays that do not agree in size; *this is then
  // unusable (restore into a fresh system and discard it on error).
  void restore(ArchiveReader& ar) {
    ar.section("DemSystem");
    std::int32_t d = 0, friction_flag = 0, model = 0;
    ar(d, friction_flag, model);
    if (d != D || friction_flag != std::int32_t(Friction) || model != normal_model_code())
      throw ArchiveError("the checkpoint holds a " + std::to_string(d) + "D system, friction " +
                         std::to_string(friction_flag) + ", normal model " + std::to_string(model) +
                         "; this one is " + std::to_string(D) + "D, friction " + std::to_string(int(Friction)) +
                         ", normal model " + std::to_string(normal_model_code()));
    fields(*this, ar);
    const std::size_t n = p.size();
    bool ok = p.consistent() && vp_.size() == n && x_built_.size() == n;
    if constexpr (Walls::moves) ok = ok && walls.ref.size() == n;
    for (const auto* block : {&pairs.small, &pairs.large}) {
      ok = ok && block->state.size() == block->pairs.size();
      for (const auto& pr : block->pairs)
        ok = ok && pr.i < pr.j && pr.j < n && pr.image < ImageShifts<D>::count;
    }
    if (!ok) throw ArchiveError("inconsistent DEM state in the checkpoint (array sizes or pair indices)");
    pairs.images.set(box);
    workspaces_.clear();
    split_ = {};
    prediction_ = {};
    decide_partner_prefetch();
  }

  // Whether the force loop prefetches the lines of each listed partner
  // ahead of its distance test (contact/contact_batch.hpp), decided at each
  // list build: see decide_partner_prefetch. Performance only: the
  // arithmetic, and so every result, is the same either way.
  bool prefetches_partners() const { return prefetch_partners_; }
  // The span it weighs: the bytes of two planes of beads and their pairs.
  double partner_span_bytes() const { return partner_span_bytes_; }

 private:
  std::vector<Vec> vp_;      // predicted velocities, used by the dashpot only
  EnergyDissipated dissipated_;
  std::vector<Vec> x_built_;
  bool prefetch_partners_ = false;  // decide_partner_prefetch
  double partner_span_bytes_ = 0.0;
  struct Spill {
    std::uint32_t j;
    Vec f;
    AngVec torque;
  };
  struct Workspace {  // one per thread; empty between steps
    std::vector<std::pair<std::uint32_t, Vec>> impulses;  // entry/exit corrections of this step
    std::vector<Spill> spill;                             // forces on beads another thread owns
    double normal_damping = 0.0, friction = 0.0;          // dissipated this step
    double wall_work = 0.0;                               // moving walls: impulse corrections' work
  };
  std::vector<Workspace> workspaces_;

  // The beads' split between threads (split_beads), for the force loop and
  // the integration: bead ranges own[t] and their first pairs first[t], made
  // at list build number `builds`; boundary[t]: the indices of thread t's
  // pairs whose j another thread owns; boundary_beads[t]: those j, each once,
  // in order.
  struct BeadSplit {
    std::vector<std::size_t> own, first;
    std::vector<std::vector<std::uint32_t>> boundary, boundary_beads;
    std::size_t builds = std::size_t(-1);
  };
  BeadSplit split_;

  static constexpr int normal_model_code() { return std::is_same_v<Normal, ConstantCollisionTime> ? 0 : 1; }

  template <class Self, class Ar>
  static void fields(Self& s, Ar& ar) {
    std::uint64_t sort_every = s.sort_every_builds;
    ar(s.p, s.box, s.normal, s.stiffness_ratio, s.friction, s.dt, s.gravity, s.sticky_plane, sort_every, s.reorders,
       s.pairs, s.steps, s.time, s.vp_, s.x_built_, s.dissipated_);
    if constexpr (Walls::moves) ar(s.walls);
    if constexpr (!std::is_const_v<Self>) s.sort_every_builds = static_cast<std::size_t>(sort_every);
  }

  // The in-plane part of a vector (3D: y zeroed): rotation is about y.
  static Vec in_plane(Vec v) {
    if constexpr (D == 3) v[1] = 0.0;
    return v;
  }

  // Wall bead i at offset r from the axis (in-plane; y kept as it is).
  void place_wall_bead(std::size_t i, const Vec& r) {
    for (int k = 0; k < D; ++k)
      if (D == 2 || k != 1) p.x[i][k] = walls.centre[k] + r[k];
    p.v[i] = walls.velocity(in_plane(r));
    p.w[i] = walls.spin();
  }

  void wrap() {
    for (std::size_t i = 0; i < p.size(); ++i)
      for (int k = 0; k < D; ++k) {
        if (!box.periodic[k]) continue;
        const double L = box.length(k);
        while (p.x[i][k] >= box.hi[k]) p.x[i][k] -= L, ++p.image[i][k];
        while (p.x[i][k] < box.lo[k]) p.x[i][k] += L, --p.image[i][k];
      }
  }

  double bead_kinetic_energy(std::size_t i) const {
    double e = 0.5 * p.mass[i] * p.v[i].squaredNorm();
    if constexpr (Friction) e += 0.5 / p.inv_inertia[i] * Dim<D>::ang_norm2(p.w[i]);
    return e;
  }

  // Pairs of two wall beads leave the list at a rebuild: once the sticky
  // plane has frozen both, their stored energy is counted as frozen.
  void account_wall_pairs() {
    for (const auto* block : {&pairs.small, &pairs.large})
      for (std::size_t m = 0; m < block->pairs.size(); ++m) {
        const auto& pr = block->pairs[m];
        const State& st = block->state[m];
        if (st.overlap <= 0.0 || !p.is_wall(pr.i) || !p.is_wall(pr.j)) continue;
        // Last evaluated as wall against flowing bead (unless both froze in
        // the same step): m_eff was the bead that froze last, taken as the
        // lighter one. Only the settling phase has such pairs.
        const double k = normal(std::min(p.mass[pr.i], p.mass[pr.j])).k;
        dissipated_.frozen += 0.5 * k * st.overlap * st.overlap;
        if constexpr (Friction) dissipated_.frozen += 0.5 * stiffness_ratio * k * st.zeta.squaredNorm();
      }
  }

  // Called by every thread of a team of T (thread t), or with the defaults
  // by one thread. The team shares the pair search, two thirds of a
  // rebuild's time (thin incline, 5,000 steps: 0.106 of 0.158 s on one
  // thread; the rebuild took 0.143 s on two); the rest is one thread's.
  // With T = 1 it uses no OpenMP construct: an orphaned single or barrier
  // binds to whatever team the caller is in (the validation's flow study
  // resets two systems at once from the threads of its own loop, and
  // crashed in here when these were unconditional).
  void rebuild(int t = 0, int T = 1) {
    if (T == 1) {
      begin_rebuild(1);
      pairs.list_small_part(p, box, 0);
      finish_rebuild();
      return;
    }
#pragma omp single
    begin_rebuild(T);
    pairs.list_small_part(p, box, t);
#pragma omp barrier
#pragma omp single
    finish_rebuild();
  }
  void begin_rebuild(int T) {
    if (sticky_plane) account_wall_pairs();
    wrap();
    pairs.drop_stateless();  // before reorder(): renumbers the contacts only
    if (sort_every_builds && pairs.builds % sort_every_builds == 0) reorder();
    pairs.begin_build(p, box, T);
  }
  void finish_rebuild() {
    pairs.finish_build(p, box);
    x_built_ = p.x;
    decide_partner_prefetch();
  }

  // The cells of reorder()'s order: their size, the bed's lower corner, the
  // cells along each axis, and the axes from the shortest extent to the
  // longest (the last varies slowest).
  struct OrderGrid {
    Vec lo = Vec::Zero();
    double cell = 0.0;
    std::array<int, D> axis{};
    std::array<std::uint64_t, D> cells{};
  };
  OrderGrid order_grid() const {
    OrderGrid g;
    const std::size_t n = p.size();
    Vec hi = p.x[0];
    g.lo = p.x[0];
    for (const auto& x : p.x) g.lo = g.lo.cwiseMin(x), hi = hi.cwiseMax(x);
    g.cell = 2.0 * p.radius[n / 2] + pairs.skin;
    for (int k = 0; k < D; ++k) g.axis[k] = k;
    std::stable_sort(g.axis.begin(), g.axis.end(), [&](int a, int b) { return hi[a] - g.lo[a] < hi[b] - g.lo[b]; });
    for (int k = 0; k < D; ++k) g.cells[k] = static_cast<std::uint64_t>((hi[k] - g.lo[k]) / g.cell) + 1;
    return g;
  }

  // A bead's partners j > i lie within about a plane of cells ahead of it
  // in reorder()'s order, so between a bead's first visit as a partner and
  // its last the loop reads some two planes of beads and their pairs. Where
  // these take more than half the L2 cache they are evicted before the
  // loop comes back to them, and the prefetch pays: measured (one thread,
  // bench/HISTORY.md 2026-12-24, late) the 70,416-bead incline (60 x 60 x
  // 20.5 d, two planes 0.90 MB) at 1.13x the rate with it (1.08-1.32, six
  // pairs in turn against the build before), the thin one (20 x 20 x
  // 20.5 d, 0.28 MB) at 0.94x with it forced on (six pairs side by side: its extra
  // instructions, 14 % of the run's, for loads that hit the L2 anyway).
  // The cut at half the L2 lies between the two, and between the thin
  // bed's tiles 2 x 1 and 2 x 2, whose cost per particle-step jumped
  // (bench/HISTORY.md, 2026-12-24, later session). Without reordering the
  // partners can lie anywhere: the whole bed counts as the span.
  void decide_partner_prefetch() {
    prefetch_partners_ = false, partner_span_bytes_ = 0.0;
    const std::size_t n = p.size();
    if (n < 2) return;
    std::size_t span_beads = n;
    if (sort_every_builds) {
      const OrderGrid g = order_grid();
      span_beads = std::min<std::size_t>(n, 2 * n / std::max<std::uint64_t>(1, g.cells[g.axis[D - 1]]));
    }
    constexpr std::size_t bead_bytes =
        (Friction ? 4 : 3) * sizeof(Vec) + (Friction ? 2 * sizeof(AngVec) : 0) + 2 * sizeof(double);
    constexpr std::size_t pair_bytes = sizeof(typename PairList<D, State>::Block::Pair) + sizeof(State);
    const double pairs_per_bead = double(pairs.small.pairs.size() + pairs.large.pairs.size()) / double(n);
    partner_span_bytes_ = double(span_beads) * (double(bead_bytes) + pairs_per_bead * double(pair_bytes));
    prefetch_partners_ = partner_span_bytes_ > 0.5 * double(l2_cache_bytes());
  }
  // The L2 cache of the processor, as the C library reports it (512 KiB
  // where it does not).
  static std::size_t l2_cache_bytes() {
    static const std::size_t bytes = [] {
      const long b = sysconf(_SC_LEVEL2_CACHE_SIZE);
      return b > 0 ? std::size_t(b) : std::size_t(512) << 10;
    }();
    return bytes;
  }

  void reorder() {
    const std::size_t n = p.size();
    if (n < 2) return;
    // Row-major cell order, the bed's longest axis slowest: the force loop
    // walks i in order, and a bead's partners j > i lie within about two
    // planes of cells ahead, so the beads it revisits stay in cache. A
    // Morton order, used before, sends the pairs across its coarse block
    // faces far ahead in memory: on the 70,416-bead incline the force
    // loop missed the cache on x[j], v[j] and f[j] (perf samples), and
    // this order made the whole process 0.77x the time (one thread).
    const OrderGrid g = order_grid();
    std::array<std::uint64_t, D> stride;
    std::uint64_t m = 1;
    for (int k = 0; k < D; ++k) {
      stride[g.axis[k]] = m;
      m *= g.cells[g.axis[k]];
    }
    std::vector<std::uint64_t> key(n);
    for (std::size_t i = 0; i < n; ++i) {
      std::uint64_t c = 0;
      for (int k = 0; k < D; ++k) c += static_cast<std::uint64_t>((p.x[i][k] - g.lo[k]) / g.cell) * stride[k];
      key[i] = c;
    }
    std::vector<std::uint32_t> order(n), new_index(n);
    for (std::uint32_t k = 0; k < n; ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
    for (std::uint32_t k = 0; k < n; ++k) new_index[order[k]] = k;
    p.permute(order);
    if constexpr (Walls::moves) walls.permute(order);
    if (vp_.size() == n) {
      std::vector<Vec> vp(n);
      for (std::size_t k = 0; k < n; ++k) vp[k] = vp_[order[k]];
      vp_.swap(vp);
    }
    pairs.renumber(new_index);
    ++reorders;
  }

  // What a thread adds up over its beads in a step, summed over the threads
  // in thread order so that a run is reproducible for a given thread count.
  struct ThreadSums {
    bool need_rebuild = false;
    bool rebuild_next = false;  // the next step will need a rebuild (kick's prediction)
    double frozen = 0.0;     // kinetic energy of beads frozen on the sticky plane
    double wall_work = 0.0;       // moving walls: work on the beads in the first half
    double wall_work_kick = 0.0;  // and in the second
  };
  std::vector<ThreadSums> sums_;
  // take_step(true) has done the next step's half kick and drift, with
  // these thread sums (advance()).
  std::vector<ThreadSums> ahead_;
  bool drifted_ahead_ = false;

  // The last step's prediction for the next (kick): made on several
  // threads for step number `steps`, with the settings it used (a scene
  // that tilts gravity between steps makes it stale); forgotten by reset()
  // and restore().
  struct RebuildPrediction {
    bool valid = false;
    std::uint64_t steps = 0;
    bool rebuild = false;
    double dt = 0.0;
    Vec gravity = Vec::Zero();
    double skin = 0.0;
    bool sticky_plane = false;
  };
  RebuildPrediction prediction_;
  bool prediction_current() const {
    const RebuildPrediction& q = prediction_;
    return q.valid && q.steps == steps && q.dt == dt && q.gravity == gravity && q.skin == pairs.skin &&
           q.sticky_plane == sticky_plane;
  }
  // How many threads have integrated their beads this step (the overlapped
  // step's wait before the boundary pairs). Copies start at zero.
  struct DriftCount {
    std::atomic<int> n{0};
    DriftCount() = default;
    DriftCount(const DriftCount&) {}
    DriftCount& operator=(const DriftCount&) { return *this; }
  };
  alignas(64) DriftCount drifted_;
  std::vector<StepPhases> phases_;  // summed over the timed steps, a thread each

  // A thread's clock for time_phases: lap(x) adds the time since the last
  // lap to x (nothing when off).
  struct PhaseClock {
    bool on;
    double last;
    explicit PhaseClock(bool enabled) : on(enabled), last(enabled ? omp_get_wtime() : 0.0) {}
    void lap(double& into) {
      if (!on) return;
      const double now = omp_get_wtime();
      into += now - last;
      last = now;
    }
  };

  // The wall rotation's cosines and sines at the start and end of the step
  // (moving walls only).
  struct Rotation {
    double c0 = 1, s0 = 0, c1 = 1, s1 = 0;
  };
  Rotation rotation() const {
    Rotation r;
    if constexpr (Walls::moves) {
      const double th0 = walls.angle(steps, dt), th1 = walls.angle(steps + 1, dt);
      r = {std::cos(th0), std::sin(th0), std::cos(th1), std::sin(th1)};
    }
    return r;
  }

  // The bead arrays as plain pointers, for the step's loops. Eigen's vector
  // stores may alias anything, so through the members the compiler reloads
  // every array's address after each store (a quarter of kick_drift's
  // instructions, callgrind); taken into locals, they stay in registers.
  struct BeadArrays {
    Vec* x;
    Vec* v;
    AngVec* w;
    Vec* f;
    AngVec* torque;
    const double* inv_mass;
    const double* inv_inertia;
    const double* radius;
  };
  BeadArrays bead_arrays() {
    return {p.x.data(),        p.v.data(),           p.w.data(),          p.f.data(), p.torque.data(),
            p.inv_mass.data(), p.inv_inertia.data(), p.radius.data()};
  }

  // A thread integrates the beads whose forces it computes (split_): they
  // stay in its core's cache between the two. (Integration ranges of equal
  // moving-bead counts, each region balanced on its own, measured 15 %
  // slower on two threads.)
  //
  // First half of the step for thread t's beads: half kick and drift, the
  // wall beads moved to their new angle, beads touching the sticky plane
  // frozen, and whether a bead has moved far enough to need a rebuild.
  void kick_drift(int t, int T, const Rotation& rot, ThreadSums& sums) {
    const auto [x, v, w, f, torque, inv_mass, inv_inertia, radius] = bead_arrays();
    const double h = 0.5 * dt, step_dt = dt;  // constants in locals too, for the same reason
    const double max_disp2 = 0.25 * pairs.skin * pairs.skin;
    const Vec g = gravity;
    const bool sticky = sticky_plane;
    constexpr int vz = Dim<D>::vertical;
    const Vec* const x_built = x_built_.data();
    Vec* const vp = vp_.data();
    bool need_rebuild = false;
    for (std::ptrdiff_t i = bead_begin(t, T), end = bead_begin(t + 1, T); i < end; ++i) {
      const double im = inv_mass[i];
      if (im == 0.0) {
        if constexpr (Walls::moves) {  // solid-body rotation, set from the closed form
          const Vec r1 = Walls::rotate(walls.ref[i], rot.c1, rot.s1);
          const Vec dx = in_plane(r1 - Walls::rotate(walls.ref[i], rot.c0, rot.s0));
          sums.wall_work -= 0.5 * f[i].dot(dx);
          if constexpr (Friction) sums.wall_work -= 0.5 * step_dt * Walls::ang_dot(torque[i], w[i]);
          place_wall_bead(i, r1);
          if ((x[i] - x_built[i]).squaredNorm() > max_disp2) need_rebuild = true;
        }
        vp[i] = v[i];  // static walls: at rest
        continue;
      }
      const Vec a = f[i] * im + g;
      const Vec vi = v[i] + h * a;
      const Vec xi = x[i] + step_dt * vi;
      v[i] = vi;
      x[i] = xi;
      vp[i] = vi + h * a;
      if constexpr (Friction) w[i] += h * (torque[i] * inv_inertia[i]);
      if (sticky && p.type[i] == BeadType::flowing && xi[vz] <= radius[i]) {
        sums.frozen += bead_kinetic_energy(i);
        p.freeze(i);
        vp[i].setZero();
        need_rebuild = true;  // wall-wall pairs must leave the list
      }
      if ((xi - x_built[i]).squaredNorm() > max_disp2) need_rebuild = true;
    }
    if (need_rebuild) sums.need_rebuild = true;
  }

  // Second half kick for thread t's beads, with the new forces. With
  // `predict`, also whether the next step's kick_drift will call for a
  // rebuild: the same expressions on the same values, so the same answer
  // to the bit (static walls only: they never call for one).
  void kick(int t, int T, const Rotation& rot, ThreadSums& sums, bool predict) {
    const auto [x, v, w, f, torque, inv_mass, inv_inertia, radius] = bead_arrays();
    const double h = 0.5 * dt, step_dt = dt;
    const Vec g = gravity;
    const double max_disp2 = 0.25 * pairs.skin * pairs.skin;
    const bool sticky = sticky_plane;
    constexpr int vz = Dim<D>::vertical;
    const Vec* const x_built = x_built_.data();
    bool rebuild_next = false;
    for (std::ptrdiff_t i = bead_begin(t, T), end = bead_begin(t + 1, T); i < end; ++i) {
      const double im = inv_mass[i];
      if (im == 0.0) {
        if constexpr (Walls::moves) {
          const Vec dx = in_plane(Walls::rotate(walls.ref[i], rot.c1, rot.s1) - Walls::rotate(walls.ref[i], rot.c0, rot.s0));
          sums.wall_work_kick -= 0.5 * f[i].dot(dx);
          if constexpr (Friction) sums.wall_work_kick -= 0.5 * step_dt * Walls::ang_dot(torque[i], w[i]);
        }
        continue;
      }
      const Vec a = f[i] * im + g;
      v[i] += h * a;
      if constexpr (Friction) w[i] += h * (torque[i] * inv_inertia[i]);
      if (predict) {
        const Vec xi = x[i] + step_dt * (v[i] + h * a);
        if ((xi - x_built[i]).squaredNorm() > max_disp2 ||
            (sticky && p.type[i] == BeadType::flowing && xi[vz] <= radius[i]))
          rebuild_next = true;
      }
    }
    if (rebuild_next) sums.rebuild_next = true;
  }

  // kick() and the next step's kick_drift() for thread t's beads in one
  // pass (static walls only: take_step asks it of no other): each bead's
  // arrays are read once for both, and the arithmetic is theirs, operation
  // for operation, so that the results are bitwise those of the two
  // passes. `next` gets the next step's sums. (Written into kick_drift as
  // a template flag instead, the same arithmetic ran 3x slower: the thin
  // incline's `finish` 0.43-0.48 s against 0.13 s per 5,000 steps.)
  void kick_drift_ahead(int t, int T, ThreadSums& next) {
    const auto [x, v, w, f, torque, inv_mass, inv_inertia, radius] = bead_arrays();
    const double h = 0.5 * dt, step_dt = dt;
    const double max_disp2 = 0.25 * pairs.skin * pairs.skin;
    const Vec g = gravity;
    const bool sticky = sticky_plane;
    constexpr int vz = Dim<D>::vertical;
    const Vec* const x_built = x_built_.data();
    Vec* const vp = vp_.data();
    bool need_rebuild = false;
    for (std::ptrdiff_t i = bead_begin(t, T), end = bead_begin(t + 1, T); i < end; ++i) {
      const double im = inv_mass[i];
      if (im == 0.0) {
        vp[i] = v[i];
        continue;
      }
      const Vec a = f[i] * im + g;  // the same for both half kicks: the forces have not changed
      const Vec vi = (v[i] + h * a) + h * a;
      const Vec xi = x[i] + step_dt * vi;
      v[i] = vi;
      x[i] = xi;
      vp[i] = vi + h * a;
      if constexpr (Friction) {
        const AngVec dw = h * (torque[i] * inv_inertia[i]);
        w[i] = (w[i] + dw) + dw;
      }
      if (sticky && p.type[i] == BeadType::flowing && xi[vz] <= radius[i]) {
        next.frozen += bead_kinetic_energy(i);
        p.freeze(i);
        vp[i].setZero();
        need_rebuild = true;
      }
      if ((xi - x_built[i]).squaredNorm() > max_disp2) need_rebuild = true;
    }
    if (need_rebuild) next.need_rebuild = true;
  }

  // Pairs of a block (which ones: `select`, below). They are sorted by i:
  // bead i's force is accumulated in registers over the run of its pairs.
  // Forces on beads at or above own_end belong to another thread: they go
  // to ws.spill and are added once every thread's loop is done
  // (gather_forces or finish_forces).
  //
  // In batches of up to Batch::capacity pairs that touch or touched at the
  // last step (about half of a dense bed's listed pairs are only within the
  // skin), four passes: the distance test, which writes the separations
  // into the batch (four pairs at a time with AVX2, select_contacts in
  // contact/contact_batch.hpp, where the pairs are consecutive); the gather of the contacts' masses, state and
  // velocities; the contact law over the whole batch, square roots and
  // divisions included (contact/contact_batch.hpp, vectorised across
  // contacts); and the scatter of forces and state, in pair order, with the
  // corrections of the contacts that begin or end. Results are bitwise those
  // of the one-contact loop it replaced, at 1.18x its speed (one thread,
  // thin incline, in-process figures).
  //
  // Which pairs it takes: with Select = PairRange, the block's pairs
  // [from, to); OwnPairs, those of them whose j is below own_end (a
  // thread's pairs among its own beads); ListedPairs, the pairs
  // list[from..to) (a thread's boundary pairs).
  struct PairRange {
    static constexpr bool skips_boundary = false;
    std::size_t operator[](std::size_t k) const { return k; }
  };
  struct OwnPairs : PairRange {
    static constexpr bool skips_boundary = true;
  };
  struct ListedPairs {
    static constexpr bool skips_boundary = false;
    const std::uint32_t* list;
    std::size_t operator[](std::size_t k) const { return list[k]; }
  };
  template <class Block, class Select = PairRange>
  void block_forces(Block& block, bool correct_crossings, std::size_t from, std::size_t to,
                    std::size_t own_end, Workspace& ws, Select select = {}) {
    using Batch = ContactBatch<D, Friction>;
    constexpr std::size_t capacity = Batch::capacity;
    const auto& shift = pairs.images.shift;
    const double h = 0.5 * dt;
    const double ratio = stiffness_ratio;
    const ContactConstants constants{normal.linear(), stiffness_ratio, friction, dt};
    double damping = 0.0;                     // energy dissipated this step (dem/energy.hpp)
    [[maybe_unused]] double sliding = 0.0;
    const auto [x, v, w, f, torque, inv_mass, inv_inertia, radius] = bead_arrays();
    const auto* const listed = block.pairs.data();  // in locals too, as bead_arrays()
    auto* const state = block.state.data();
    const Vec* const vp = vp_.data();
    Batch b;  // about 13 KB, uninitialised: passes 1 and 2 fill what the kernel reads
    std::uint32_t bm[capacity];  // the batch's pair indices
    // The run of pairs of bead i in progress (it may span batches).
    std::uint32_t i = std::uint32_t(-1);
    Vec fi = Vec::Zero();
    double ri = 0.0, imi = 0.0;
    AngVec ti = Dim<D>::ang_zero();
    const auto flush = [&] {
      if (i == std::uint32_t(-1)) return;
      f[i] += fi;
      if constexpr (Friction) torque[i] += ti;
    };
    // The distance test four pairs at a time where the pairs are
    // consecutive (contact/contact_batch.hpp), the loop below taking the
    // rest; both pack the same batch.
    static_assert(sizeof(typename Block::Pair) == 3 * sizeof(std::uint32_t) && sizeof(Vec) == D * sizeof(double) &&
                  sizeof(State) % sizeof(double) == 0);
    constexpr bool consecutive = std::is_base_of_v<PairRange, Select>;
    const typename PairGeometry<D>::Partners partners{
        reinterpret_cast<const double*>(vp),     reinterpret_cast<const double*>(f), inv_mass,
        reinterpret_cast<const double*>(v),      reinterpret_cast<const double*>(w),
        reinterpret_cast<const double*>(torque)};
    const PairGeometry<D> geometry{reinterpret_cast<const std::uint32_t*>(listed),
                                   reinterpret_cast<const double*>(x),
                                   radius,
                                   shift[0].data(),
                                   state ? &state->overlap : nullptr,
                                   sizeof(State) / sizeof(double),
                                   Select::skips_boundary ? std::uint32_t(own_end) : std::uint32_t(-1),
                                   prefetch_partners_ ? &partners : nullptr};
    for (std::size_t q = from; q < to;) {
      std::size_t count = 0;
      if constexpr (consecutive) count = select_contacts(b, bm, geometry, q, to, count);
      for (; q < to && count < capacity; ++q) {
        const std::size_t m = select[q];
        const auto pr = listed[m];
        if constexpr (Select::skips_boundary)
          if (pr.j >= own_end) continue;
        const Vec dx = x[pr.i] - (x[pr.j] + shift[pr.image]);
        const double r2 = dx.squaredNorm();
        const double rsum = radius[pr.i] + radius[pr.j];
        bm[count] = static_cast<std::uint32_t>(m);
        for (int c = 0; c < D; ++c) b.n[c][count] = dx[c];
        b.r2[count] = r2;
        b.rsum[count] = rsum;
        count += (r2 < rsum * rsum) | (state[m].overlap > 0.0);
      }
      b.count = count;
      for (std::size_t k = 0; k < count; ++k) {
        const auto pr = listed[bm[k]];
        const State& st = state[bm[k]];
        const Vec vrel = vp[pr.i] - vp[pr.j];
        for (int c = 0; c < D; ++c) b.vrel[c][k] = vrel[c];
        b.inv_mass_sum[k] = inv_mass[pr.i] + inv_mass[pr.j];
        b.overlap0[k] = st.overlap, b.fn0[k] = st.fn;
        if constexpr (Friction) {
          const Vec vh = v[pr.i] - v[pr.j];
          const AngVec wsum = radius[pr.i] * w[pr.i] + radius[pr.j] * w[pr.j];
          for (int c = 0; c < D; ++c) b.vh[c][k] = vh[c], b.zeta[c][k] = st.zeta[c];
          if constexpr (D == 3)
            for (int c = 0; c < 3; ++c) b.wsum[c][k] = wsum[c];
          else
            b.wsum[0][k] = wsum;
        }
      }
      evaluate_contacts(b, constants);
      for (std::size_t k = 0; k < count; ++k) {
        const std::size_t m_k = bm[k];
        const auto pr = listed[m_k];
        State& st = state[m_k];
        if (pr.i != i) {
          flush();
          i = pr.i;
          ri = radius[i], imi = inv_mass[i];
          fi = Vec::Zero();
          ti = Dim<D>::ang_zero();
        }
        const std::uint32_t j = pr.j;
        const double imj = inv_mass[j];
        Vec n;
        for (int c = 0; c < D; ++c) n[c] = b.n[c][k];
        if (b.r2[k] >= b.rsum[k] * b.rsum[k]) {  // contact ended during this step
          if (correct_crossings) {
            const double sk = b.k[k], sc = b.c[k];
            const double s = st.overlap / (st.overlap - b.delta[k]);  // fraction of step still in contact
            const double fc = -sc * b.vn[k];  // force at the crossing (spring is zero)
            const double J = s * h * (st.fn + fc) - h * st.fn;     // impulse correction
            ws.impulses.push_back({i, (J * imi) * n});
            ws.impulses.push_back({j, (-J * imj) * n});
            if constexpr (Walls::moves) ws.wall_work += impulse_work(J, n, imi, imj, vp[i], vp[j]);
            damping -= 0.5 * (st.fn - sk * st.overlap + fc) * st.overlap;
            if constexpr (Friction) {
              // With no normal force the Coulomb cap is zero: the spring
              // goes to zero like a sliding one, and the bodies keep the
              // work the tangential force did in the first half of the step.
              Vec vt;
              for (int c = 0; c < D; ++c) vt[c] = b.vt[c][k];
              const Vec zeta_old = st.zeta - st.zeta.dot(n) * n;
              sliding += 0.5 * ratio * sk * zeta_old.dot(zeta_old + vt * dt);
            }
          }
          st = State{};
          continue;
        }
        const double fn = b.fn[k];
        if (correct_crossings) {
          if (st.overlap <= 0.0) {  // contact began during this step
            const double vn = b.vn[k], delta = b.delta[k];
            const double in_contact = vn < 0.0 ? std::min(1.0, delta / (-vn * dt)) : 1.0;
            const double J = h * (in_contact * (fn - b.c[k] * vn) - fn);
            ws.impulses.push_back({i, (J * imi) * n});
            ws.impulses.push_back({j, (-J * imj) * n});
            if constexpr (Walls::moves) ws.wall_work += impulse_work(J, n, imi, imj, vp[i], vp[j]);
          }
          damping += b.damping[k];
        }
        st.overlap = b.delta[k];
        st.fn = fn;
        Vec force;
        for (int c = 0; c < D; ++c) force[c] = b.force[c][k];
        AngVec tj = Dim<D>::ang_zero();
        if constexpr (Friction) {
          for (int c = 0; c < D; ++c) st.zeta[c] = b.zeta[c][k];
          sliding += b.sliding[k];
          AngVec tq;
          if constexpr (D == 3)
            tq = AngVec(b.torque[0][k], b.torque[1][k], b.torque[2][k]);
          else
            tq = b.torque[0][k];
          ti += ri * tq;
          tj = radius[j] * tq;
        }
        fi += force;
        if (j < own_end) {
          f[j] -= force;
          if constexpr (Friction) torque[j] += tj;
        } else {
          ws.spill.push_back({j, -force, tj});
        }
      }
    }
    flush();
    ws.normal_damping += damping;
    if constexpr (Friction) ws.friction += sliding;
  }

  // Work of a wall bead through an impulse correction J n on i (-J n on j):
  // minus the impulse the wall bead receives, dotted with its velocity.
  static double impulse_work(double J, const Vec& n, double imi, double imj, const Vec& vi, const Vec& vj) {
    double w = 0.0;
    if (imi == 0.0) w -= J * n.dot(vi);
    if (imj == 0.0) w += J * n.dot(vj);
    return w;
  }

  void zero_forces(std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      p.f[i].setZero();
      if constexpr (Friction) p.torque[i] = Dim<D>::ang_zero();
    }
  }

  // Cuts the beads between T threads into contiguous ranges of about equal
  // cost: the pairs a bead leads in the small block, and its integration if
  // it moves. A pair in contact costs several times one that is only listed
  // (the contact law, friction and the scatter against a distance test), so
  // pairs are weighted by whether they touched at the last list build: from
  // x_built_, which checkpoints keep, so a resumed run cuts exactly as the
  // uninterrupted one. Made once per build. Measured on the thin incline:
  // halves by pair count left the thread with the base (dense, all in
  // contact) 1.7x the other's force work, and halves by bead index left the
  // other thread 4x the integration (the base's wall beads come first in
  // bead order).
  void split_beads(int T) {
    const auto& small = pairs.small;
    const std::size_t n = p.size(), m = small.pairs.size();
    std::vector<double> cost(n + 1, 0.0);  // cost[i + 1]: beads 0..i
    for (std::size_t i = 0; i < n; ++i) cost[i + 1] = p.inv_mass[i] == 0.0 ? 0.0 : kBeadWeight;
    for (std::size_t k = 0; k < m; ++k) {
      const auto& pr = small.pairs[k];
      const Vec dx = x_built_[pr.i] - (x_built_[pr.j] + pairs.images.shift[pr.image]);
      const double rsum = p.radius[pr.i] + p.radius[pr.j];
      cost[pr.i + 1] += dx.squaredNorm() < rsum * rsum ? kContactWeight : 1.0;
    }
    for (std::size_t i = 0; i < n; ++i) cost[i + 1] += cost[i];
    split_.own.assign(T + 1, 0);
    split_.first.assign(T + 1, 0);
    split_.own[T] = n, split_.first[T] = m;
    for (int t = 1; t < T; ++t) {
      const double target = cost[n] * t / T;
      split_.own[t] = std::max<std::size_t>(split_.own[t - 1],
                                            std::lower_bound(cost.begin(), cost.end(), target) - cost.begin());
      split_.own[t] = std::min(split_.own[t], n);
      split_.first[t] = std::lower_bound(small.pairs.begin(), small.pairs.end(), split_.own[t],
                                         [](const auto& pr, std::size_t i) { return pr.i < i; }) -
                        small.pairs.begin();
    }
    split_.boundary.resize(T);
    split_.boundary_beads.resize(T);
    for (int t = 0; t < T; ++t) {
      auto& list = split_.boundary[t];
      list.clear();
      for (std::size_t k = split_.first[t]; k < split_.first[t + 1]; ++k)
        if (small.pairs[k].j >= split_.own[t + 1]) list.push_back(std::uint32_t(k));
      auto& beads = split_.boundary_beads[t];
      beads.clear();
      for (auto k : list) beads.push_back(small.pairs[k].j);
      std::sort(beads.begin(), beads.end());
      beads.erase(std::unique(beads.begin(), beads.end()), beads.end());
    }
    split_.builds = pairs.builds;
  }
  // Weights measured on the thin incline, two threads (perf samples per
  // thread): with the batched contact law, 4 and 4 left the thread with the
  // base 1.6x the other's force work; 8 and 2 balance them within 13 %
  // (timings of 6 to 10 and 1 to 2 are within noise of each other).
  static constexpr double kContactWeight = 8.0;  // cost of a touching pair over a listed one
  static constexpr double kBeadWeight = 2.0;     // of integrating a moving bead

  // The thread count of a step: one for small systems, where the threads
  // would cost more than they save, and inside a parallel region of the
  // caller's (a nested team would get one thread, and the step's barriers
  // and spin-wait assume `threads`).
  int step_threads() const {
    return threads > 1 && pairs.small.pairs.size() > 64 * std::size_t(threads) && !omp_in_parallel() ? threads : 1;
  }
  // First bead of thread t's range (t = T: the end), from split_ when it is
  // current for T threads, else equal counts.
  std::ptrdiff_t bead_begin(int t, int T) const {
    if (T == 1) return t == 0 ? 0 : std::ptrdiff_t(p.size());
    if (split_current(T)) return std::ptrdiff_t(split_.own[t]);
    return std::ptrdiff_t(p.size() * std::size_t(t) / std::size_t(T));
  }

  // Threads own contiguous ranges of beads of about equal cost (split_beads);
  // each evaluates the pairs whose i it owns. After the join, spilled
  // forces, the large block and the crossing impulses are applied in a fixed
  // order, so a run is reproducible for a given thread count.
  void compute_forces(bool correct_crossings = true) {
    const int T = step_threads();
    prepare_forces(T);
#pragma omp parallel num_threads(T) if (T > 1)
    thread_forces(T > 1 ? omp_get_thread_num() : 0, T, correct_crossings);
    finish_forces(T, correct_crossings);
  }

  bool split_current(int T) const { return split_.builds == pairs.builds && split_.own.size() == std::size_t(T) + 1; }
  bool forces_prepared(int T) const { return workspaces_.size() >= std::size_t(T) && (T == 1 || split_current(T)); }
  void prepare_forces(int T) {
    if (workspaces_.size() < std::size_t(T)) workspaces_.resize(T);
    if (T > 1 && !split_current(T)) split_beads(T);
  }

  // Thread t's part of the force evaluation: its beads' forces zeroed, then
  // the pairs of the small block that its beads lead, on several threads
  // those among its own beads before its boundary pairs.
  void thread_forces(int t, int T, bool correct_crossings) {
    if (T == 1) {
      auto& small = pairs.small;
      workspaces_[0].spill.clear();
      workspaces_[0].impulses.clear();
      zero_forces(0, p.size());
      block_forces(small, correct_crossings, 0, small.pairs.size(), p.size(), workspaces_[0]);
      return;
    }
    own_pair_forces(t, correct_crossings);
    boundary_pair_forces(t, correct_crossings);
  }
  // Thread t's beads' forces zeroed and its pairs among its own beads: they
  // read only beads that it integrates itself. The boundary pass after it
  // reads beads that another core has just kicked and drifted, whose lines
  // it waited on from that core's cache one miss at a time; so the own
  // pairs run in own_pass_slices runs of whole rows (f[i] is added once per
  // row, so positions and forces are bitwise those of a single pass; the
  // energy accounts are summed per run), each after prefetching the next
  // slice of the boundary beads' lines, and the transfers overlap the own
  // pass. Measured on the thin incline, two threads, 5,000 steps, six
  // rounds in turn: 35.33 against 33.66 M particle-steps/s (medians;
  // 1.05x), thread 0's forces 0.80-0.83 against 0.87-0.88 s; 4 and 8
  // slices 1.03x and 1.05x in an earlier set (16: 1.06x), all at once
  // before the pass 1.01x (bench/HISTORY.md, 2026-12-25).
  static constexpr std::size_t own_pass_slices = 16;
  void own_pair_forces(int t, bool correct_crossings) {
    Workspace& ws = workspaces_[t];
    ws.spill.clear();  // read by the other threads after the last step's forces
    ws.impulses.clear();
    zero_forces(split_.own[t], split_.own[t + 1]);
    const auto& listed = pairs.small.pairs;
    const auto& beads = split_.boundary_beads[t];
    const std::size_t from = split_.first[t], to = split_.first[t + 1];
    const std::size_t slices = beads.empty() ? 1 : own_pass_slices;
    std::size_t q = from, prefetched = 0;
    for (std::size_t s = 1; s <= slices && q < to; ++s) {
      for (const std::size_t upto = beads.size() * s / slices; prefetched < upto; ++prefetched)
        prefetch_read_lines(beads[prefetched]);
      std::size_t end = s == slices ? to : std::max(q, from + (to - from) * s / slices);
      while (end < to && end > from && listed[end].i == listed[end - 1].i) ++end;  // rows stay whole
      block_forces(pairs.small, correct_crossings, q, end, split_.own[t + 1], ws, OwnPairs{});
      q = end;
    }
  }
  // The lines of bead j that a pair's distance test and gather read.
  void prefetch_read_lines(std::uint32_t j) const {
    __builtin_prefetch(p.x.data() + j);
    __builtin_prefetch(p.radius.data() + j);
    __builtin_prefetch(p.inv_mass.data() + j);
    __builtin_prefetch(vp_.data() + j);
    if constexpr (Friction) {
      __builtin_prefetch(p.v.data() + j);
      __builtin_prefetch(p.w.data() + j);
    }
  }
  // Thread t's pairs whose j another thread owns (and integrates).
  void boundary_pair_forces(int t, bool correct_crossings) {
    const auto& list = split_.boundary[t];
    block_forces(pairs.small, correct_crossings, 0, list.size(), split_.own[t + 1], workspaces_[t],
                 ListedPairs{list.data()});
  }

  // Thread t's share of finish_forces when there is no large block: the
  // forces the other threads spilled on its beads and the crossing
  // corrections of its beads, each bead's in the same order as
  // finish_forces adds them (so the results are bitwise the same), and, on
  // thread 0, the energy accounts.
  void gather_forces(int t, int T) {
    const std::uint32_t lo = std::uint32_t(bead_begin(t, T)), hi = std::uint32_t(bead_begin(t + 1, T));
    for (int u = 0; u < T; ++u)
      for (const auto& sp : workspaces_[u].spill)
        if (sp.j >= lo && sp.j < hi) {
          p.f[sp.j] += sp.f;
          if constexpr (Friction) p.torque[sp.j] += sp.torque;
        }
    for (int u = 0; u < T; ++u)
      for (const auto& [i, dv] : workspaces_[u].impulses)
        if (i >= lo && i < hi) p.v[i] += dv;
    if (t == 0) add_energy_accounts(T);
  }

  // The energy the threads' force loops dissipated this step, added in
  // thread order (unless `count` is false: a reset's evaluation is not a
  // step and dissipates nothing), and the threads' accounts cleared.
  void add_energy_accounts(int T, bool count = true) {
    for (int u = 0; u < T; ++u) {
      Workspace& ws = workspaces_[u];
      if (count) {
        dissipated_.normal_damping += ws.normal_damping;
        dissipated_.friction += ws.friction;
        if constexpr (Walls::moves) walls.work += ws.wall_work;
      }
      ws.normal_damping = ws.friction = ws.wall_work = 0.0;
    }
  }

  // After every thread's part: the spilled forces, the large block, the
  // crossing corrections (after the loop, so that every pair saw the same
  // half-step velocities) and the energy accounts.
  void finish_forces(int T, bool correct_crossings) {
    for (int t = 0; t < T; ++t) {
      for (const auto& sp : workspaces_[t].spill) {
        p.f[sp.j] += sp.f;
        if constexpr (Friction) p.torque[sp.j] += sp.torque;
      }
      workspaces_[t].spill.clear();
    }
    block_forces(pairs.large, correct_crossings, 0, pairs.large.pairs.size(), p.size(), workspaces_[0]);
    for (int t = 0; t < T; ++t) {
      for (const auto& [i, dv] : workspaces_[t].impulses) p.v[i] += dv;
      workspaces_[t].impulses.clear();
    }
    add_energy_accounts(T, correct_crossings);
  }
};

}  // namespace granseg
