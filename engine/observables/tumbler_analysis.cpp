#include "observables/tumbler_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "observables/series_analysis.hpp"

namespace granseg {

std::vector<Passage> static_zone_passages(std::span<const double> t, std::span<const double> x,
                                          std::span<const double> z, double omega) {
  if (t.size() != x.size() || t.size() != z.size())
    throw std::invalid_argument("static_zone_passages: t, x and z differ in size");
  std::vector<Passage> out;
  const double sense = omega >= 0 ? 1.0 : -1.0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    const double a = sense * x[k - 1], b = sense * x[k];
    if (!(a < 0.0 && b >= 0.0) || z[k - 1] >= 0.0 || z[k] >= 0.0) continue;
    const double f = a / (a - b);  // fraction of the interval at the crossing
    Passage p;
    p.t = t[k - 1] + f * (t[k] - t[k - 1]);
    p.z = z[k - 1] + f * (z[k] - z[k - 1]);
    p.radius = std::abs(p.z);
    out.push_back(p);
  }
  return out;
}

std::vector<LayerCrossing> flowing_layer_crossings(std::span<const double> t, std::span<const double> x,
                                                   std::span<const double> z, double height_at_axis,
                                                   double angle_deg, double thickness, double omega) {
  if (t.size() != x.size() || t.size() != z.size())
    throw std::invalid_argument("flowing_layer_crossings: t, x and z differ in size");
  std::vector<LayerCrossing> out;
  if (!(thickness > 0)) return out;  // no layer found (NaN)
  const double a = angle_deg * std::numbers::pi / 180.0, c = std::cos(a), s = std::sin(a);
  const double sense = omega >= 0 ? 1.0 : -1.0;
  const double surface = height_at_axis * c;  // the surface's point on the normal line, as a coordinate along it
  for (std::size_t k = 1; k < t.size(); ++k) {
    // Along the surface (up-slope positive, times the sense) and along its normal.
    const double u0 = sense * (x[k - 1] * c + z[k - 1] * s), u1 = sense * (x[k] * c + z[k] * s);
    if (!(u0 > 0.0 && u1 <= 0.0)) continue;
    const double f = u0 / (u0 - u1);
    const double n0 = -x[k - 1] * s + z[k - 1] * c, n1 = -x[k] * s + z[k] * c;
    const double depth = surface - (n0 + f * (n1 - n0));
    if (depth > thickness) continue;  // below the layer: the solid-body part
    out.push_back({t[k - 1] + f * (t[k] - t[k - 1]), depth});
  }
  return out;
}

LayerPlace layer_place(std::span<const LayerCrossing> crossings, double from, double thickness, double tracer_d) {
  std::vector<double> depths;
  for (const LayerCrossing& c : crossings)
    if (c.t >= from) depths.push_back(c.depth);
  LayerPlace p;
  if (depths.empty()) return p;
  const MeanStd ms = mean_std(depths);
  p.crossings = ms.n;
  p.depth = ms.mean;
  p.depth_std = ms.stddev;
  p.top_gap = ms.mean - 0.5 * tracer_d;
  p.bottom_gap = thickness - ms.mean - 0.5 * tracer_d;
  return p;
}

RadialPosition radial_position(std::span<const double> radii, std::size_t min_kept) {
  RadialPosition r;
  r.passages = radii.size();
  r.transient = radii.size() >= 4 ? mser_truncation(radii, 1) : 0;
  const MeanStd ms = mean_std(radii.subspan(r.transient));
  r.kept = ms.n;
  r.mean = ms.mean;
  r.stddev = ms.stddev;
  r.converged = r.kept >= min_kept;
  return r;
}

VelocityMap::VelocityMap(double hw, int n) : half_width(hw), bins(n) {
  const std::size_t m = std::size_t(n) * std::size_t(n);
  count.assign(m, 0.0);
  sum_vx.assign(m, 0.0);
  sum_vz.assign(m, 0.0);
  sum_measure.assign(m, 0.0);
}

void VelocityMap::add(double x, double z, double vx, double vz, double measure) {
  const int ix = int(std::floor((x + half_width) / cell())), iz = int(std::floor((z + half_width) / cell()));
  if (ix < 0 || iz < 0 || ix >= bins || iz >= bins) return;
  const std::size_t k = std::size_t(iz) * bins + ix;
  count[k] += 1.0;
  sum_vx[k] += vx;
  sum_vz[k] += vz;
  sum_measure[k] += measure;
}

bool VelocityMap::velocity(int ix, int iz, double& vx, double& vz) const {
  if (ix < 0 || iz < 0 || ix >= bins || iz >= bins) return false;
  const std::size_t k = std::size_t(iz) * bins + ix;
  if (count[k] <= 0) return false;
  vx = sum_vx[k] / count[k];
  vz = sum_vz[k] / count[k];
  return true;
}

double VelocityMap::packing(int ix, int iz, double depth) const {
  if (ix < 0 || iz < 0 || ix >= bins || iz >= bins || samples == 0) return 0.0;
  return sum_measure[std::size_t(iz) * bins + ix] / (double(samples) * cell() * cell() * depth);
}

bool VelocityMap::velocity_at(double x, double z, double& vx, double& vz, double min_count) const {
  const double fx = (x + half_width) / cell() - 0.5, fz = (z + half_width) / cell() - 0.5;
  const int ix = int(std::floor(fx)), iz = int(std::floor(fz));
  const double ax = fx - ix, az = fz - iz;
  double wsum = 0, sx = 0, sz = 0;
  for (int b = 0; b < 2; ++b)
    for (int a = 0; a < 2; ++a) {
      const int i = ix + a, j = iz + b;
      if (i < 0 || j < 0 || i >= bins || j >= bins) continue;
      const std::size_t k = std::size_t(j) * bins + i;
      if (count[k] < min_count) continue;
      const double w = (a ? ax : 1 - ax) * (b ? az : 1 - az);
      wsum += w;
      sx += w * sum_vx[k] / count[k];
      sz += w * sum_vz[k] / count[k];
    }
  if (wsum < 0.5) return false;  // mostly outside the populated bins
  vx = sx / wsum;
  vz = sz / wsum;
  return true;
}

std::vector<std::vector<std::array<double, 2>>> streamlines(const VelocityMap& map,
                                                            std::span<const std::array<double, 2>> starts,
                                                            double max_length) {
  std::vector<std::vector<std::array<double, 2>>> lines;
  const double h = 0.25 * map.cell();
  const double min_count = std::max(1.0, 0.05 * double(map.samples));
  auto dir = [&](double x, double z, double& dx, double& dz) {
    double vx, vz;
    if (!map.velocity_at(x, z, vx, vz, min_count)) return false;
    const double s = std::hypot(vx, vz);
    if (!(s > 0)) return false;
    dx = vx / s, dz = vz / s;
    return true;
  };
  for (const auto& s0 : starts) {
    std::vector<std::array<double, 2>> line{s0};
    double x = s0[0], z = s0[1], travelled = 0;
    while (travelled < max_length) {
      double dx, dz, mx, mz;
      if (!dir(x, z, dx, dz)) break;
      if (!dir(x + 0.5 * h * dx, z + 0.5 * h * dz, mx, mz)) break;
      x += h * mx, z += h * mz;
      travelled += h;
      line.push_back({x, z});
      if (travelled > 4 * map.cell() && std::hypot(x - s0[0], z - s0[1]) < map.cell()) break;
    }
    lines.push_back(std::move(line));
  }
  return lines;
}

SurfaceAnalysis analyse_surface(const VelocityMap& map, double R, double depth) {
  SurfaceAnalysis out;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const int n = map.bins;
  double bulk = 0;
  int nb = 0;
  for (int iz = 0; iz < n; ++iz)
    for (int ix = 0; ix < n; ++ix) {
      const double x = map.centre(ix), z = map.centre(iz);
      if (std::hypot(x, z) < 0.6 * R && z < -0.3 * R) bulk += map.packing(ix, iz, depth), ++nb;
    }
  out.bulk_packing = nb ? bulk / nb : nan;
  const double half = 0.5 * out.bulk_packing;
  std::vector<double> xs, zs;
  for (int ix = 0; ix < n; ++ix) {
    const double x = map.centre(ix);
    if (std::abs(x) > 0.6 * R) continue;
    for (int iz = n - 1; iz > 0; --iz) {
      const double p_hi = map.packing(ix, iz, depth), p_lo = map.packing(ix, iz - 1, depth);
      if (p_hi < half && p_lo >= half) {
        const double f = (half - p_hi) / (p_lo - p_hi);
        const double z = map.centre(iz) - f * map.cell();
        xs.push_back(x), zs.push_back(z);
        out.points.push_back({x, z});
        break;
      }
      if (p_hi >= half) break;  // the column starts full: no surface found in it
    }
  }
  out.angle_deg = out.height_at_axis = out.curvature_R = out.rms_deviation = nan;
  out.flowing_layer_thickness = out.surface_speed = nan;
  if (xs.size() < 3) return out;
  const LinearFit lf = linear_fit(xs, zs);
  out.angle_deg = std::atan(lf.slope) * 180.0 / std::numbers::pi;
  out.height_at_axis = lf.intercept;
  double ss = 0;
  for (std::size_t k = 0; k < xs.size(); ++k) ss += std::pow(zs[k] - (lf.intercept + lf.slope * xs[k]), 2);
  out.rms_deviation = std::sqrt(ss / double(xs.size()));
  {  // quadratic least squares, normal equations in (1, x, x^2)
    double S[5] = {0, 0, 0, 0, 0}, T[3] = {0, 0, 0};
    for (std::size_t k = 0; k < xs.size(); ++k) {
      double p = 1;
      for (int e = 0; e < 5; ++e) S[e] += p, p *= xs[k];
      T[0] += zs[k], T[1] += zs[k] * xs[k], T[2] += zs[k] * xs[k] * xs[k];
    }
    const double A[3][3] = {{S[0], S[1], S[2]}, {S[1], S[2], S[3]}, {S[2], S[3], S[4]}};
    auto det3 = [](const double M[3][3]) {
      return M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
             M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
    };
    const double det = det3(A);
    if (std::abs(det) > 0) {
      double C[3][3];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) C[r][c] = c == 2 ? T[r] : A[r][c];
      out.curvature_R = 2 * det3(C) / det * R;
    }
  }
  // Along the normal through the axis: t = (cos, sin) up the slope, n = (-sin, cos).
  const double th = std::atan(lf.slope), ct = std::cos(th), st = std::sin(th);
  const double s_surface = lf.intercept * ct;  // the surface point is s_surface * n
  const double step = 0.25 * map.cell();
  const double min_count = std::max(1.0, 0.05 * double(map.samples));
  double prev_u = nan, prev_s = nan;
  for (double s = s_surface; s > -R; s -= step) {
    const double x = -s * st, z = s * ct;
    double vx, vz;
    if (!map.velocity_at(x, z, vx, vz, min_count)) continue;
    const double u = vx * ct + vz * st;
    const int ix = int(std::floor((x + map.half_width) / map.cell())), iz = int(std::floor((z + map.half_width) / map.cell()));
    out.normal_profile.push_back({s_surface - s, u, map.packing(ix, iz, depth)});
    if (std::isnan(out.surface_speed)) out.surface_speed = std::abs(u);
    if (!std::isnan(prev_u) && prev_u < 0 && u >= 0 && std::isnan(out.flowing_layer_thickness)) {
      const double s0 = prev_s - step * prev_u / (prev_u - u);
      out.flowing_layer_thickness = s_surface - s0;
    }
    prev_u = u, prev_s = s;
  }
  return out;
}

}  // namespace granseg
