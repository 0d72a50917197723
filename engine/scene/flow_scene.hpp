// What the scenes (incline, tumbler) share: a scene's description, hooks,
// engine, random stream, preparation record and flow state, and what they do
// with them alike: the settling loop with its checkpoints, putting tracers in
// the bed, the flow loop with its sampling, snapshot, checkpoint and progress
// schedule, the checkpoint archive around the engine's state (of the flow or
// of the settling), and the health check at every sample with the largest
// overlap it saw.
//
// A scene derives from FlowScene<Scene, Sys, Flow> (CRTP) and provides
//   static constexpr const char* checkpoint_section;  // the archive's section
//   template <class Self, class Ar> static void archive_scene_fields(Self&, Ar&);
//                                     // its own fields, after the random stream
//   void sample();                    // one sample of the flow
//   std::string progress_detail();    // the end of the flow's progress line
// and prepare(), finish_preparation(), begin_flow(), flow() and bed(); run()
// runs it as prepare() + begin_flow() + flow(), or restore() + flow() from a
// flow checkpoint, or restore() + finish_preparation() + begin_flow() +
// flow() from a settling checkpoint (settling begun by begin_settling()).
// Flow derives from FlowProgress (below) and holds samples.tracer_xyz; it
// archives its fields itself, in its own order, so that the checkpoint
// formats of the scenes stay as they were.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <span>
#include <stdexcept>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/archive.hpp"
#include "io/checkpoint.hpp"
#include "observables/energy_audit.hpp"
#include "scene/description.hpp"
#include "scene/run_output.hpp"
#include "scene/scene_common.hpp"

namespace granseg {

// What FlowScene keeps of the flow in progress, beside a scene's own fields
// and samples: the base of every scene's flow state, which a checkpoint holds.
struct FlowProgress {
  std::uint64_t step = 0;                 // flow steps done
  std::vector<std::uint64_t> tracers;     // tracer indices (valid for `seen_order`)
  std::vector<std::int64_t> tracer_ids;
  std::uint64_t seen_order = 0;           // sys.reorders when `tracers` was found
  std::uint64_t walls = 0, flowing = 0;   // bead counts at the start of the flow
  std::uint64_t builds0 = 0;              // list builds before the flow
  double wall_seconds = 0.0;              // flow wall time of earlier sessions, up to their checkpoint
  std::vector<std::uint64_t> resumed_at;  // flow steps this run was resumed at
  EnergyAudit energy;                     // begun when the flow begins
};

template <class Scene, class Sys, class Flow>
class FlowScene {
 public:
  static constexpr int D = Sys::dimension;
  using Vec = typename Sys::Vec;

  // The state after `flow_.step` steps of flow, or in the settling, as a
  // checkpoint archive.
  std::vector<std::byte> save(CheckpointStage stage = CheckpointStage::flow) const {
    ArchiveWriter ar;
    CheckpointHeader h = checkpoint_header_for(s_);
    h.stage = stage;
    h.flow_step = stage == CheckpointStage::flow ? flow_.step : 0;
    h.flow_steps = total_steps();
    h.flow_time = sys_.time;
    write_checkpoint_header(ar, h);
    ar.section(Scene::checkpoint_section);
    std::ostringstream rng;
    rng << rng_;
    ar(rng.str());
    if (stage == CheckpointStage::flow) {
      Scene::archive_scene_fields(scene(), ar);
      ar(preparation_.dump(), flow_, overlap_);
    } else {
      ar(preparation_.dump(), next_id_, settle_);
    }
    sys_.save(ar);
    ar.section("end");
    return ar.take();
  }

  // The whole run, from the start or from a checkpoint's bytes.
  RunOutput run(std::span<const std::byte> resume_from) {
    if (resume_from.empty()) {
      scene().prepare();
      scene().begin_flow();
    } else if (restore(resume_from) == CheckpointStage::settling) {
      scene().finish_preparation();
      scene().begin_flow();
    }
    return scene().flow();
  }

  // The bed prepared from scratch and measured (the scene's bed()), with
  // the preparation's wall time.
  auto prepared_bed() {
    const auto t0 = SceneClock::now();
    scene().prepare();
    const double wall = seconds_since(t0);
    auto r = scene().bed();
    r.wall_seconds = wall;
    return r;
  }

  // Replaces prepare() + begin_flow() for a flow checkpoint, and the
  // preparation up to the checkpoint for a settling one: the scene then
  // goes on with finish_preparation(). Returns the checkpoint's stage.
  // Throws InputError when the checkpoint is of another scene (naming the
  // first differing key), ArchiveError when it cannot be read.
  CheckpointStage restore(std::span<const std::byte> bytes) {
    ArchiveReader ar(bytes);
    const CheckpointHeader h = read_checkpoint_header(ar);
    check_checkpoint_scene(s_, h, s_.source.empty() ? std::string("scene") : s_.source);
    ar.section(Scene::checkpoint_section);
    std::string rng, preparation;
    ar(rng);
    if (h.stage == CheckpointStage::flow) {
      Scene::archive_scene_fields(scene(), ar);
      ar(preparation, flow_);
      if (h.version >= 3) ar(overlap_);
      else overlap_ = {.tracked_from_time = h.flow_time};  // written before the record was kept
    } else {
      ar(preparation, next_id_, settle_);
    }
    std::istringstream(rng) >> rng_;
    preparation_ = nlohmann::json::parse(preparation);
    sys_.restore(ar);
    ar.section("end");
    if (!ar.at_end()) throw ArchiveError("unexpected bytes after the end of the checkpoint");
    sys_.change_skin(s_.integration.skin * s_.beads.diameter);  // as configure_contact() sets it
    if (h.stage == CheckpointStage::settling) {
      if (h.flow_step != 0 || settle_.start_step > sys_.steps)
        throw ArchiveError("inconsistent settling state in the checkpoint");
      settle_.resumed_at_times.push_back(sys_.time);
      return h.stage;
    }
    if (flow_.step != h.flow_step || flow_.tracers.size() != flow_.tracer_ids.size() ||
        flow_.samples.tracer_xyz.size() != flow_.tracers.size())
      throw ArchiveError("inconsistent flow state in the checkpoint");
    for (const auto t : flow_.tracers)
      if (t >= sys_.p.size()) throw ArchiveError("inconsistent flow state in the checkpoint (tracer index)");
    flow_.resumed_at.push_back(flow_.step);
    return h.stage;
  }

 protected:
  FlowScene(const SceneDescription& s, const RunHooks& hooks) : s_(s), hooks_(hooks), rng_(s.run.seed) {}

  const SceneDescription& s_;
  const RunHooks& hooks_;
  std::mt19937_64 rng_;
  Sys sys_;
  std::int64_t next_id_ = 1;
  nlohmann::json preparation_;
  Flow flow_;

  // The largest contact overlap over the smaller radius at the flow's samples:
  // how far the contacts are from hard spheres, beside the health limit.
  struct OverlapRecord {
    double largest = 0.0;            // over the smaller radius
    double at_time = 0.0;            // flow time of that sample [s]
    double tracked_from_time = 0.0;  // > 0 when resumed from a checkpoint older than the record
    template <class Self, class Ar>
    static void archive_fields(Self& s, Ar& ar) { ar(s.largest, s.at_time, s.tracked_from_time); }
  };
  OverlapRecord overlap_;

  // The settling's own state, which its checkpoints keep.
  struct SettleRecord {
    double start_time = 0;     // sys_.time when the settling began [s]
    std::uint64_t start_step = 0;  // sys_.steps then
    double wall_seconds = 0;   // its wall time, earlier sessions of a resumed run included
    EnergyAudit energy;        // from its start
    std::vector<double> resumed_at_times;  // the settling clock at each resume [s]
    template <class Self, class Ar>
    static void archive_fields(Self& s, Ar& ar) {
      ar(s.start_time, s.start_step, s.wall_seconds, s.energy, s.resumed_at_times);
    }
  };
  SettleRecord settle_;

  // The engine's health check at a sample of `phase` ("flow", "rotation"):
  // throws, naming the step and time, when it fails; keeps the largest overlap.
  void check_health(std::string_view phase) {
    const auto h = sys_.health_check();
    if (!h.problem.empty())
      throw std::runtime_error(fmt::format("{} step {} (t = {:.6g} s): {}", phase, sys_.steps, sys_.time, h.problem));
    if (h.largest_overlap > overlap_.largest) overlap_.largest = h.largest_overlap, overlap_.at_time = sys_.time;
  }

  nlohmann::json overlap_summary() const {
    return {{"over_smaller_radius", overlap_.largest},
            {"at_time", overlap_.at_time},
            {"tracked_from_time", overlap_.tracked_from_time},
            {"limit", s_.run.max_overlap}};
  }

  std::uint64_t total_steps() const { return s_.flow_steps(); }  // sys_.dt is s_.time_step()
  std::uint64_t steps_per(double interval) const {
    return interval > 0 ? std::max<std::uint64_t>(1, std::llround(interval / sys_.dt)) : 0;
  }
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }

  // The settling begins here, with the engine set for it (gravity, walls,
  // reset): its record starts from the engine's state.
  void begin_settling() {
    settle_ = {};
    settle_.start_time = sys_.time;
    settle_.start_step = sys_.steps;
    settle_.energy.begin(sys_.energy_state(), sys_.energy_dissipated());
  }

  // The settling's record in the preparation's: time, wall time, energy
  // balance, and the settling clock at each resume.
  void record_settling() {
    preparation_["settle_time"] = sys_.time;
    preparation_["dem_settle_time"] = sys_.time - settle_.start_time;
    preparation_["settle_wall_seconds"] = settle_.wall_seconds;
    preparation_["settle_energy"] = to_json(settle_.energy.balance(sys_.energy_state(), sys_.energy_dissipated()));
    preparation_["settle_resumed_at_times"] = settle_.resumed_at_times;
  }

  // Steps in chunks of 0.01 s (from begin_settling() or the settling
  // checkpoint resumed) until done() (asked from t = 0.1 s on) or until
  // max_time, reporting as "settling", with a settling checkpoint at the
  // first chunk's end at or after each run.checkpoint_interval of settling.
  // Returns whether done() came.
  template <class Done, class Detail>
  bool settle_until(double max_time, Done&& done, Detail&& detail) {
    const auto t0 = SceneClock::now();
    const double wall_before = settle_.wall_seconds;
    const std::uint64_t steps0 = sys_.steps;
    auto last_report = t0;
    const std::uint64_t chunk = std::max<std::uint64_t>(1, std::llround(0.01 / sys_.dt));
    const std::uint64_t check_every = hooks_.checkpoint ? steps_per(s_.run.checkpoint_interval) : 0;
    bool settled = false;
    while (sys_.time < max_time) {
      sys_.advance(chunk);
      if (sys_.time > 0.1 && done()) {
        settled = true;
        break;
      }
      // Counted in steps from the settling's start, so that a resumed
      // settling keeps the schedule.
      const std::uint64_t n = sys_.steps - settle_.start_step;
      if (check_every && n / check_every > (n - chunk) / check_every) {
        settle_.wall_seconds = wall_before + seconds_since(t0);
        hooks_.checkpoint({save(CheckpointStage::settling), 0, total_steps(), sys_.time, CheckpointStage::settling});
      }
      if (hooks_.progress && seconds_since(last_report) > s_.run.progress_interval) {
        last_report = SceneClock::now();
        const double rate = double(sys_.steps - steps0) / seconds_since(t0);
        hooks_.progress({"settling", sys_.time, max_time, rate, (max_time - sys_.time) / sys_.dt / rate, detail()});
      }
    }
    settle_.wall_seconds = wall_before + seconds_since(t0);
    return settled;
  }

  // Removes the flowing beads that overlap a tracer of radius rt to be put
  // at one of `placed`; returns how many.
  std::size_t make_room_for_tracers(const std::vector<Vec>& placed, double rt) {
    std::vector<bool> drop(sys_.p.size(), false);
    std::size_t removed = 0;
    for (std::size_t i = 0; i < sys_.p.size(); ++i) {
      if (sys_.p.type[i] != BeadType::flowing) continue;
      for (const auto& y : placed) {
        Vec sep = sys_.p.x[i] - y;
        sep += sys_.box.minimum_image_shift(sep);
        const double rs = rt + sys_.p.radius[i];
        if (sep.squaredNorm() < rs * rs) { drop[i] = true; ++removed; break; }
      }
    }
    sys_.p.remove(drop);
    return removed;
  }

  // The flow state at its start: the tracers (by index and id), the bead
  // counts, the list builds and the energy audit's reference.
  void start_flow_state() {
    const auto& p = sys_.p;
    flow_ = {};
    overlap_ = {};
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.type[i] == BeadType::tracer) {
        flow_.tracers.push_back(i);
        flow_.tracer_ids.push_back(p.id[i]);
      }
      flow_.walls += p.type[i] == BeadType::wall;
      flow_.flowing += p.type[i] == BeadType::flowing;
    }
    flow_.seen_order = sys_.reorders;
    flow_.samples.tracer_xyz.resize(flow_.tracers.size());
    flow_.builds0 = sys_.rebuilds();
    flow_.energy.begin(sys_.energy_state(), sys_.energy_dissipated());
  }

  // The flow's first sample, and its snapshot and checkpoint at step 0.
  void first_sample() {
    scene().sample();
    if (steps_per(s_.run.snapshot_interval) && hooks_.snapshot) hooks_.snapshot(make_snapshot(sys_, 0));
    if (steps_per(s_.run.checkpoint_interval) && hooks_.checkpoint) checkpoint(0.0);
  }

  // Runs the flow from flow_.step to its end: a sample every sample_interval,
  // a snapshot every snapshot_interval, a checkpoint at the first sample at
  // or after each multiple of checkpoint_interval (after that step's
  // snapshot, so a resumed run repeats none) and at the end, progress lines
  // as `phase`.
  // Returns the flow's wall time, earlier sessions of a resumed run included.
  double run_flow(std::string_view phase) {
    const std::uint64_t total = total_steps();
    const std::uint64_t every = steps_per(s_.run.sample_interval);
    const std::uint64_t snap_every = steps_per(s_.run.snapshot_interval);
    const std::uint64_t check_every = hooks_.checkpoint ? steps_per(s_.run.checkpoint_interval) : 0;
    const std::uint64_t first = flow_.step;
    auto next_multiple = [&](std::uint64_t n) {
      return check_every ? (n / check_every + 1) * check_every : std::numeric_limits<std::uint64_t>::max();
    };
    std::uint64_t next_check = next_multiple(first);
    std::uint64_t checkpointed = first;  // the state at `first` is in a checkpoint already (or none is kept)
    const double wall_before = flow_.wall_seconds;  // earlier sessions of a resumed run
    const auto t0 = SceneClock::now();
    auto last_report = t0;
    // Up to the next step at which something reads the state (a sample, a
    // snapshot, a progress line: every 256th step), the steps run as one
    // advance().
    const auto next_after = [](std::uint64_t n, std::uint64_t k) { return (n / k + 1) * k; };
    for (std::uint64_t n = first; n < total;) {
      std::uint64_t stop = std::min(total, next_after(n, every));
      if (snap_every && hooks_.snapshot) stop = std::min(stop, next_after(n, snap_every));
      if (hooks_.progress) stop = std::min(stop, next_after(n, 256));
      sys_.advance(stop - n);
      n = stop;
      if (snap_every && n % snap_every == 0 && hooks_.snapshot) hooks_.snapshot(make_snapshot(sys_, n));
      if (n % every == 0) {
        scene().sample();
        if (n >= next_check) {
          flow_.step = n;
          checkpoint(wall_before + seconds_since(t0));
          checkpointed = n;
          next_check = next_multiple(n);
        }
      }
      if (hooks_.progress && (n & 255) == 0 && seconds_since(last_report) > s_.run.progress_interval) {
        last_report = SceneClock::now();
        const double rate = double(n - first) / seconds_since(t0);
        refresh_tracers();
        hooks_.progress({std::string(phase), sys_.time, s_.run.duration, rate, double(total - n) / rate,
                         scene().progress_detail()});
      }
    }
    flow_.step = std::max(first, total);
    refresh_tracers();
    const double wall = wall_before + seconds_since(t0);
    // The end state too, so that a finished run can be extended (resumed
    // with a longer run.duration).
    if (check_every && flow_.step > checkpointed) checkpoint(wall);
    return wall;
  }

  // Tracers are followed by index, re-found by id when the engine reorders beads.
  void refresh_tracers() {
    if (sys_.reorders == flow_.seen_order) return;
    flow_.seen_order = sys_.reorders;
    const auto& p = sys_.p;
    for (std::size_t i = 0, k = 0; i < p.size() && k < flow_.tracers.size(); ++i)
      if (p.type[i] == BeadType::tracer)
        for (std::size_t t = 0; t < flow_.tracer_ids.size(); ++t)
          if (p.id[i] == flow_.tracer_ids[t]) flow_.tracers[t] = i, ++k;
  }

  void checkpoint(double wall_seconds_now) {
    flow_.wall_seconds = wall_seconds_now;
    hooks_.checkpoint({save(), flow_.step, total_steps(), sys_.time});
  }

 private:
  Scene& scene() { return static_cast<Scene&>(*this); }
  const Scene& scene() const { return static_cast<const Scene&>(*this); }
};

}  // namespace granseg
