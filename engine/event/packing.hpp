// Lubachevsky-Stillinger (LS) packings: hard disks (2D) or spheres (3D) in a
// periodic box whose diameters all grow in proportion, sigma_i(t) = d_i s(t)
// with s(t) = s0 + rate t (so the size distribution is kept exactly), while
// they fly and collide (B. D. Lubachevsky & F. H. Stillinger, J. Stat. Phys.
// 60, 561 (1990); A. Donev, S. Torquato & F. H. Stillinger, J. Comput. Phys.
// 202, 737 (2005)). Fast growth jams the beads in a random packing before they
// can order; slow growth lets them order and pack more densely.
// Writes no files.
//
// Collisions are elastic in the frame of the growing surfaces. The gap of a
// pair changes at u_n - sigma_dot, u_n the rate of change of the centre
// distance, sigma_dot = rate (d_i + d_j) / 2 that of the contact distance;
// the impulse reverses it, u_n' = -u_n + 2 sigma_dot, so the pair always
// separates faster than its surfaces grow. That puts kinetic energy in, a
// known amount per collision; once kT has risen by temperature_tolerance the
// velocities are scaled back to kT = 1. A rescaling changes every course, so
// every bead is predicted afresh: at 5 % (every ~2 collisions per bead when
// rate is 0.01) that is about a tenth of the predictions, and the rate
// relative to the thermal speed drifts by at most 2.5 %; at 1 % the run took
// 35 % longer, with the same phi_J to within the spread between seeds.
//
// Units: kT = 1, m_i = d_i^D, lengths those of the box. ls_random_start sets
// the mean d_i to 1 and the box so that s = 1 at a packing fraction near the
// final one, so `rate` is close to d(sigma)/dt of a mean bead in units of its
// final diameter and of the thermal speed: the expansion rate gamma of
// Skoge, Donev, Stillinger & Torquato, Phys. Rev. E 74, 041127 (2006).
//
// Jamming criterion: the reduced pressure Z = PV/(NkT) = 1 + W / (D N kT dt),
// W the collision virial (elastic part of the impulses, as LS codes report
// it, Donev et al. 2005) over one window of duration dt (pressure_window
// collisions per bead, or up to a rescaling; kT the mean of its ends). Near
// jamming the free-volume law gives Z ~ D / (1 - phi / phi_J), so
// Z > jam_pressure (1e9 by default) leaves phi within ~3e-9 (relative) of
// phi_J: far below the statistical spread of phi_J between packings (~1e-3), while the gaps it
// leaves (~1e-9 d) stay far above round-off in positions (~1e-14 d). A window
// whose collisions all fall at one floating-point time (dt = 0) counts as
// infinite pressure. A run that reaches neither the target nor jamming
// within collision_limit collisions per bead stops and says so.
//
// Engine: the single-event scheme of edmd_system.hpp (one scheduled event
// per bead, lazy positions, collision counters for stale predictions), with
// the growing-sphere contact time of event/flight.hpp. Cells must be as wide
// as the largest contact distance s d_max for as long as they are used: the
// grid is laid out for the present size (at most ~N cells in all, for the
// dilute start) and laid out again, coarser, at the time the beads outgrow
// it; both then and at a velocity rescaling every bead is predicted afresh.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "core/box.hpp"
#include "core/dim.hpp"
#include "event/calendar.hpp"
#include "event/cell_grid.hpp"
#include "event/event_loop.hpp"
#include "event/flight.hpp"

namespace granseg {

struct LsSettings {
  double growth_rate = 0.01;         // ds/dt (see Units above), > 0
  double target_fraction = 0;        // > 0: stop when the packing fraction reaches it; 0: grow until jammed
  double jam_pressure = 1e9;         // jammed once a window's reduced pressure PV/(NkT) exceeds this
  double temperature_tolerance = 0.05;  // velocities are scaled back to kT = 1 once kT exceeds 1 + this
  double pressure_window = 1;        // collisions per bead in one pressure window (at most)
  double collision_limit = 1e5;      // collisions per bead before giving up
};

enum class LsStop { target_reached, jammed, collision_limit };

inline const char* to_string(LsStop s) {
  switch (s) {
    case LsStop::target_reached: return "target_reached";
    case LsStop::jammed: return "jammed";
    case LsStop::collision_limit: return "collision_limit";
  }
  return "?";
}

// One pressure window, closed after pressure_window collisions per bead or
// at a velocity rescaling.
struct LsWindow {
  double time = 0;
  double packing_fraction = 0;
  double reduced_pressure = 0;  // PV/(NkT) over the window
  std::uint64_t collisions = 0;  // total at the window's end
};

struct LsCounters {
  std::uint64_t collisions = 0;
  std::uint64_t cell_crossings = 0;
  std::uint64_t stale = 0;     // predictions whose partner had changed course when due
  std::uint64_t rescales = 0;  // velocity rescalings
  std::uint64_t regrids = 0;   // cell grids laid out after the first
  double virial = 0;           // sum over collisions of r_ij . dp (elastic part)
  double injected = 0;         // kinetic energy the growth term put in (taken out again by the rescalings)
};

template <int D>
class LsPacking : EventLoop<LsPacking<D>> {
  friend EventLoop<LsPacking>;

 public:
  using Vec = typename Dim<D>::Vec;

  // Beads at x with relative diameters d: diameter d_i s(t), s(t) = scale0 +
  // rate t; Maxwell velocities at kT = 1, zero total momentum, drawn from
  // seed. Every direction of the box must be periodic; the beads must not
  // overlap at scale0 (scale0 = 0: points). Throws std::invalid_argument.
  LsPacking(const std::vector<Vec>& x, const std::vector<double>& d, const Box<D>& box, const LsSettings& settings,
            std::uint64_t seed, double scale0 = 0)
      : box_(box), settings_(settings), scale0_(scale0), rate_(settings.growth_rate) {
    const std::size_t n = x.size();
    if (d.size() != n || n < 2) throw std::invalid_argument("LsPacking: need at least 2 beads, one diameter each");
    for (int k = 0; k < D; ++k)
      if (!box.periodic[k] || !(box.length(k) > 0))
        throw std::invalid_argument("LsPacking: every direction must be periodic, of positive length");
    if (!(settings.growth_rate > 0) || !(settings.target_fraction >= 0 && settings.target_fraction < 1) ||
        !(settings.jam_pressure > 1) || !(settings.temperature_tolerance > 0) || !(settings.pressure_window > 0) ||
        !(settings.collision_limit > 0) || !(scale0 >= 0))
      throw std::invalid_argument(
          "LsPacking: need growth_rate > 0, 0 <= target_fraction < 1, jam_pressure > 1, temperature_tolerance > 0, "
          "pressure_window > 0, collision_limit > 0, scale0 >= 0");
    beads_.resize(n);
    inv_mass_.resize(n);
    reset_events(n);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> gauss;
    Vec momentum = Vec::Zero();
    double mass_sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!(d[i] > 0)) throw std::invalid_argument("LsPacking: diameters must be positive");
      Bead& b = beads_[i];
      b.d = d[i];
      b.t = 0;
      b.x = x[i];
      for (int k = 0; k < D; ++k) b.x[k] -= std::floor((b.x[k] - box.lo[k]) / box.length(k)) * box.length(k);
      const double m = std::pow(d[i], D);
      inv_mass_[i] = 1 / m;
      for (int k = 0; k < D; ++k) b.v[k] = gauss(rng) / std::sqrt(m);
      momentum += m * b.v;
      mass_sum += m;
      d_max_ = std::max(d_max_, d[i]);
      solid_at_unit_scale_ += Dim<D>::measure(0.5 * d[i]);
    }
    for (Bead& b : beads_) b.v -= momentum / mass_sum;
    scale_velocities(1 / std::sqrt(temperature()));
    volume_ = 1;
    for (int k = 0; k < D; ++k) volume_ *= box.length(k);
    max_cells_per_axis_ = std::max(3, static_cast<int>(std::floor(std::pow(double(n), 1.0 / D))));
    if (settings.target_fraction > 0) {
      const double s_target = std::pow(settings.target_fraction * volume_ / solid_at_unit_scale_, 1.0 / D);
      if (!(s_target > scale0)) throw std::invalid_argument("LsPacking: the beads already fill the target fraction");
      stop_time_ = (s_target - scale0) / rate_;
    }
    lay_out_cells();
    if (scale0 > 0 && min_relative_gap() < -1e-12)
      throw std::invalid_argument("LsPacking: the beads overlap at the start");
    predict_all();
  }

  // Grows until the target fraction, jamming or the collision limit;
  // on_window(const LsWindow&) sees each pressure window as it closes (progress).
  LsStop run() {
    return run([](const LsWindow&) {});
  }
  template <class OnWindow>
  LsStop run(OnWindow&& on_window) {
    const std::size_t n = size();
    const auto window = std::max<std::uint64_t>(1, std::llround(settings_.pressure_window * n));
    const auto limit = static_cast<std::uint64_t>(settings_.collision_limit * n);
    for (;;) {
      const bool hot = kT_ > 1 + settings_.temperature_tolerance;
      if (hot || counters_.collisions - window_collisions_ >= window) {
        const bool jammed = close_window();
        on_window(windows_.back());
        if (jammed) {
          advance_all();
          return LsStop::jammed;
        }
        if (hot) rescale();
      }
      if (counters_.collisions >= limit) {
        advance_all();
        return LsStop::collision_limit;
      }
      const double t = calendar_.next_time();
      // The predictions are complete only while the cells are wide enough.
      if (std::min(t, stop_time_) >= cells_valid_until_) {
        now_ = cells_valid_until_;
        lay_out_cells();
        predict_all();
        ++counters_.regrids;
        continue;
      }
      if (t >= stop_time_) {
        now_ = stop_time_;
        advance_all();
        return LsStop::target_reached;
      }
      step();
    }
  }

  std::size_t size() const { return beads_.size(); }
  double time() const { return now_; }
  const Box<D>& box() const { return box_; }
  double scale() const { return scale0_ + rate_ * now_; }
  double diameter(std::size_t i) const { return beads_[i].d * scale(); }
  double packing_fraction() const { return solid_at_unit_scale_ * std::pow(scale(), D) / volume_; }
  const LsCounters& counters() const { return counters_; }
  const std::vector<LsWindow>& windows() const { return windows_; }
  // Reduced pressure of the last closed window (0 before the first).
  double reduced_pressure() const { return windows_.empty() ? 0.0 : windows_.back().reduced_pressure; }

  // Position, wrapped into the box, and velocity at the present time.
  Vec position(std::size_t i) const {
    Vec x = beads_[i].x + beads_[i].v * (now_ - beads_[i].t);
    for (int k = 0; k < D; ++k) x[k] -= std::floor((x[k] - box_.lo[k]) / box_.length(k)) * box_.length(k);
    return x;
  }
  Vec velocity(std::size_t i) const { return beads_[i].v; }

  // kT from the kinetic energy over the D (N - 1) degrees of freedom left
  // by the zero total momentum.
  double temperature() const {
    double e2 = 0;
    for (std::size_t i = 0; i < size(); ++i) e2 += beads_[i].v.squaredNorm() / inv_mass_[i];
    return e2 / (D * (size() - 1.0));
  }

  // Smallest (distance - contact distance) / contact distance over all pairs
  // at the present time; negative: an overlap.
  double min_relative_gap() const {
    double gap = std::numeric_limits<double>::infinity();
    for_pairs([&](std::size_t, std::size_t, double rel) { gap = std::min(gap, rel); });
    return gap;
  }

  // Per bead, the neighbours within a relative gap of `tolerance`.
  std::vector<int> contact_numbers(double tolerance) const {
    std::vector<int> z(size(), 0);
    for_pairs([&](std::size_t i, std::size_t j, double rel) {
      if (rel < tolerance) ++z[i], ++z[j];
    });
    return z;
  }

 private:
  struct alignas(D == 3 ? 64 : 16) Bead {
    Vec x;     // position at time t
    Vec v;     // velocity (constant between events)
    double t;  // time of this bead's last update
    double d;  // relative diameter: the diameter is d s(t)
  };
  using Loop = EventLoop<LsPacking>;  // event/event_loop.hpp
  using typename Loop::Prediction;
  using Loop::now_, Loop::counter_, Loop::pred_, Loop::calendar_;
  using Loop::reset_events, Loop::schedule, Loop::predict, Loop::step, Loop::earliest_in_hand, Loop::keep_earliest;

  Box<D> box_;
  LsSettings settings_;
  double scale0_, rate_;
  double volume_ = 1, solid_at_unit_scale_ = 0, d_max_ = 0;
  double stop_time_ = EventCalendar::never;
  double cells_valid_until_ = 0;
  int max_cells_per_axis_ = 3;
  std::vector<Bead> beads_;
  std::vector<double> inv_mass_;
  CellGrid<D> grid_;
  LsCounters counters_;
  // The open pressure window: when it opened, and the totals then.
  double window_time_ = 0, window_virial_ = 0, window_kT_ = 1;
  double kT_ = 1;  // the present kT, kept up to date collision by collision
  std::uint64_t window_collisions_ = 0;
  std::vector<LsWindow> windows_;

  template <class F>
  void for_pairs(F&& f) const {
    const double s = scale();
    for (std::size_t i = 0; i < size(); ++i) {
      const Vec xi = beads_[i].x + beads_[i].v * (now_ - beads_[i].t);
      grid_.for_cells(grid_.cell(i), -1, 0, [&](std::int32_t j, const Vec& shift) {
        if (static_cast<std::size_t>(j) <= i) return;
        const Vec xj = beads_[j].x + beads_[j].v * (now_ - beads_[j].t) + shift;
        const double sigma = 0.5 * s * (beads_[i].d + beads_[j].d);
        f(i, static_cast<std::size_t>(j), ((xj - xi).norm() - sigma) / sigma);
      });
    }
  }

  void scale_velocities(double factor) {
    for (Bead& b : beads_) b.v *= factor;
  }

  void advance(std::uint32_t i) {
    Bead& b = beads_[i];
    b.x += b.v * (now_ - b.t);
    b.t = now_;
  }
  // Every bead to the present. Each stays in its cell (crossings move it on
  // and wrap it), so inside the box up to round-off.
  void advance_all() {
    for (std::uint32_t i = 0; i < size(); ++i) advance(i);
  }

  // A grid for the present size, a hair ahead of it so that it lasts; every
  // bead advanced, wrapped and inserted.
  void lay_out_cells() {
    const double reach = d_max_ * scale() * (1 + 1e-6);
    if (!grid_.layout(box_, reach, size(), max_cells_per_axis_))
      throw std::runtime_error("LsPacking: the beads have outgrown a third of the box; use more beads");
    for (std::uint32_t i = 0; i < size(); ++i) {
      advance(i);
      Bead& b = beads_[i];
      for (int k = 0; k < D; ++k) b.x[k] -= std::floor((b.x[k] - box_.lo[k]) / box_.length(k)) * box_.length(k);
      grid_.insert(static_cast<std::int32_t>(i), b.x);
    }
    // Valid while the largest contact distance s d_max, with the hair the
    // layout keeps, stays within the narrowest cell.
    cells_valid_until_ = (grid_.narrowest() / (d_max_ * (1 + 1e-9)) - scale0_) / rate_;
  }

  void predict_all() {
    for (std::uint32_t i = 0; i < size(); ++i) {
      advance(i);
      predict(i);
    }
  }

  // Closes the pressure window at the present time and opens the next;
  // true when jammed.
  bool close_window() {
    const double dt = now_ - window_time_;
    const double kT_mean = 0.5 * (window_kT_ + kT_);
    LsWindow w;
    w.time = now_;
    w.packing_fraction = packing_fraction();
    w.collisions = counters_.collisions;
    w.reduced_pressure = dt > 0 ? 1 + (counters_.virial - window_virial_) / (D * size() * kT_mean * dt)
                                : std::numeric_limits<double>::infinity();
    windows_.push_back(w);
    window_time_ = now_;
    window_collisions_ = counters_.collisions;
    window_virial_ = counters_.virial;
    window_kT_ = kT_;
    return w.reduced_pressure > settings_.jam_pressure;
  }

  // Velocities back to kT = 1 (measured afresh: the running kT_ has summed
  // round-off), every bead predicted afresh.
  void rescale() {
    advance_all();
    scale_velocities(1 / std::sqrt(temperature()));
    predict_all();
    kT_ = window_kT_ = 1;
    ++counters_.rescales;
  }

  void search(std::uint32_t i, int fixed, int layer) {
    const Bead& bi = beads_[i];
    const double s = scale();
    EarliestContact earliest = earliest_in_hand(i);
    grid_.for_cells(grid_.cell(i), fixed, layer, [&](std::int32_t j, const Vec& shift) {
      if (static_cast<std::uint32_t>(j) == i) return;  // growing, a bead would "touch" itself
      const Bead& bj = beads_[j];
      const Vec r = bj.x + bj.v * (now_ - bj.t) + shift - bi.x;
      const double half_sum = 0.5 * (bi.d + bj.d);
      earliest.offer(flight::growing_contact_time(r, Vec(bj.v - bi.v), s * half_sum, rate_ * half_sum), j);
    });
    keep_earliest(i, earliest);
  }

  void predict_crossing(std::uint32_t i) {
    const Bead& b = beads_[i];
    Prediction& P = pred_[i];
    double best = EventCalendar::never;
    for (int k = 0; k < D; ++k) {
      const double lo = grid_.lower_face(i, k), hi = lo + grid_.width(k);
      const double up = flight::straight_exit_time(b.x[k], b.v[k], hi, 1);
      const double down = flight::straight_exit_time(b.x[k], b.v[k], lo, -1);
      if (up < best) best = up, P.axis = k, P.dir = 1;
      if (down < best) best = down, P.axis = k, P.dir = -1;
    }
    P.crossing = now_ + best;
  }

  void cross(std::uint32_t i) {
    advance(i);
    Prediction& P = pred_[i];
    const int k = P.axis;
    if (const int wrapped = grid_.move(static_cast<std::int32_t>(i), k, P.dir))
      beads_[i].x[k] -= wrapped * box_.length(k);
    ++counters_.cell_crossings;
    this->search_after_crossing(i, k, P.dir);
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
    const double un = (bj.v - bi.v).dot(n);          // rate of the centre distance
    const double grow = rate_ * 0.5 * (bi.d + bj.d);  // rate of the contact distance
    const double wi = inv_mass_[i], wj = inv_mass_[j];
    const double J = 2 * (grow - un) / (wi + wj);     // impulse on j along n: u_n' = 2 grow - u_n
    bi.v -= J * wi * n;
    bj.v += J * wj * n;
    counters_.virial += dist * (-2 * un / (wi + wj));
    const double gained = 2 * grow * (grow - un) / (wi + wj);
    counters_.injected += gained;
    kT_ += 2 * gained / (D * (size() - 1.0));
    ++counters_.collisions;
    ++counter_[i];
    ++counter_[j];
    predict(i);
    predict(j);
  }
};

// Kinds of size distribution of the relative diameters.
struct SizeDistribution {
  enum class Kind { mono, uniform, bidisperse };
  Kind kind = Kind::mono;
  double ratio = 1;            // uniform: d_max / d_min (d uniform in between); bidisperse: d_large / d_small
  double large_fraction = 0.5;  // bidisperse: number fraction of large beads (the count is rounded)
};

// n relative diameters with the smallest 1.
inline std::vector<double> draw_diameters(const SizeDistribution& dist, std::size_t n, std::uint64_t seed) {
  std::vector<double> d(n, 1.0);
  std::mt19937_64 rng(seed);
  if (dist.kind == SizeDistribution::Kind::uniform) {
    std::uniform_real_distribution<double> u(1.0, dist.ratio);
    for (double& x : d) x = u(rng);
  } else if (dist.kind == SizeDistribution::Kind::bidisperse) {
    const auto large = static_cast<std::size_t>(std::llround(dist.large_fraction * n));
    for (std::size_t i = 0; i < large; ++i) d[i] = dist.ratio;
    std::shuffle(d.begin(), d.end(), rng);
  }
  return d;
}

// Uniform random points in a periodic cube (square) and the diameters
// normalised to mean 1, the box sized so that the beads fill
// `reference_fraction` of it at scale 1.
template <int D>
struct LsStart {
  std::vector<typename Dim<D>::Vec> x;
  std::vector<double> d;
  Box<D> box;
};

template <int D>
LsStart<D> ls_random_start(std::vector<double> d, double reference_fraction, std::uint64_t seed) {
  LsStart<D> s;
  double mean = 0;
  for (double x : d) mean += x;
  mean /= static_cast<double>(d.size());
  double solid = 0;
  for (double& x : d) x /= mean, solid += Dim<D>::measure(0.5 * x);
  const double L = std::pow(solid / reference_fraction, 1.0 / D);
  for (int k = 0; k < D; ++k) s.box.hi[k] = L, s.box.periodic[k] = true;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, L);
  s.x.resize(d.size());
  for (auto& x : s.x)
    for (int k = 0; k < D; ++k) x[k] = u(rng);
  s.d = std::move(d);
  return s;
}

}  // namespace granseg
