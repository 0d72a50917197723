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
//
// The forces themselves are computed a batch of contacts at a time
// (contact_batch.hpp); this header holds the models' constants.
#pragma once

#include <cmath>
#include <numbers>

namespace granseg {

struct SpringDashpot {
  double k;  // normal stiffness [N/m]
  double c;  // normal damping [kg/s]
};

// Either model as data, for the batched contact law (contact_batch.hpp):
// k_n = k_per_mass m_eff when per_mass, else k_fixed; c = c_per_mass m_eff.
struct LinearNormal {
  bool per_mass;
  double k_fixed, k_per_mass, c_per_mass;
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
  LinearNormal linear() const { return {true, 0.0, k_per_mass, c_per_mass}; }
  template <class Self, class Ar>
  static void archive_fields(Self& s, Ar& ar) { ar(s.k_per_mass, s.c_per_mass); }
};

struct ConstantStiffness {
  double kn;       // [N/m]
  double gamma_n;  // LAMMPS convention [1/s]
  SpringDashpot operator()(double m_eff) const { return {kn, gamma_n * m_eff}; }
  LinearNormal linear() const { return {false, kn, 0.0, gamma_n}; }
  template <class Self, class Ar>
  static void archive_fields(Self& s, Ar& ar) { ar(s.kn, s.gamma_n); }
};

}  // namespace granseg
