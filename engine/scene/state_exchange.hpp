// Bead states to and from LAMMPS data files (atom_style sphere), so the same
// state runs in LAMMPS and in granseg. 2D scenes map their (x, vertical)
// plane onto LAMMPS's (x, y) plane, as LAMMPS's own 2D runs use it.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"
#include "io/input_error.hpp"
#include "io/lammps_data.hpp"
#include "scene/description.hpp"
#include "scene/model_factory.hpp"

namespace granseg {

template <int D>
LammpsData to_lammps_data(const Particles<D>& p, const Box<D>& box, const SceneDescription& s,
                          const std::string& title) {
  LammpsData data;
  data.title = title;
  data.atom_types = 3;  // BeadType: 1 flowing, 2 wall, 3 tracer
  double zmax = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) zmax = std::max(zmax, p.x[i][D - 1] + p.radius[i]);
  for (int k = 0; k < 3; ++k) data.lo[k] = 0.0, data.hi[k] = 1.0;
  for (int k = 0; k < D; ++k) {
    data.lo[k] = box.lo[k];
    data.hi[k] = box.periodic[k] ? box.hi[k] : 1.2 * zmax;  // room above the free surface
  }
  if (D == 2) data.lo[2] = -0.5 * s.beads.diameter, data.hi[2] = 0.5 * s.beads.diameter;
  data.has_velocities = true;
  for (std::size_t i = 0; i < p.size(); ++i) {
    ParticleRecord r;
    r.id = p.id[i];
    r.type = p.type[i];
    r.diameter = 2.0 * p.radius[i];
    r.density = p.mass[i] / bead_mass<D>(s, p.radius[i]) * s.material.density;
    for (int k = 0; k < D; ++k) r.x[k] = p.x[i][k], r.v[k] = p.v[i][k], r.image[k] = p.image[i][k];
    if constexpr (D == 2) r.omega[2] = p.w[i];
    else for (int k = 0; k < 3; ++k) r.omega[k] = p.w[i][k];
    data.atoms.push_back(r);
  }
  return data;
}

// Fills p and box from a data file. Atoms of a frozen type become wall beads,
// of a tracer type tracers, the rest flowing beads. Periodic: x (and y in 3D).
template <int D>
void from_lammps_data(const LammpsData& data, const SceneDescription& s, const std::string& file,
                      Particles<D>& p, Box<D>& box) {
  using Vec = typename Dim<D>::Vec;
  const auto& frozen = s.initial.frozen_types;
  const auto& tracer_types = s.initial.tracer_types;
  for (int k = 0; k < D; ++k) {
    box.lo[k] = data.lo[k];
    box.hi[k] = data.hi[k];
    box.periodic[k] = k < D - 1;
  }
  for (const auto& a : data.atoms) {
    if (a.diameter <= 0 || a.density <= 0)
      throw InputError(file, "initial.lammps_data",
                       "atom " + std::to_string(a.id) + " has a non-positive diameter or density");
    const double r = 0.5 * a.diameter;
    const bool is_wall = std::find(frozen.begin(), frozen.end(), a.type) != frozen.end();
    const bool is_tracer = std::find(tracer_types.begin(), tracer_types.end(), a.type) != tracer_types.end();
    Vec x;
    for (int k = 0; k < D; ++k) x[k] = a.x[k];
    const double m = bead_mass<D>(s, r) * a.density / s.material.density;
    p.add(x, r, m, is_wall ? BeadType::wall : is_tracer ? BeadType::tracer : BeadType::flowing, a.id);
    const std::size_t i = p.size() - 1;
    for (int k = 0; k < D; ++k) p.image[i][k] = a.image[k];
    if (!is_wall) {
      for (int k = 0; k < D; ++k) p.v[i][k] = a.v[k];
      if constexpr (D == 2) p.w[i] = a.omega[2];
      else for (int k = 0; k < 3; ++k) p.w[i][k] = a.omega[k];
    }
  }
}

}  // namespace granseg
