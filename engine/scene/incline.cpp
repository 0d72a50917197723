#include "scene/incline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "io/input_error.hpp"
#include "observables/energy_audit.hpp"
#include "observables/series_analysis.hpp"
#include "scene/dispatch.hpp"
#include "scene/flow_scene.hpp"
#include "scene/hybrid_fill.hpp"
#include "scene/planned_size.hpp"
#include "scene/model_factory.hpp"
#include "scene/scene_common.hpp"
#include "scene/state_exchange.hpp"

namespace granseg {
namespace {

// Hybrid fill (incline.fill = "hybrid"): the handover criterion and its
// measurements are in scene/hybrid_fill.hpp (kHandoverRate, kHandoverWindow).

template <int D>
double horizontal_area(const Box<D>& box) {
  double a = 1.0;
  for (int k = 0; k < D - 1; ++k) a *= box.length(k);
  return a;  // 2D: a length
}


// Samples of the flow: tracer positions, the mean velocity, depth profiles.
template <int D>
struct FlowSamples {
  std::vector<double> t, mean_vx, kinetic_energy;
  std::vector<double> energy_residual;  // relative residual of the energy audit since the flow began
  std::vector<std::vector<std::array<double, 3>>> tracer_xyz;  // [tracer][sample]
  std::vector<std::vector<double>> volume, mobile_volume, vx_volume;  // [sample][bin]

  template <class Self, class Ar>
  static void archive_fields(Self& s, Ar& ar) {
    ar(s.t, s.mean_vx, s.kinetic_energy, s.energy_residual, s.tracer_xyz, s.volume, s.mobile_volume, s.vx_volume);
  }
};

// The flow phase between two steps, beside the DEM state: what a checkpoint
// holds to continue the flow exactly (the energy audit begun when the slope
// is set).
template <int D>
struct FlowState : FlowProgress {
  double wall_cover = 0.0;  // base cover at the start of the flow
  FlowSamples<D> samples;

  template <class Self, class Ar>
  static void archive_fields(Self& s, Ar& ar) {
    ar(s.step, s.tracers, s.tracer_ids, s.seen_order, s.walls, s.flowing, s.wall_cover, s.builds0, s.wall_seconds,
       s.resumed_at, s.energy);
    ar.section("FlowSamples");
    ar(s.samples);
  }
};

template <class Sys>
class Incline : public FlowScene<Incline<Sys>, Sys, FlowState<Sys::dimension>> {
  using Base = FlowScene<Incline<Sys>, Sys, FlowState<Sys::dimension>>;
  friend Base;
  using Base::s_, Base::hooks_, Base::sys_, Base::next_id_, Base::preparation_, Base::flow_;
  using Base::total_steps, Base::steps_per, Base::uniform, Base::refresh_tracers;

 public:
  static constexpr int D = Sys::dimension;
  using Vec = typename Sys::Vec;

  Incline(const SceneDescription& s, const RunHooks& hooks) : Base(s, hooks) {
    configure_contact(sys_, s);
    sys_.sort_every_builds = 20;
    d_ = s.beads.diameter;
  }

  void prepare() {
    if (!s_.initial.lammps_data.empty()) {
      {  // the file's records are freed before the pair list is built: they would set the peak memory
        const auto data = read_lammps_data(s_.initial.lammps_data);
        from_lammps_data<D>(data, s_, s_.initial.lammps_data, sys_.p, sys_.box);
      }
      sys_.sticky_plane = true;
      sys_.reset();
      check_initial_overlaps();
    } else {
      make_box();
      place_beads_at_random();
      preparation_["fill"] = s_.incline.fill == InclineFill::hybrid ? "hybrid" : "dem";
      if (s_.incline.fill == InclineFill::hybrid) fill_event_driven();
      begin_settling();
      settle();
    }
    release_tracers_unless_given();
  }

  // The rest of prepare() when resumed from a settling checkpoint: the
  // settling to its end, then the tracers.
  void finish_preparation() {
    settle();
    release_tracers_unless_given();
  }

  // The flow: begin_flow() tilts and takes the first sample (and snapshot and
  // checkpoint); flow() runs it to the end and analyses it. After restore()
  // from a checkpoint, flow() continues where the checkpoint was taken.
  void begin_flow();
  RunOutput flow();

  LammpsData state() const { return to_lammps_data<D>(sys_.p, sys_.box, s_, "granseg incline state"); }

  // The prepared bed's packing profile (every bead, base included, as the
  // flow's profiles) and its free surface.
  InclineFillResult bed() const {
    const auto& p = sys_.p;
    const double bin = s_.run.profile_bin * d_;
    std::vector<double> vol;
    InclineFillResult r;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double z = p.x[i][D - 1], rad = p.radius[i];
      const auto b0 = static_cast<std::size_t>(std::max(0.0, std::floor((z - rad) / bin)));
      const auto b1 = static_cast<std::size_t>(std::max(0.0, std::floor((z + rad) / bin)));
      if (b1 >= vol.size()) vol.resize(b1 + 1, 0.0);
      for (std::size_t b = b0; b <= b1; ++b) vol[b] += volume_in_slab<D>(rad, z, b * bin, (b + 1) * bin);
      r.base_beads += p.is_wall(i);
    }
    std::vector<double> zc(vol.size()), phi(vol.size());
    for (std::size_t b = 0; b < vol.size(); ++b) {
      zc[b] = (b + 0.5) * bin;
      phi[b] = vol[b] / (horizontal_area<D>(sys_.box) * bin);
    }
    const FreeSurface fs = free_surface_height(zc, phi, d_);
    r.preparation = preparation_;
    r.beads = p.size();
    r.h_max = fs.h_max;
    r.h_max_d = fs.h_max_d;
    r.packing_fraction = fs.bulk;
    r.kinetic_energy_per_bead = mobile_kinetic_energy_per_bead();
    return r;
  }

  FlowTiming time_flow(std::uint64_t warmup, std::uint64_t steps) {
    tilt();
    return time_steps(sys_, warmup, steps);
  }

 private:
  static constexpr const char* checkpoint_section = "Incline";
  template <class Self, class Ar>
  static void archive_scene_fields(Self& s, Ar& ar) { ar(s.next_id_); }

  double d_ = 0;

  void sample();
  std::string progress_detail() const {
    if (flow_.tracers.empty()) return "";
    return "tracer z = " + std::to_string(sys_.p.x[flow_.tracers[0]][D - 1]) + " m";
  }

  void make_box() {
    sys_.box.lo.setZero();
    sys_.box.hi.setZero();
    sys_.box.hi[0] = s_.incline.length * d_;
    sys_.box.periodic[0] = true;
    if constexpr (D == 3) {
      sys_.box.hi[1] = s_.incline.width * d_;
      sys_.box.periodic[1] = true;
    }
  }

  // After sys_.reset(): every overlapping pair is in the pair list. Overlaps
  // larger than 1% of the smaller diameter mean a broken state.
  void check_initial_overlaps() const {
    const auto& p = sys_.p;
    for (const auto* block : {&sys_.pairs.small, &sys_.pairs.large})
      for (const auto& pr : block->pairs) {
        const Vec dx = p.x[pr.i] - (p.x[pr.j] + sys_.pairs.images.shift[pr.image]);
        const double overlap = p.radius[pr.i] + p.radius[pr.j] - dx.norm();
        const double allowed = 0.02 * std::min(p.radius[pr.i], p.radius[pr.j]);
        if (overlap > allowed)
          throw InputError(s_.initial.lammps_data, "initial.lammps_data",
                           "atoms " + std::to_string(p.id[pr.i]) + " and " + std::to_string(p.id[pr.j]) +
                               " overlap by " + std::to_string(overlap) + " m; allowed at most 1% of the smaller diameter");
      }
  }

  std::size_t bed_bead_count() const { return planned_incline_bed(s_, horizontal_area<D>(sys_.box)); }

  // Random sequential placement without overlaps in a box of fill_height_factor
  // times the target thickness (raised when it is too full to place a bead).
  void place_beads_at_random() {
    const std::size_t n = bed_bead_count();
    const double rmax = 0.5 * d_ * (1 + s_.beads.polydispersity);
    double height = std::max(s_.incline.fill_height_factor * s_.incline.thickness, 4 * rmax);
    const double cell = 2 * rmax;
    std::array<int, D> nc{};
    for (int k = 0; k < D - 1; ++k) nc[k] = std::max(1, int(sys_.box.length(k) / cell));
    auto cell_of = [&](const Vec& x, int k) {
      if (k == D - 1) return int(x[k] / cell);
      return std::min(nc[k] - 1, int(x[k] / sys_.box.length(k) * nc[k]));
    };
    std::vector<std::vector<std::uint32_t>> grid;
    auto key = [&](std::array<int, D> c) {
      std::size_t idx = c[D - 1];
      for (int k = D - 2; k >= 0; --k) idx = idx * nc[k] + c[k];
      return idx;
    };
    auto ensure = [&](std::size_t idx) { if (idx >= grid.size()) grid.resize(idx + 1); };
    for (std::size_t b = 0; b < n; ++b) {
      const double r = 0.5 * d_ * (1 + s_.beads.polydispersity * uniform(-1, 1));
      for (int attempt = 0;; ++attempt) {
        if (attempt > 0 && attempt % 2000 == 0) height *= 1.1;
        Vec x;
        for (int k = 0; k < D - 1; ++k) x[k] = uniform(0, sys_.box.length(k));
        x[D - 1] = uniform(r, height - r);
        std::array<int, D> c;
        for (int k = 0; k < D; ++k) c[k] = cell_of(x, k);
        bool free = true;
        for (int st = 0; st < (D == 2 ? 9 : 27) && free; ++st) {
          std::array<int, D> cn;
          int rest = st;
          for (int k = 0; k < D; ++k, rest /= 3) cn[k] = c[k] + rest % 3 - 1;
          if (cn[D - 1] < 0) continue;
          for (int k = 0; k < D - 1; ++k) cn[k] = (cn[k] + nc[k]) % nc[k];
          const std::size_t idx = key(cn);
          if (idx >= grid.size()) continue;
          for (std::uint32_t j : grid[idx]) {
            Vec dx = x - sys_.p.x[j];
            dx += sys_.box.minimum_image_shift(dx);
            const double rs = r + sys_.p.radius[j];
            if (dx.squaredNorm() < rs * rs) { free = false; break; }
          }
        }
        if (!free) continue;
        const std::size_t idx = key(c);
        ensure(idx);
        grid[idx].push_back(static_cast<std::uint32_t>(sys_.p.size()));
        sys_.p.add(x, r, bead_mass<D>(s_, r), BeadType::flowing, next_id_++);
        break;
      }
    }
    preparation_["placed_beads"] = n;
    preparation_["placement_height"] = height;
  }

  double mobile_kinetic_energy_per_bead() const {
    std::size_t mobile = 0;
    for (std::size_t i = 0; i < sys_.p.size(); ++i) mobile += !sys_.p.is_wall(i);
    return mobile ? sys_.kinetic_energy() / double(mobile) : 0.0;
  }

  // The hybrid fill's first stage: the placed beads fall as hard spheres onto
  // the sticky floor (event/edmd_deposit.hpp, same e, TC model at t_c) until
  // the handover criterion (scene/hybrid_fill.hpp); the state is then the
  // DEM's, velocities as flown, frozen beads as wall beads, the clock at the
  // handover time.
  void fill_event_driven() {
    EventDrivenFill fill;
    fill.deposit = {s_.contact.restitution, s_.contact.collision_time, s_.material.gravity};
    fill.max_time = s_.incline.settle_max_time;
    fill.bead_diameter = d_;
    fill.hooks = &hooks_;
    fill.progress_interval = s_.run.progress_interval;
    preparation_["event_driven"] = granseg::fill_event_driven<D>(sys_.p, sys_.box, fill, sys_.time);
  }

  // Falls under vertical gravity on the sticky plane until the kinetic energy
  // per mobile bead is below incline.settle_kinetic_energy (not before 0.1 s
  // from the placement; the hybrid fill's DEM stage starts at its handover time).
  void begin_settling() {
    sys_.gravity.setZero();
    sys_.gravity[D - 1] = -s_.material.gravity;
    sys_.sticky_plane = true;
    sys_.reset();
    Base::begin_settling();
  }

  void settle() {
    const bool settled = this->settle_until(
        s_.incline.settle_max_time,
        [&] { return mobile_kinetic_energy_per_bead() < s_.incline.settle_kinetic_energy; }, [] { return std::string(); });
    this->record_settling();
    preparation_["settled"] = settled;
    preparation_["settle_steps"] = sys_.steps;
    preparation_["settle_kinetic_energy_per_bead"] = mobile_kinetic_energy_per_bead();
  }

  // A LAMMPS data file may give the tracers; otherwise they are released now.
  void release_tracers_unless_given() {
    bool has_tracers = false;
    for (int t : sys_.p.type) has_tracers |= t == BeadType::tracer;
    if (!has_tracers) release_tracers();
  }

  double top_of_flowing(const Vec& axis_point, double radius) const {
    // Highest bead top within a horizontal distance `radius` of the point.
    double top = 0.0;
    for (std::size_t i = 0; i < sys_.p.size(); ++i) {
      if (sys_.p.type[i] == BeadType::wall) continue;
      Vec dx = sys_.p.x[i] - axis_point;
      dx[D - 1] = 0.0;
      dx += sys_.box.minimum_image_shift(dx);
      if (dx.squaredNorm() < radius * radius) top = std::max(top, sys_.p.x[i][D - 1] + sys_.p.radius[i]);
    }
    return top;
  }

  double base_top() const {
    double top = 0.0;
    for (std::size_t i = 0; i < sys_.p.size(); ++i)
      if (sys_.p.type[i] == BeadType::wall) top = std::max(top, sys_.p.x[i][D - 1] + sys_.p.radius[i]);
    return top;
  }

  void release_tracers() {
    const auto& t = s_.tracers;
    const double rt = 0.5 * t.size_ratio * d_;
    const std::size_t count = tracer_count<D>(s_, sys_.p, rt);
    if (count == 0) return;
    const double z_base = base_top();
    std::vector<Vec> placed;
    auto clear_of_tracers = [&](const Vec& x) {
      for (const auto& y : placed) {
        Vec dx = x - y;
        dx += sys_.box.minimum_image_shift(dx);
        if (dx.squaredNorm() < 4 * rt * rt) return false;
      }
      return true;
    };
    for (std::size_t n = 0; n < count; ++n) {
      Vec x;
      bool ok = false;
      for (int attempt = 0; attempt < 1000 && !ok; ++attempt) {
        for (int k = 0; k < D - 1; ++k) x[k] = uniform(0, sys_.box.length(k));
        const double surface = top_of_flowing(x, rt + d_);
        switch (t.release) {
          case TracerRelease::surface: x[D - 1] = surface + rt + 0.05 * d_; break;
          case TracerRelease::bottom: x[D - 1] = z_base + rt + 0.01 * d_; break;
          case TracerRelease::random: x[D - 1] = uniform(z_base + rt, std::max(z_base + rt, surface - rt)); break;
        }
        ok = clear_of_tracers(x);
      }
      if (!ok) {  // crowded: stack above the highest tracer
        double zmax = 0;
        for (const auto& y : placed) zmax = std::max(zmax, y[D - 1]);
        x[D - 1] = zmax + 2 * rt + 0.05 * d_;
      }
      placed.push_back(x);
    }
    // Flowing beads overlapping a tracer make room.
    const std::size_t removed = this->make_room_for_tracers(placed, rt);
    std::int64_t id = 0;
    for (auto v : sys_.p.id) id = std::max(id, v);
    for (const auto& y : placed) sys_.p.add(y, rt, bead_mass<D>(s_, rt), BeadType::tracer, ++id);
    sys_.reset();
    preparation_["tracers_released"] = count;
    preparation_["beads_removed_for_tracers"] = removed;
  }

  void tilt() {
    const double th = s_.slope_deg * std::numbers::pi / 180.0;
    sys_.gravity.setZero();
    sys_.gravity[0] = s_.material.gravity * std::sin(th);
    sys_.gravity[D - 1] = -s_.material.gravity * std::cos(th);
    sys_.sticky_plane = true;  // a flowing bead that reaches z = 0 would stick, as during the deposit
    sys_.time = 0.0;
    sys_.steps = 0;
  }

  // incline.start_surface_velocity > 0: v_x = u_s [1 - (1 - z/h)^(3/2)] for
  // every moving bead (the steady profile of a thick bed, Silbert et al.,
  // Phys. Rev. E 64, 051302 (2001)); the other components and the spins
  // keep the settled bed's residual motion.
  void start_bagnold_profile() {
    const double us = s_.incline.start_surface_velocity;
    if (us == 0.0) return;
    auto& p = sys_.p;
    double h = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!p.is_wall(i)) h = std::max(h, p.x[i][D - 1] + p.radius[i]);
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!p.is_wall(i)) {
        const double depth = std::clamp(1.0 - p.x[i][D - 1] / h, 0.0, 1.0);
        p.v[i][0] = us * (1.0 - depth * std::sqrt(depth));
      }
    sys_.reset();  // forces and the step's prediction anew (the tangential springs start from zero)
  }
};

}  // namespace

namespace {

template <class Sys>
void Incline<Sys>::sample() {
  this->check_health("flow");
  refresh_tracers();
  const auto& p = sys_.p;
  auto& fs = flow_.samples;
  const double bin = s_.run.profile_bin * d_;
  fs.t.push_back(sys_.time);
  for (std::size_t k = 0; k < flow_.tracers.size(); ++k) {
    const Vec u = sys_.unwrapped(flow_.tracers[k]);
    std::array<double, 3> xyz{};
    xyz[0] = u[0];
    xyz[2] = u[D - 1];
    if constexpr (D == 3) xyz[1] = u[1];
    fs.tracer_xyz[k].push_back(xyz);
  }
  double vx = 0.0;
  std::size_t nflow = 0;
  std::vector<double> vol, mvol, vxvol;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double z = p.x[i][D - 1], r = p.radius[i];
    if (p.type[i] == BeadType::flowing) vx += p.v[i][0], ++nflow;
    const std::size_t b0 = static_cast<std::size_t>(std::max(0.0, std::floor((z - r) / bin)));
    const std::size_t b1 = static_cast<std::size_t>(std::max(0.0, std::floor((z + r) / bin)));
    if (b1 >= vol.size()) vol.resize(b1 + 1, 0.0), mvol.resize(b1 + 1, 0.0), vxvol.resize(b1 + 1, 0.0);
    for (std::size_t b = b0; b <= b1; ++b) {
      const double v = volume_in_slab<D>(r, z, b * bin, (b + 1) * bin);
      vol[b] += v;
      if (!p.is_wall(i)) mvol[b] += v, vxvol[b] += v * p.v[i][0];
    }
  }
  fs.mean_vx.push_back(nflow ? vx / double(nflow) : 0.0);
  fs.kinetic_energy.push_back(sys_.kinetic_energy());
  const EnergyBalance balance = flow_.energy.balance(sys_.energy_state(), sys_.energy_dissipated());
  fs.energy_residual.push_back(balance.relative_residual);
  if (const std::string gain = energy_gain_diagnostic(balance); !gain.empty())
    throw std::runtime_error(fmt::format("flow step {} (t = {:.6g} s): {}", sys_.steps, sys_.time, gain));
  fs.volume.push_back(std::move(vol));
  fs.mobile_volume.push_back(std::move(mvol));
  fs.vx_volume.push_back(std::move(vxvol));
}

template <class Sys>
void Incline<Sys>::begin_flow() {
  tilt();
  start_bagnold_profile();
  this->start_flow_state();
  const auto& p = sys_.p;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.type[i] == BeadType::wall)
      flow_.wall_cover += D == 3 ? std::numbers::pi * p.radius[i] * p.radius[i] : 2 * p.radius[i];
  this->first_sample();
}

template <class Sys>
RunOutput Incline<Sys>::flow() {
  auto& p = sys_.p;
  const double bin = s_.run.profile_bin * d_;
  const double area = horizontal_area<D>(sys_.box);
  auto& fs = flow_.samples;
  auto& tracers = flow_.tracers;
  const auto& tracer_ids = flow_.tracer_ids;

  const std::uint64_t total = total_steps();
  const double wall = this->run_flow("flow");

  // Steady flow: MSER-5 truncation of the mean-velocity series.
  const std::size_t k0 = mser_truncation(fs.mean_vx);
  const std::size_t ns = fs.t.size();
  const auto vstat = mean_std(std::span(fs.mean_vx).subspan(k0));

  std::size_t nbins = 0;
  for (std::size_t k = k0; k < ns; ++k) nbins = std::max(nbins, fs.volume[k].size());
  std::vector<double> zc(nbins), phi(nbins, 0.0), vxp(nbins, 0.0), mv(nbins, 0.0);
  for (std::size_t k = k0; k < ns; ++k)
    for (std::size_t b = 0; b < fs.volume[k].size(); ++b) {
      phi[b] += fs.volume[k][b];
      mv[b] += fs.mobile_volume[k][b];
      vxp[b] += fs.vx_volume[k][b];
    }
  Table profiles{{"z", "z_over_d", "packing_fraction", "vx"}, {}};
  for (std::size_t b = 0; b < nbins; ++b) {
    zc[b] = (b + 0.5) * bin;
    phi[b] /= double(ns - k0) * area * bin;
    const double vx = mv[b] > 0 ? vxp[b] / mv[b] : std::numeric_limits<double>::quiet_NaN();
    profiles.rows.push_back({zc[b], zc[b] / d_, phi[b], vx});
  }
  const FreeSurface surface = free_surface_height(zc, phi, d_);

  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  auto opt = [&](const std::optional<double>& v) { return v ? num(*v) : nlohmann::json(nullptr); };
  nlohmann::json js;
  js["h_max"] = num(surface.h_max);
  js["h_max_d"] = num(surface.h_max / d_);
  js["bulk_packing_fraction"] = num(surface.bulk);
  js["mean_velocity"] = num(vstat.mean);
  js["mean_velocity_std"] = num(vstat.stddev);
  js["flow_transient_end_time"] = fs.t.empty() ? 0.0 : fs.t[std::min(k0, ns - 1)];

  Table tracer_table{D == 3 ? std::vector<std::string>{"t", "tracer", "x", "y", "z"}
                            : std::vector<std::string>{"t", "tracer", "x", "z"}, {}};
  nlohmann::json jt = nlohmann::json::array();
  std::vector<double> depths;
  for (std::size_t k = 0; k < tracers.size(); ++k) {
    std::vector<double> x(ns), z(ns);
    for (std::size_t m = 0; m < ns; ++m) {
      x[m] = fs.tracer_xyz[k][m][0];
      z[m] = fs.tracer_xyz[k][m][2];
      const auto& q = fs.tracer_xyz[k][m];
      if constexpr (D == 3) tracer_table.rows.push_back({fs.t[m], double(tracer_ids[k]), q[0], q[1], q[2]});
      else tracer_table.rows.push_back({fs.t[m], double(tracer_ids[k]), q[0], q[2]});
    }
    const TracerMigration mig = analyse_tracer(fs.t, x, z, d_);
    depths.push_back(mig.h);
    jt.push_back({{"id", tracer_ids[k]},
                  {"diameter", 2 * p.radius[tracers[k]]},
                  {"size_ratio", 2 * p.radius[tracers[k]] / d_},
                  {"z_release", num(mig.z_release)},
                  {"h", num(mig.h)},
                  {"h_std", num(mig.h_std)},
                  {"h_over_h_max", num(mig.h / surface.h_max)},
                  {"h_samples", mig.h_samples},
                  {"drift", num(mig.drift)},
                  {"converged", mig.converged},
                  {"transient_end_time", num(mig.transient_end_time)},
                  {"migrated", mig.migrated},
                  {"v_sink", opt(mig.v_sink)},
                  {"v_sink_stderr", opt(mig.v_sink_stderr)},
                  {"settling_time", opt(mig.settling_time)},
                  {"settling_distance_d", opt(mig.settling_distance_d)}});
  }
  js["tracers"] = jt;
  if (depths.size() > 1) {
    const auto ds = mean_std(depths);
    js["tracer_depths"] = {{"count", ds.n}, {"mean", num(ds.mean)}, {"std", num(ds.stddev)},
                           {"mean_over_h_max", num(ds.mean / surface.h_max)}};
  }
  js["steps"] = total;
  js["time_step"] = sys_.dt;
  js["particles"] = p.size();
  js["flowing_beads"] = flow_.flowing;
  js["wall_beads"] = flow_.walls;
  js["tracer_count"] = tracers.size();
  js["base_areal_compacity"] = flow_.wall_cover / area;
  js["wall_seconds"] = wall;
  js["particle_steps_per_second"] = double(p.size()) * double(total) / wall;
  js["neighbour_rebuilds"] = sys_.rebuilds() - flow_.builds0;
  js["resumed_at_steps"] = flow_.resumed_at;
  js["largest_overlap"] = this->overlap_summary();
  js["energy"] = to_json(flow_.energy.balance(sys_.energy_state(), sys_.energy_dissipated()));
  js["preparation"] = preparation_;

  Table series{{"t", "mean_vx", "kinetic_energy", "energy_relative_residual"}, {}};
  for (std::size_t m = 0; m < ns; ++m)
    series.rows.push_back({fs.t[m], fs.mean_vx[m], fs.kinetic_energy[m], fs.energy_residual[m]});

  RunOutput out;
  out.summary = std::move(js);
  out.tables.push_back({"tracers", std::move(tracer_table)});
  out.tables.push_back({"profiles", std::move(profiles)});
  out.tables.push_back({"flow", std::move(series)});
  return out;
}

}  // namespace

RunOutput run_incline(const SceneDescription& s, const RunHooks& hooks, std::span<const std::byte> resume_from) {
  return dispatch_system(s, [&]<class Sys>() {
    Incline<Sys> scene(s, hooks);
    return scene.run(resume_from);
  });
}

LammpsData prepare_incline(const SceneDescription& s, const RunHooks& hooks) {
  return dispatch_system(s, [&]<class Sys>() {
    Incline<Sys> scene(s, hooks);
    scene.prepare();
    return scene.state();
  });
}

InclineFillResult fill_incline(const SceneDescription& s) {
  return dispatch_system(s, [&]<class Sys>() {
    RunHooks none;
    Incline<Sys> scene(s, none);
    return scene.prepared_bed();
  });
}

FlowTiming time_incline_flow(const SceneDescription& s, std::uint64_t warmup, std::uint64_t steps) {
  return dispatch_system(s, [&]<class Sys>() {
    RunHooks none;
    Incline<Sys> scene(s, none);
    scene.prepare();
    return scene.time_flow(warmup, steps);
  });
}

}  // namespace granseg
