// Free flight between events and the roots that time the next event.
// Without gravity a bead flies straight; with gravity g along a parabola.
// Two beads under the same g move in a straight line relative to each other,
// so only a bead against a fixed surface (here: a cell face) needs a quadratic.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace granseg::flight {

inline constexpr double never = std::numeric_limits<double>::infinity();

// Time s >= 0 until a bead at x flying straight at v reaches the face at
// `face` moving up (dir 1) or down (dir -1); never when it moves the other
// way. A bead a hair beyond the face (round-off) is on it: s = 0.
inline double straight_exit_time(double x, double v, double face, int dir) {
  if (dir > 0) return v > 0 ? std::max(0.0, (face - x) / v) : never;
  return v < 0 ? std::max(0.0, (face - x) / v) : never;
}

// Earliest s > 0 with a s^2 + b s + c = 0 for a surface the bead is inside of
// (c <= 0 means the bead is on the inner side; c = x - face for the upper
// face, face - x for the lower one, so c <= 0 up to round-off).
// The roots are taken as q = -(b + sign(b) sqrt(disc)) / 2, s = q / a and
// s = c / q: no difference of nearly equal numbers, so a bead sitting on
// the face (c ~ 0) gets s ~ 0 or its true flight time, never noise.
inline double first_exit_time(double a, double b, double c) {
  if (c > 0) c = 0;  // round-off put the bead a hair beyond the face: it is on it
  if (a == 0) return b > 0 ? -c / b : never;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return never;  // turns back before the face (a < 0)
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
  if (q == 0) return a > 0 ? 0.0 : never;  // at rest on the face (b = c = 0)
  double s1 = q / a, s2 = c / q;
  if (s1 > s2) std::swap(s1, s2);
  // With c <= 0 and a > 0 one root is <= 0 and the other >= 0; with a < 0 both
  // have the sign of b. Only a root ahead of the bead, moving outwards, counts.
  if (s1 > 0 || (s1 == 0 && b > 0)) return s1;
  if (s2 > 0 || (s2 == 0 && b > 0)) return s2;
  return never;
}

// Time s >= 0 until two spheres with relative position r, relative velocity u
// (both of the partner minus this bead) come to distance sigma; `never` when
// they do not approach or miss. c / (-b + sqrt(disc)) is the smaller root
// without cancellation. A pair already overlapping and approaching (round-off
// after a nearby collision) collides now. The early return on b >= 0 (half of
// the candidates, bead i against itself among them: r = u = 0) is worth its
// branch: a branch-free version measured 20 % slower in the neighbour search.
template <class Vec>
double contact_time(const Vec& r, const Vec& u, double sigma) {
  const double b = r.dot(u);
  if (b >= 0) return never;
  const double c = r.squaredNorm() - sigma * sigma;
  if (c <= 0) return 0.0;
  const double disc = b * b - u.squaredNorm() * c;
  if (disc < 0) return never;
  return c / (-b + std::sqrt(disc));
}

// Time s >= 0 until two growing spheres come to contact: their contact
// distance is sigma now and grows at sigma_rate (Lubachevsky-Stillinger),
// r and u as for contact_time. |r + u s| = sigma + sigma_rate s gives
// a s^2 + 2 b s + c = 0 with a = u.u - sigma_rate^2, b = r.u - sigma sigma_rate,
// c = r.r - sigma^2 (2 b: the rate of change of c). Unlike fixed spheres, a
// pair with b >= 0 may still meet when growth outruns separation (a < 0).
// Roots as q = -(b + sign(b) sqrt(b^2 - a c)): s = c / q when approaching
// (b < 0: the smaller positive root), s = q / a when not (b >= 0, a < 0: the
// one positive root), each free of cancellation. A pair overlapping by
// round-off counts as touching (c = 0): it collides now if approaching.
template <class Vec>
inline double growing_contact_time(const Vec& r, const Vec& u, double sigma, double sigma_rate) {
  const double b = r.dot(u) - sigma * sigma_rate;
  const double a = u.squaredNorm() - sigma_rate * sigma_rate;
  if (b >= 0) {
    if (a >= 0) return never;  // separating faster than growing: the common case
    const double c = std::max(r.squaredNorm() - sigma * sigma, 0.0);
    return (b + std::sqrt(b * b - a * c)) / -a;
  }
  const double c = std::max(r.squaredNorm() - sigma * sigma, 0.0);
  const double disc = b * b - a * c;
  if (disc < 0) return never;  // only when a > 0: the pair passes by
  return c / (std::sqrt(disc) - b);
}

}  // namespace granseg::flight
