// From a scene description to the numbers a DemSystem needs: contact law
// coefficients, time step, bead masses. Shared by every scene.
#pragma once

#include <cmath>
#include <numbers>

#include "contact/contact_law.hpp"
#include "core/dim.hpp"
#include "scene/description.hpp"

namespace granseg {

// Mass of a bead of radius r: spheres in 3D; in 2D, disks as cylinders of
// thickness disk_thickness * d.
template <int D>
double bead_mass(const SceneDescription& s, double r) {
  double m = s.material.density * Dim<D>::measure(r);
  if constexpr (D == 2) m *= s.beads.disk_thickness * s.beads.diameter;
  return m;
}

template <class Normal>
Normal make_normal_model(const SceneDescription& s);

template <>
inline ConstantCollisionTime make_normal_model<ConstantCollisionTime>(const SceneDescription& s) {
  return ConstantCollisionTime::from(s.contact.restitution, s.contact.collision_time);
}

// The LAMMPS-style constant stiffness. Underived values reproduce the paper's
// contact for two beads of the mean small diameter (k_n = 7.3145e4 N/m for
// d = 6 mm in 3D; the paper prints 7.32e4).
template <int D>
ConstantStiffness make_constant_stiffness(const SceneDescription& s) {
  const auto ct = ConstantCollisionTime::from(s.contact.restitution, s.contact.collision_time);
  const double m = bead_mass<D>(s, 0.5 * s.beads.diameter);
  const double m_eff = 0.5 * m;
  return {s.contact.kn > 0 ? s.contact.kn : ct.k_per_mass * m_eff,
          s.contact.gamma_n >= 0 ? s.contact.gamma_n : ct.c_per_mass};
}

template <class Sys>
void configure_contact(Sys& sys, const SceneDescription& s) {
  using N = decltype(sys.normal);
  if constexpr (std::is_same_v<N, ConstantCollisionTime>) sys.normal = make_normal_model<ConstantCollisionTime>(s);
  else sys.normal = make_constant_stiffness<Sys::dimension>(s);
  sys.friction = s.contact.friction;
  sys.stiffness_ratio = s.stiffness_ratio();
  sys.dt = s.time_step();
  sys.set_skin(s.integration.skin * s.beads.diameter);
  sys.threads = s.run.threads;
  sys.max_overlap = s.run.max_overlap;
}

}  // namespace granseg
