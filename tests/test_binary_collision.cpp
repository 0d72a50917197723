// Closed forms of the linear spring-dashpot contact (paper, "The numerical
// method"): restitution exactly e and contact time exactly t_c for any pair of
// masses, measured on single collisions. 2D and 3D run the same bodies.
#define BOOST_TEST_MODULE binary_collision
#include <boost/test/unit_test.hpp>

#include "dims.hpp"
#include <cmath>

#include "scene/binary_collision.hpp"

using namespace granseg;

namespace {

template <class T>
SceneDescription collision_scene() {
  SceneDescription s;
  s.type = SceneType::binary_collision;
  s.dimension = T::value;
  s.contact.friction = 0.0;
  return s;
}

// Worst error over start phases: where in a step the contact begins matters.
double worst_restitution_error(SceneDescription s, int phases = 8) {
  double worst = 0;
  for (int k = 0; k < phases; ++k) {
    s.run.seed = 100 + k;
    const auto r = run_binary_collision(s);
    BOOST_REQUIRE(r.separated);
    worst = std::max(worst, std::abs(r.restitution - s.contact.restitution));
  }
  return worst;
}
}  // namespace

BOOST_AUTO_TEST_CASE_TEMPLATE(restitution_matches_input_for_every_e, T, Dims) {
  auto s = collision_scene<T>();
  for (double e : {0.1, 0.3, 0.5, 0.7, 0.87, 0.95, 1.0}) {
    s.contact.restitution = e;
    const double err = worst_restitution_error(s);
    BOOST_TEST_MESSAGE("D=" << T::value << " e=" << e << " worst |e_measured - e| = " << err);
    BOOST_TEST(err < 1e-3, "e=" << e << " error " << err);
  }
}

BOOST_AUTO_TEST_CASE_TEMPLATE(restitution_error_is_second_order, T, Dims) {
  // The entry/exit correction leaves Verlet's O(dt^2): doubling the steps per
  // contact divides the error by about 4.
  auto s = collision_scene<T>();
  s.contact.restitution = 0.3;
  const double e50 = worst_restitution_error(s);
  s.integration.steps_per_collision = 100;
  const double e100 = worst_restitution_error(s);
  BOOST_TEST_MESSAGE("e=0.3 worst error: 50 steps " << e50 << ", 100 steps " << e100);
  BOOST_TEST(e100 < e50 / 3.0);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(contact_lasts_collision_time, T, Dims) {
  auto s = collision_scene<T>();
  for (double e : {0.1, 0.5, 0.87, 1.0}) {
    s.contact.restitution = e;
    for (int k = 0; k < 4; ++k) {
      s.run.seed = k;
      const auto r = run_binary_collision(s);
      // Crossings of overlap = 0 are interpolated linearly between steps.
      BOOST_TEST(std::abs(r.contact_time / s.contact.collision_time - 1.0) < 5e-3,
                 "e=" << e << " t_contact/t_c=" << r.contact_time / s.contact.collision_time);
    }
  }
}

BOOST_AUTO_TEST_CASE_TEMPLATE(unequal_masses_up_to_1e4, T, Dims) {
  auto s = collision_scene<T>();
  for (double ratio : {1.0, 10.0, 100.0, 1e4}) {
    s.collision.density_ratio = ratio;
    const double err = worst_restitution_error(s, 4);
    BOOST_TEST(err < 1e-3, "mass ratio " << ratio << " error " << err);
    s.run.seed = 7;
    const auto r = run_binary_collision(s);
    BOOST_TEST(std::abs(r.contact_time / s.contact.collision_time - 1.0) < 5e-3);
    BOOST_TEST(r.momentum_change < 1e-12, "momentum change " << r.momentum_change);
  }
  s.collision.density_ratio = 1.0;
  s.collision.diameter_ratio = 8.0;  // a tracer-sized partner
  BOOST_TEST(worst_restitution_error(s, 4) < 1e-3);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(bead_on_wall_bead, T, Dims) {
  auto s = collision_scene<T>();
  s.collision.second_is_wall = true;
  for (double e : {0.1, 0.87, 1.0}) {
    s.contact.restitution = e;
    BOOST_TEST(worst_restitution_error(s, 4) < 1e-3, "e=" << e);
    const auto r = run_binary_collision(s);
    BOOST_TEST(std::abs(r.contact_time / s.contact.collision_time - 1.0) < 5e-3);
  }
}

BOOST_AUTO_TEST_CASE_TEMPLATE(elastic_frictionless_conserves_energy, T, Dims) {
  auto s = collision_scene<T>();
  s.contact.restitution = 1.0;
  for (int steps : {25, 50, 100}) {
    s.integration.steps_per_collision = steps;
    const auto r = run_binary_collision(s);
    const double rel = std::abs(r.kinetic_energy_out / r.kinetic_energy_in - 1.0);
    BOOST_TEST_MESSAGE("steps/contact " << steps << " energy error " << rel);
    // Velocity Verlet: second order in dt/t_c.
    BOOST_TEST(rel < 1.0 / (steps * steps), "steps " << steps << " energy error " << rel);
  }
}

BOOST_AUTO_TEST_CASE_TEMPLATE(oblique_sliding_matches_walton, T, Dims) {
  // An impact that slides throughout: the tangential impulse is mu times the
  // normal one, so beta = -1 + mu (1+e)(1+1/q) |g_n|/|g_t| (Walton 1993),
  // q = I/(m r^2). The dashpot's small attractive phase at the end makes the
  // friction impulse slightly exceed mu times the net normal impulse.
  auto s = collision_scene<T>();
  s.contact.friction = 0.1;
  s.collision.impact_angle_deg = 60.0;
  const double q = T::value == 3 ? 0.4 : 0.5;
  const double e = s.contact.restitution;
  const double theta = s.collision.impact_angle_deg * M_PI / 180.0;
  // Two equal free beads: the contact point's tangential velocity changes by
  // the impulse over the pair's reduced mass, with the same factor (1 + 1/q).
  const double expected = -1.0 + s.contact.friction * (1 + e) * (1 + 1 / q) / std::tan(theta);
  const auto r = run_binary_collision(s);
  BOOST_TEST_MESSAGE("D=" << T::value << " beta=" << r.tangential_restitution << " Walton " << expected);
  BOOST_TEST(std::abs(r.tangential_restitution - expected) < 0.02);
  BOOST_TEST(std::abs(r.restitution - e) < 1e-3);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(oblique_sticking_reverses_tangential_velocity, T, Dims) {
  // Sticking throughout (large mu, small angle), e = 1 and k_s/k_n = 2/7
  // (spheres) or 1/3 (disks): the tangential spring has the normal period, so
  // the contact point's tangential velocity is reversed: beta = +1. The beads
  // roll a little on each other during the contact, which turns the normal by
  // O(overlap/r); a slow impact (overlap/r ~ 1e-4) keeps that below 5e-4.
  auto s = collision_scene<T>();
  s.collision.speed = 0.05;
  s.contact.restitution = 1.0;
  s.contact.friction = 10.0;
  s.collision.impact_angle_deg = 10.0;
  for (bool wall : {false, true}) {
    s.collision.second_is_wall = wall;
    const auto r = run_binary_collision(s);
    BOOST_TEST_MESSAGE("D=" << T::value << " wall=" << wall << " beta=" << r.tangential_restitution);
    BOOST_TEST(std::abs(r.tangential_restitution - 1.0) < 1e-3);
  }
  // Frictionless: the tangential contact velocity is untouched, beta = -1
  // (up to the same turning of the normal).
  s.contact.friction = 0.0;
  BOOST_TEST(std::abs(run_binary_collision(s).tangential_restitution + 1.0) < 1e-3);
}
