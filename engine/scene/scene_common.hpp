// Helpers shared by the scenes (incline, tumbler): wall-clock timing, the mean
// bead measure of the polydisperse small beads, and snapshots of a DemSystem.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>

#include "core/particles.hpp"
#include "scene/description.hpp"
#include "scene/run_output.hpp"

namespace granseg {

using SceneClock = std::chrono::steady_clock;
inline double seconds_since(SceneClock::time_point t0) {
  return std::chrono::duration<double>(SceneClock::now() - t0).count();
}

// Mean bead measure (volume, or area for disks) for diameters uniform in d(1 +- p).
template <int D>
double mean_bead_measure(const SceneDescription& s) {
  const double a = 0.5 * s.beads.diameter * (1 - s.beads.polydispersity);
  const double b = 0.5 * s.beads.diameter * (1 + s.beads.polydispersity);
  const double moment = b > a ? (std::pow(b, D + 1) - std::pow(a, D + 1)) / ((D + 1) * (b - a)) : std::pow(a, D);
  return Dim<D>::measure(1.0) * moment;
}

// The state of a system's beads in 3D coordinates (2D: (x, z) -> (x, 0, z)).
// How many tracers of radius r_t a scene asks for: tracers.count, or the
// number that makes tracers.volume_fraction of the tracer + flowing-bead
// volume (at least one).
template <int D>
std::size_t tracer_count(const SceneDescription& s, const Particles<D>& p, double r_t) {
  const auto& t = s.tracers;
  if (!(t.volume_fraction > 0)) return static_cast<std::size_t>(t.count);
  double small = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == BeadType::flowing) small += Dim<D>::measure(p.radius[i]);
  return std::max<std::size_t>(
      1, std::llround(t.volume_fraction / (1 - t.volume_fraction) * small / Dim<D>::measure(r_t)));
}

// Times `steps` steps after `warmup` untimed ones (the benchmarks), with
// each thread's time in the parts of the step.
template <class Sys>
FlowTiming time_steps(Sys& sys, std::uint64_t warmup, std::uint64_t steps) {
  sys.advance(warmup);
  const std::size_t builds0 = sys.rebuilds();
  sys.clear_phases();
  sys.time_phases = true;
  const auto t0 = SceneClock::now();
  sys.advance(steps);
  FlowTiming t;
  t.seconds = seconds_since(t0);
  sys.time_phases = false;
  t.phases = sys.phases();
  t.particles = sys.p.size();
  t.steps = steps;
  t.particle_steps_per_second = double(t.particles) * double(steps) / t.seconds;
  t.rebuilds = sys.rebuilds() - builds0;
  t.prefetch_partners = sys.prefetches_partners();
  t.partner_span_bytes = sys.partner_span_bytes();
  for (const auto* block : {&sys.pairs.small, &sys.pairs.large}) {
    t.listed_pairs += block->pairs.size();
    for (const auto& st : block->state) t.contacts += st.overlap > 0.0;
  }
  return t;
}

template <class Sys>
Snapshot make_snapshot(const Sys& sys, std::uint64_t step) {
  constexpr int D = Sys::dimension;
  Snapshot snap;
  snap.time = sys.time;
  snap.step = step;
  for (std::size_t i = 0; i < sys.p.size(); ++i) {
    std::array<double, 3> x{}, v{}, w{};
    if constexpr (D == 2) {
      x = {sys.p.x[i][0], 0.0, sys.p.x[i][1]};
      v = {sys.p.v[i][0], 0.0, sys.p.v[i][1]};
      w = {0.0, -sys.p.w[i], 0.0};  // about +y in (x, y, z) with z up: the (x, z) plane's normal is -y
    } else {
      for (int k = 0; k < 3; ++k) x[k] = sys.p.x[i][k], v[k] = sys.p.v[i][k], w[k] = sys.p.w[i][k];
    }
    snap.x.push_back(x);
    snap.v.push_back(v);
    snap.omega.push_back(w);
    snap.radius.push_back(sys.p.radius[i]);
    snap.type.push_back(sys.p.type[i]);
    snap.id.push_back(sys.p.id[i]);
  }
  return snap;
}

}  // namespace granseg
