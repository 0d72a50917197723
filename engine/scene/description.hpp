// Plain description of a scene: numbers and choices only, no behaviour.
// The scene file (io/scene_file) fills it; the engine reads it. Every field
// here has a key in the scene schema (io/scene_schema.cpp) with its default,
// its allowed range and a one-line meaning.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dem/health_limits.hpp"

namespace granseg {

enum class SceneType { incline, binary_collision, tumbler };
enum class NormalModel {
  constant_collision_time,  // the paper: k_n and damping scale with m_eff per pair
  constant_stiffness        // LAMMPS gran/hooke/history: one k_n, gamma_n for all pairs
};
enum class TracerRelease { surface, bottom, random };
enum class TracerStart { random, point };
// How the incline's random dilute placement becomes a settled bed.
enum class InclineFill { dem, hybrid };
// How the tumbler's random placement falls into a bed in the drum at rest.
enum class TumblerFill { dem, hybrid };

struct ContactParams {
  NormalModel model = NormalModel::constant_collision_time;
  double restitution = 0.87;      // e, (0, 1]
  double collision_time = 1e-4;   // Delta t_c [s]
  double friction = 0.7;          // mu >= 0; 0 removes the tangential history
  // k_s / k_n. Negative means "default for the dimension": 2/7 for spheres
  // (equal normal and tangential periods), 1/3 for disks.
  double stiffness_ratio = -1.0;
  // constant_stiffness only. Negative means "derived": k_n from the paper's
  // formula for two beads of the mean small diameter, gamma_n = 2|ln e|/t_c
  // (LAMMPS convention, 1/s), so small-small pairs match the paper exactly.
  double kn = -1.0;       // [N/m]
  double gamma_n = -1.0;  // [1/s]
};

struct IntegrationParams {
  int steps_per_collision = 50;   // dt = collision_time / steps_per_collision
  double skin = 0.1;              // Verlet skin, in small-bead diameters
};

struct MaterialParams {
  double density = 1308.0;  // cellulose acetate [kg/m^3]
  double gravity = 9.81;    // [m/s^2]
};

struct BeadParams {
  double diameter = 0.006;       // d, mean small-bead diameter [m]
  double polydispersity = 0.05;  // diameters uniform in d*(1 +- polydispersity)
  // 2D only: disks are cylinders of this thickness (in d) for their mass.
  // With the paper's per-pair constant collision time the dynamics do not
  // depend on it; it sets the force and energy units.
  double disk_thickness = 1.0;
};

struct InclineParams {
  double length = 20.0;  // periodic extent along x, in d
  double width = 20.0;   // periodic extent along y, in d (3D only)
  // The bed: a bead count, or a target flow thickness h_max (m) from which the
  // count is estimated with the packing fraction below. beads > 0 wins.
  std::int64_t beads = 0;
  double thickness = 0.112;          // target h_max [m]
  double packing_estimate = -1.0;    // <0: 0.55 in 3D, 0.78 in 2D (includes the base layer)
  double fill_height_factor = 2.5;   // random placement box height / target thickness
  double settle_max_time = 3.0;      // [s] give up settling after this
  double settle_kinetic_energy = 1e-7;  // [J per bead] settled below this
  // [m/s] 0: the bed starts flowing from rest, as in the paper. > 0: the
  // moving beads start with Bagnold's profile of this surface velocity, so
  // that a bed close to arrest cannot jam before it has started.
  double start_surface_velocity = 0.0;
  // dem: the fall is DEM from the start. hybrid: event-driven hard spheres
  // (same e, TC model with t_c) until contacts start to last, then DEM.
  InclineFill fill = InclineFill::dem;
};

// The half-filled rotating tumbler (scene/tumbler.hpp). Its axis is the y
// axis through x = z = 0; 2D: disks in the (x, z) plane.
struct TumblerParams {
  // Diameter D = 2R of the space inside the wall [m]: the wall beads' centres
  // are on the circle of diameter D + d (their inner tips on D), so the drum
  // with its wall is D + 2d across (the paper's "48.5 mm plus two bead
  // diameters"). R_t / R uses R = D / 2.
  double inner_diameter = 0.0485;
  double rpm = 15.0;                   // rotation speed [turns per minute]; > 0 turns x towards z
  double fill_fraction = 0.5;          // of the inner area (volume) the settled bed fills
  double packing_estimate = -1.0;      // bed packing for the bead count; < 0: 0.82 (2D), 0.60 (3D)
  double axial_length = 10.0;          // 3D: periodic length along the axis y, in d
  TracerStart tracer_start = TracerStart::random;
  double tracer_x = 0.0;               // tracer_start = point: centre relative to the axis [m]
  double tracer_z = -0.008;
  double settle_max_time = 2.0;        // [s] settling under gravity before the rotation, at most
  double settle_speed = 0.005;         // [m/s] settled when the mean bead speed is below this
  // dem: the fall is DEM from the start. hybrid: event-driven hard spheres
  // bouncing off the wall beads (same e, TC model with t_c) until contacts
  // start to last (the incline's criterion), then DEM.
  TumblerFill fill = TumblerFill::dem;
  double map_after_turns = 1.0;        // velocity maps average the samples after this many turns
  int map_bins = 60;                   // map bins along x and z, over D + 2d
};

struct TracerParams {
  double size_ratio = 8.0;        // d_t / d
  double diameter = -1.0;         // d_t [m] when > 0: beads.diameter follows as d_t / size_ratio
  int count = 1;                  // number of tracers (used when volume_fraction == 0)
  double volume_fraction = 0.0;   // of the flowing volume; > 0 overrides count
  TracerRelease release = TracerRelease::surface;
};

struct BinaryCollisionParams {
  double diameter_ratio = 1.0;     // d_2 / d_1, d_1 = beads.diameter
  double density_ratio = 1.0;      // rho_2 / rho_1 (mass ratios up to 1e4)
  bool second_is_wall = false;     // bead 2 is a frozen (infinite-mass) wall bead
  double speed = 0.5;              // approach speed [m/s]
  double impact_angle_deg = 0.0;   // 0 = head-on
};

struct RunParams {
  double duration = 10.0;        // simulated flow time after the tilt [s]
  std::uint64_t seed = 1;
  double sample_interval = 0.01; // observables sampled every this [s]
  double snapshot_interval = 0;  // ParaView snapshots every this [s]; 0 = none
  double profile_bin = 0.5;      // depth-profile bin, in d
  double progress_interval = 2;  // progress line every this many wall seconds
  // Checkpoint (for --resume) at the start of the flow and then at the first
  // sample after every this many simulated seconds of flow [s]; 0 = none.
  double checkpoint_interval = 0.1;
  int threads = 1;               // threads of the DEM step (results depend on it at round-off)
  // The health check stops the run above this overlap over the smaller radius
  // (dem/health_limits.hpp).
  double max_overlap = default_max_overlap;
};

struct InitialParams {
  std::string lammps_data;           // start from this LAMMPS data file if set
  std::vector<int> frozen_types;     // atom types that are wall beads
  std::vector<int> tracer_types;     // atom types that are tracers
};

struct SceneDescription {
  std::string source;  // file the scene was read from (for messages)
  SceneType type = SceneType::incline;
  int dimension = 3;
  double slope_deg = 23.0;
  ContactParams contact;
  IntegrationParams integration;
  MaterialParams material;
  BeadParams beads;
  InclineParams incline;
  TracerParams tracers;
  BinaryCollisionParams collision;
  TumblerParams tumbler;
  RunParams run;
  InitialParams initial;

  double time_step() const { return contact.collision_time / integration.steps_per_collision; }
  // Steps of the flow: run.duration in time steps.
  std::uint64_t flow_steps() const { return static_cast<std::uint64_t>(std::llround(run.duration / time_step())); }
  double stiffness_ratio() const {
    return contact.stiffness_ratio >= 0 ? contact.stiffness_ratio : (dimension == 3 ? 2.0 / 7.0 : 1.0 / 3.0);
  }
};

}  // namespace granseg
