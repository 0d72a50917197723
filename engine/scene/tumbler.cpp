#include "scene/tumbler.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "io/input_error.hpp"
#include "observables/energy_audit.hpp"
#include "observables/series_analysis.hpp"
#include "observables/tumbler_analysis.hpp"
#include "scene/dispatch.hpp"
#include "scene/flow_scene.hpp"
#include "scene/hybrid_fill.hpp"
#include "scene/planned_size.hpp"
#include "scene/model_factory.hpp"
#include "scene/scene_common.hpp"

namespace granseg {
namespace {

// Area of the disk of radius a below the line z = h.
double segment_area(double a, double h) {
  h = std::clamp(h, -a, a);
  return a * a * (std::numbers::pi - std::acos(h / a)) + h * std::sqrt(a * a - h * h);
}

template <int D>
struct TumblerSamples {
  std::vector<double> t, kinetic_energy, energy_residual;
  std::vector<std::vector<std::array<double, 3>>> tracer_xyz;  // [tracer][sample], relative to the axis (y unwrapped)
  template <class Self, class Ar>
  static void archive_fields(Self& s, Ar& ar) { ar(s.t, s.kinetic_energy, s.energy_residual, s.tracer_xyz); }
};

// The rotation between two steps, beside the DEM state (as the incline's
// FlowState; the energy audit begun when the rotation starts).
template <int D>
struct TumblerFlowState : FlowProgress {
  double wall_work0 = 0.0;
  VelocityMap map;
  TumblerSamples<D> samples;
  template <class Self, class Ar>
  static void archive_fields(Self& s, Ar& ar) {
    ar(s.step, s.tracers, s.tracer_ids, s.seen_order, s.walls, s.flowing, s.builds0, s.wall_seconds, s.resumed_at,
       s.energy, s.wall_work0, s.map);
    ar.section("TumblerSamples");
    ar(s.samples);
  }
};

template <class Sys>
class Tumbler : public FlowScene<Tumbler<Sys>, Sys, TumblerFlowState<Sys::dimension>> {
  using Base = FlowScene<Tumbler<Sys>, Sys, TumblerFlowState<Sys::dimension>>;
  friend Base;
  using Base::s_, Base::hooks_, Base::sys_, Base::next_id_, Base::preparation_, Base::flow_;
  using Base::total_steps, Base::steps_per, Base::uniform, Base::refresh_tracers;

 public:
  static constexpr int D = Sys::dimension;
  static constexpr int vz = Dim<D>::vertical;
  using Vec = typename Sys::Vec;
  static_assert(Sys::moving_walls, "the tumbler needs a DemSystem with RotatingWalls");

  Tumbler(const SceneDescription& s, const RunHooks& hooks) : Base(s, hooks) {
    configure_contact(sys_, s);
    sys_.sort_every_builds = 20;
    d_ = s.beads.diameter;
    R_ = 0.5 * s.tumbler.inner_diameter;
  }

  double omega() const { return 2.0 * std::numbers::pi * s_.tumbler.rpm / 60.0; }
  double period() const { return s_.tumbler.rpm > 0 ? 60.0 / s_.tumbler.rpm : std::numeric_limits<double>::infinity(); }
  double depth() const { return D == 3 ? sys_.box.length(1) : 1.0; }  // of the velocity map's bins

  void prepare() {
    make_drum();
    place_beads_at_random();
    preparation_["fill"] = s_.tumbler.fill == TumblerFill::hybrid ? "hybrid" : "dem";
    if (s_.tumbler.fill == TumblerFill::hybrid) fill_event_driven();
    begin_settling();
    finish_preparation();
  }

  // The rest of prepare() from the settling begun (or resumed from a
  // settling checkpoint): the settling to its end, then the tracers.
  void finish_preparation() {
    settle();
    release_tracers();
  }

  // The prepared bed, measured (observables: see TumblerFillResult).
  TumblerFillResult bed() const;

  void start_rotation() {
    sys_.steps = 0;
    sys_.time = 0.0;
    sys_.walls.omega = omega();
    sys_.reset();  // wall references at angle 0, wall velocities set
  }

  void begin_flow();
  RunOutput flow();

  FlowTiming time_flow(std::uint64_t warmup, std::uint64_t steps) {
    start_rotation();
    return time_steps(sys_, warmup, steps);
  }

 private:
  static constexpr const char* checkpoint_section = "Tumbler";
  template <class Self, class Ar>
  static void archive_scene_fields(Self&, Ar&) {}

  double d_ = 0, R_ = 0;

  // The wall ring(s); the axis is x = z = 0.
  void make_drum() {
    sys_.box.lo.setZero();
    sys_.box.hi.setZero();
    int rings = 1;
    if constexpr (D == 3) {
      rings = planned_tumbler_rings(s_);
      sys_.box.hi[1] = rings * d_;
      sys_.box.periodic[1] = true;
    }
    sys_.walls.centre = Vec::Zero();
    sys_.walls.omega = 0.0;
    const double rw = R_ + 0.5 * d_;
    const int around = planned_tumbler_around(s_);
    const bool stagger = rings % 2 == 0;
    for (int k = 0; k < rings; ++k)
      for (int m = 0; m < around; ++m) {
        const double a = 2 * std::numbers::pi * (m + (stagger && k % 2 ? 0.5 : 0.0)) / around;
        Vec x = Vec::Zero();
        x[0] = rw * std::cos(a);
        x[vz] = rw * std::sin(a);
        if constexpr (D == 3) x[1] = (k + 0.5) * d_;
        sys_.p.add(x, 0.5 * d_, bead_mass<D>(s_, 0.5 * d_), BeadType::wall, next_id_++);
      }
    preparation_["wall_beads"] = rings * around;
    preparation_["wall_beads_around"] = around;
    preparation_["wall_rings"] = rings;
    preparation_["wall_centre_radius"] = rw;
    preparation_["wall_spacing_over_d"] = 2 * std::numbers::pi * rw / around / d_;
    preparation_["axial_length"] = D == 3 ? rings * d_ : 0.0;
  }

  double packing() const { return planned_tumbler_packing(s_); }

  std::size_t bed_bead_count() const { return planned_tumbler_bed(s_, depth()); }

  // Random sequential placement without overlaps inside the drum, below a
  // height chosen for a loose packing (raised when too full).
  void place_beads_at_random() {
    const std::size_t n = bed_bead_count();
    const double rmax = 0.5 * d_ * (1 + s_.beads.polydispersity);
    const double a = R_ - rmax;  // bead centres within this radius clear the wall
    const double loose = D == 3 ? 0.25 : 0.40;
    const double target = double(n) * mean_bead_measure<D>(s_) / (loose * depth());
    double lo = -a, hi = a;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (segment_area(a, mid) < target ? lo : hi) = mid;
    }
    // 3D beads need most of the drum at a random packing of ~0.3 (random
    // sequential addition jams at 0.38): start from the whole drum.
    double top = D == 3 ? a : hi;
    const double cell = 2 * rmax;
    const int nc = int(std::ceil(2 * R_ / cell)) + 1;
    const int ny = D == 3 ? std::max(1, int(sys_.box.length(1) / cell)) : 1;
    std::vector<std::vector<std::uint32_t>> grid(std::size_t(nc) * nc * ny);
    auto cell_of = [&](const Vec& x, int k) {
      if (D == 3 && k == 1) return std::min(ny - 1, int(x[1] / sys_.box.length(1) * ny));
      return std::clamp(int((x[k] + R_) / cell), 0, nc - 1);
    };
    auto key = [&](int ix, int iy, int iz) { return (std::size_t(iy) * nc + iz) * nc + ix; };
    for (std::size_t b = 0; b < n; ++b) {
      const double r = 0.5 * d_ * (1 + s_.beads.polydispersity * uniform(-1, 1));
      for (int attempt = 0;; ++attempt) {
        if (attempt > 0 && attempt % 2000 == 0) {
          if (top >= a && attempt >= 200000)
            throw std::runtime_error("tumbler: the drum is too full to place the beads at random "
                                     "(lower tumbler.fill_fraction or tumbler.packing_estimate)");
          top = std::min(a, top + 0.05 * a);
        }
        Vec x = Vec::Zero();
        do {
          x[0] = uniform(-a, a);
          x[vz] = uniform(-a, top);
        } while (x[0] * x[0] + x[vz] * x[vz] > (R_ - r) * (R_ - r));
        if constexpr (D == 3) x[1] = uniform(0, sys_.box.length(1));
        const int cx = cell_of(x, 0), cz = cell_of(x, vz), cy = D == 3 ? cell_of(x, 1) : 0;
        bool free = true;
        for (int dz = -1; dz <= 1 && free; ++dz)
          for (int dx = -1; dx <= 1 && free; ++dx)
            for (int dy = (D == 3 ? -1 : 0); dy <= (D == 3 ? 1 : 0) && free; ++dy) {
              const int ix = cx + dx, iz = cz + dz, iy = (cy + dy + ny) % ny;
              if (ix < 0 || iz < 0 || ix >= nc || iz >= nc) continue;
              for (std::uint32_t j : grid[key(ix, iy, iz)]) {
                Vec sep = x - sys_.p.x[j];
                sep += sys_.box.minimum_image_shift(sep);
                const double rs = r + sys_.p.radius[j];
                if (sep.squaredNorm() < rs * rs) { free = false; break; }
              }
            }
        if (!free) continue;
        grid[key(cx, cy, cz)].push_back(static_cast<std::uint32_t>(sys_.p.size()));
        sys_.p.add(x, r, bead_mass<D>(s_, r), BeadType::flowing, next_id_++);
        break;
      }
    }
    preparation_["placed_beads"] = n;
    preparation_["placement_top"] = top;
  }

  double mean_speed() const {
    double s = 0;
    std::size_t m = 0;
    for (std::size_t i = 0; i < sys_.p.size(); ++i)
      if (!sys_.p.is_wall(i)) s += sys_.p.v[i].norm(), ++m;
    return m ? s / double(m) : 0.0;
  }

  // The hybrid fill's first stage: the placed beads fall as hard spheres in
  // the drum at rest (event/edmd_deposit.hpp without the sticky floor, same
  // e, TC model at t_c), bouncing off the static wall beads, until the
  // incline's handover criterion (scene/hybrid_fill.hpp); the state is then
  // the DEM's, velocities as flown, the clock at the handover time. No bead
  // may have left the drum: every centre stays inside the circle of the wall
  // beads' centres (a bead cannot pass between two wall beads).
  void fill_event_driven() {
    EventDrivenFill fill;
    fill.deposit = {s_.contact.restitution, s_.contact.collision_time, s_.material.gravity};
    fill.deposit.sticky_floor = false;
    fill.max_time = s_.tumbler.settle_max_time;
    fill.bead_diameter = d_;
    fill.hooks = &hooks_;
    fill.progress_interval = s_.run.progress_interval;
    nlohmann::json record = granseg::fill_event_driven<D>(sys_.p, sys_.box, fill, sys_.time);
    const double rw = R_ + 0.5 * d_;
    std::size_t outside = 0;
    double farthest = 0;
    for (std::size_t i = 0; i < sys_.p.size(); ++i) {
      if (sys_.p.is_wall(i)) continue;
      const Vec u = sys_.p.x[i] - sys_.walls.centre;
      const double r = std::hypot(u[0], u[vz]);
      farthest = std::max(farthest, r);
      outside += r >= rw;
    }
    record["beads_outside_drum"] = outside;
    record["max_centre_radius_over_R"] = farthest / R_;
    preparation_["event_driven"] = std::move(record);
    if (outside > 0)
      throw std::runtime_error(fmt::format("event-driven fill: {} beads left the drum", outside));
  }

  // The beads fall under gravity in the drum at rest (the hybrid fill's DEM
  // stage starts at its handover time).
  void begin_settling() {
    sys_.gravity.setZero();
    sys_.gravity[vz] = -s_.material.gravity;
    sys_.walls.omega = 0.0;
    sys_.reset();
    Base::begin_settling();
  }

  void settle() {
    const bool settled = this->settle_until(
        s_.tumbler.settle_max_time, [&] { return mean_speed() < s_.tumbler.settle_speed; },
        [&] { return fmt::format("mean speed {:.3g} m/s", mean_speed()); });
    if (const std::string problem = sys_.health_check().problem; !problem.empty())
      throw std::runtime_error("tumbler settling: " + problem);
    this->record_settling();
    preparation_["settled"] = settled;
    preparation_["settle_mean_speed"] = mean_speed();
  }

  // The measure of small beads whose centres are within `radius` of x.
  double bed_measure_near(const Vec& x, double radius) const {
    double m = 0;
    for (std::size_t i = 0; i < sys_.p.size(); ++i) {
      if (sys_.p.type[i] != BeadType::flowing) continue;
      Vec sep = sys_.p.x[i] - x;
      sep += sys_.box.minimum_image_shift(sep);
      if (sep.squaredNorm() < radius * radius) m += Dim<D>::measure(sys_.p.radius[i]);
    }
    return m;
  }

  void release_tracers() {
    const auto& t = s_.tracers;
    const double rt = 0.5 * t.size_ratio * d_;
    const std::size_t count = tracer_count<D>(s_, sys_.p, rt);
    if (count == 0) return;
    std::vector<Vec> placed;
    const double probe = rt + 0.5 * d_;  // inside the bed: small beads fill this ball at half the packing
    const double need = 0.5 * packing() * Dim<D>::measure(probe) / (D == 2 ? 1.0 : 1.0);
    for (std::size_t n = 0; n < count; ++n) {
      Vec x = Vec::Zero();
      if (s_.tumbler.tracer_start == TracerStart::point) {
        x[0] = s_.tumbler.tracer_x;
        x[vz] = s_.tumbler.tracer_z;
        if constexpr (D == 3) x[1] = 0.5 * sys_.box.length(1);
      } else {
        const double a = R_ - rt - 0.5 * d_;
        bool ok = false;
        for (int attempt = 0; attempt < 100000 && !ok; ++attempt) {
          x[0] = uniform(-a, a);
          x[vz] = uniform(-a, a);
          if (x[0] * x[0] + x[vz] * x[vz] > a * a) continue;
          if constexpr (D == 3) x[1] = uniform(0, sys_.box.length(1));
          ok = true;
          for (const auto& y : placed) {
            Vec sep = x - y;
            sep += sys_.box.minimum_image_shift(sep);
            if (sep.squaredNorm() < 4 * rt * rt) ok = false;
          }
          if (ok) ok = bed_measure_near(x, probe) >= need;
        }
        if (!ok) throw std::runtime_error("tumbler: found no place for a tracer inside the settled bed");
      }
      placed.push_back(x);
    }
    const std::size_t removed = this->make_room_for_tracers(placed, rt);
    for (const auto& y : placed) sys_.p.add(y, rt, bead_mass<D>(s_, rt), BeadType::tracer, next_id_++);
    sys_.reset();
    preparation_["tracers_released"] = count;
    preparation_["beads_removed_for_tracers"] = removed;
    nlohmann::json starts = nlohmann::json::array();
    for (const auto& y : placed) starts.push_back({y[0], y[vz]});
    preparation_["tracer_start_xz"] = starts;
  }

  void sample();
  std::string progress_detail() const {
    std::string detail = fmt::format("turn {:.2f}", sys_.time / period());
    if (!flow_.tracers.empty()) {
      const Vec u = sys_.p.x[flow_.tracers[0]] - sys_.walls.centre;
      detail += fmt::format(" | tracer r/R = {:.3f}", std::hypot(u[0], u[vz]) / R_);
    }
    return detail;
  }
};

template <class Sys>
TumblerFillResult Tumbler<Sys>::bed() const {
  const auto& p = sys_.p;
  const double bin = s_.run.profile_bin * d_;
  const std::size_t nb = static_cast<std::size_t>(std::ceil(2 * R_ / bin));
  const Vec c = sys_.walls.centre;
  std::vector<double> vol(nb, 0.0), zc(nb), phi(nb);
  TumblerFillResult r;
  double speed = 0;
  const double rw = R_ + 0.5 * d_;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.is_wall(i)) {
      ++r.wall_beads;
      continue;
    }
    ++r.beads;
    speed += p.v[i].norm();
    const Vec u = p.x[i] - c;
    const double centre = std::hypot(u[0], u[vz]);
    r.max_extent_over_R = std::max(r.max_extent_over_R, (centre + p.radius[i]) / R_);
    r.beads_outside_drum += centre >= rw;
    const double z = u[vz] + R_, rad = p.radius[i];  // from the drum's lowest point
    const auto b0 = static_cast<std::size_t>(std::max(0.0, std::floor((z - rad) / bin)));
    const auto b1 = std::min(nb - 1, static_cast<std::size_t>(std::max(0.0, std::floor((z + rad) / bin))));
    for (std::size_t b = b0; b <= b1; ++b) vol[b] += volume_in_slab<D>(rad, z, b * bin, (b + 1) * bin);
  }
  for (std::size_t b = 0; b < nb; ++b) {
    zc[b] = (b + 0.5) * bin;
    const double inner = (segment_area(R_, (b + 1) * bin - R_) - segment_area(R_, b * bin - R_)) * depth();
    phi[b] = vol[b] / inner;
  }
  const FreeSurface fs = free_surface_height(zc, phi, d_);
  r.preparation = preparation_;
  r.fill_level = fs.h_max;
  r.fill_level_d = fs.h_max_d;
  r.surface_height_d = (fs.h_max - R_) / d_;
  r.packing_fraction = fs.bulk;
  r.mean_speed = r.beads ? speed / double(r.beads) : 0.0;
  return r;
}

template <class Sys>
void Tumbler<Sys>::sample() {
  this->check_health("rotation");
  refresh_tracers();
  const auto& p = sys_.p;
  auto& fs = flow_.samples;
  fs.t.push_back(sys_.time);
  const Vec c = sys_.walls.centre;
  for (std::size_t k = 0; k < flow_.tracers.size(); ++k) {
    const Vec u = sys_.unwrapped(flow_.tracers[k]);
    std::array<double, 3> xyz{u[0] - c[0], 0.0, u[vz] - c[vz]};
    if constexpr (D == 3) xyz[1] = u[1];
    fs.tracer_xyz[k].push_back(xyz);
  }
  fs.kinetic_energy.push_back(sys_.kinetic_energy());
  const EnergyBalance balance = with_wall_work(flow_.energy.balance(sys_.energy_state(), sys_.energy_dissipated()),
                                               sys_.walls.work - flow_.wall_work0);
  fs.energy_residual.push_back(balance.relative_residual);
  if (const std::string gain = energy_gain_diagnostic(balance); !gain.empty())
    throw std::runtime_error(fmt::format("rotation step {} (t = {:.6g} s): {}", sys_.steps, sys_.time, gain));
  if (sys_.time >= s_.tumbler.map_after_turns * period() - 0.5 * sys_.dt) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.type[i] != BeadType::flowing) continue;
      flow_.map.add(p.x[i][0] - c[0], p.x[i][vz] - c[vz], p.v[i][0], p.v[i][vz], Dim<D>::measure(p.radius[i]));
    }
    flow_.map.end_sample();
  }
}

template <class Sys>
void Tumbler<Sys>::begin_flow() {
  start_rotation();
  this->start_flow_state();
  flow_.wall_work0 = sys_.walls.work;
  flow_.map = VelocityMap(R_ + d_, s_.tumbler.map_bins);
  this->first_sample();
}

template <class Sys>
RunOutput Tumbler<Sys>::flow() {
  auto& fs = flow_.samples;
  const double wall = this->run_flow("rotation");
  const auto& p = sys_.p;

  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  const std::size_t ns = fs.t.size();
  nlohmann::json js;
  Table tracer_table{D == 3 ? std::vector<std::string>{"t", "tracer", "x", "y", "z", "r", "r_over_R"}
                            : std::vector<std::string>{"t", "tracer", "x", "z", "r", "r_over_R"}, {}};
  Table passage_table{{"tracer", "passage", "t", "turns", "R_ti", "R_ti_over_R", "kept"}, {}};
  nlohmann::json jt = nlohmann::json::array();
  const VelocityMap& map = flow_.map;
  const SurfaceAnalysis sa = analyse_surface(map, R_, depth());  // also where each tracer flows in the layer
  for (std::size_t k = 0; k < flow_.tracers.size(); ++k) {
    std::vector<double> x(ns), z(ns);
    for (std::size_t m = 0; m < ns; ++m) {
      const auto& q = fs.tracer_xyz[k][m];
      x[m] = q[0], z[m] = q[2];
      const double r = std::hypot(q[0], q[2]);
      if constexpr (D == 3) tracer_table.rows.push_back({fs.t[m], double(flow_.tracer_ids[k]), q[0], q[1], q[2], r, r / R_});
      else tracer_table.rows.push_back({fs.t[m], double(flow_.tracer_ids[k]), q[0], q[2], r, r / R_});
    }
    const auto passages = static_zone_passages(fs.t, x, z, sys_.walls.omega);
    std::vector<double> radii;
    for (const auto& ps : passages) radii.push_back(ps.radius);
    const RadialPosition rp = radial_position(radii);
    for (std::size_t i = 0; i < passages.size(); ++i)
      passage_table.rows.push_back({double(flow_.tracer_ids[k]), double(i), passages[i].t, passages[i].t / period(),
                                    passages[i].radius, passages[i].radius / R_, i >= rp.transient ? 1.0 : 0.0});
    const double dt_ = 2 * p.radius[flow_.tracers[k]];
    nlohmann::json one = {{"id", flow_.tracer_ids[k]},
                          {"diameter", dt_},
                          {"size_ratio", dt_ / d_},
                          {"R_t", num(rp.mean)},
                          {"R_t_std", num(rp.stddev)},
                          {"R_t_over_R", num(rp.mean / R_)},
                          {"R_t_std_over_R", num(rp.stddev / R_)},
                          {"periphery_R_t_over_R", (R_ - 0.5 * dt_) / R_},
                          {"passages", rp.passages},
                          {"transient_passages", rp.transient},
                          {"kept_passages", rp.kept},
                          {"converged", rp.converged},
                          {"convergence_time", rp.transient < passages.size() ? num(passages[rp.transient].t) : nullptr}};
    // Where it flows in the layer, once converged (a tracer still migrating has no place yet).
    const auto crossings = flowing_layer_crossings(fs.t, x, z, sa.height_at_axis, sa.angle_deg,
                                                   sa.flowing_layer_thickness, sys_.walls.omega);
    const LayerPlace lp = layer_place(crossings, rp.converged ? passages[rp.transient].t : INFINITY,
                                      sa.flowing_layer_thickness, dt_);
    one.update({{"layer_crossings", lp.crossings},
                {"layer_depth_d", num(lp.depth / d_)},
                {"layer_depth_std_d", num(lp.depth_std / d_)},
                {"layer_top_gap_d", num(lp.top_gap / d_)},
                {"layer_bottom_gap_d", num(lp.bottom_gap / d_)}});
    jt.push_back(one);
    if (k == 0) {
      js["R_t"] = one["R_t"];
      js["R_t_std"] = one["R_t_std"];
      js["R_t_over_R"] = one["R_t_over_R"];
      js["R_t_std_over_R"] = one["R_t_std_over_R"];
      js["passages"] = rp.passages;
      js["kept_passages"] = rp.kept;
      js["converged"] = rp.converged;
    }
  }
  js["tracers"] = jt;
  js["R"] = R_;
  js["revolutions"] = sys_.time / period();
  js["rpm"] = s_.tumbler.rpm;

  // Maps, surface, flowing layer, streamlines.
  js["map_samples"] = map.samples;
  js["flowing_layer_thickness"] = num(sa.flowing_layer_thickness);
  js["flowing_layer_thickness_d"] = num(sa.flowing_layer_thickness / d_);
  js["surface_angle_deg"] = num(sa.angle_deg);
  js["surface_curvature_R"] = num(sa.curvature_R);
  js["surface_rms_deviation_over_R"] = num(sa.rms_deviation / R_);
  js["surface_height_at_axis"] = num(sa.height_at_axis);
  js["surface_speed"] = num(sa.surface_speed);
  js["bulk_packing_fraction"] = num(sa.bulk_packing);
  const double w = sys_.walls.omega;
  Table map_table{{"x", "z", "count", "packing_fraction", "vx", "vz", "speed", "vx_rotating", "vz_rotating"}, {}};
  for (int iz = 0; iz < map.bins; ++iz)
    for (int ix = 0; ix < map.bins; ++ix) {
      const double x = map.centre(ix), z = map.centre(iz);
      double vx = std::numeric_limits<double>::quiet_NaN(), vzv = vx;
      map.velocity(ix, iz, vx, vzv);
      map_table.rows.push_back({x, z, map.count[std::size_t(iz) * map.bins + ix], map.packing(ix, iz, depth()), vx,
                                vzv, std::hypot(vx, vzv), vx + w * z, vzv - w * x});
    }
  std::vector<std::array<double, 2>> starts;
  for (int k = 1; k <= 9; ++k) starts.push_back({0.0, -0.1 * k * R_});
  const auto lines = streamlines(map, starts, 4 * std::numbers::pi * R_);
  Table stream_table{{"line", "start_r_over_R", "point", "x", "z"}, {}};
  for (std::size_t l = 0; l < lines.size(); ++l)
    for (std::size_t m = 0; m < lines[l].size(); ++m)
      stream_table.rows.push_back({double(l), 0.1 * double(l + 1), double(m), lines[l][m][0], lines[l][m][1]});
  Table surface_table{{"x", "z"}, {}};
  for (const auto& q : sa.points) surface_table.rows.push_back({q[0], q[1]});
  Table normal_table{{"depth", "u_along_surface", "packing_fraction"}, {}};
  for (const auto& q : sa.normal_profile) normal_table.rows.push_back({q[0], q[1], q[2]});

  js["steps"] = flow_.step;
  js["time_step"] = sys_.dt;
  js["particles"] = p.size();
  js["flowing_beads"] = flow_.flowing;
  js["wall_beads"] = flow_.walls;
  js["tracer_count"] = flow_.tracers.size();
  js["wall_seconds"] = wall;
  js["particle_steps_per_second"] = double(p.size()) * double(flow_.step) / std::max(1e-9, wall);
  js["neighbour_rebuilds"] = sys_.rebuilds() - flow_.builds0;
  js["resumed_at_steps"] = flow_.resumed_at;
  js["largest_overlap"] = this->overlap_summary();
  js["energy"] = to_json(with_wall_work(flow_.energy.balance(sys_.energy_state(), sys_.energy_dissipated()),
                                        sys_.walls.work - flow_.wall_work0));
  js["preparation"] = preparation_;

  Table series{{"t", "kinetic_energy", "energy_relative_residual"}, {}};
  for (std::size_t m = 0; m < ns; ++m) series.rows.push_back({fs.t[m], fs.kinetic_energy[m], fs.energy_residual[m]});

  RunOutput out;
  out.summary = std::move(js);
  out.tables.push_back({"tracers", std::move(tracer_table)});
  out.tables.push_back({"passages", std::move(passage_table)});
  out.tables.push_back({"velocity_map", std::move(map_table)});
  out.tables.push_back({"streamlines", std::move(stream_table)});
  out.tables.push_back({"surface", std::move(surface_table)});
  out.tables.push_back({"normal_profile", std::move(normal_table)});
  out.tables.push_back({"flow", std::move(series)});
  return out;
}

}  // namespace

RunOutput run_tumbler(const SceneDescription& s, const RunHooks& hooks, std::span<const std::byte> resume_from) {
  return dispatch_system<RotatingWalls>(s, [&]<class Sys>() {
    Tumbler<Sys> scene(s, hooks);
    return scene.run(resume_from);
  });
}

TumblerFillResult fill_tumbler(const SceneDescription& s) {
  return dispatch_system<RotatingWalls>(s, [&]<class Sys>() {
    RunHooks none;
    Tumbler<Sys> scene(s, none);
    return scene.prepared_bed();
  });
}

FlowTiming time_tumbler_flow(const SceneDescription& s, std::uint64_t warmup, std::uint64_t steps) {
  return dispatch_system<RotatingWalls>(s, [&]<class Sys>() {
    RunHooks none;
    Tumbler<Sys> scene(s, none);
    scene.prepare();
    return scene.time_flow(warmup, steps);
  });
}

}  // namespace granseg
