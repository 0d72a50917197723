// The contact law over a batch of contacts at once, in structure-of-arrays
// form: the DEM force loop gathers up to `capacity` contacts' geometry, state
// and velocities into a ContactBatch, evaluate_contacts computes every
// contact's forces and new state with no indirect access (a loop the
// compiler vectorises across contacts), and the loop scatters the results.
//
// The model is contact_law.hpp's. The arithmetic is that of the one-contact
// kernels this replaced, expression for expression (same operations in the
// same order, no fused multiply-add), so results are bitwise those of the
// force loop before it (revision 366b12a). Every lane is evaluated as a
// contact that goes on; the force loop handles the contacts that begin or
// end in the step (their impulse corrections and energy terms) when it
// scatters.
//
// evaluate_contacts is compiled three times, for x86-64, AVX2 (four doubles
// a vector) and AVX-512F (eight), and the processor picks at run time: the
// binary stays portable, and the three round alike (no fused multiply-adds),
// so a run does not depend on the processor. The AVX-512F clone made the
// thin incline's whole process 7 % faster on one thread here (median of 10
// pairs run in turn against the AVX2 one; CSVs bitwise the same).
#pragma once

#include <cstddef>
#include <cstdint>

#include "contact/contact_law.hpp"

namespace granseg {

template <int D, bool Friction>
struct ContactBatch {
  static constexpr std::size_t capacity = 32;
  static constexpr int A = D == 3 ? 3 : 1;  // components of an angular vector
  std::size_t count = 0;
  // In: the separation x_i - x_j (its periodic image) and its square, the
  // sum of the radii and of the inverse masses, the predicted relative
  // velocity (for the dashpot) and last step's overlap and normal force.
  double n[D][capacity];  // the separation in, the unit normal (from j to i) out
  double r2[capacity], rsum[capacity], inv_mass_sum[capacity];
  double vrel[D][capacity];
  double overlap0[capacity], fn0[capacity];
  // In (friction): the half-step relative velocity, r_i w_i + r_j w_j, and
  // the stored tangential displacement, replaced by its update.
  double vh[Friction ? D : 1][capacity];
  double wsum[Friction ? A : 1][capacity];
  double zeta[Friction ? D : 1][capacity];
  // Out: the overlap rsum - r (negative once apart), the spring and dashpot
  // constants, normal velocity, normal force, total force on i, -n x F_t (the
  // torque on i over r_i, on j over r_j), the tangential relative velocity,
  // and this step's energy terms: the dashpot's (as for a contact that goes
  // on, or one that begins if overlap0 <= 0) and the Coulomb cap's.
  double delta[capacity], k[capacity], c[capacity];
  double vn[capacity], fn[capacity];
  double force[D][capacity];
  double torque[Friction ? A : 1][capacity];
  double vt[Friction ? D : 1][capacity];
  double damping[capacity], sliding[capacity];
};

struct ContactConstants {
  LinearNormal normal;
  double stiffness_ratio;  // k_s / k_n
  double friction;         // mu
  double dt;
};

// The force loop's distance test over a run of consecutive listed pairs,
// four at a time: the separations x_i - (x_j + shift) and their squares,
// the sums of the radii, and which pairs touch or touched at the last step
// (overlap > 0), packed into the batch from `count` on as the one-pair
// loop of the force loop packs them, the same values to the bit (the same
// operations in the same order). Pairs whose j is at or above own_end are
// left out, as that loop leaves them.
//
// With `partners` set, the test also prefetches, for the pairs
// partner_prefetch_ahead places ahead, every line of bead j that the
// force loop reads or writes after it (position and radius for the test,
// velocities, spin and inverse mass for the gather, force and torque for
// the scatter): on a bed whose partners fall out of the L2 cache before
// the loop comes back to them, the loads of the gather and the scatter
// otherwise wait on the L3 or on memory (DemSystem::decide_partner_prefetch
// says which beds, and bench/HISTORY.md what it measured).
template <int D>
struct PairGeometry {
  const std::uint32_t* pairs;  // (i, j, image) for each pair, i < j
  const double* x;             // D coordinates a bead
  const double* radius;
  const double* shift;         // D coordinates an image code
  const double* overlap;       // last step's overlap of pair m at overlap[m * state_stride]
  std::size_t state_stride;
  std::uint32_t own_end;        // std::uint32_t(-1): every pair is taken
  struct Partners {
    const double* vp;        // D a bead: the predicted velocity (the dashpot's)
    const double* f;         // D a bead
    const double* inv_mass;
    const double* v;         // D a bead; with friction only, as are w and torque
    const double* w;         // D == 3 ? 3 : 1 a bead
    const double* torque;    // the same
  };
  const Partners* partners = nullptr;  // null: no prefetch
};

// 32 pairs are some nine beads' pairs, a few hundred nanoseconds of the
// loop: measured on the 70,416-bead incline against 16 (0.98x the rate)
// and 64 (0.87x), bench/HISTORY.md 2026-12-24, late.
inline constexpr std::size_t partner_prefetch_ahead = 32;

// Takes pairs q, q+1, ... in groups of four while a group fits before `to`
// and in the batch's capacity; returns the new count and leaves q at the
// first pair not taken, for the one-pair loop to go on from. It needs AVX2
// (and takes nothing on a processor without it); the shuffles that pack
// the selected lanes have no SSE2 equivalent worth having. It made the
// thin incline's whole process 0.93x the time (bench/HISTORY.md,
// 2026-12-22).
template <int D, bool Friction>
std::size_t select_contacts(ContactBatch<D, Friction>& b, std::uint32_t* bm, const PairGeometry<D>& g,
                            std::size_t& q, std::size_t to, std::size_t count);

void evaluate_contacts(ContactBatch<2, false>& b, const ContactConstants& cc);
void evaluate_contacts(ContactBatch<2, true>& b, const ContactConstants& cc);
void evaluate_contacts(ContactBatch<3, false>& b, const ContactConstants& cc);
void evaluate_contacts(ContactBatch<3, true>& b, const ContactConstants& cc);

}  // namespace granseg
