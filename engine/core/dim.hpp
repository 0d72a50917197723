// The one switch between disks (2D) and spheres (3D): vector types, the
// rotation algebra and the measure of a bead. Everything dimension-dependent
// lives here, so the rest of the engine is written once.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products
#include <numbers>

namespace granseg {

template <int D>
struct Dim;

// Disks in the (x, z) plane. Coordinates are stored as (x, z): index 0 is the
// flow direction, index 1 (= vertical) points up. Angular velocity is the
// scalar component normal to the plane.
template <>
struct Dim<2> {
  static constexpr int d = 2;
  static constexpr int vertical = 1;
  using Vec = Eigen::Vector2d;
  using AngVec = double;
  static constexpr double inertia_factor = 0.5;  // I = q m r^2, solid disk
  static AngVec ang_zero() { return 0.0; }
  static double ang_norm2(AngVec w) { return w * w; }
  static AngVec cross(const Vec& a, const Vec& b) { return a[0] * b[1] - a[1] * b[0]; }
  static Vec cross(AngVec w, const Vec& r) { return Vec(-w * r[1], w * r[0]); }  // w x r
  static double measure(double r) { return std::numbers::pi * r * r; }          // area
};

template <>
struct Dim<3> {
  static constexpr int d = 3;
  static constexpr int vertical = 2;
  using Vec = Eigen::Vector3d;
  using AngVec = Eigen::Vector3d;
  static constexpr double inertia_factor = 0.4;  // solid sphere
  static AngVec ang_zero() { return AngVec::Zero(); }
  static double ang_norm2(const AngVec& w) { return w.squaredNorm(); }
  static AngVec cross(const Vec& a, const Vec& b) { return a.cross(b); }
  static double measure(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }  // volume
};

}  // namespace granseg
