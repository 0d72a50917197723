// Numerics (reference_data/numerics.toml): which settings can be trusted.
//
// Stability: the extreme cases of the engine (size ratio 60 in 2D and 20 in
// 3D, e = 0.1 and 1, mu = 0 and 1.5) run to the end with their energy
// balanced; bad time steps and overlapping initial beads are refused.
//
// Error against run time (reduced study, default tier): the restitution of one
// collision against the steps per contact, and the mean velocity and bulk
// packing fraction of a small steady 3D incline against the steps per
// contact, the collision time, the lateral domain size and the averaging
// time, each against the finest setting of its series. The claims check the
// default setting (50 steps per contact, t_c = 1e-4 s); the figures show every
// setting's error against its wall time.
#include "claims.hpp"
#include "figures.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <exception>
#include <mutex>

#include <fmt/format.h>

#include "core/particles.hpp"
#include "io/input_error.hpp"
#include "io/lammps_data.hpp"
#include "io/scene_file.hpp"
#include "observables/series_analysis.hpp"
#include "scene/binary_collision.hpp"
#include "scene/incline.hpp"
#include "scene/tumbler.hpp"

namespace granseg::validation {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// ---- stability --------------------------------------------------------------

SceneDescription small_incline(int dim) {
  SceneDescription s;
  s.source = "granseg-validate (scene built in code)";
  s.type = SceneType::incline;
  s.dimension = dim;
  s.slope_deg = 25.0;
  s.incline.length = dim == 2 ? 24 : 8;
  s.incline.width = 8;
  s.incline.thickness = 8 * s.beads.diameter;
  s.tracers.count = 1;
  s.tracers.size_ratio = 2.0;
  s.tracers.release = TracerRelease::bottom;
  s.run.duration = 0.2;
  s.run.sample_interval = 0.005;
  return s;
}

// A tracer of ratio R dropped on a thin bed wider than 2R (the periodic
// extent must exceed twice the tracer).
SceneDescription large_tracer(int dim, double ratio) {
  SceneDescription s = small_incline(dim);
  s.incline.length = 2 * ratio + 6;
  s.incline.width = 2 * ratio + 2;
  s.incline.thickness = (dim == 2 ? 8 : 3) * s.beads.diameter;
  s.tracers.size_ratio = ratio;
  s.tracers.release = TracerRelease::surface;
  s.run.duration = dim == 2 ? 0.2 : 0.1;
  return s;
}

// Runs the incline to its end: any health-check stop or error fails the
// claim with its diagnostic; the measurement is the energy residual.
Measurement runs_balanced(SceneDescription s) {
  check_scene(s);
  const RunOutput out = run_incline(s, {});
  const auto& js = out.summary;
  Measurement m;
  m.expected = 0.0;
  m.measured = std::abs(js.at("energy").at("relative_residual").get<double>());
  m.details = {{"energy", js.at("energy")},
               {"settle_energy", js.at("preparation").at("settle_energy")},
               {"particles", js.at("particles")},
               {"steps", js.at("steps")},
               {"wall_seconds", js.at("wall_seconds")},
               {"mean_velocity", js.at("mean_velocity")}};
  return m;
}

// A drum turning fast enough that the beads centrifuge: omega^2 R = 2 g.
Measurement centrifuging_drum() {
  SceneDescription s;
  s.source = "granseg-validate (scene built in code)";
  s.type = SceneType::tumbler;
  s.dimension = 2;
  s.beads.diameter = 0.0015;
  s.tumbler.inner_diameter = 0.04;
  s.tumbler.rpm = 300;
  s.tumbler.settle_max_time = 0.5;
  s.tracers.count = 0;
  s.run.duration = 0.6;  // three turns
  s.run.sample_interval = 0.005;
  s.run.checkpoint_interval = 0;
  check_scene(s);
  const auto js = run_tumbler(s, {}).summary;
  Measurement m;
  m.expected = 0.0;
  m.measured = std::abs(js.at("energy").at("relative_residual").get<double>());
  m.details = {{"energy", js.at("energy")}, {"particles", js.at("particles")}, {"rpm", s.tumbler.rpm}};
  return m;
}

// 1 when `attempt` throws an InputError whose message holds every word of
// `must_name`, 0 otherwise; the message goes into the details.
Measurement refused(const std::function<void()>& attempt, const std::vector<std::string>& must_name) {
  Measurement m{1.0, 0.0, {}};
  try {
    attempt();
    m.details["message"] = "accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    m.details["message"] = msg;
    bool all = true;
    for (const auto& w : must_name) all = all && msg.find(w) != std::string::npos;
    m.measured = all ? 1.0 : 0.0;
  }
  return m;
}

// Two beads of diameter d whose centres are 0.9 d apart, as a LAMMPS data file.
std::string overlapping_beads_file() {
  SceneDescription s = small_incline(3);
  LammpsData data;
  data.title = "two overlapping beads";
  data.atom_types = 3;
  data.lo = {0, 0, 0};
  data.hi = {8 * s.beads.diameter, 8 * s.beads.diameter, 8 * s.beads.diameter};
  for (int k = 0; k < 2; ++k) {
    ParticleRecord r;
    r.id = 101 + k;
    r.type = BeadType::flowing;
    r.diameter = s.beads.diameter;
    r.density = s.material.density;
    r.x = {0.02 + 0.9 * k * s.beads.diameter, 0.02, 0.01};
    data.atoms.push_back(r);
  }
  const std::string path = (fs::temp_directory_path() / "granseg_validate_overlap.data").string();
  write_lammps_data(path, data);
  return path;
}

void add_stability_claims(std::vector<Claim>& out) {
  struct Case {
    std::string id, words;
    std::function<SceneDescription()> scene;
  };
  const std::vector<Case> cases = {
      {"stability-size-ratio-60-2d", "2D incline, a d_t/d = 60 tracer on an 8 d bed (mass ratio 3600)",
       [] { return large_tracer(2, 60); }},
      {"stability-size-ratio-20-3d", "3D incline, a d_t/d = 20 tracer on a 3 d bed (mass ratio 8000)",
       [] { return large_tracer(3, 20); }},
      {"stability-e0.1-3d", "3D small incline with e = 0.1", [] {
         auto s = small_incline(3);
         s.contact.restitution = 0.1;
         return s;
       }},
      {"stability-e1-3d", "3D small incline with e = 1 (friction the only loss)", [] {
         auto s = small_incline(3);
         s.contact.restitution = 1.0;
         return s;
       }},
      {"stability-mu0-3d", "3D small incline with mu = 0 (no friction: no rotation, no history)", [] {
         auto s = small_incline(3);
         s.contact.friction = 0.0;
         s.slope_deg = 10.0;  // frictionless beads flow at any slope; keep them slow
         return s;
       }},
      {"stability-mu1.5-3d", "3D small incline with mu = 1.5", [] {
         auto s = small_incline(3);
         s.contact.friction = 1.5;
         s.slope_deg = 30.0;
         return s;
       }},
  };
  for (const auto& c : cases)
    out.push_back({c.id,
                   c.words + ": runs to the end (no health-check stop, no NaN) with |energy residual| small",
                   "energy_residual_extreme", "", [scene = c.scene](const Reference&) { return runs_balanced(scene()); }});

  out.push_back({"stability-refuses-short-contact",
                 "integration.steps_per_collision = 9 (below the limit of 10) is refused naming the key and range",
                 "refused_input", "", [](const Reference&) {
                   return refused([] {
                     auto s = small_incline(3);
                     s.integration.steps_per_collision = 9;
                     check_scene(s);
                   }, {"integration.steps_per_collision", "[10, 100000]"});
                 }});
  out.push_back({"stability-refuses-stiff-kn",
                 "constant stiffness k_n = 1e7 N/m (4 steps per contact of the lightest pair) is refused naming "
                 "contact.kn and its allowed maximum",
                 "refused_input", "", [](const Reference&) {
                   return refused([] {
                     auto s = small_incline(3);
                     s.contact.model = NormalModel::constant_stiffness;
                     s.contact.kn = 1e7;
                     check_scene(s);
                   }, {"contact.kn", "allowed k_n <="});
                 }});
  out.push_back({"stability-refuses-initial-overlap",
                 "a LAMMPS data file with two beads overlapping by 10% of d is refused naming both atom ids",
                 "refused_input", "", [](const Reference&) {
                   const std::string path = overlapping_beads_file();
                   auto m = refused([&] {
                     auto s = small_incline(3);
                     s.initial.lammps_data = path;
                     s.tracers.count = 0;
                     run_incline(s, {});
                   }, {"101", "102"});
                   fs::remove(path);
                   return m;
                 }});
  out.push_back({"stability-centrifuging-drum",
                 "2D drum (D = 40 mm, d = 1.5 mm) at 300 rpm, centripetal acceleration 2 g at the wall: runs 3 turns "
                 "with |energy residual| small (walls' work included)",
                 "energy_residual_extreme", "", [](const Reference&) { return centrifuging_drum(); }});
}

// ---- error against run time ----------------------------------------------------

struct CollisionPoint {
  int steps_per_collision;
  double error, seconds;  // worst |e - 0.87| over 8 phases; wall time of the 8 collisions
};

std::vector<CollisionPoint> restitution_study() {
  std::vector<CollisionPoint> out;
  for (int n : {10, 20, 50, 100}) {
    SceneDescription s;
    s.type = SceneType::binary_collision;
    s.dimension = 3;
    s.contact.friction = 0.0;
    s.integration.steps_per_collision = n;
    CollisionPoint p{n, 0.0, 0.0};
    const auto t0 = Clock::now();
    for (int k = 1; k <= 8; ++k) {
      s.run.seed = k;
      const auto r = run_binary_collision(s);
      p.error = std::max(p.error, std::abs(r.restitution - s.contact.restitution));
    }
    p.seconds = seconds_since(t0);
    out.push_back(p);
  }
  return out;
}

// The bed of the study: the paper's thin 3D incline (h_max = 0.112 m, 23
// degrees) on 6 d x 6 d instead of 20 d x 20 d (about 700 beads), flowing
// 5 s from Bagnold's profile with a surface velocity of 0.7 m/s (that of the
// 20 d x 20 d bed of record in steady flow). From rest, as the paper starts,
// such a bed starts after a random delay (it reached 0.1 m/s after 0.3 to
// 2.9 s) or not at all, and is still gaining speed at 5 s: with the engine
// of 6677b0a it jammed from one random bed in six at 5 d x 5 d (seed 1, the
// study's, 0.0027 m/s) and at 8 d x 8 d (seed 2), not at 6 d x 6 d
// (experiments/studies/study-bed-width.toml, run at f185e76, 2026-12-20).
// Started flowing, it flows from t = 0 (6 d x 6 d, seed 1: 0.32-0.39 m/s
// throughout, mean 0.356 m/s; 8 d x 8 d, seed 2, jammed from rest: 0.34-0.42,
// mean 0.387 m/s), so the study measures the flow, not its start-up. (A
// 5 d x 5 d bed started so accelerates, to 1.1 m/s: the domain series' coarse
// end.) Thinner beds (12 d at 24 degrees) stopped or accelerated at some
// settings, which measures no error.
SceneDescription study_bed() {
  SceneDescription s = small_incline(3);
  s.slope_deg = 23.0;
  s.incline.length = s.incline.width = 6;
  s.incline.thickness = 0.112;
  s.incline.start_surface_velocity = 0.7;
  s.tracers.count = 0;
  s.run.duration = 5.0;
  s.run.sample_interval = 0.01;
  return s;
}

// The study's series (finest last for steps and domain, first for t_c).
const std::vector<int> kStepsPerCollision = {10, 20, 50, 100};
const std::vector<double> kCollisionTimes = {5e-5, 1e-4, 2e-4, 4e-4};
const std::vector<double> kDomains = {5.0, 6.0, 8.0};
constexpr int kExtraSeeds = 2;  // the default setting rerun from other random beds: the study's noise
constexpr double kFlowingVelocity = 0.02;  // [m/s] below this the bed has stopped

struct FlowPoint {
  std::string series;  // steps_per_collision, collision_time, domain, averaging_time
  double setting = 0;
  double velocity = 0, velocity_stderr = 0, packing = 0;
  double wall_seconds = 0;
  double transient_end = 0;  // [s] where MSER cut the flow's transient
  double velocity_error = 0, packing_error = 0;  // relative to the series' finest setting
};

// The study: every setting's point, and the run-to-run spread of the default
// setting over random beds (relative standard deviation of 1 + kExtraSeeds
// runs), which bounds what a difference between two runs can resolve.
struct FlowStudy {
  std::vector<FlowPoint> points;
  double velocity_noise = 0, packing_noise = 0;
  // A difference beyond what two runs differ by at random (2 sigma of a
  // difference of two runs, 2 sqrt(2) sigma); 0 when within it.
  double excess(double difference, double noise) const {
    return std::max(0.0, difference - 2.0 * std::sqrt(2.0) * noise);
  }
};

// Mean of mean_vx over [t_from, t_to] of a flow table, with the standard
// error from 10 batch means. It understates the error of slow fluctuations:
// on the 20 d x 20 d beds of record the mean velocity's integrated
// autocorrelation time is 1.7-2.3 s (scripts/flow_noise.py), longer than
// these batches, which is why the claims use the run-to-run spread.
std::pair<double, double> windowed_velocity(const Table& flow, double t_from, double t_to) {
  std::vector<double> v;
  for (const auto& row : flow.rows)
    if (row[0] >= t_from && row[0] <= t_to) v.push_back(row[1]);
  const std::size_t batches = 10, per = v.size() / batches;
  std::vector<double> means;
  for (std::size_t b = 0; b < batches && per > 0; ++b) {
    double sum = 0;
    for (std::size_t k = 0; k < per; ++k) sum += v[b * per + k];
    means.push_back(sum / double(per));
  }
  const auto st = mean_std(v), bm = mean_std(means);
  return {st.mean, bm.stddev / std::sqrt(double(means.size()))};
}

// Runs one setting; `flow_table` (if given) receives the run's flow.csv table.
FlowPoint run_flow(const std::string& series, double setting, const SceneDescription& s, Table* flow_table = nullptr) {
  const RunOutput out = run_incline(s, {});
  const auto& js = out.summary;
  FlowPoint p;
  p.series = series;
  p.setting = setting;
  const Table* flow = nullptr;
  for (const auto& t : out.tables)
    if (t.name == "flow") flow = &t.table;
  p.transient_end = js.at("flow_transient_end_time").get<double>();
  std::tie(p.velocity, p.velocity_stderr) = windowed_velocity(*flow, p.transient_end, s.run.duration);
  p.packing = js.at("bulk_packing_fraction").get<double>();
  p.wall_seconds = js.at("wall_seconds").get<double>() + js.at("preparation").at("settle_wall_seconds").get<double>();
  if (flow_table) *flow_table = *flow;
  return p;
}

void relative_to_finest(std::vector<FlowPoint>& points, const std::string& series, double finest) {
  const FlowPoint* ref = nullptr;
  for (const auto& p : points)
    if (p.series == series && p.setting == finest) ref = &p;
  for (auto& p : points)
    if (p.series == series) {
      p.velocity_error = std::abs(p.velocity / ref->velocity - 1.0);
      p.packing_error = std::abs(p.packing / ref->packing - 1.0);
    }
}

// Every setting's run, two at a time (one per core). Throws when the bed
// stopped flowing at the default or at a series' finest setting.
FlowStudy run_flow_study() {
  std::vector<FlowPoint> points;
  const SceneDescription base = study_bed();
  struct Job {
    std::string series;
    double setting;
    SceneDescription scene;
  };
  std::vector<Job> jobs;
  for (int n : kStepsPerCollision) {
    jobs.push_back({"steps_per_collision", double(n), base});
    jobs.back().scene.integration.steps_per_collision = n;
  }
  for (double tc : kCollisionTimes) {
    if (tc == base.contact.collision_time) continue;  // the reference run
    jobs.push_back({"collision_time", tc, base});
    jobs.back().scene.contact.collision_time = tc;
  }
  for (double w : kDomains) {
    if (w == base.incline.length) continue;
    jobs.push_back({"domain", w, base});
    jobs.back().scene.incline.length = jobs.back().scene.incline.width = w;
  }
  for (int k = 1; k <= kExtraSeeds; ++k) {
    jobs.push_back({"seed", double(base.run.seed + k), base});
    jobs.back().scene.run.seed = base.run.seed + k;
  }
  std::vector<FlowPoint> done(jobs.size());
  std::vector<Table> flows(jobs.size());
#pragma omp parallel for num_threads(2) schedule(dynamic, 1)
  for (std::size_t k = 0; k < jobs.size(); ++k)
    done[k] = run_flow(jobs[k].series, jobs[k].setting, jobs[k].scene, &flows[k]);
  // A coarse setting may stop the flow: that is its error (1, in full).
  // The default and the finest settings must flow, or nothing is measured.
  for (const auto& p : done) {
    const bool finest = (p.series == "steps_per_collision" && p.setting == kStepsPerCollision.back()) ||
                        (p.series == "collision_time" && p.setting == kCollisionTimes.front()) ||
                        (p.series == "domain" && p.setting == kDomains.back());
    const bool is_default = p.series == "steps_per_collision" && p.setting == base.integration.steps_per_collision;
    if ((finest || is_default) && !(p.velocity > kFlowingVelocity))
      throw std::runtime_error(fmt::format("the study bed stopped flowing at a reference setting ({} = {:g}: mean "
                                           "velocity {:.3g} m/s): no error can be measured against it",
                                           p.series, p.setting, p.velocity));
  }
  points = done;
  std::size_t ref = 0;
  while (!(done[ref].series == "steps_per_collision" && done[ref].setting == base.integration.steps_per_collision))
    ++ref;
  const FlowPoint reference = done[ref];
  for (const char* series : {"collision_time", "domain"}) {
    FlowPoint same = reference;
    same.series = series;
    same.setting = std::string(series) == "domain" ? base.incline.length : base.contact.collision_time;
    points.push_back(same);
  }
  // Averaging time: the reference run's velocity over its first T seconds
  // after the transient; wall time in proportion.
  const double t0 = reference.transient_end;
  const double span = base.run.duration - t0;
  for (double frac : {0.125, 0.25, 0.5, 1.0}) {
    FlowPoint p = reference;
    p.series = "averaging_time";
    p.setting = frac * span;
    std::tie(p.velocity, p.velocity_stderr) = windowed_velocity(flows[ref], t0, t0 + frac * span);
    p.wall_seconds = reference.wall_seconds * (t0 + frac * span) / base.run.duration;
    points.push_back(p);
  }
  relative_to_finest(points, "steps_per_collision", kStepsPerCollision.back());
  relative_to_finest(points, "collision_time", kCollisionTimes.front());
  relative_to_finest(points, "domain", kDomains.back());
  relative_to_finest(points, "averaging_time", span);
  FlowStudy study;
  std::vector<double> v{reference.velocity}, phi{reference.packing};
  for (const auto& p : done)
    if (p.series == "seed") v.push_back(p.velocity), phi.push_back(p.packing);
  const auto sv = mean_std(v), sp = mean_std(phi);
  study.velocity_noise = sv.stddev / sv.mean;
  study.packing_noise = sp.stddev / sp.mean;
  study.points = std::move(points);
  return study;
}

// The study, run once per process and shared by the claims and figures.
const FlowStudy& flow_study() {
  static FlowStudy points;
  static std::exception_ptr failure;  // a failed study is not run again by the next claim
  static std::once_flag once;
  std::call_once(once, [] {
    try {
      points = run_flow_study();
    } catch (...) {
      failure = std::current_exception();
    }
  });
  if (failure) std::rethrow_exception(failure);
  return points;
}

nlohmann::json to_json(const FlowStudy& study) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : study.points)
    a.push_back({{"series", p.series}, {"setting", p.setting}, {"mean_velocity", p.velocity},
                 {"mean_velocity_stderr", p.velocity_stderr}, {"bulk_packing_fraction", p.packing},
                 {"wall_seconds", p.wall_seconds}, {"velocity_error", p.velocity_error},
                 {"packing_error", p.packing_error},
                 {"velocity_excess", study.excess(p.velocity_error, study.velocity_noise)},
                 {"packing_excess", study.excess(p.packing_error, study.packing_noise)}});
  return {{"points", a}, {"velocity_noise", study.velocity_noise}, {"packing_noise", study.packing_noise}};
}

// The default setting's point of a series.
const FlowPoint& default_point(const std::string& series, double setting) {
  for (const auto& p : flow_study().points)
    if (p.series == series && p.setting == setting) return p;
  throw std::logic_error("no study point " + series);
}

void add_convergence_claims(std::vector<Claim>& out) {
  out.push_back({"convergence-restitution-50-steps",
                 "3D head-on collision, e = 0.87: worst restitution error over 8 phases at the default 50 steps per "
                 "contact (study: 10, 20, 50, 100)",
                 "convergence_restitution", "convergence_restitution", [](const Reference&) {
                   const auto study = restitution_study();
                   Measurement m{0.0, 0.0, {}};
                   nlohmann::json a = nlohmann::json::array();
                   for (const auto& p : study) {
                     a.push_back({{"steps_per_collision", p.steps_per_collision}, {"error", p.error},
                                  {"wall_seconds", p.seconds}});
                     if (p.steps_per_collision == 50) m.measured = p.error;
                   }
                   m.details["study"] = a;
                   return m;
                 }});
  struct Check {
    std::string id, series, words;
    double setting;
    bool velocity;
  };
  const SceneDescription bed = study_bed();
  const double width = bed.incline.length, widest = kDomains.back();
  const std::vector<Check> checks = {
      {"convergence-velocity-steps", "steps_per_collision", "mean velocity, 50 against 100 steps per contact", 50, true},
      {"convergence-packing-steps", "steps_per_collision", "bulk packing fraction, 50 against 100 steps per contact",
       50, false},
      {"convergence-velocity-collision-time", "collision_time", "mean velocity, t_c = 1e-4 s against 5e-5 s", 1e-4,
       true},
      {"convergence-packing-collision-time", "collision_time", "bulk packing fraction, t_c = 1e-4 s against 5e-5 s",
       1e-4, false},
      {"convergence-velocity-domain", "domain",
       fmt::format("mean velocity, {0:g} d x {0:g} d against {1:g} d x {1:g} d", width, widest), width, true},
      {"convergence-packing-domain", "domain",
       fmt::format("bulk packing fraction, {0:g} d x {0:g} d against {1:g} d x {1:g} d", width, widest), width,
       false},
  };
  for (const auto& c : checks)
    out.push_back({c.id,
                   fmt::format("reduced thin 3D incline ({0:g} d x {0:g} d, h = {1:g} m, {2:g} degrees, {3:g} s from "
                               "a surface velocity of {4:g} m/s): relative difference, beyond the run-to-run noise "
                               "of 3 random beds, of the {5}",
                               width, bed.incline.thickness, bed.slope_deg, bed.run.duration,
                               bed.incline.start_surface_velocity, c.words),
                   c.velocity ? "convergence_velocity" : "convergence_packing", "convergence_flow",
                   [c](const Reference& ref) {
                     const FlowStudy& study = flow_study();
                     const FlowPoint& p = default_point(c.series, c.setting);
                     const double difference = c.velocity ? p.velocity_error : p.packing_error;
                     const double noise = c.velocity ? study.velocity_noise : study.packing_noise;
                     Measurement m{0.0, study.excess(difference, noise), {}};
                     m.details["difference"] = difference;
                     m.details["noise"] = noise;
                     m.details["study"] = to_json(study);
                     // Noise wider than the tolerance leaves nothing to claim.
                     if (2.0 * std::sqrt(2.0) * noise > ref.tolerance)
                       throw NotRun(fmt::format(
                                        "the reduced study cannot resolve this: the default setting's run-to-run "
                                        "spread over 3 random beds is {:.3g} (2 sqrt(2) x spread = {:.3g} > tolerance "
                                        "{:.3g}); measured difference {:.3g}; the study table is in the report",
                                        noise, 2.0 * std::sqrt(2.0) * noise, ref.tolerance, difference),
                                    m.details);
                     return m;
                   }});
}

// ---- figures -------------------------------------------------------------------

Table restitution_convergence_table(const TierResult& r) {
  Table t{{"steps_per_collision", "error", "wall_seconds"}, {}};
  for (const auto& c : r.claims)
    if (c.figure == "convergence_restitution" && c.details.contains("study"))
      for (const auto& p : c.details["study"])
        t.rows.push_back({p["steps_per_collision"], p["error"], p["wall_seconds"]});
  return t;
}

// One row per setting; series as a number (1 steps per contact, 2 collision
// time, 3 domain, 4 averaging time) for gnuplot.
Table flow_convergence_table(const TierResult& r) {
  static const std::map<std::string, double> code = {
      {"steps_per_collision", 1}, {"collision_time", 2}, {"domain", 3}, {"averaging_time", 4}, {"seed", 5}};
  Table t{{"series", "setting", "wall_seconds", "velocity_error", "packing_error", "velocity_resolution",
           "packing_resolution"},
          {}};
  for (const auto& c : r.claims) {
    if (c.figure != "convergence_flow" || !c.details.contains("study")) continue;
    const auto& study = c.details["study"];
    const double rv = 2.0 * std::sqrt(2.0) * double(study["velocity_noise"]);
    const double rp = 2.0 * std::sqrt(2.0) * double(study["packing_noise"]);
    for (const auto& p : study["points"])
      t.rows.push_back({code.at(p["series"]), p["setting"], p["wall_seconds"], p["velocity_error"],
                        p["packing_error"], rv, rp});
    break;  // every flow claim carries the same study
  }
  return t;
}

// The study as a table, and the cheapest setting of each series whose
// differences from the finest are within the claims' tolerances.
std::string flow_findings(const TierResult& r) {
  double tol_v = NAN, tol_p = NAN;
  const nlohmann::json* study = nullptr;
  for (const auto& c : r.claims) {
    if (c.figure != "convergence_flow" || !c.details.contains("study")) continue;
    study = &c.details["study"];
    (c.reference->id == "convergence_velocity" ? tol_v : tol_p) = c.reference->allowed_deviation(0.0);
  }
  if (!study) return {};
  const double noise_v = (*study)["velocity_noise"], noise_p = (*study)["packing_noise"];
  std::string md = fmt::format(
      "Run-to-run noise of the default setting over 3 random beds (relative standard deviation): mean velocity "
      "{:.3f}, packing fraction {:.4f}. A difference counts only beyond 2 sqrt(2) times that (\"excess\").\n\n",
      noise_v, noise_p);
  md += "| series | setting | wall s | mean velocity m/s | rel. difference | excess | packing fraction | rel. "
        "difference | excess | within both |\n|---|---|---|---|---|---|---|---|---|---|\n";
  std::map<std::string, std::pair<double, double>> cheapest;  // series -> (wall, setting)
  for (const auto& p : (*study)["points"]) {
    const double v = p["velocity_error"], ph = p["packing_error"], wall = p["wall_seconds"];
    const double ev = p["velocity_excess"], ep = p["packing_excess"];
    const bool ok = ev <= tol_v && ep <= tol_p;
    const std::string series = p["series"];
    md += fmt::format("| {} | {:g} | {:.1f} | {:.4f} ± {:.4f} | {:.3f} | {:.3f} | {:.4f} | {:.4f} | {:.4f} | {} |\n",
                      series, double(p["setting"]), wall, double(p["mean_velocity"]),
                      double(p["mean_velocity_stderr"]), v, ev, double(p["bulk_packing_fraction"]), ph, ep,
                      ok ? "yes" : "no");
    if (series == "seed") continue;
    auto it = cheapest.find(series);
    if (ok && (it == cheapest.end() || wall < it->second.first)) cheapest[series] = {wall, p["setting"]};
  }
  const double resolution_v = 2.0 * std::sqrt(2.0) * noise_v, resolution_p = 2.0 * std::sqrt(2.0) * noise_p;
  if (resolution_v > tol_v || resolution_p > tol_p)
    md += fmt::format("\nThe study cannot resolve its targets: a difference between two runs must exceed {:.3g} "
                      "(velocity) and {:.3g} (packing fraction) to count, against tolerances {:g} and {:g}. What "
                      "follows is within the noise, not a recommendation from the flow.\n",
                      resolution_v, resolution_p, tol_v, tol_p);
  md += fmt::format("\nWithin both tolerances (excess: velocity {:g}, packing fraction {:g}) at least cost: ", tol_v,
                    tol_p);
  bool first = true;
  for (const auto& [series, best] : cheapest) {
    md += fmt::format("{}{} = {:g} ({:.1f} s)", first ? "" : "; ", series, best.second, best.first);
    first = false;
  }
  md += ". Velocity values are ± one batch-means standard error of the run's time average (which the "
        "run-to-run noise exceeds: the flow has slow fluctuations).\n";
  // The restitution study bounds the steps per contact from below too.
  for (const auto& c : r.claims) {
    if (c.figure != "convergence_restitution" || !c.details.contains("study")) continue;
    int fewest = 0;
    for (const auto& p : c.details["study"])
      if (double(p["error"]) <= c.allowed_deviation && (fewest == 0 || int(p["steps_per_collision"]) < fewest))
        fewest = p["steps_per_collision"];
    const auto it = cheapest.find("steps_per_collision");
    const int flow = it == cheapest.end() ? 0 : int(it->second.second);
    const bool resolved = resolution_v <= tol_v && resolution_p <= tol_p;
    if (fewest > 0 && flow > 0 && resolved)
      md += fmt::format("\nRecommended steps per contact: {} (restitution within {:g} from {} steps; flow "
                        "observables within tolerance from {} steps).\n",
                        std::max(fewest, flow), c.allowed_deviation, fewest, flow);
    else if (fewest > 0)
      md += fmt::format("\nRecommended steps per contact: {}, from the restitution alone (within {:g}); the flow "
                        "study does not resolve the time step.\n",
                        fewest, c.allowed_deviation);
  }
  return md;
}

}  // namespace

void add_numerics_claims(Tier tier, std::vector<Claim>& out) {
  if (tier != Tier::default_tier) return;
  add_stability_claims(out);
  add_convergence_claims(out);
}

void add_numerics_figures(Tier tier, std::vector<Figure>& out) {
  if (tier != Tier::default_tier) return;
  out.push_back({"convergence_restitution", "convergence_restitution.gp",
                 "restitution error against steps per contact and wall time",
                 "Worst restitution error of a 3D head-on collision (e = 0.87, 8 start phases) against the steps per "
                 "contact (left) and the wall time of the 8 collisions (right), with the 1e-3 tolerance.",
                 restitution_convergence_table});
  out.push_back({"convergence_flow", "convergence_flow.gp", "incline error against wall time",
                 "Reduced thin 3D incline: relative difference of the mean velocity (left) and the bulk packing fraction "
                 "(right) from the finest setting of each series, against the run's wall time; the dashed line is "
                 "the study's resolution, 2 sqrt(2) times the default setting's run-to-run spread over 3 random "
                 "beds: differences below it are noise.",
                 flow_convergence_table, flow_findings});
}

}  // namespace granseg::validation
