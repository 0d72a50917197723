// Observables of the rotating tumbler (Thomas & D'Ortona, PRE 97, 022903
// (2018), section "Rotating cylindrical tumblers"): pure functions and plain
// accumulators on numbers, no engine types, no I/O.
//
// Coordinates are relative to the drum axis: x horizontal, z vertical (up),
// in the plane normal to the axis. omega > 0 turns x towards z: the bed is
// lifted on the x > 0 side, the solid-body part crosses the vertical plane
// x = 0 below the axis moving towards +x, and the flowing layer runs down the
// surface towards -x.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace granseg {

// One passage of the tracer through the vertical plane x = 0 in the static
// rotating zone. Definition used here: the tracer's x changes sign in the
// rotation's sense (from x < 0 to x >= 0 for omega > 0) between two
// consecutive samples, both below the axis (z < 0). In a half-filled drum the
// flowing layer at x = 0 lies about the axis and runs against the rotation, so
// such a crossing is made in the solid-body part. The crossing is linearly
// interpolated between the two samples; R_ti = sqrt(x^2 + z^2) there (= |z|).
struct Passage {
  double t = 0;       // interpolated crossing time [s]
  double z = 0;       // height of the crossing relative to the axis [m]
  double radius = 0;  // R_ti [m]
};
std::vector<Passage> static_zone_passages(std::span<const double> t, std::span<const double> x,
                                          std::span<const double> z, double omega);

// R_t = mean of the R_ti after the convergence transient, with the sample
// standard deviation. Convergence criterion: the transient is cut at the MSER
// truncation point of the R_ti series with batches of one passage (White
// 1997; the first half of the series is searched, so at least half of the
// passages are kept); `converged` when at least `min_kept` passages remain.
struct RadialPosition {
  double mean = 0, stddev = 0;
  std::size_t passages = 0;  // all passages
  std::size_t transient = 0; // passages dropped
  std::size_t kept = 0;
  bool converged = false;
};
RadialPosition radial_position(std::span<const double> radii, std::size_t min_kept = 3);

// The tracer's depth in the flowing layer (the paper's "depth within the
// flowing layer", judged on trajectories: surface, intermediate, touching
// the bottom). Taken where the tracer crosses the middle of the flowing
// layer: the line through the axis normal to the fitted free surface z =
// height_at_axis + x tan(angle), crossed down-slope (against the rotation:
// towards -x along the surface for omega > 0). depth: of the tracer's centre
// below the surface along that line, interpolated linearly between the two
// samples; only crossings within the flowing layer (depth at most
// `thickness`, the layer's bottom there) are listed.
struct LayerCrossing {
  double t = 0;      // interpolated crossing time [s]
  double depth = 0;  // centre below the free surface [m]
};
std::vector<LayerCrossing> flowing_layer_crossings(std::span<const double> t, std::span<const double> x,
                                                   std::span<const double> z, double height_at_axis,
                                                   double angle_deg, double thickness, double omega);

// The crossings from time `from` on, summed up for a tracer of diameter
// tracer_d: the mean depth of its centre and its spread, and the gaps from
// its top to the surface (depth - d_t/2) and from its bottom to the layer's
// bottom (thickness - depth - d_t/2; 0: touching it, the reverse position).
// NaN when no crossing counts.
struct LayerPlace {
  std::size_t crossings = 0;
  double depth = std::numeric_limits<double>::quiet_NaN(), depth_std = depth;  // [m]
  double top_gap = depth, bottom_gap = depth;                                  // [m]
};
LayerPlace layer_place(std::span<const LayerCrossing> crossings, double from, double thickness, double tracer_d);

// A map of the mean velocity and the packing fraction of beads on a square
// grid of bins x bins over [-half_width, half_width]^2 in (x, z). A bead is
// counted in the bin of its centre; add() its velocity and measure (area, or
// volume), end_sample() after each sample. Velocities are bead-number means.
struct VelocityMap {
  double half_width = 0;
  int bins = 0;
  std::size_t samples = 0;
  std::vector<double> count, sum_vx, sum_vz, sum_measure;  // [iz * bins + ix]

  VelocityMap() = default;
  VelocityMap(double half_width, int bins);
  double cell() const { return 2 * half_width / bins; }
  double centre(int i) const { return -half_width + (i + 0.5) * cell(); }
  void add(double x, double z, double vx, double vz, double measure);
  void end_sample() { ++samples; }
  // Mean velocity in bin (ix, iz); false when the bin saw no bead.
  bool velocity(int ix, int iz, double& vx, double& vz) const;
  // Packing fraction: measure per sample over the bin's area times `depth`
  // (3D: the axial length; 2D: 1).
  double packing(int ix, int iz, double depth) const;
  // Bilinear interpolation of the bin-mean velocity between bin centres,
  // over bins that saw at least min_count beads; false outside them.
  bool velocity_at(double x, double z, double& vx, double& vz, double min_count = 1) const;

  template <class Self, class Ar>
  static void archive_fields(Self& s, Ar& ar) {
    ar(s.half_width, s.bins, s.samples, s.count, s.sum_vx, s.sum_vz, s.sum_measure);
  }
};

// Streamlines of the mapped velocity, integrated in arc length (midpoint
// rule, steps of a quarter bin) from each start point until they leave the
// populated bins, close on themselves (back within a bin of the start after
// travelling more than 4 bins) or reach max_length.
std::vector<std::vector<std::array<double, 2>>> streamlines(const VelocityMap& map,
                                                            std::span<const std::array<double, 2>> starts,
                                                            double max_length);

// The free surface and the flowing layer of a map (R the inner radius).
// Bulk packing: mean over bins inside r < 0.6 R below z < -0.3 R. Surface:
// in each bin column with |x| < 0.6 R, scanned from the top, the height where
// the packing first exceeds half the bulk (interpolated between bin centres).
// Angle: least-squares line z = a + b x through these points, atan(b).
// Curvature: the quadratic fit's 2 c (z = a + b x + c x^2), times R.
// Flowing-layer thickness: along the line through the axis normal to the
// fitted surface, the distance from the surface down to where the velocity
// along the surface changes sign (down-slope in the flowing layer, up-slope
// with the solid-body rotation below it).
struct SurfaceAnalysis {
  double bulk_packing = 0;
  double angle_deg = 0;         // > 0: the surface rises towards +x
  double height_at_axis = 0;    // fitted surface height at x = 0 [m]
  double curvature_R = 0;       // 2 c R, dimensionless (0 for a flat surface)
  double rms_deviation = 0;     // of the surface points from the line [m]
  double flowing_layer_thickness = 0;  // [m]; NaN when not found
  double surface_speed = 0;     // |velocity| along the surface at the normal line's surface point [m/s]
  std::vector<std::array<double, 2>> points;  // (x, z) of the surface
  std::vector<std::array<double, 3>> normal_profile;  // (distance below the surface, u along surface, packing)
};
SurfaceAnalysis analyse_surface(const VelocityMap& map, double R, double depth);

}  // namespace granseg
