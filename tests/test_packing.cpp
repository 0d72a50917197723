// Lubachevsky-Stillinger packings (engine/event/packing.hpp): the contact
// time of growing spheres against closed forms, the collision rule with its
// growth term, the equation of state on the way up, and the jammed states
// against the literature, 2D and 3D: no overlaps, the size distribution kept,
// random close packing, and a faster growth jamming looser.
#define BOOST_TEST_MODULE packing
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <cmath>
#include <ostream>

#include "event/flight.hpp"
#include "event/packing.hpp"

using namespace granseg;
namespace tt = boost::test_tools;

namespace granseg {
std::ostream& operator<<(std::ostream& os, LsStop s) { return os << to_string(s); }
}  // namespace granseg

namespace {

// Smallest (distance - contact distance) / contact distance over all pairs,
// by brute force (independent of the engine's cells).
template <int D>
double brute_min_relative_gap(const LsPacking<D>& p) {
  double gap = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      typename Dim<D>::Vec r = p.position(j) - p.position(i);
      r += p.box().minimum_image_shift(r);
      const double sigma = 0.5 * (p.diameter(i) + p.diameter(j));
      gap = std::min(gap, (r.norm() - sigma) / sigma);
    }
  return gap;
}

struct Packed {
  double phi = 0;
  double min_gap = 0;
  double pressure = 0;
  LsStop stop = LsStop::collision_limit;
  std::vector<double> d_final, d_relative;
};

template <int D>
Packed pack(std::size_t n, SizeDistribution dist, LsSettings s, double reference_fraction, std::uint64_t seed) {
  auto start = ls_random_start<D>(draw_diameters(dist, n, seed), reference_fraction, seed + 1);
  LsPacking<D> p(start.x, start.d, start.box, s, seed + 2);
  Packed out;
  out.stop = p.run();
  out.phi = p.packing_fraction();
  out.min_gap = brute_min_relative_gap(p);
  out.pressure = p.reduced_pressure();
  for (std::size_t i = 0; i < n; ++i) out.d_final.push_back(p.diameter(i)), out.d_relative.push_back(start.d[i]);
  return out;
}

// Jammed: a window's reduced pressure above 1e6 leaves phi within ~3e-6
// (relative) of phi_J (free-volume law Z ~ D / (1 - phi/phi_J)); measured,
// Z > 1e9 changes phi by < 1e-5 here and costs 50 % more collisions.
LsSettings jam(double rate) {
  LsSettings s;
  s.growth_rate = rate;
  s.jam_pressure = 1e6;
  return s;
}

// 1000 equal spheres grown at rate 0.01, jammed; shared by two cases.
const Packed& spheres_slow() {
  static const Packed p = pack<3>(1000, {}, jam(0.01), 0.64, 1);
  return p;
}

}  // namespace

BOOST_AUTO_TEST_SUITE(contact_time)

using V3 = Eigen::Vector3d;

// Head on, closing at w, contact distance sigma growing at g: the gap
// (L - sigma) closes at w + g.
BOOST_AUTO_TEST_CASE(head_on_and_at_rest) {
  BOOST_TEST(flight::growing_contact_time(V3(3, 0, 0), V3(-1, 0, 0), 1.0, 0.5) == 2.0 / 1.5, tt::tolerance(1e-15));
  BOOST_TEST(flight::growing_contact_time(V3(0, 3, 0), V3(0, 0, 0), 1.0, 0.25) == 8.0, tt::tolerance(1e-15));
}

// Moving apart slower than the surfaces grow still meets; faster never does.
BOOST_AUTO_TEST_CASE(separating_pairs) {
  BOOST_TEST(flight::growing_contact_time(V3(2, 0, 0), V3(0.5, 0, 0), 1.0, 1.0) == 2.0, tt::tolerance(1e-15));
  BOOST_TEST(flight::growing_contact_time(V3(2, 0, 0), V3(1.5, 0, 0), 1.0, 1.0) == flight::never);
  // Passing by: with u perpendicular to r, |r + u s|^2 = 4 + s^2 against (1 + 0.1 s)^2: never equal.
  BOOST_TEST(flight::growing_contact_time(V3(2, 0, 0), V3(0, 1, 0), 1.0, 0.1) == flight::never);
}

// A gap of 2^-40 closing at about 1 (r and sigma chosen so that c is exact
// to ~1e-12): the root to full precision against long double, where the
// naive (-b - sqrt(disc)) / a, a difference of two numbers near 1, keeps
// only ~4 digits.
BOOST_AUTO_TEST_CASE(tiny_gap_without_cancellation) {
  const double g = std::ldexp(1.0, -40);
  const V3 r(1 + g, 0, 0), u(-1, 0.3, 0);
  const double s = flight::growing_contact_time(r, u, 1.0, 0.0);
  const long double A = 1.09L, B = -(1 + (long double)g), C = 2 * (long double)g + (long double)g * g;
  const long double exact = C / (-B + std::sqrt(B * B - A * C));
  BOOST_TEST(s == double(exact), tt::tolerance(1e-9));
  // Overlapping by round-off and approaching: collides now; moving apart
  // faster than growth: never.
  BOOST_TEST(flight::growing_contact_time(V3(1 - 1e-15, 0, 0), V3(-1, 0, 0), 1.0, 0.01) == 0.0);
  BOOST_TEST(flight::growing_contact_time(V3(1 - 1e-15, 0, 0), V3(1, 0, 0), 1.0, 0.01) == flight::never);
}

BOOST_AUTO_TEST_SUITE_END()

// One collision of a large and a small sphere (masses d^3): momentum kept,
// tangential velocities kept, the normal relative velocity turned into
// 2 sigma_dot - u_n, the pair exactly in contact.
BOOST_AUTO_TEST_CASE(collision_rule_includes_growth) {
  Box<3> box;
  for (int k = 0; k < 3; ++k) box.hi[k] = 40, box.periodic[k] = true;
  const std::vector<Eigen::Vector3d> x{{20, 20, 20}, {21.5, 20.5, 20}};
  const std::vector<double> d{2.0, 1.0};
  LsSettings s;
  s.growth_rate = 0.3;
  s.collision_limit = 0.5;          // 0.5 per bead: one collision
  s.temperature_tolerance = 1e9;    // no rescaling of the velocities
  LsPacking<3> p(x, d, box, s, 42, 1.0);
  const Eigen::Vector3d v0 = p.velocity(0), v1 = p.velocity(1);
  const double m0 = 8, m1 = 1;
  BOOST_TEST(p.run() == LsStop::collision_limit);
  BOOST_TEST(p.counters().collisions == 1u);
  Eigen::Vector3d r = p.position(1) - p.position(0);
  r += box.minimum_image_shift(r);
  const double sigma = 0.5 * (p.diameter(0) + p.diameter(1));
  BOOST_TEST(r.norm() == sigma, tt::tolerance(1e-12));
  const Eigen::Vector3d n = r / r.norm();
  const double grow = s.growth_rate * 1.5;
  BOOST_TEST((p.velocity(1) - p.velocity(0)).dot(n) == 2 * grow - (v1 - v0).dot(n), tt::tolerance(1e-12));
  BOOST_TEST((m0 * p.velocity(0) + m1 * p.velocity(1) - m0 * v0 - m1 * v1).norm() < 1e-12);
  const auto tangential = [&](const Eigen::Vector3d& v) { return Eigen::Vector3d(v - v.dot(n) * n); };
  BOOST_TEST((tangential(p.velocity(0)) - tangential(v0)).norm() < 1e-12);
  BOOST_TEST((tangential(p.velocity(1)) - tangential(v1)).norm() < 1e-12);
}

// Grown slowly, the fluid on its way up is near equilibrium: the pressure of
// the collision virial meets Carnahan-Starling, Z = (1 + eta + eta^2 -
// eta^3) / (1 - eta)^3 (J. Chem. Phys. 51, 635 (1969)). Time-weighted over
// the windows between eta = 0.28 and 0.32 (about 20 collisions per sphere):
// measured +0.65 % (other seeds: -0.2 % at rate 0.01, +0.4 % at 0.002);
// 2 % allows the statistics and the lag of the structure behind the growth;
// a virial off by a factor (half the impulse, say) would miss by ~40 %.
BOOST_AUTO_TEST_CASE(pressure_follows_carnahan_starling) {
  auto start = ls_random_start<3>(draw_diameters({}, 1000, 5), 0.64, 6);
  LsSettings s;
  s.growth_rate = 0.01;
  s.target_fraction = 0.32;
  LsPacking<3> p(start.x, start.d, start.box, s, 7);
  BOOST_TEST(p.run() == LsStop::target_reached);
  BOOST_TEST(p.packing_fraction() == 0.32, tt::tolerance(1e-12));
  double z_dt = 0, eta_dt = 0, duration = 0, t_prev = 0;
  for (const LsWindow& w : p.windows()) {
    if (w.packing_fraction >= 0.28) {
      const double dt = w.time - t_prev;
      z_dt += w.reduced_pressure * dt, eta_dt += w.packing_fraction * dt, duration += dt;
    }
    t_prev = w.time;
  }
  BOOST_TEST_REQUIRE(duration > 0);
  const double z = z_dt / duration, eta = eta_dt / duration;
  const double z_cs = (1 + eta + eta * eta - eta * eta * eta) / std::pow(1 - eta, 3);
  BOOST_TEST_MESSAGE("eta " << eta << ": Z " << z << ", Carnahan-Starling " << z_cs);
  BOOST_TEST(z == z_cs, tt::tolerance(0.02));
}

// Stopping at a target fraction: exactly there, nothing overlapping, the
// uniform size distribution kept (every diameter its relative one times the
// same scale).
BOOST_AUTO_TEST_CASE(target_fraction_2d_uniform_sizes) {
  SizeDistribution dist;
  dist.kind = SizeDistribution::Kind::uniform;
  dist.ratio = 2.0;
  LsSettings s;
  s.growth_rate = 0.05;
  s.target_fraction = 0.75;
  const Packed p = pack<2>(400, dist, s, 0.75, 3);
  BOOST_TEST(p.stop == LsStop::target_reached);
  BOOST_TEST(p.phi == 0.75, tt::tolerance(1e-12));
  BOOST_TEST(p.min_gap > -1e-9);
  const double scale = p.d_final[0] / p.d_relative[0];
  double worst = 0, lo = 1e9, hi = 0;
  for (std::size_t i = 0; i < p.d_final.size(); ++i) {
    worst = std::max(worst, std::abs(p.d_final[i] / (scale * p.d_relative[i]) - 1));
    lo = std::min(lo, p.d_final[i]), hi = std::max(hi, p.d_final[i]);
  }
  BOOST_TEST(worst < 1e-12);
  BOOST_TEST(hi / lo > 1.9);  // 400 draws from [1, 2] reach near both ends
  BOOST_TEST(hi / lo <= 2.0 + 1e-12);
}

// Equal spheres grown at rate 0.01 (thermal speed 1, final diameter ~1) jam
// at random close packing. Literature: phi_MRJ ~ 0.64 (Torquato, Truskett &
// Debenedetti, Phys. Rev. Lett. 84, 2064 (2000)); LS compressions fast enough
// to avoid crystallisation jam at 0.64-0.645 (Donev, Torquato & Stillinger,
// J. Comput. Phys. 202, 737 (2005); Skoge et al., Phys. Rev. E 74, 041127
// (2006)). Measured here with N = 1000: 0.6454, 0.6426, 0.6437 for three
// seeds (this case: seed 1, 0.6454). Band 0.635-0.652: the literature range
// widened by the spread between seeds at this N (~0.002) and 0.005 for the
// drift of phi_J with the rate (0.635 at rate 0.03, 0.647 at 0.003).
BOOST_AUTO_TEST_CASE(spheres_jam_at_random_close_packing) {
  const Packed& p = spheres_slow();
  BOOST_TEST_MESSAGE("3D N = 1000, rate 0.01: phi_J " << p.phi << ", Z " << p.pressure);
  BOOST_TEST(p.stop == LsStop::jammed);
  BOOST_TEST(p.pressure > 1e6);
  BOOST_TEST(p.phi > 0.635);
  BOOST_TEST(p.phi < 0.652);
  BOOST_TEST(p.min_gap > -1e-9);  // no overlap beyond round-off
}

// LS's signature: a faster growth leaves the beads less time to rearrange
// and jams them looser. Rate 0.1 against 0.01, both N = 1000: measured
// 0.6215 against 0.6454 (three seeds at 0.1: 0.6215, 0.6216, 0.6225); the
// gap, 0.02, is ten times the spread between seeds.
BOOST_AUTO_TEST_CASE(faster_growth_jams_looser) {
  const Packed fast = pack<3>(1000, {}, jam(0.1), 0.64, 1);
  const Packed& slow = spheres_slow();
  BOOST_TEST_MESSAGE("3D N = 1000: phi_J " << fast.phi << " at rate 0.1, " << slow.phi << " at rate 0.01");
  BOOST_TEST(fast.stop == LsStop::jammed);
  BOOST_TEST(fast.min_gap > -1e-9);
  BOOST_TEST(slow.phi - fast.phi > 0.01);
}

// The 50:50 mixture of disks with diameter ratio 1.4, a standard glass
// former: amorphous jammed packings span 0.84 (fast protocols) to 0.853
// (Schreck, O'Hern & Silbert, Phys. Rev. E 84, 011305 (2011),
// arXiv:1007.2162; 0.842 for fast quenches, O'Hern et al., Phys. Rev. E 68,
// 011306 (2003)); GUIDE section 6 expects 0.82-0.84 for polydisperse disks.
// LS at rate 0.01 measured here: 0.8470, 0.8464 (two seeds, N = 1000),
// 0.8446 with N = 2000; 0.8407 at rate 0.03, 0.829 at 0.1. Band 0.835-0.855:
// the published range widened by the spread between seeds at N = 1000.
BOOST_AUTO_TEST_CASE(bidisperse_disks_jam_near_084) {
  SizeDistribution dist;
  dist.kind = SizeDistribution::Kind::bidisperse;
  dist.ratio = 1.4;
  dist.large_fraction = 0.5;
  const Packed p = pack<2>(1000, dist, jam(0.01), 0.84, 1);
  BOOST_TEST_MESSAGE("2D bidisperse 1:1.4 N = 1000, rate 0.01: phi_J " << p.phi << ", Z " << p.pressure);
  BOOST_TEST(p.stop == LsStop::jammed);
  BOOST_TEST(p.phi > 0.835);
  BOOST_TEST(p.phi < 0.855);
  BOOST_TEST(p.min_gap > -1e-9);
  // The size ratio kept, and half of the disks large.
  const auto [lo, hi] = std::minmax_element(p.d_final.begin(), p.d_final.end());
  BOOST_TEST(*hi / *lo == 1.4, tt::tolerance(1e-12));
  BOOST_TEST(std::count_if(p.d_final.begin(), p.d_final.end(), [&](double d) { return d > 1.2 * *lo; }) == 500);
}

BOOST_AUTO_TEST_CASE(bad_settings_are_refused) {
  auto start = ls_random_start<2>(draw_diameters({}, 50, 1), 0.5, 2);
  LsSettings s;
  s.growth_rate = 0;
  BOOST_CHECK_THROW(LsPacking<2>(start.x, start.d, start.box, s, 3), std::invalid_argument);
  s.growth_rate = 0.01;
  s.target_fraction = 1.2;
  BOOST_CHECK_THROW(LsPacking<2>(start.x, start.d, start.box, s, 3), std::invalid_argument);
  s.target_fraction = 0;
  start.box.periodic[1] = false;
  BOOST_CHECK_THROW(LsPacking<2>(start.x, start.d, start.box, s, 3), std::invalid_argument);
}
