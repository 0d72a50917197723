// The event-driven hard-sphere engine against closed forms and the
// literature, 2D and 3D: conservation, the collision rule and the TC model,
// free fall, the mean free time (Lue), the collision-virial pressure
// (Carnahan-Starling) and Haff's cooling law; hard flat walls along the
// vertical: a bouncing bead in closed form, conservation between two walls
// and the wall pressure against the bulk collision virial.
#define BOOST_TEST_MODULE edmd
#include <boost/test/unit_test.hpp>

#include "dims.hpp"
#include <cmath>
#include <numbers>

#include "event/edmd_system.hpp"
#include "event/lattice_gas.hpp"

using namespace granseg;

namespace {

// Reduced units: diameter, mass and kT of the initial state are 1.
template <int D>
EdmdSystem<D> fluid(int cells, double phi, EdmdSettings s = {}, std::uint64_t seed = 7) {
  auto [p, box] = lattice_gas<D>(cells, phi, 1.0, 1.0, 1.0, seed);
  return EdmdSystem<D>(p, box, s);
}

template <int D, bool G>
double temperature(const EdmdSystem<D, G>& sys) {  // zero total momentum: D (N - 1) degrees of freedom
  return 2 * sys.kinetic_energy() / (D * (sys.size() - 1.0));
}

// Three beads on a line in a large box: A (moving) hits B, B hits C a short
// time later. Returns C's velocity after the two collisions and what they dissipated.
std::pair<double, double> chain_of_three(double e, double contact_time) {
  Particles<3> p;
  p.add({1.0, 5, 5}, 0.5, 1.0, BeadType::flowing, 1);
  p.add({2.5, 5, 5}, 0.5, 1.0, BeadType::flowing, 2);
  p.add({3.6, 5, 5}, 0.5, 1.0, BeadType::flowing, 3);
  p.v[0] = {1.0, 0, 0};
  Box<3> box;
  for (int k = 0; k < 3; ++k) box.hi[k] = 10, box.periodic[k] = true;
  EdmdSystem<3> sys(p, box, {e, contact_time});
  sys.run_collisions(2);
  BOOST_TEST(sys.counters().collisions == 2u);
  return {sys.velocity(2)[0], sys.counters().dissipated};
}

}  // namespace

BOOST_AUTO_TEST_CASE_TEMPLATE(elastic_gas_conserves_energy_and_momentum, T, Dims) {
  constexpr int D = T::value;
  auto sys = fluid<D>(D == 2 ? 16 : 5, 0.35);  // 512 disks, 500 spheres
  const double e0 = sys.kinetic_energy();
  sys.run_collisions(200 * sys.size());
  BOOST_TEST(std::abs(sys.kinetic_energy() / e0 - 1) < 1e-12);
  BOOST_TEST(sys.momentum().norm() < 1e-11);  // |v| ~ 1 per bead: round-off
  BOOST_TEST(sys.counters().dissipated == 0.0);
  BOOST_TEST(sys.min_gap() > -1e-12);  // no pair ever overlapped beyond round-off
  BOOST_TEST(sys.counters().cell_crossings > 0u);
}

// e and the TC model in closed form: A hits B (e applies), B then hits C
// 0.1 / 0.75 later; within t_c that second collision is elastic.
BOOST_AUTO_TEST_CASE(restitution_and_tc_model) {
  const double e = 0.5;
  const double first_loss = 0.5 * (1 - e * e) * 0.5 * 1.0;  // (1 - e^2) m_ij u^2 / 2, m_ij = 1/2, u = 1
  const double vb = (1 + e) / 2;                           // B after the first collision
  const auto [vc_tc, loss_tc] = chain_of_three(e, 0.5);
  BOOST_TEST(vc_tc == vb, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(loss_tc == first_loss, boost::test_tools::tolerance(1e-12));
  const auto [vc, loss] = chain_of_three(e, 0.0);
  BOOST_TEST(vc == (1 + e) / 2 * vb, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(loss == first_loss + 0.5 * (1 - e * e) * 0.5 * vb * vb, boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(infinite_mass_bead_reflects) {
  Particles<2> p;
  p.add({2.0, 5}, 0.5, 1.0, BeadType::flowing, 1);
  p.add({4.0, 5}, 0.5, 1.0, BeadType::wall, 2);
  p.v[0] = {1.0, 0.0};
  Box<2> box;
  for (int k = 0; k < 2; ++k) box.hi[k] = 10, box.periodic[k] = true;
  EdmdSystem<2> sys(p, box, {0.8, 0.0});
  sys.run_collisions(1);
  BOOST_TEST(sys.time() == 1.0, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(sys.velocity(0)[0] == -0.8, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(sys.velocity(1).norm() == 0.0);
}

// In a fully periodic box uniform gravity is a change of frame: the same
// collisions happen, each bead is displaced by g t^2 / 2 and sped up by g t.
// The vertical cell crossings take the quadratic root (event/flight.hpp).
BOOST_AUTO_TEST_CASE_TEMPLATE(gravity_is_free_fall, T, Dims) {
  constexpr int D = T::value;
  using Vec = typename Dim<D>::Vec;
  auto [p, box] = lattice_gas<D>(D == 2 ? 8 : 3, 0.3, 1.0, 1.0, 1.0, 11);
  Vec g = Vec::Zero();
  g[Dim<D>::vertical] = -2.0;
  EdmdSystem<D> flat(p, box, {});
  EdmdSystem<D, true> falling(p, box, {}, g);
  const double t = 1.0;  // ~ 5 collisions per bead: round-off has not yet grown chaotic
  flat.run_until(t);
  falling.run_until(t);
  BOOST_TEST(falling.counters().collisions == flat.counters().collisions);
  BOOST_TEST(falling.counters().cell_crossings > flat.counters().cell_crossings);  // it falls through cells
  double worst_x = 0, worst_v = 0;
  for (std::size_t i = 0; i < flat.size(); ++i) {
    Vec dx = falling.position(i) - (flat.position(i) + 0.5 * t * t * g);
    dx += box.minimum_image_shift(dx);
    worst_x = std::max(worst_x, dx.norm());
    worst_v = std::max(worst_v, (falling.velocity(i) - flat.velocity(i) - t * g).norm());
  }
  BOOST_TEST(worst_x < 1e-9);
  BOOST_TEST(worst_v < 1e-9);
}

// Mean free time (mean time between two collisions of one sphere) of the
// elastic fluid at rho sigma^3 = 0.5: 0.1303 sigma sqrt(m / kT) (Lue, J. Chem.
// Phys. 122, 044513 (2005), doi:10.1063/1.1834498), to 1 %.
BOOST_AUTO_TEST_CASE(mean_free_time_lue) {
  const double rho = 0.5, phi = std::numbers::pi / 6 * rho;
  auto sys = fluid<3>(6, phi);  // 864 spheres
  sys.run_collisions(50 * sys.size());
  const double t0 = sys.time();
  const auto c0 = sys.counters().collisions;
  sys.run_collisions(400 * sys.size());
  const double tau = sys.size() * (sys.time() - t0) / (2.0 * (sys.counters().collisions - c0));
  const double reduced = tau * std::sqrt(temperature(sys));  // sigma = m = 1
  // Enskog with the Carnahan-Starling contact value, for the message only.
  const double g_cs = (1 - phi / 2) / std::pow(1 - phi, 3);
  const double enskog = 1 / (4 * rho * std::sqrt(std::numbers::pi) * g_cs);
  BOOST_TEST_MESSAGE("mean free time " << reduced << " (Lue 0.1303, Enskog-CS " << enskog << ")");
  BOOST_TEST(reduced == 0.1303, boost::test_tools::tolerance(0.01));
}

// Compressibility factor from the collision virial, P V = 2 K / D + W / (D t),
// so Z = (N - 1) / N + W / (D N kT t) with kT over the D (N - 1) free degrees,
// against Carnahan-Starling Z = (1 + eta + eta^2 - eta^3) / (1 - eta)^3
// (J. Chem. Phys. 51, 635 (1969)), itself within 0.5 % of simulation here; 1 %.
BOOST_AUTO_TEST_CASE(pressure_carnahan_starling) {
  for (double eta : {0.1, 0.2, 0.3, 0.4}) {
    auto sys = fluid<3>(5, eta);  // 500 spheres
    sys.run_collisions(30 * sys.size());
    const double t0 = sys.time(), w0 = sys.counters().virial;
    sys.run_collisions(600 * sys.size());  // statistical error of Z ~ 0.2 %
    const double kT = temperature(sys);
    const double n = static_cast<double>(sys.size());
    const double z = (n - 1) / n + (sys.counters().virial - w0) / (3 * n * kT * (sys.time() - t0));
    const double z_cs = (1 + eta + eta * eta - eta * eta * eta) / std::pow(1 - eta, 3);
    BOOST_TEST_MESSAGE("eta " << eta << ": Z " << z << ", Carnahan-Starling " << z_cs);
    BOOST_TEST(z == z_cs, boost::test_tools::tolerance(0.01));
  }
}

// Haff's law for a homogeneous cooling gas, T(t) = T0 / (1 + t / tau)^2. Each
// collision removes (1 - e^2) kT on average (the collision-weighted mean of
// u_n^2 is 4 kT / m), so dT/dt = -(1 - e^2) w T / D with the collision
// frequency per bead w = w0 sqrt(T / T0): tau = 2 D / ((1 - e^2) w0). w0 is
// measured on the elastic gas of the same start. Dilute and e close to 1 so
// that the gas stays homogeneous over the run (T falls to T0 / 4).
BOOST_AUTO_TEST_CASE_TEMPLATE(haff_cooling, T, Dims) {
  constexpr int D = T::value;
  const double e = 0.97, phi = D == 2 ? 0.08 : 0.05;
  const int cells = D == 2 ? 20 : 6;  // 800 disks, 864 spheres
  auto [p, box] = lattice_gas<D>(cells, phi, 1.0, 1.0, 1.0, 5);
  EdmdSystem<D> elastic(p, box, {});
  elastic.run_collisions(30 * elastic.size());
  elastic.write_to(p);
  const double t0 = elastic.time();
  const auto c0 = elastic.counters().collisions;
  elastic.run_collisions(100 * elastic.size());
  const double w0 = 2.0 * (elastic.counters().collisions - c0) / (elastic.size() * (elastic.time() - t0));
  const double tau = 2 * D / ((1 - e * e) * w0);

  EdmdSystem<D> cooling(p, box, {e, 0.0});
  const double T0 = temperature(cooling);
  // sqrt(T0 / T) - 1 = t / tau: least squares through the origin.
  double sty = 0, stt = 0;
  for (int k = 1; k <= 20; ++k) {
    const double t = k * tau / 20;
    cooling.run_until(t);
    const double y = std::sqrt(T0 / temperature(cooling)) - 1;
    sty += t * y, stt += t * t;
  }
  const double tau_fit = stt / sty;
  BOOST_TEST_MESSAGE(D << "D Haff: tau fitted " << tau_fit << ", theory " << tau << ", T(end)/T0 "
                       << temperature(cooling) / T0);
  BOOST_TEST(tau_fit == tau, boost::test_tools::tolerance(0.03));
  BOOST_TEST(cooling.counters().dissipated > 0.0);
}

namespace {

// A box periodic across and walled along the vertical z, from a periodic
// lattice gas: the walls are put half a diameter beyond the box, so that
// every lattice bead lies between them.
template <int D>
std::pair<Particles<D>, Box<D>> walled_gas(int cells, double phi, std::uint64_t seed) {
  auto [p, box] = lattice_gas<D>(cells, phi, 1.0, 1.0, 1.0, seed);
  constexpr int z = Dim<D>::vertical;
  box.lo[z] -= 0.5;
  box.hi[z] += 0.5;
  box.periodic[z] = false;
  return {std::move(p), box};
}

}  // namespace

// One bead dropped from rest at height h (its surface above the floor) under
// g onto the bottom wall with e_w: bounce k at t_k = t1 + sum_{m<k} 2 e_w^m v1 / g,
// t1 = sqrt(2 h / g), leaving at e_w^k v1, v1 = sqrt(2 g h). Checked at each
// apex (midway between two bounces) from the bead's last collision time and
// its velocity, to 1e-12 relative; the apex height to 1e-12 of the box.
BOOST_AUTO_TEST_CASE_TEMPLATE(bead_bouncing_on_the_floor, T, Dims) {
  constexpr int D = T::value;
  constexpr int z = Dim<D>::vertical;
  using Vec = typename Dim<D>::Vec;
  const double r = 0.5, g = 2.0, ew = 0.8;
  Box<D> box;
  for (int k = 0; k < D; ++k) box.hi[k] = 10, box.periodic[k] = k != z;
  Vec x = Vec::Constant(3.3);
  x[z] = 7.0;
  const double h = x[z] - r - box.lo[z];
  Particles<D> p;
  p.add(x, r, 1.0, BeadType::flowing, 1);
  Vec gv = Vec::Zero();
  gv[z] = -g;
  EdmdSettings s;
  s.wall_restitution = ew;
  // Without the TC model an inelastic floor under gravity is refused (the
  // bounces would shrink to zero-time events); t_c = 1e-6 is far below the
  // 12 bounces' intervals (> 0.3), so it changes none of them.
  BOOST_CHECK_THROW((EdmdSystem<D, true, false, true>(p, box, s, gv)), std::invalid_argument);
  s.contact_time = 1e-6;
  EdmdSystem<D, true, false, true> sys(p, box, s, gv);
  const double v1 = std::sqrt(2 * g * h);
  double tk = std::sqrt(2 * h / g), worst_t = 0, worst_v = 0, worst_z = 0;
  for (int k = 1; k <= 12; ++k) {
    const double vk = std::pow(ew, k) * v1;  // leaving bounce k
    const double apex = tk + vk / g;
    sys.run_until(apex);
    BOOST_TEST(sys.counters().wall_collisions == static_cast<std::uint64_t>(k));
    const double t_hit = sys.last_collision_time(0);
    const double v_out = sys.velocity(0)[z] + g * (sys.time() - t_hit);
    worst_t = std::max(worst_t, std::abs(t_hit / tk - 1));
    worst_v = std::max(worst_v, std::abs(v_out / vk - 1));
    worst_z = std::max(worst_z, std::abs(sys.position(0)[z] - (box.lo[z] + r + vk * vk / (2 * g))) / box.length(z));
    BOOST_TEST(t_hit == tk, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(v_out == vk, boost::test_tools::tolerance(1e-12));
    tk += 2 * vk / g;
  }
  BOOST_TEST_MESSAGE(D << "D bouncing bead, 12 bounces: worst relative error of the bounce times " << worst_t
                       << ", of the speeds " << worst_v << ", apex height error / box " << worst_z);
  BOOST_TEST(worst_z < 1e-12);
  BOOST_TEST(sys.counters().dissipated == 0.5 * v1 * v1 * (1 - std::pow(ew, 24)), boost::test_tools::tolerance(1e-12));
  BOOST_TEST((sys.counters().wall_momentum[1] == 0.0));
}

// An elastic gas between two walls, periodic across: kinetic energy and the
// momentum across conserved, no bead ever beyond a wall nor overlapping.
BOOST_AUTO_TEST_CASE_TEMPLATE(elastic_gas_between_walls, T, Dims) {
  constexpr int D = T::value;
  constexpr int z = Dim<D>::vertical;
  auto [p, box] = walled_gas<D>(D == 2 ? 16 : 5, 0.3, 3);  // 512 disks, 500 spheres
  EdmdSystem<D, false, false, true> sys(p, box, {});
  const double e0 = sys.kinetic_energy();
  double worst_wall = 0;  // largest excursion beyond a wall (<= 0: none)
  for (int chunk = 0; chunk < 10; ++chunk) {
    sys.run_collisions(20 * sys.size());
    for (std::size_t i = 0; i < sys.size(); ++i) {
      const double zi = sys.position(i)[z];
      worst_wall = std::max({worst_wall, box.lo[z] - (zi - sys.radius(i)), zi + sys.radius(i) - box.hi[z]});
    }
  }
  auto across = sys.momentum();
  across[z] = 0;
  BOOST_TEST_MESSAGE(D << "D gas between walls: " << sys.counters().collisions << " collisions, "
                       << sys.counters().wall_collisions << " wall collisions, energy drift "
                       << sys.kinetic_energy() / e0 - 1 << ", |momentum across| " << across.norm()
                       << ", worst excursion beyond a wall " << worst_wall << ", min gap " << sys.min_gap());
  BOOST_TEST(std::abs(sys.kinetic_energy() / e0 - 1) < 1e-10);
  BOOST_TEST(across.norm() < 1e-11);
  BOOST_TEST(worst_wall <= 1e-12);
  BOOST_TEST(sys.min_gap() > -1e-12);  // pairs and walls
  BOOST_TEST(sys.counters().dissipated == 0.0);
  BOOST_TEST(sys.counters().wall_collisions > 5 * sys.size());  // ~ 8 per bead in 2D, 13 in 3D
}

// Wall pressure against the bulk pressure of a dilute elastic gas (eta 0.05).
// The virial theorem along z with the walls' force at the contact heights
// lo + r, hi - r gives exactly P_wall A (L_z - 2 r) = 2 K_z + W_zz; the bulk
// estimate P = (2 K + W) / (D V), V = A (L_z - 2 r), differs from it only by
// the anisotropy of the pair virial near the walls, O(eta d / L_z) of the
// excess pressure (Z - 1 ~ 0.2 here). Tolerance 1.5 %: the statistical error
// of either is a few 0.1 %.
BOOST_AUTO_TEST_CASE(wall_pressure_equals_bulk_virial_pressure) {
  constexpr int D = 3, z = 2;
  auto [p, box] = walled_gas<D>(6, 0.05, 9);  // 864 spheres
  EdmdSystem<D, false, false, true> sys(p, box, {});
  sys.run_collisions(30 * sys.size());
  const double t0 = sys.time(), w0 = sys.counters().virial;
  const double m0 = sys.counters().wall_momentum[0] + sys.counters().wall_momentum[1];
  const auto hits0 = sys.counters().wall_collisions;
  sys.run_collisions(600 * sys.size());
  const double dt = sys.time() - t0;
  const double area = box.length(0) * box.length(1);
  const double volume = area * (box.length(z) - 1.0);  // where the centres can go
  const double n = static_cast<double>(sys.size());
  const double p_wall = (sys.counters().wall_momentum[0] + sys.counters().wall_momentum[1] - m0) / (2 * area * dt);
  const double p_bulk = (2 * sys.kinetic_energy() + (sys.counters().virial - w0) / dt) / (D * volume);
  const double nkT = 2 * sys.kinetic_energy() / (D * volume);  // n kT, the ideal gas
  BOOST_TEST_MESSAGE("wall pressure " << p_wall << " (" << sys.counters().wall_collisions - hits0
                                      << " wall hits), bulk virial pressure " << p_bulk << ", n kT " << nkT
                                      << ": Z_wall " << p_wall / nkT << ", Z_bulk " << p_bulk / nkT << ", N " << n);
  BOOST_TEST(p_wall == p_bulk, boost::test_tools::tolerance(0.015));
}

// Walton's rule against a wall (Spin): a spinning bead hits the floor with
// e_w = 0.9. Sticking (mu = 1e6, beta0 = 0.6): the contact point's normal
// velocity becomes -e_w times itself, its tangential one -beta0 times itself.
// Sliding (mu = 0.1): the tangential impulse is mu times the normal one.
// Either way the energy lost is what the counter says, to 1e-12.
BOOST_AUTO_TEST_CASE_TEMPLATE(walton_rule_against_a_wall, T, Dims) {
  constexpr int D = T::value;
  constexpr int z = Dim<D>::vertical;
  using Vec = typename Dim<D>::Vec;
  using AngVec = typename Dim<D>::AngVec;
  const double r = 0.5, ew = 0.9, beta0 = 0.6;
  Box<D> box;
  for (int k = 0; k < D; ++k) box.hi[k] = 10, box.periodic[k] = k != z;
  Vec x = Vec::Constant(5.0), v = Vec::Constant(0.3);
  x[z] = 3.0, v[0] = 1.0, v[z] = -1.0;
  Particles<D> p;
  p.add(x, r, 1.0, BeadType::flowing, 1);
  p.v[0] = v;
  if constexpr (D == 3) p.w[0] = AngVec(0.5, -2.0, 1.0);
  else p.w[0] = 2.0;
  Vec n = Vec::Zero();
  n[z] = -1;  // from the bead to the floor
  const auto contact_velocity = [&](const Vec& vel, const AngVec& w) { return Vec(vel + Dim<D>::cross(w, Vec(r * n))); };
  for (const double mu : {1e6, 0.1}) {
    EdmdSettings s;
    s.friction = mu, s.tangential_restitution = beta0, s.wall_restitution = ew;
    EdmdSystem<D, false, true, true> sys(p, box, s);
    const double e_before = sys.kinetic_energy() + sys.rotational_energy();
    sys.run_until(3.0);  // the contact is at t = 2.5
    BOOST_TEST(sys.counters().wall_collisions == 1u);
    const Vec c0 = contact_velocity(p.v[0], p.w[0]), c1 = contact_velocity(sys.velocity(0), sys.angular_velocity(0));
    const Vec ct0 = c0 - c0.dot(n) * n, ct1 = c1 - c1.dot(n) * n;
    BOOST_TEST(c1.dot(n) == -ew * c0.dot(n), boost::test_tools::tolerance(1e-12));
    const Vec dv = sys.velocity(0) - p.v[0];
    const Vec dvt = dv - dv.dot(n) * n;
    if (mu > 1) {
      BOOST_TEST((ct1 + beta0 * ct0).norm() < 1e-12);
      BOOST_TEST(sys.counters().sliding == 0u);
    } else {
      BOOST_TEST(dvt.norm() == mu * std::abs(dv.dot(n)), boost::test_tools::tolerance(1e-12));
      BOOST_TEST(dvt.normalized().dot(ct0.normalized()) == -1.0, boost::test_tools::tolerance(1e-12));  // against the slip
      BOOST_TEST(sys.counters().sliding == 1u);
    }
    const double e_after = sys.kinetic_energy() + sys.rotational_energy();
    BOOST_TEST(e_before - e_after == sys.counters().dissipated, boost::test_tools::tolerance(1e-12));
  }
}

// run_collisions returns when no bead-bead collision is coming: a lone bead
// bouncing between two walls makes wall collisions only.
BOOST_AUTO_TEST_CASE_TEMPLATE(run_collisions_returns_when_none_is_coming, T, Dims) {
  constexpr int D = T::value;
  constexpr int z = Dim<D>::vertical;
  using Vec = typename Dim<D>::Vec;
  Box<D> box;
  for (int k = 0; k < D; ++k) box.hi[k] = 10, box.periodic[k] = k != z;
  Particles<D> p;
  p.add(Vec::Constant(5.0), 0.5, 1.0, BeadType::flowing, 1);
  p.v[0] = Vec::Constant(0.3);
  p.v[0][z] = 1.0;
  EdmdSystem<D, false, false, true> sys(p, box, {});
  sys.run_collisions(1);
  BOOST_TEST(sys.counters().collisions == 0u);
  BOOST_TEST(sys.counters().wall_collisions > 20u);
}

// Beads of infinite mass: two that moved could meet (impulse 0 / 0), so they
// must be at rest, and under gravity they would fall, so they are refused.
BOOST_AUTO_TEST_CASE_TEMPLATE(infinite_mass_beads_must_be_at_rest, T, Dims) {
  constexpr int D = T::value;
  using Vec = typename Dim<D>::Vec;
  Box<D> box;
  for (int k = 0; k < D; ++k) box.hi[k] = 10, box.periodic[k] = true;
  Particles<D> p;
  Vec x = Vec::Constant(5.0);
  p.add(x, 0.5, 1.0, BeadType::flowing, 1);
  x[0] += 2.0;
  p.add(x, 0.5, 1.0, BeadType::flowing, 2);
  p.freeze(0), p.freeze(1);
  EdmdSystem<D> at_rest(p, box, {});
  at_rest.run_collisions(1);
  BOOST_TEST(at_rest.counters().collisions == 0u);
  Vec g = Vec::Zero();
  g[Dim<D>::vertical] = -1.0;
  BOOST_CHECK_THROW((EdmdSystem<D, true>(p, box, {}, g)), std::invalid_argument);
  p.v[1][0] = -1.0;  // towards bead 0
  BOOST_CHECK_THROW(EdmdSystem<D>(p, box, {}), std::invalid_argument);
}
