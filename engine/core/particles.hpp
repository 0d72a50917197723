// Bead state as structure-of-arrays. A wall bead is a bead with infinite mass
// (inv_mass == 0): it is never integrated, and against it m_eff is the moving
// bead's mass, as in the paper.
#pragma once

#include <array>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "core/dim.hpp"

namespace granseg {

// Bead roles, numbered as the atom types of the LAMMPS data files we exchange.
enum BeadType : int { flowing = 1, wall = 2, tracer = 3 };

template <int D>
struct Particles {
  using Vec = typename Dim<D>::Vec;
  using AngVec = typename Dim<D>::AngVec;

  std::vector<Vec> x;           // position (wrapped into the box at list rebuilds)
  std::vector<Vec> v;           // velocity
  std::vector<Vec> f;           // contact force of the last evaluation
  std::vector<AngVec> w;        // angular velocity
  std::vector<AngVec> torque;   // contact torque of the last evaluation
  std::vector<double> radius;
  std::vector<double> mass;     // finite even for wall beads (kept for output)
  std::vector<double> inv_mass;     // 0 for wall beads
  std::vector<double> inv_inertia;  // 0 for wall beads
  std::vector<std::int64_t> id;     // stable identity across reorderings
  std::vector<int> type;            // BeadType
  std::vector<std::array<int, D>> image;  // periodic images crossed (unwrapped x = x + image*L)

  std::size_t size() const { return x.size(); }
  // Whether every array has one entry per bead (a restored state must).
  bool consistent() const {
    const std::size_t n = size();
    return v.size() == n && f.size() == n && w.size() == n && torque.size() == n && radius.size() == n &&
           mass.size() == n && inv_mass.size() == n && inv_inertia.size() == n && id.size() == n &&
           type.size() == n && image.size() == n;
  }
  bool is_wall(std::size_t i) const { return inv_mass[i] == 0.0; }

  // Appends a bead of the given radius and mass (mass <= 0: a wall bead).
  void add(const Vec& pos, double r, double m, int bead_type, std::int64_t bead_id) {
    x.push_back(pos);
    v.push_back(Vec::Zero());
    f.push_back(Vec::Zero());
    w.push_back(Dim<D>::ang_zero());
    torque.push_back(Dim<D>::ang_zero());
    radius.push_back(r);
    mass.push_back(m);
    const bool frozen = bead_type == BeadType::wall;
    inv_mass.push_back(frozen ? 0.0 : 1.0 / m);
    inv_inertia.push_back(frozen ? 0.0 : 1.0 / (Dim<D>::inertia_factor * m * r * r));
    id.push_back(bead_id);
    type.push_back(bead_type);
    image.push_back({});
  }

  // Turns bead i into an infinite-mass wall bead at rest.
  void freeze(std::size_t i) {
    inv_mass[i] = 0.0;
    inv_inertia[i] = 0.0;
    v[i].setZero();
    w[i] = Dim<D>::ang_zero();
    type[i] = BeadType::wall;
  }

  void remove(const std::vector<bool>& drop) {
    std::size_t k = 0;
    for (std::size_t i = 0; i < size(); ++i) {
      if (drop[i]) continue;
      x[k] = x[i]; v[k] = v[i]; f[k] = f[i]; w[k] = w[i]; torque[k] = torque[i];
      radius[k] = radius[i]; mass[k] = mass[i]; inv_mass[k] = inv_mass[i];
      inv_inertia[k] = inv_inertia[i]; id[k] = id[i]; type[k] = type[i]; image[k] = image[i];
      ++k;
    }
    resize(k);
  }

  // Reorders the beads: bead k becomes the former bead order[k].
  void permute(const std::vector<std::uint32_t>& order) {
    auto apply = [&](auto& a) {
      std::remove_reference_t<decltype(a)> b(a.size());
      for (std::size_t k = 0; k < order.size(); ++k) b[k] = a[order[k]];
      a.swap(b);
    };
    apply(x); apply(v); apply(f); apply(w); apply(torque); apply(radius); apply(mass);
    apply(inv_mass); apply(inv_inertia); apply(id); apply(type); apply(image);
  }

  // Every array, for checkpoints (core/archive.hpp).
  template <class Self, class Ar>
  static void archive_fields(Self& s, Ar& ar) {
    ar(s.x, s.v, s.f, s.w, s.torque, s.radius, s.mass, s.inv_mass, s.inv_inertia, s.id, s.type, s.image);
  }

  void resize(std::size_t n) {
    x.resize(n); v.resize(n); f.resize(n); w.resize(n); torque.resize(n);
    radius.resize(n); mass.resize(n); inv_mass.resize(n); inv_inertia.resize(n);
    id.resize(n); type.resize(n); image.resize(n);
  }
};

}  // namespace granseg
