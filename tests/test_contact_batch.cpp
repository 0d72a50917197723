// The batched contact law (contact/contact_batch.hpp) lane by lane against
// the closed forms of the model: the normal spring-dashpot, a sticking and a
// sliding tangential spring, the turn of a stored displacement into the
// tangent plane, the torque, and the energy terms. Five lanes, so that a
// vectorised loop also runs its remainder. And the four-pair distance test
// (select_contacts) against the one-pair loop it stands in for.
#define BOOST_TEST_MODULE contact_batch
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "contact/contact_batch.hpp"

using namespace granseg;

namespace {

using Batch3 = ContactBatch<3, true>;
using V3 = std::array<double, 3>;

constexpr double kn = 2.0e5, cn = 3.0, mu = 0.5, ratio = 2.0 / 7.0, dt = 2e-6;

double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 lane3(const double (&a)[3][Batch3::capacity], int k) { return {a[0][k], a[1][k], a[2][k]}; }

// Lane k: unit normal n, overlap delta, the given velocities and history,
// constant stiffness kn (inverse-mass sum 1, so c = cn).
void set_lane(Batch3& b, int k, const V3& n, double delta, const V3& vrel, const V3& vh, const V3& wsum,
              const V3& zeta, double overlap0, double fn0) {
  const double r = 0.003 - delta;  // radii sum 0.003
  for (int c = 0; c < 3; ++c) {
    b.n[c][k] = n[c] * r;  // the separation goes in
    b.vrel[c][k] = vrel[c];
    b.vh[c][k] = vh[c];
    b.wsum[c][k] = wsum[c];
    b.zeta[c][k] = zeta[c];
  }
  b.r2[k] = r * r;
  b.rsum[k] = 0.003;
  b.inv_mass_sum[k] = 1.0;
  b.overlap0[k] = overlap0;
  b.fn0[k] = fn0;
}

ContactConstants constants() { return {ConstantStiffness{kn, cn}.linear(), ratio, mu, dt}; }

}  // namespace

BOOST_AUTO_TEST_CASE(sticking_sliding_turning_and_new_contacts) {
  Batch3 b;
  const V3 ez{0, 0, 1}, zero{0, 0, 0};
  const double delta = 1e-5;
  // 0: sticking (small displacement and slip); 1: sliding (slip too large);
  // 2: a new contact (no history, overlap0 <= 0); 3: a stored displacement
  // with a component along the normal and no slip; 4: approaching, spinning.
  set_lane(b, 0, ez, delta, {0, 0, -0.01}, {1e-3, 0, 0}, zero, {1e-7, 0, 0}, 0.9e-5, 1.8);
  set_lane(b, 1, ez, delta, {0, 0, 0.02}, {50.0, 0, 0}, zero, {0, 2e-6, 0}, 0.9e-5, 1.8);
  set_lane(b, 2, ez, delta, {0, 0, -0.3}, {1e-3, 0, 0}, zero, zero, -1e-7, 0.0);
  const double tilt = 1e-3;  // the normal turned by 1e-3 rad since zeta was stored
  set_lane(b, 3, {std::sin(tilt), 0, std::cos(tilt)}, delta, zero, zero, zero, {1e-7, 0, 0}, 0.9e-5, 1.8);
  set_lane(b, 4, ez, delta, {0, 0, -0.1}, zero, {0, 0.002, 0}, zero, 0.9e-5, 1.8);
  b.count = 5;
  evaluate_contacts(b, constants());

  const double ks = ratio * kn;
  for (int k = 0; k < 5; ++k) {
    const V3 n = lane3(b.n, k);
    BOOST_TEST(dot(n, n) == 1.0, boost::test_tools::tolerance(1e-14));
    BOOST_TEST(b.delta[k] == delta, boost::test_tools::tolerance(1e-9));
    BOOST_TEST(b.k[k] == kn);
    BOOST_TEST(b.c[k] == cn);
    // F_n = k delta - c v_n
    const double vn = b.vn[k];
    BOOST_TEST(b.fn[k] == kn * b.delta[k] - cn * vn, boost::test_tools::tolerance(1e-14));
    // total force = F_n n + F_t, and the torque factor is -n x F_t
    const V3 f = lane3(b.force, k), tq = lane3(b.torque, k);
    const V3 ft{f[0] - b.fn[k] * n[0], f[1] - b.fn[k] * n[1], f[2] - b.fn[k] * n[2]};
    const V3 nxft{n[1] * ft[2] - n[2] * ft[1], n[2] * ft[0] - n[0] * ft[2], n[0] * ft[1] - n[1] * ft[0]};
    for (int c = 0; c < 3; ++c) BOOST_TEST(tq[c] == -nxft[c], boost::test_tools::tolerance(1e-9));
    // the tangential force stays within the Coulomb cap
    BOOST_TEST(std::sqrt(dot(ft, ft)) <= mu * std::abs(b.fn[k]) * (1 + 1e-12));
  }

  // 0: sticking: zeta += vt dt, F_t = -k_s zeta, nothing dissipated by the cap.
  const V3 z0 = lane3(b.zeta, 0);
  BOOST_TEST(z0[0] == 1e-7 + 1e-3 * dt, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(b.force[0][0] == -ks * z0[0], boost::test_tools::tolerance(1e-12));
  BOOST_TEST(b.sliding[0] == 0.0);
  // and the dashpot term of a contact that goes on: the trapezoid of the
  // dashpot force over the overlap change
  const double fd0 = b.fn[0] - kn * delta;
  BOOST_TEST(b.damping[0] == 0.5 * (1.8 - kn * 0.9e-5 + fd0) * (delta - 0.9e-5), boost::test_tools::tolerance(1e-12));

  // 1: sliding: |F_t| = mu F_n, along -trial, zeta = -F_t / k_s, and the cap
  // takes 0.5 k_s (zeta_old + zeta).(trial - zeta) > 0.
  const V3 trial{50.0 * dt, 2e-6, 0.0};
  const V3 ft1{b.force[0][1], b.force[1][1], 0.0};
  const double cap = mu * b.fn[1];
  BOOST_TEST(std::sqrt(dot(ft1, ft1)) == cap, boost::test_tools::tolerance(1e-12));
  for (int c = 0; c < 2; ++c) {
    BOOST_TEST(ft1[c] == -cap * trial[c] / std::sqrt(dot(trial, trial)), boost::test_tools::tolerance(1e-12));
    BOOST_TEST(b.zeta[c][1] == -ft1[c] / ks, boost::test_tools::tolerance(1e-12));
  }
  const V3 z1 = lane3(b.zeta, 1), zold1{0, 2e-6, 0};
  const V3 sum{zold1[0] + z1[0], zold1[1] + z1[1], 0}, diff{trial[0] - z1[0], trial[1] - z1[1], 0};
  BOOST_TEST(b.sliding[1] > 0.0);
  BOOST_TEST(b.sliding[1] == 0.5 * ks * dot(sum, diff), boost::test_tools::tolerance(1e-9));

  // 2: a new contact: the dashpot term is its force times the overlap.
  BOOST_TEST(b.damping[2] == (b.fn[2] - kn * delta) * delta, boost::test_tools::tolerance(1e-12));

  // 3: the stored displacement is turned into the tangent plane, its length kept.
  const V3 z3 = lane3(b.zeta, 3), n3 = lane3(b.n, 3);
  BOOST_TEST(std::abs(dot(z3, n3)) < 1e-12 * std::sqrt(dot(z3, z3)));
  BOOST_TEST(std::sqrt(dot(z3, z3)) == 1e-7, boost::test_tools::tolerance(1e-12));

  // 4: spin alone makes slip: vt = -(w x n), with w = (0, 0.002, 0), n = z.
  BOOST_TEST(b.vt[0][4] == -0.002, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(b.zeta[0][4] == -0.002 * dt, boost::test_tools::tolerance(1e-12));
}

BOOST_AUTO_TEST_CASE(collision_time_model_scales_with_the_effective_mass) {
  ContactBatch<2, false> b;
  const double m_eff = 0.25;
  for (int k = 0; k < 3; ++k) {
    b.n[0][k] = 0.0, b.n[1][k] = 0.002;  // r = 0.002, normal +y
    b.r2[k] = 0.002 * 0.002;
    b.rsum[k] = 0.0021;
    b.inv_mass_sum[k] = 1.0 / m_eff;
    b.vrel[0][k] = 0.0, b.vrel[1][k] = -0.1 * k;
    b.overlap0[k] = 1e-5, b.fn0[k] = 0.0;
  }
  b.count = 3;
  const auto model = ConstantCollisionTime::from(0.9, 1e-4);
  evaluate_contacts(b, {model.linear(), 1.0 / 3.0, 0.0, dt});
  for (int k = 0; k < 3; ++k) {
    BOOST_TEST(b.k[k] == model.k_per_mass * m_eff, boost::test_tools::tolerance(1e-14));
    BOOST_TEST(b.c[k] == model.c_per_mass * m_eff, boost::test_tools::tolerance(1e-14));
    BOOST_TEST(b.force[0][k] == 0.0);
    BOOST_TEST(b.force[1][k] == b.k[k] * 1e-4 + b.c[k] * 0.1 * k, boost::test_tools::tolerance(1e-12));
    BOOST_TEST(b.sliding[k] == 0.0);
  }
}

namespace {

// Random beads, pairs and last-step overlaps for the distance test: the
// beads are crowded, so that many pairs touch and many do not; 30 % of
// the pairs touched at the last step (overlap > 0), the others have a zero
// or negative overlap; the pairs use every image code. 60 % of the 3D
// pairs and 77 % of the 2D ones are selected.
template <int D>
struct PairScene {
  static constexpr int images = D == 2 ? 9 : 27;
  std::vector<double> x, radius, shift, state;  // state: 5 doubles a pair, the overlap first
  std::vector<std::uint32_t> pairs;
  std::size_t count() const { return pairs.size() / 3; }
  explicit PairScene(std::uint32_t beads, std::size_t npairs) {
    std::mt19937_64 rng(12345 + D);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (std::uint32_t b = 0; b < beads; ++b) {
      for (int c = 0; c < D; ++c) x.push_back(0.004 * u(rng));
      radius.push_back(0.001 + 0.0005 * u(rng));
    }
    for (int g = 0; g < images; ++g)
      for (int c = 0; c < D; ++c) shift.push_back(g == images / 2 ? 0.0 : 1e-4 * (u(rng) - 0.5));
    for (std::size_t m = 0; m < npairs; ++m) {
      const auto i = std::uint32_t(u(rng) * (beads - 1));
      const auto j = i + 1 + std::uint32_t(u(rng) * (beads - 1 - i));
      pairs.insert(pairs.end(), {i, std::min(j, beads - 1), std::uint32_t(u(rng) * images) % images});
      const double ov = u(rng) < 0.3 ? 1e-6 : (u(rng) < 0.5 ? -1e-6 : 0.0);
      state.insert(state.end(), {ov, 0.0, 0.0, 0.0, 0.0});
    }
  }
  PairGeometry<D> geometry(std::uint32_t own_end) const {
    return {pairs.data(), x.data(), radius.data(), shift.data(), state.data(), 5, own_end};
  }
};

// The one-pair loop of the force loop (DemSystem::block_forces), as the
// reference: pairs [q, to) into the batch from `count`, up to its capacity.
template <int D>
std::size_t select_one_by_one(ContactBatch<D, true>& b, std::uint32_t* bm, const PairGeometry<D>& g,
                              std::size_t& q, std::size_t to, std::size_t count) {
  for (; q < to && count < b.capacity; ++q) {
    const std::uint32_t i = g.pairs[3 * q], j = g.pairs[3 * q + 1], image = g.pairs[3 * q + 2];
    if (j >= g.own_end) continue;
    double dx[D];
    for (int c = 0; c < D; ++c) dx[c] = g.x[D * i + c] - (g.x[D * j + c] + g.shift[D * image + c]);
    double r2 = dx[0] * dx[0] + dx[1] * dx[1];
    if constexpr (D == 3) r2 += dx[2] * dx[2];
    const double rsum = g.radius[i] + g.radius[j];
    bm[count] = std::uint32_t(q);
    for (int c = 0; c < D; ++c) b.n[c][count] = dx[c];
    b.r2[count] = r2, b.rsum[count] = rsum;
    count += (r2 < rsum * rsum) | (g.overlap[q * g.state_stride] > 0.0);
  }
  return count;
}

// Batch after batch over every pair, both ways, the same to the bit.
template <int D>
void check_select_contacts(std::uint32_t own_end) {
  const PairScene<D> scene(60, 1001);  // not a multiple of four: the one-pair loop ends every batch
  const auto g = scene.geometry(own_end);
  ContactBatch<D, true> fast, slow;
  std::uint32_t bm_fast[ContactBatch<D, true>::capacity], bm_slow[ContactBatch<D, true>::capacity];
  std::size_t q_fast = 0, q_slow = 0, selected = 0, taken_four_at_a_time = 0;
  while (q_slow < scene.count()) {
    const std::size_t start = q_fast;
    std::size_t n_fast = select_contacts(fast, bm_fast, g, q_fast, scene.count(), 0);
    taken_four_at_a_time += q_fast - start;
    n_fast = select_one_by_one(fast, bm_fast, g, q_fast, scene.count(), n_fast);
    const std::size_t n_slow = select_one_by_one(slow, bm_slow, g, q_slow, scene.count(), 0);
    BOOST_TEST_REQUIRE(n_fast == n_slow);
    BOOST_TEST_REQUIRE(q_fast == q_slow);
    for (std::size_t k = 0; k < n_slow; ++k) {
      BOOST_TEST(bm_fast[k] == bm_slow[k]);
      for (int c = 0; c < D; ++c) BOOST_TEST(fast.n[c][k] == slow.n[c][k]);
      BOOST_TEST(fast.r2[k] == slow.r2[k]);
      BOOST_TEST(fast.rsum[k] == slow.rsum[k]);
    }
    selected += n_slow;
  }
  BOOST_TEST_MESSAGE(D << "D, own_end " << own_end << ": " << selected << " of " << scene.count() << " pairs selected");
  BOOST_TEST(selected > scene.count() / 8);  // the scene has contacts, and leaves pairs out
  BOOST_TEST(selected < scene.count());
  if (taken_four_at_a_time == 0)
    BOOST_TEST_MESSAGE("no AVX2 on this processor: select_contacts takes no pairs, the one-pair loop all");
  else
    BOOST_TEST(taken_four_at_a_time > scene.count() / 2);
}

}  // namespace

BOOST_AUTO_TEST_CASE(four_pair_distance_test_packs_the_batch_as_the_one_pair_loop) {
  check_select_contacts<3>(std::uint32_t(-1));
  check_select_contacts<2>(std::uint32_t(-1));
  // pairs whose j another thread owns are left out
  check_select_contacts<3>(40);
  check_select_contacts<2>(40);
}
