// Contact kernels: pure functions of a contact's geometry and state.
//
// Normal force (Thomas & D'Ortona 2018, "The numerical method"):
//   F_n = [k_n delta - c v_n] n,   v_n = (V_i - V_j).n,  n from j to i,
// a linear spring and a dashpot that opposes the normal relative velocity.
// The paper prints "-2 gamma_n m_eff (V.n)" with gamma_n = ln(e)/t_c < 0; read
// literally that term feeds energy in, so here c = 2|ln e|/t_c * m_eff, which
// gives restitution exactly e (see GUIDE.md §2). No part of the force is
// clipped: near the end of a contact the dashpot may pull, as the closed-form
// solution with restitution e requires.
//
// Two normal models differ only in how k_n and c depend on m_eff:
//  * ConstantCollisionTime (the paper): k_n = m_eff[(pi/t_c)^2 + (ln e/t_c)^2],
//    c = 2|ln e|/t_c m_eff, so every pair, whatever its masses, collides in t_c
//    with restitution e.
//  * ConstantStiffness (LAMMPS gran/hooke/history): one k_n for all pairs and
//    c = gamma_n m_eff with LAMMPS's gamma_n [1/s].
//
// Tangential force: a spring on the tangential displacement zeta accumulated
// since the contact began, F_t = -k_s zeta, capped at the Coulomb limit
// |F_t| <= mu |F_n|; while sliding zeta is reset to the cap, so F_t follows the
// sliding direction. zeta is kept in the current tangent plane.
#pragma once

#include <cmath>
#include <numbers>

#include "core/dim.hpp"

namespace granseg {

struct SpringDashpot {
  double k;  // normal stiffness [N/m]
  double c;  // normal damping [kg/s]
};

struct ConstantCollisionTime {
  double k_per_mass;  // (pi/t_c)^2 + (ln e/t_c)^2   [1/s^2]
  double c_per_mass;  // 2 |ln e| / t_c              [1/s]
  static ConstantCollisionTime from(double restitution, double collision_time) {
    const double g = std::log(restitution) / collision_time;
    const double w = std::numbers::pi / collision_time;
    return {w * w + g * g, 2.0 * std::abs(g)};
  }
  SpringDashpot operator()(double m_eff) const { return {k_per_mass * m_eff, c_per_mass * m_eff}; }
  template <class Self, class Ar>
  static void archive_fields(Self& s, Ar& ar) { ar(s.k_per_mass, s.c_per_mass); }
};

struct ConstantStiffness {
  double kn;       // [N/m]
  double gamma_n;  // LAMMPS convention [1/s]
  SpringDashpot operator()(double m_eff) const { return {kn, gamma_n * m_eff}; }
  template <class Self, class Ar>
  static void archive_fields(Self& s, Ar& ar) { ar(s.kn, s.gamma_n); }
};

// Normal force magnitude (positive = repulsive) for overlap delta > 0 and
// normal relative velocity vn (negative on approach).
inline double normal_force(const SpringDashpot& sd, double delta, double vn) { return sd.k * delta - sd.c * vn; }

// The first part of a tangential update: the stored displacement zeta is
// rotated into the current tangent plane, keeping its length, as
// zeta' = (zeta - zn n) * scale with zn = zeta.n. The normal turns by ~1e-3
// rad per step at most, so q = zn^2/|zeta|^2 < 1e-6 and the rescaling
// sqrt(1/(1-q)) is expanded to second order (error below 1e-18). Split from
// the rest so that a batch of contacts can do its divisions together.
struct TangentRotation {
  double zn = 0.0;
  double scale = 1.0;
};
template <int D>
inline TangentRotation tangent_rotation(const typename Dim<D>::Vec& zeta, const typename Dim<D>::Vec& n) {
  const double len2 = zeta.squaredNorm();
  if (!(len2 > 0.0)) return {};
  const double zn = zeta.dot(n);
  const double q = zn * zn / len2;
  return {zn, 1.0 + q * (0.5 + 0.375 * q)};
}

// Updates the tangential displacement zeta by one step, its rotation into
// the tangent plane given, and returns F_t on bead i.
// vt: tangential relative velocity at the contact point, n: unit normal.
// Adds to `dissipated` the energy the Coulomb cap takes from the spring this
// step (dem/energy.hpp): zero while sticking.
template <int D>
inline typename Dim<D>::Vec tangential_force(typename Dim<D>::Vec& zeta, const TangentRotation& rot,
                                             const typename Dim<D>::Vec& vt, const typename Dim<D>::Vec& n,
                                             double ks, double coulomb_limit, double dt, double& dissipated) {
  zeta = (zeta - rot.zn * n) * rot.scale;  // unchanged when zeta is zero
  const typename Dim<D>::Vec zeta_old = zeta;
  zeta += vt * dt;
  typename Dim<D>::Vec ft = -ks * zeta;
  const double ft2 = ft.squaredNorm();
  if (ft2 > coulomb_limit * coulomb_limit) {  // sliding: cap the force and the spring
    ft *= coulomb_limit / std::sqrt(ft2);
    const typename Dim<D>::Vec trial = zeta;
    zeta = ft * (-1.0 / ks);
    dissipated += 0.5 * ks * (zeta_old + zeta).dot(trial - zeta);
  }
  return ft;
}

}  // namespace granseg
