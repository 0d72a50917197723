// A small incline bed (24 d long in 2D, 8 d x 8 d in 3D, 8 d thick) with one
// d_t/d = 2 tracer released at the bottom: seconds to prepare and flow.
#pragma once

#include "scene/description.hpp"

template <int D>
granseg::SceneDescription small_bed(double slope = 25.0) {
  granseg::SceneDescription s;
  s.source = "small_bed.toml";
  s.dimension = D;
  s.slope_deg = slope;
  s.incline.length = D == 2 ? 24 : 8;
  s.incline.width = 8;
  s.incline.thickness = 8 * s.beads.diameter;
  s.tracers.size_ratio = 2.0;
  s.tracers.count = 1;
  s.tracers.release = granseg::TracerRelease::bottom;
  s.run.duration = 0.15;
  s.run.sample_interval = 0.005;
  return s;
}
