// The rotating tumbler: exact solid-body rotation of the wall, the R_ti
// extraction, the velocity map, and a small drum in the rolling regime with a
// closed energy balance (W_gravity + W_walls = dKE + dU + dissipated).
// Thomas & D'Ortona, PRE 97, 022903 (2018), doi:10.1103/PhysRevE.97.022903.
#define BOOST_TEST_MODULE tumbler
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <map>
#include <numbers>

#include "dims.hpp"
#include "small_drum.hpp"
#include "dem/dem_system.hpp"
#include "io/input_error.hpp"
#include "io/scene_file.hpp"
#include "observables/tumbler_analysis.hpp"
#include "scene/tumbler.hpp"
#include "scene/planned_size.hpp"

using namespace granseg;

BOOST_AUTO_TEST_CASE_TEMPLATE(wall_follows_exact_rotation_for_ten_turns, T, Dims) {
  constexpr int D = T::value;
  constexpr int vz = Dim<D>::vertical;
  using Sys = DemSystem<D, ConstantCollisionTime, true, RotatingWalls<D>>;
  using Vec = typename Sys::Vec;
  Sys sys;
  sys.normal = ConstantCollisionTime::from(0.87, 1e-4);
  sys.friction = 0.7;
  sys.dt = 1e-4;
  sys.set_skin(1e-4);
  sys.sort_every_builds = 1;  // reorder at every list build: references must follow the beads
  const double d = 1e-3, Rw = 0.01;
  if constexpr (D == 3) {
    sys.box.hi[1] = 4 * d;
    sys.box.periodic[1] = true;
  }
  sys.walls.centre[0] = 0.003;
  sys.walls.centre[vz] = -0.002;
  const int around = 60;
  std::map<std::int64_t, Vec> start;
  std::int64_t id = 1;
  for (int k = 0; k < (D == 3 ? 4 : 1); ++k)
    for (int m = 0; m < around; ++m) {
      Vec x = sys.walls.centre;
      x[0] += Rw * std::cos(2 * std::numbers::pi * m / around);
      x[vz] += Rw * std::sin(2 * std::numbers::pi * m / around);
      if constexpr (D == 3) x[1] = (k + 0.5) * d;
      start[id] = x;
      sys.p.add(x, 0.5 * d, 1e-6, BeadType::wall, id++);
    }
  // One flowing bead at rest on the axis, clear of the wall.
  sys.p.add(sys.walls.centre + Vec::Constant(1e-9), 0.5 * d, 1e-6, BeadType::flowing, id++);
  sys.walls.omega = 2 * std::numbers::pi * 10 / (20000 * sys.dt);  // 10 turns in 20,000 steps
  sys.reset();
  for (int n = 0; n < 20000; ++n) sys.step();
  BOOST_TEST(sys.reorders > 10u);
  const double th = sys.walls.omega * 20000 * sys.dt, c = std::cos(th), s = std::sin(th);
  double worst = 0, worst_v = 0;
  for (std::size_t i = 0; i < sys.p.size(); ++i) {
    if (!sys.p.is_wall(i)) continue;
    const Vec r0 = start.at(sys.p.id[i]) - sys.walls.centre;
    Vec expect = start.at(sys.p.id[i]);
    expect[0] = sys.walls.centre[0] + c * r0[0] - s * r0[vz];
    expect[vz] = sys.walls.centre[vz] + s * r0[0] + c * r0[vz];
    worst = std::max(worst, (sys.p.x[i] - expect).norm());
    Vec v = Vec::Zero();
    v[0] = -sys.walls.omega * (expect[vz] - sys.walls.centre[vz]);
    v[vz] = sys.walls.omega * (expect[0] - sys.walls.centre[0]);
    worst_v = std::max(worst_v, (sys.p.v[i] - v).norm() / v.norm());
  }
  BOOST_TEST_MESSAGE("D=" << D << " largest deviation from the closed form after 10 turns: " << worst << " m");
  BOOST_TEST(worst < 1e-15);  // round-off of c + R(theta) x_ref on 1e-2 m: no drift
  BOOST_TEST(worst_v < 1e-12);
}

BOOST_AUTO_TEST_CASE(flowing_layer_crossings_of_a_synthetic_trajectory) {
  // A surface at 20 degrees through z = 1 mm above the axis, a layer 6 mm
  // thick. The tracer runs down-slope 2 mm below the surface, then 8 mm
  // below it (beneath the layer), then back up-slope 2 mm below: only the
  // first is a crossing of the flowing layer, at t = 0.01 s, 2 mm deep.
  const double angle = 20, a = 0.001, thickness = 0.006, omega = 1.0;
  const double c = std::cos(angle * std::numbers::pi / 180), sn = std::sin(angle * std::numbers::pi / 180);
  std::vector<double> t, x, z;
  const auto at = [&](double s, double depth, double along) {  // along the surface from the normal line
    const double normal = a * c - depth;
    t.push_back(s), x.push_back(-normal * sn + along * c), z.push_back(normal * c + along * sn);
  };
  for (int k = 0; k <= 20; ++k) at(0.001 * k, 0.002, 0.01 - 0.001 * k);           // down-slope, in the layer
  for (int k = 0; k <= 20; ++k) at(0.1 + 0.001 * k, 0.008, 0.01 - 0.001 * k);     // down-slope, below it
  for (int k = 0; k <= 20; ++k) at(0.2 + 0.001 * k, 0.002, -0.01 + 0.001 * k);    // up-slope, in the layer
  const auto cs = flowing_layer_crossings(t, x, z, a, angle, thickness, omega);
  BOOST_TEST_REQUIRE(cs.size() == 1u);
  BOOST_TEST(cs[0].t == 0.01, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(cs[0].depth == 0.002, boost::test_tools::tolerance(1e-9));
  // The opposite rotation: the mirrored trajectory (x, and the surface's slope) gives the same crossing.
  std::vector<double> xm(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) xm[k] = -x[k];
  const auto mirrored = flowing_layer_crossings(t, xm, z, a, -angle, thickness, -omega);
  BOOST_TEST_REQUIRE(mirrored.size() == 1u);
  BOOST_TEST(mirrored[0].depth == 0.002, boost::test_tools::tolerance(1e-9));
}

BOOST_AUTO_TEST_CASE(passages_of_a_synthetic_trajectory) {
  // Solid-body rotation at 15 rpm at radius r_k during turn k (the tracer
  // changes radius while on top, as it would in the flowing layer): crossings
  // of x = 0 below the axis, moving towards +x, are at t = k T with R = r_k.
  const double omega = 2 * std::numbers::pi * 15 / 60, T = 4.0;
  const std::vector<double> r = {0.020, 0.015, 0.012, 0.0121, 0.0119, 0.0120, 0.0120};
  std::vector<double> t, x, z;
  for (double s = 0; s < T * (r.size() - 0.5); s += 0.013) {
    const std::size_t k = std::size_t(std::floor(s / T + 0.5));  // radius changes at the top (s = (k + 1/2) T)
    const double th = omega * s - std::numbers::pi / 2;
    t.push_back(s), x.push_back(r[k] * std::cos(th)), z.push_back(r[k] * std::sin(th));
  }
  const auto ps = static_zone_passages(t, x, z, omega);
  BOOST_TEST_REQUIRE(ps.size() == r.size() - 1);  // t = 0 starts on the plane: not a crossing
  for (std::size_t i = 0; i < ps.size(); ++i) {
    BOOST_TEST(std::abs(ps[i].t - T * double(i + 1)) < 1e-3);
    BOOST_TEST(std::abs(ps[i].radius - r[i + 1]) < 1e-5);  // linear interpolation of a circle: O(h^2)
  }
  // The opposite rotation finds the crossings of the mirrored trajectory.
  std::vector<double> xm(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) xm[k] = -x[k];
  BOOST_TEST(static_zone_passages(t, xm, z, -omega).size() == ps.size());
  BOOST_TEST(static_zone_passages(t, xm, z, omega).size() == 0u);
  // Convergence: the transient (0.015) is cut, the mean is the plateau.
  std::vector<double> radii;
  for (const auto& p : ps) radii.push_back(p.radius);
  const RadialPosition rp = radial_position(radii);
  BOOST_TEST(rp.transient >= 1u);
  BOOST_TEST(rp.converged);
  BOOST_TEST(std::abs(rp.mean - 0.0120) < 1e-4);
  BOOST_TEST(rp.stddev < 2e-4);
}

BOOST_AUTO_TEST_CASE(velocity_map_of_a_solid_body_rotation) {
  const double omega = 1.5, R = 0.02;
  VelocityMap map(R, 20);
  for (int s = 0; s < 3; ++s) {
    for (int iz = 0; iz < 20; ++iz)  // a 4 x 4 sub-grid in each bin, symmetric about its centre
      for (int ix = 0; ix < 20; ++ix)
        for (int b = 0; b < 4; ++b)
          for (int a = 0; a < 4; ++a) {
            const double x = map.centre(ix) + (a - 1.5) * map.cell() / 4, z = map.centre(iz) + (b - 1.5) * map.cell() / 4;
            if (std::hypot(x, z) < R) map.add(x, z, -omega * z, omega * x, 1e-8);
          }
    map.end_sample();
  }
  // Bin means of a linear field are the field at the mean position of the
  // points in the bin (here the bin centre); interpolation between bin
  // centres is then exact.
  int checked = 0;
  for (int iz = 0; iz < 20; ++iz)
    for (int ix = 0; ix < 20; ++ix) {
      const double xc = map.centre(ix), zc = map.centre(iz);
      if (std::hypot(xc, zc) > 0.8 * R) continue;
      double vx, vz;
      BOOST_TEST_REQUIRE(map.velocity(ix, iz, vx, vz));
      BOOST_TEST(std::abs(std::hypot(vx, vz) - omega * std::hypot(xc, zc)) < 1e-12);
      ++checked;
    }
  BOOST_TEST(checked > 100);
  double vx, vz;
  BOOST_TEST_REQUIRE(map.velocity_at(0.003, -0.005, vx, vz));
  BOOST_TEST(std::abs(vx - omega * 0.005) < 1e-12);
  BOOST_TEST(std::abs(vz - omega * 0.003) < 1e-12);
  // Streamlines are circles.
  const std::vector<std::array<double, 2>> starts = {{0.0, -0.01}};
  const auto lines = streamlines(map, starts, 0.1);
  BOOST_TEST_REQUIRE(lines[0].size() > 50u);
  double dev = 0;
  for (const auto& q : lines[0]) dev = std::max(dev, std::abs(std::hypot(q[0], q[1]) - 0.01));
  BOOST_TEST(dev < 0.05 * map.cell());
  BOOST_TEST(std::hypot(lines[0].back()[0], lines[0].back()[1] + 0.01) < map.cell());  // closed
}


BOOST_AUTO_TEST_CASE(small_drum_rolls_with_a_flat_surface_and_a_closed_energy_balance) {
  const SceneDescription s = small_drum();
  const RunOutput out = run_tumbler(s, {});
  const auto& js = out.summary;
  BOOST_TEST_MESSAGE(js.dump());
  BOOST_TEST(bool(js["preparation"]["settled"]));
  // Rolling regime: a continuous flowing layer under a flat surface.
  const double angle = js["surface_angle_deg"];
  BOOST_TEST(angle > 15.0);
  BOOST_TEST(angle < 45.0);
  BOOST_TEST(std::abs(double(js["surface_curvature_R"])) < 0.5);
  BOOST_TEST(double(js["surface_rms_deviation_over_R"]) < 0.05);
  const double h = js["flowing_layer_thickness"];
  BOOST_TEST(h > 2 * s.beads.diameter);
  BOOST_TEST(h < 0.5 * s.tumbler.inner_diameter);
  // Half-filled: the surface passes near the axis.
  BOOST_TEST(std::abs(double(js["surface_height_at_axis"])) < 0.15 * s.tumbler.inner_diameter);
  // The walls drive the flow: their work is an input, and the balance closes.
  const auto& e = js["energy"];
  BOOST_TEST(double(e["work_walls"]) > 0.0);
  BOOST_TEST(std::abs(double(e["relative_residual"])) < 1e-3);
  BOOST_TEST(int(js["passages"]) >= 1);
  // Where the tracer flows in the layer: none before it has converged; then
  // its gaps above and below and its diameter add up to the layer.
  const auto& tracer = js["tracers"][0];
  BOOST_TEST_REQUIRE(tracer.contains("layer_crossings"));
  if (bool(tracer["converged"]) && int(tracer["layer_crossings"]) > 0)
    BOOST_TEST(double(tracer["layer_top_gap_d"]) + double(tracer["layer_bottom_gap_d"]) +
                   double(tracer["size_ratio"]) == double(js["flowing_layer_thickness_d"]),
               boost::test_tools::tolerance(1e-9));
  else
    BOOST_TEST(tracer["layer_bottom_gap_d"].is_null());
  // The planned size (the validation report's cost projections) is what was
  // built, but for the small beads the tracer displaced.
  const PlannedSize plan = planned_size(s);
  BOOST_TEST(plan.wall_beads == std::size_t(js["wall_beads"]));
  BOOST_TEST(plan.particles() >= std::size_t(js["particles"]));
  BOOST_TEST(plan.particles() <= std::size_t(js["particles"]) + std::size_t(std::pow(s.tracers.size_ratio + 1, 2)) + 1);  // within r_t + r
}

BOOST_AUTO_TEST_CASE(resumed_tumbler_run_matches_the_uninterrupted_one) {
  SceneDescription s = small_drum();
  s.run.duration = 0.2;
  s.run.checkpoint_interval = 0.1;
  std::vector<std::byte> mid;
  RunHooks hooks;
  hooks.checkpoint = [&](const Checkpoint& c) {
    if (c.step > 0 && mid.empty()) mid = c.state;
  };
  const RunOutput whole = run_tumbler(s, hooks);
  BOOST_TEST_REQUIRE(!mid.empty());
  const RunOutput resumed = run_tumbler(s, {}, mid);
  const auto& a = whole.tables[0].table.rows;  // tracers
  const auto& b = resumed.tables[0].table.rows;
  BOOST_TEST_REQUIRE(a.size() == b.size());
  BOOST_TEST(a.back() == b.back(), boost::test_tools::per_element());
  BOOST_TEST(double(whole.summary["energy"]["residual"]) == double(resumed.summary["energy"]["residual"]));
}

// Stopped in its settling, the drum resumes from the settling checkpoint to
// the uninterrupted run: the same release of the tracer, the same flow; the
// settling's energy balance closes (the wall is at rest).
BOOST_AUTO_TEST_CASE(tumbler_resumed_in_its_settling_matches_the_uninterrupted_one) {
  SceneDescription s = small_drum();
  s.run.duration = 0.1;
  s.run.checkpoint_interval = 0.05;
  std::vector<std::byte> settling;
  RunHooks hooks;
  hooks.checkpoint = [&](const Checkpoint& c) {
    if (c.stage == CheckpointStage::settling) settling = c.state;  // the last one
  };
  const RunOutput whole = run_tumbler(s, hooks);
  BOOST_TEST_REQUIRE(!settling.empty());
  const RunOutput resumed = run_tumbler(s, {}, settling);
  const auto& a = whole.tables[0].table.rows;  // tracers
  const auto& b = resumed.tables[0].table.rows;
  BOOST_TEST_REQUIRE(a.size() == b.size());
  BOOST_TEST(a.front() == b.front(), boost::test_tools::per_element());
  BOOST_TEST(a.back() == b.back(), boost::test_tools::per_element());
  BOOST_TEST(double(whole.summary["energy"]["residual"]) == double(resumed.summary["energy"]["residual"]));
  const auto& pa = whole.summary["preparation"];
  const auto& pb = resumed.summary["preparation"];
  BOOST_TEST(pa["tracer_start_xz"] == pb["tracer_start_xz"]);
  BOOST_TEST(pa["settle_time"] == pb["settle_time"]);
  BOOST_TEST(pb["settle_resumed_at_times"].size() == 1u);
  BOOST_TEST(std::abs(double(pa["settle_energy"]["relative_residual"])) < 1e-3);
}

BOOST_AUTO_TEST_CASE(bad_tumbler_input_names_the_key_and_range) {
  const std::string base = "[scene]\ntype = \"tumbler\"\ndimension = 2\nsize_ratio = 16\n[beads]\ndiameter = 0.002\n";
  try {
    parse_scene(base, "drum.toml", {});
    BOOST_FAIL("a 32 mm tracer in a 48.5 mm drum was accepted");
  } catch (const InputError& e) {
    const std::string what = e.what();
    BOOST_TEST_MESSAGE(what);
    BOOST_TEST(what.find("drum.toml") != std::string::npos);
    BOOST_TEST(what.find("scene.size_ratio") != std::string::npos);
  }
  try {
    parse_scene("[scene]\ntype = \"tumbler\"\n[tumbler]\nrpm = -3\n", "drum.toml", {});
    BOOST_FAIL("a negative rpm was accepted");
  } catch (const InputError& e) {
    BOOST_TEST(std::string(e.what()).find("tumbler.rpm") != std::string::npos);
  }
  try {
    parse_scene(base + "[tumbler]\ntracer_start = \"point\"\ntracer_z = -0.03\n", "drum.toml",
                {"scene.size_ratio=2"});
    BOOST_FAIL("a tracer outside the drum was accepted");
  } catch (const InputError& e) {
    BOOST_TEST(std::string(e.what()).find("tumbler.tracer_x") != std::string::npos);
  }
}
