#include "scene/planned_size.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "scene/scene_common.hpp"

namespace granseg {
namespace {

double mean_measure(const SceneDescription& s) {
  return s.dimension == 3 ? mean_bead_measure<3>(s) : mean_bead_measure<2>(s);
}

// tracer_count's estimate without the built bed: the tracers' share of the
// flowing volume (bed beads times their mean measure).
std::size_t planned_tracers(const SceneDescription& s, std::size_t bed) {
  const auto& t = s.tracers;
  if (!(t.volume_fraction > 0)) return static_cast<std::size_t>(t.count);
  const double rt = 0.5 * t.size_ratio * s.beads.diameter;
  const double tracer = s.dimension == 3 ? Dim<3>::measure(rt) : Dim<2>::measure(rt);
  return std::max<std::size_t>(
      1, std::llround(t.volume_fraction / (1 - t.volume_fraction) * double(bed) * mean_measure(s) / tracer));
}

}  // namespace

std::size_t planned_incline_bed(const SceneDescription& s, double box_measure) {
  if (s.incline.beads > 0) return static_cast<std::size_t>(s.incline.beads);
  const double phi = s.incline.packing_estimate > 0 ? s.incline.packing_estimate : (s.dimension == 3 ? 0.55 : 0.78);
  return static_cast<std::size_t>(std::llround(phi * box_measure * s.incline.thickness / mean_measure(s)));
}

double planned_tumbler_packing(const SceneDescription& s) {
  return s.tumbler.packing_estimate > 0 ? s.tumbler.packing_estimate : (s.dimension == 3 ? 0.60 : 0.82);
}

std::size_t planned_tumbler_bed(const SceneDescription& s, double depth) {
  const double packing = planned_tumbler_packing(s);
  const double R = 0.5 * s.tumbler.inner_diameter;
  const double inner = std::numbers::pi * R * R * depth;
  return static_cast<std::size_t>(std::llround(s.tumbler.fill_fraction * packing * inner / mean_measure(s)));
}

int planned_tumbler_rings(const SceneDescription& s) {
  return s.dimension == 3 ? std::max(1, int(std::lround(s.tumbler.axial_length))) : 1;
}

int planned_tumbler_around(const SceneDescription& s) {
  const double d = s.beads.diameter;
  const double rw = 0.5 * s.tumbler.inner_diameter + 0.5 * d;
  return std::max(3, int(std::floor(2 * std::numbers::pi * rw / d)));
}

PlannedSize planned_size(const SceneDescription& s) {
  PlannedSize p;
  const double d = s.beads.diameter;
  p.time_step = s.time_step();
  p.flow_steps = s.flow_steps();
  if (s.type == SceneType::incline) {
    if (s.initial.lammps_data.empty())
      p.bed_beads = planned_incline_bed(s, s.incline.length * d * (s.dimension == 3 ? s.incline.width * d : 1.0));
  } else if (s.type == SceneType::tumbler) {
    const int rings = planned_tumbler_rings(s);
    p.bed_beads = planned_tumbler_bed(s, s.dimension == 3 ? rings * d : 1.0);
    p.wall_beads = std::size_t(rings) * planned_tumbler_around(s);
  }
  if (s.type != SceneType::binary_collision) p.tracers = planned_tracers(s, p.bed_beads);
  return p;
}

}  // namespace granseg
