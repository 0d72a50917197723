// The incline scene on small beds, 2D and 3D: the base is made as the paper
// makes it, the bed flows downslope only when tilted, and the observables
// come out consistent with each other.
#define BOOST_TEST_MODULE incline
#include <boost/test/unit_test.hpp>

#include "dims.hpp"
#include "small_bed.hpp"
#include <cmath>
#include <filesystem>

#include "core/particles.hpp"
#include "io/lammps_data.hpp"

#include "io/scene_file.hpp"
#include "scene/incline.hpp"
#include "scene/planned_size.hpp"

using namespace granseg;

BOOST_AUTO_TEST_CASE_TEMPLATE(base_bed_and_flow_are_consistent, T, Dims) {
  constexpr int D = T::value;
  const SceneDescription s = small_bed<D>(25.0);
  const RunOutput out = run_incline(s, {});
  const auto& js = out.summary;
  const double d = s.beads.diameter;
  BOOST_TEST_MESSAGE("D=" << D << " " << js.dump());
  const bool settled = js["preparation"]["settled"];
  BOOST_TEST(settled);
  // Base: a monolayer on the sticky plane (3D: areal compacity; 2D: line coverage).
  const double base = js["base_areal_compacity"];
  BOOST_TEST(base > (D == 3 ? 0.4 : 0.6));
  BOOST_TEST(base < (D == 3 ? 0.75 : 1.0));
  // Bulk packing fraction of a sheared bed: spheres ~0.55-0.62, disks ~0.78-0.84.
  const double phi = js["bulk_packing_fraction"];
  BOOST_TEST(phi > (D == 3 ? 0.5 : 0.72));
  BOOST_TEST(phi < (D == 3 ? 0.66 : 0.86));
  // The free surface lies near the target thickness the bead count was set for.
  const double h_max = js["h_max"];
  BOOST_TEST(std::abs(h_max - s.incline.thickness) < 2.5 * d);
  const double mean_velocity = js["mean_velocity"];
  BOOST_TEST(mean_velocity > 0.0);
  const int particles = js["particles"], flowing = js["flowing_beads"], walls = js["wall_beads"],
            tracer_count = js["tracer_count"];
  BOOST_TEST(particles == flowing + walls + tracer_count);
  // The planned size (the validation report's cost projections) is what was
  // built, but for the small beads the tracer displaced.
  const PlannedSize plan = planned_size(s);
  BOOST_TEST(plan.flow_steps == std::uint64_t(std::llround(s.run.duration / double(js["time_step"]))));
  BOOST_TEST(int(plan.particles()) >= particles);
  BOOST_TEST(int(plan.particles()) <= particles + int(std::pow(s.tracers.size_ratio + 1, D)) + 1);  // the beads within r_t + r of its centre
  // The tracer released at the bottom starts just above the base.
  const double z0 = js["tracers"][0]["z_release"];
  BOOST_TEST(z0 < 0.5 * s.tracers.size_ratio * d + 1.2 * d);
  // Tables: one row per sample for the tracer; a profile reaching the surface.
  const auto& tracers = out.tables.at(0);
  BOOST_TEST(tracers.name == "tracers");
  BOOST_TEST(tracers.table.rows.size() == std::size_t(std::llround(s.run.duration / s.run.sample_interval)) + 1);
  const auto& profiles = out.tables.at(1).table;
  BOOST_TEST(profiles.rows.back()[0] > h_max);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(no_flow_without_tilt, T, Dims) {
  constexpr int D = T::value;
  const double flat = run_incline(small_bed<D>(0.0), {}).summary["mean_velocity"];
  const double tilted = run_incline(small_bed<D>(30.0), {}).summary["mean_velocity"];
  BOOST_TEST_MESSAGE("D=" << D << " mean velocity flat " << flat << " tilted " << tilted);
  BOOST_TEST(std::abs(flat) < 2e-3);
  BOOST_TEST(tilted > 10 * std::abs(flat));
}

BOOST_AUTO_TEST_CASE(prepared_state_round_trips_through_lammps_data) {
  // prepare -> LAMMPS data -> run from it: the same beads, types and box.
  SceneDescription s = small_bed<3>(25.0);
  s.tracers.count = 0;
  const LammpsData data = prepare_incline(s, {});
  const std::string path = (std::filesystem::temp_directory_path() / "granseg_prepared.data").string();
  write_lammps_data(path, data);
  s.initial.lammps_data = path;
  s.initial.frozen_types = {2};
  s.initial.tracer_types = {3};
  s.run.duration = 0.01;
  const auto js = run_incline(s, {}).summary;
  std::size_t walls = 0;
  for (const auto& a : data.atoms) walls += a.type == 2;
  BOOST_TEST(js["particles"].get<std::size_t>() == data.atoms.size());
  BOOST_TEST(js["wall_beads"].get<std::size_t>() == walls);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(a_bed_started_with_bagnolds_profile_starts_at_it, T, Dims) {
  // incline.start_surface_velocity: at the flow's first snapshot every moving
  // bead has v_x = u_s [1 - (1 - z/h)^(3/2)] (h the highest moving bead's
  // top), the wall beads are at rest; with 0 the settled bed starts at rest.
  constexpr int D = T::value;
  for (const double us : {0.5, 0.0}) {
    SceneDescription s = small_bed<D>(25.0);
    s.incline.start_surface_velocity = us;
    s.run.duration = 0.01;
    s.run.snapshot_interval = 0.01;
    Snapshot first;
    bool seen = false;
    RunHooks hooks;
    hooks.snapshot = [&](const Snapshot& snap) {
      if (!seen) first = snap, seen = true;
    };
    run_incline(s, hooks);
    BOOST_REQUIRE(seen);
    BOOST_TEST(first.step == 0u);
    double h = 0.0;
    for (std::size_t i = 0; i < first.x.size(); ++i)
      if (first.type[i] != BeadType::wall) h = std::max(h, first.x[i][2] + first.radius[i]);
    double worst = 0.0, mean = 0.0;
    std::size_t moving = 0;
    for (std::size_t i = 0; i < first.x.size(); ++i) {
      const double depth = 1.0 - first.x[i][2] / h;
      const double expected = first.type[i] == BeadType::wall ? 0.0 : us * (1.0 - std::pow(depth, 1.5));
      worst = std::max(worst, std::abs(first.v[i][0] - expected));
      if (first.type[i] != BeadType::wall) mean += first.v[i][0], ++moving;
    }
    BOOST_TEST_MESSAGE("D=" << D << " u_s " << us << ": mean v_x " << mean / double(moving) << ", worst error "
                            << worst);
    if (us > 0) {  // set exactly; its mean is 0.6 u_s for a uniform bed
      BOOST_TEST(worst < 1e-12);
      BOOST_TEST(mean / double(moving) > 0.5 * us);
    } else {  // the settled bed's residual motion only
      BOOST_TEST(std::abs(mean / double(moving)) < 0.01);
    }
  }
}
