// granseg command line: run a scene, prepare an initial state, benchmark.
//   granseg run SCENE.toml --out DIR [--set key=value ...] [--overwrite] [--resume]
//   granseg prepare SCENE.toml --data FILE.data [--set key=value ...]
//   granseg tile FILE.data --times NX NY --out BIG.data
//   granseg bench incline3d-thin|tumbler2d|tumbler3d|edmd-hs[-rough]|fill-incline3d|fill-tumbler2d|core-latency|memory [--out DIR] [--steps N]
//   granseg pack --dim 2|3 --beads N [--fraction PHI | --jam] --out FILE.vtp [--data FILE.data]
//   granseg record RUN_DIR --name NAME [--into DIR]
//   granseg peek RUN_DIR --out DIR (the results so far of a run in progress)
//   granseg keys
// Exit status: 0 success, 2 bad input (the message names file, key, range;
// also a checkpoint that cannot be resumed), 3 stopped by a testing option
// (--stop-after-steps, --stop-in-settling), 1 any other failure. A failed
// run leaves no results directory behind, except DIR.partial when it holds a
// checkpoint (to be continued with --resume). A finished run is extended
// with --resume and a longer run.duration.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <malloc.h>
#include <map>
#include <string>
#include <sys/resource.h>
#include <unistd.h>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "compacity_command.hpp"
#include "record_command.hpp"
#include "core_latency.hpp"
#include "memory_bandwidth.hpp"
#include "event/edmd_bench.hpp"
#include "pack_command.hpp"
#include "sweep_command.hpp"
#include "core/build_info.hpp"
#include "io/checkpoint.hpp"
#include "io/input_error.hpp"
#include "io/lammps_data.hpp"
#include "io/results_files.hpp"
#include "io/run_record.hpp"
#include "io/scene_file.hpp"
#include "io/scene_schema.hpp"
#include "io/vtp_writer.hpp"
#include "scene/binary_collision.hpp"
#include "scene/incline.hpp"
#include "scene/tumbler.hpp"

namespace fs = std::filesystem;
using namespace granseg;

namespace {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const long t = std::lround(s);
  return fmt::format("{}:{:02d}:{:02d}", t / 3600, int(t / 60 % 60), int(t % 60));
}

// "[flow] t = 1.234 / 10 s | 812 steps/s | ETA 0:03:12" on stderr; redrawn in
// place on a terminal, one line per report otherwise (logs, CI).
void print_progress(const Progress& p) {
  static const bool tty = isatty(fileno(stderr));
  std::fprintf(stderr, "%s[%s] t = %.4g / %.4g s | %.0f steps/s | ETA %s%s%s%s", tty ? "\r" : "", p.phase.c_str(),
               p.sim_time, p.phase_time, p.steps_per_second, format_duration(p.eta_seconds).c_str(),
               p.detail.empty() ? "" : " | ", p.detail.c_str(), tty ? "   " : "\n");
  std::fflush(stderr);
}

nlohmann::json provenance(const SceneDescription& scene) {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return {{"git_revision", build_info::git_revision}, {"compiler", build_info::compiler},
          {"compiler_flags", build_info::flags},      {"build_type", build_info::build_type},
          {"seed", scene.run.seed},                   {"finished_at", stamp},
          {"host", this_machine()},                   {"scene", resolved_scene_json(scene)}};
}

// Results go to DIR.partial and are renamed to DIR only once complete. A
// DIR.partial left by an interrupted run is continued with --resume (when it
// holds a checkpoint), discarded with --overwrite, and otherwise refused. A
// finished run keeps its end state as DIR/final_checkpoint.bin: --resume with
// a longer run.duration extends it, in a copy (DIR.partial), so that DIR
// stays whole until the longer run has finished.
class ResultsDir {
 public:
  static constexpr const char* final_checkpoint_name = "final_checkpoint.bin";

  // can_extend(final checkpoint path) throws when the finished run in DIR
  // cannot be extended to the scene given now.
  template <class CanExtend>
  ResultsDir(const std::string& dir, bool overwrite, bool resume, CanExtend&& can_extend)
      : final_(dir), partial_(dir + ".partial"), checkpoint_((fs::path(partial_) / "checkpoint.bin").string()) {
    const fs::path final_checkpoint = fs::path(final_) / final_checkpoint_name;
    if (fs::exists(final_) && !overwrite) {
      if (!resume || !fs::exists(final_checkpoint))
        throw InputError("--out", "",
                         "results directory '" + dir + "' exists" +
                             (resume ? " (that run finished and kept no final checkpoint to extend it from)" : "") +
                             "; use --overwrite to replace it" +
                             (fs::exists(final_checkpoint) ? ", or --resume with a longer run.duration to extend it"
                                                           : ""));
      extending_ = resuming_ = true;
      if (fs::exists(checkpoint_)) return;  // an extension, interrupted: go on with it
      can_extend(final_checkpoint.string());
      fs::remove_all(partial_);
      fs::copy(final_, partial_, fs::copy_options::recursive);
      fs::rename(fs::path(partial_) / final_checkpoint_name, checkpoint_);  // from here on, a resumable run
      return;
    }
    if (fs::exists(partial_)) {
      if (resume && fs::exists(checkpoint_)) {
        resuming_ = true;
        return;
      }
      if (resume) {
        std::cerr << "granseg: " << partial_ << " holds no checkpoint (the run stopped before its first): "
                  << "starting over\n";
      } else if (!overwrite) {
        throw InputError("--out", "",
                         "'" + partial_ + "' holds an interrupted run" +
                             (fs::exists(checkpoint_) ? " with a checkpoint" : "") +
                             "; continue it with --resume, or discard it with --overwrite");
      }
      fs::remove_all(partial_);
    }
    fs::create_directories(partial_);
  }
  ~ResultsDir() {
    if (committed_) return;
    std::error_code ec;
    if (fs::exists(checkpoint_, ec)) {
      std::cerr << "granseg: " << partial_ << " is kept: it holds a checkpoint; continue the run with --resume\n";
      return;
    }
    fs::remove_all(partial_, ec);
  }
  bool resuming() const { return resuming_; }
  bool extending() const { return extending_; }
  const std::string& checkpoint_path() const { return checkpoint_; }
  std::string path(const std::string& name) const { return (fs::path(partial_) / name).string(); }
  // keep_end_state: the checkpoint holds the flow's end (not a stale earlier
  // state, as when a resumed run was given run.checkpoint_interval = 0).
  void commit(bool keep_end_state) {
    if (keep_end_state) fs::rename(checkpoint_, path(final_checkpoint_name));
    else fs::remove(checkpoint_);
    fs::remove(checkpoint_ + ".tmp");
    fs::remove_all(final_);
    fs::rename(partial_, final_);
    committed_ = true;
  }

 private:
  std::string final_, partial_, checkpoint_;
  bool resuming_ = false;
  bool extending_ = false;
  bool committed_ = false;
};

// Thrown by the hooks of a run given --stop-after-steps or --stop-in-settling:
// stops it as a kill would (its checkpoint stays), for testing --resume.
struct StopRequested {
  std::string where;  // e.g. "flow step 12500 (--stop-after-steps)"
};

struct RunOptions {
  bool overwrite = false;
  bool resume = false;
  std::uint64_t stop_after_steps = 0;  // 0: run to the end
  bool stop_in_settling = false;       // at the first settling checkpoint
  nlohmann::json summary_note = nlohmann::json::object();  // merged into summary.json last (peek: "interim")
};

nlohmann::json pvd_entries_json(const PvdCollection& pvd) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& [time, file] : pvd.entries()) list.push_back({time, file});
  return list;
}

// `scene_path`: where the scene came from, for messages.
int run_scene(const SceneDescription& scene, const std::string& scene_path, const std::string& out_dir,
              const RunOptions& options) {
  ResultsDir dir(out_dir, options.overwrite, options.resume, [&](const std::string& final_checkpoint) {
    const CheckpointHeader done = read_checkpoint_file(final_checkpoint).header;
    check_checkpoint_scene(scene, done, scene_path);
    if (scene.flow_steps() == done.flow_step)
      throw InputError(scene_path, "run.duration",
                       fmt::format("is {} s, the duration the run in '{}' finished at: to extend it, give a longer "
                                   "one (--set run.duration=...)",
                                   scene.run.duration, out_dir));
  });
  const auto t0 = std::chrono::steady_clock::now();
  nlohmann::json summary;
  bool end_state_kept = false;  // the checkpoint in DIR.partial is the flow's end
  if (scene.type == SceneType::binary_collision) {
    const auto r = run_binary_collision(scene);
    summary = to_json(r);
    summary["particles"] = 2;
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    summary["wall_seconds"] = wall;
    summary["particle_steps_per_second"] = 2.0 * double(r.steps) / wall;
  } else {
    PvdCollection pvd(dir.path("snapshots.pvd"));
    int snap_index = 0;
    CheckpointFile resume;
    // The granseg that started the run, and the run's resumes: where each
    // began, by which granseg, and the keys it changed; kept in the
    // checkpoints' driver part, given in the summary (a checkpoint written
    // before they were kept: the start unknown, the list begun at its resume).
    nlohmann::json started_by = build_info::git_revision;
    nlohmann::json resumes = nlohmann::json::array();
    if (dir.resuming()) {
      resume = read_checkpoint_file(dir.checkpoint_path());
      check_checkpoint_scene(scene, resume.header, scene_path);
      started_by = resume.driver.value("started_by", nlohmann::json(nullptr));
      if (resume.driver.contains("resumes")) resumes = resume.driver.at("resumes");
      resumes.push_back(
          {{"stage", resume.header.stage == CheckpointStage::settling ? "settling" : "flow"},
           {"flow_step", resume.header.flow_step},
           {"time", resume.header.flow_time},
           {"git_revision", build_info::git_revision},
           {"changed", keys_changed_on_resume(resolved_scene_json(scene),
                                              nlohmann::json::parse(resume.header.scene_json))}});
      // The snapshots the checkpoint knows of; later ones (written after it,
      // before the interruption) are made again, identically.
      std::vector<std::string> kept;
      for (const auto& entry : resume.driver.at("snapshots")) {
        pvd.add(entry.at(0).get<double>(), entry.at(1).get<std::string>());
        kept.push_back(entry.at(1).get<std::string>());
      }
      snap_index = static_cast<int>(kept.size());
      if (fs::exists(dir.path("snapshots")))
        for (const auto& f : fs::directory_iterator(dir.path("snapshots"))) {
          const std::string name = "snapshots/" + f.path().filename().string();
          if (std::find(kept.begin(), kept.end(), name) == kept.end()) fs::remove(f.path());
        }
      if (!kept.empty()) pvd.write();
      end_state_kept = resume.header.flow_step == scene.flow_steps();
      if (resume.header.stage == CheckpointStage::settling)
        std::cerr << fmt::format("granseg: resuming {} in its settling (t = {:.6g} s)\n", dir.checkpoint_path(),
                                 resume.header.flow_time);
      else
        std::cerr << fmt::format("granseg: {} {} at flow step {} (t = {:.6g} s) to {:.6g} s\n",
                                 dir.extending() ? "extending" : "resuming", dir.checkpoint_path(),
                                 resume.header.flow_step, resume.header.flow_time, scene.run.duration);
    }
    const auto maybe_stop = [&](std::uint64_t step) {
      if (options.stop_after_steps && step >= options.stop_after_steps)
        throw StopRequested{fmt::format("flow step {} (--stop-after-steps)", step)};
    };
    RunHooks hooks;
    hooks.progress = print_progress;
    hooks.snapshot = [&](const Snapshot& s) {
      fs::create_directories(dir.path("snapshots"));
      const std::string name = fmt::format("snapshots/state_{:06d}.vtp", snap_index++);
      std::vector<std::int32_t> type(s.type.begin(), s.type.end()), id(s.id.begin(), s.id.end());
      write_vtp(dir.path(name), s.x,
                {scalar_array("radius", s.radius), vector_array("velocity", s.v), vector_array("omega", s.omega),
                 int_array("type", type), int_array("id", id)});
      pvd.add(s.time, name);
      pvd.write();
      maybe_stop(s.step);
    };
    hooks.checkpoint = [&](const Checkpoint& c) {
      write_checkpoint_file(dir.checkpoint_path(), c.state,
                            {{"snapshots", pvd_entries_json(pvd)}, {"started_by", started_by},
                             {"resumes", resumes}});
      end_state_kept = c.stage == CheckpointStage::flow && c.step == c.total_steps;
      if (c.stage == CheckpointStage::settling) {
        if (options.stop_in_settling)
          throw StopRequested{fmt::format("t = {:.6g} s of the settling (--stop-in-settling)", c.time)};
      } else {
        maybe_stop(c.step);
      }
    };
    RunOutput out;
    try {
      out = scene.type == SceneType::tumbler ? run_tumbler(scene, hooks, resume.archive)
                                             : run_incline(scene, hooks, resume.archive);
    } catch (const ArchiveError& e) {
      throw InputError(dir.checkpoint_path(), "", std::string("cannot resume from this checkpoint: ") + e.what());
    }
    std::fputc('\n', stderr);
    summary = std::move(out.summary);
    summary["started_by"] = started_by;
    summary["resumes"] = resumes;
    for (const auto& t : out.tables) write_csv(dir.path(t.name + ".csv"), t.table);
  }
  summary.update(provenance(scene));
  summary.update(options.summary_note);
  write_json(dir.path("summary.json"), summary);
  dir.commit(end_state_kept);
  std::cout << "results in " << out_dir << "\n";
  return 0;
}

int run_command(const std::string& scene_path, const std::string& out_dir, const std::vector<std::string>& sets,
                const RunOptions& options) {
  return run_scene(load_scene(scene_path, sets), scene_path, out_dir, options);
}

// The results of a run in progress at its last flow checkpoint, as a run of
// that duration would write them, into another folder: the run itself
// (RUN.partial) is only read, and may be running. The scene is the
// checkpoint's own; the checkpoint is resumed, in a copy, at its own end.
int peek_command(const std::string& run_dir, const std::string& out_dir, bool overwrite) {
  const std::string source = (fs::path(run_dir + ".partial") / "checkpoint.bin").string();
  if (!fs::exists(source)) {
    if (fs::exists(fs::path(run_dir) / "summary.json"))
      throw InputError(run_dir, "", "has finished: its results are in it, there is no run in progress to peek at");
    throw InputError(run_dir, "", "no run in progress: no " + source + " (give a run's --out folder)");
  }
  CheckpointFile ckpt = read_checkpoint_file(source);
  const CheckpointHeader& h = ckpt.header;
  if (h.stage == CheckpointStage::settling)
    throw InputError(source, "", fmt::format("is in its settling (t = {:.6g} s of it): the flow has not begun, "
                                             "there is nothing to analyse yet",
                                             h.flow_time));
  if (h.flow_step == 0)
    throw InputError(source, "", "is at the start of the flow: there is nothing to analyse yet");
  const std::string header = "# granseg peek: the scene of " + source + "\n";
  SceneDescription scene = parse_scene(scene_file_text(nlohmann::json::parse(h.scene_json), header), source);
  const double planned_duration = scene.run.duration;
  scene.run.duration = double(h.flow_step) * scene.time_step();
  if (scene.flow_steps() != h.flow_step)
    throw std::runtime_error(fmt::format("granseg peek: flow step {} is no whole number of steps of {} s", h.flow_step,
                                         scene.time_step()));
  if (fs::exists(out_dir) || fs::exists(out_dir + ".partial")) {
    if (!overwrite) throw InputError("--out", "", "'" + out_dir + "' exists; use --overwrite to replace it");
    fs::remove_all(out_dir);
    fs::remove_all(out_dir + ".partial");
  }
  // The run's snapshots stay with it: the copy lists none.
  ckpt.driver["snapshots"] = nlohmann::json::array();
  fs::create_directories(out_dir + ".partial");
  write_checkpoint_file((fs::path(out_dir + ".partial") / "checkpoint.bin").string(), ckpt.archive, ckpt.driver);
  RunOptions options;
  options.resume = true;
  options.summary_note = {{"interim",
                           {{"of", fs::absolute(run_dir).lexically_normal().string()},
                            {"checkpoint_time", h.flow_time},
                            {"planned_duration", planned_duration},
                            {"note", "results of a run in progress at its last checkpoint (granseg peek); its last "
                                     "resume is the peek itself; not a finished run"}}}};
  run_scene(scene, source, out_dir, options);
  fs::remove(fs::path(out_dir) / ResultsDir::final_checkpoint_name);  // an analysis, not a run to go on with
  std::cout << fmt::format("interim results of {} at t = {:.6g} s of {:.6g} s (flow step {} of {})\n", run_dir,
                           h.flow_time, planned_duration, h.flow_step, h.flow_steps);
  return 0;
}

int prepare_command(const std::string& scene_path, const std::string& data_path, const std::vector<std::string>& sets) {
  const SceneDescription scene = load_scene(scene_path, sets);
  if (scene.type != SceneType::incline) throw InputError(scene_path, "scene.type", "prepare needs an incline scene");
  RunHooks hooks;
  hooks.progress = print_progress;
  const LammpsData data = prepare_incline(scene, hooks);
  std::fputc('\n', stderr);
  if (auto parent = fs::path(data_path).parent_path(); !parent.empty()) fs::create_directories(parent);
  write_lammps_data(data_path, data);
  std::cout << "wrote " << data.atoms.size() << " atoms to " << data_path
            << " (types: 1 flowing, 2 wall, 3 tracer; use initial.frozen_types = [2], initial.tracer_types = [3])\n";
  return 0;
}

// The thin 3D incline from a settled start, timed over `steps` steps after a
// warm-up. The settled state is kept as a LAMMPS data file so that the
// LAMMPS side (bench/run_lammps.sh) runs the very same beads.
// Writes results/bench/NAME-granseg[-Nthreads].json with the revision and prints it.
void write_bench(const std::string& out_dir, const std::string& name, int threads, nlohmann::json js) {
  js["code"] = "granseg";
  js["case"] = name;
  js["threads"] = threads;
  js["git_revision"] = build_info::git_revision;
  js["compiler"] = build_info::compiler;
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) == 0) js["peak_rss_kb"] = usage.ru_maxrss;  // Linux: KiB
  const std::string suffix = threads > 1 ? "-granseg-" + std::to_string(threads) + "threads" : "-granseg";
  write_json((fs::path(out_dir) / (name + suffix + ".json")).string(), js);
  std::cout << js.dump() << "\n";
}

// With each thread's seconds in the parts of the step (dem/step_phases.hpp):
// on several threads, the waits say how far the threads were out of balance.
nlohmann::json timing_json(const FlowTiming& t) {
  nlohmann::json phases = nlohmann::json::array();
  for (const StepPhases& ph : t.phases)
    phases.push_back({{"integrate", ph.integrate},
                      {"wait_positions", ph.wait_positions},
                      {"rebuild", ph.rebuild},
                      {"forces", ph.forces},
                      {"wait_forces", ph.wait_forces},
                      {"finish", ph.finish}});
  return {{"atoms", t.particles},
          {"steps", t.steps},
          {"loop_seconds", t.seconds},
          {"particle_steps_per_second", t.particle_steps_per_second},
          {"neighbour_rebuilds", t.rebuilds},
          {"listed_pairs", t.listed_pairs},
          {"contacts", t.contacts},
          {"prefetch_partners", t.prefetch_partners},
          {"partner_span_bytes", t.partner_span_bytes},
          {"thread_phase_seconds", phases}};
}

// ---- fill-incline3d (issue 4): the hybrid event-driven/DEM fill against DEM alone ----
// Wall time from the random dilute placement to a settled bed on the thin 3D
// incline's scene (experiments/bench/incline3d-thin.toml), each fill once, one
// thread; the settled beds' bulk packing fraction and h_max compared.
int bench_fill_incline(const std::string& out_dir) {
  const fs::path scene_path = fs::path(GRANSEG_SOURCE_DIR) / "experiments" / "bench" / "incline3d-thin.toml";
  SceneDescription scene = load_scene(scene_path.string(), {});
  scene.run.threads = 1;
  auto bed_json = [](const InclineFillResult& r) {
    return nlohmann::json{{"wall_seconds", r.wall_seconds},     {"packing_fraction", r.packing_fraction},
                          {"h_max", r.h_max},                   {"h_max_d", r.h_max_d},
                          {"beads", r.beads},                   {"base_beads", r.base_beads},
                          {"kinetic_energy_per_bead", r.kinetic_energy_per_bead},
                          {"preparation", r.preparation}};
  };
  std::map<std::string, InclineFillResult> beds;
  for (const char* fill : {"hybrid", "dem"}) {
    scene.incline.fill = std::string(fill) == "hybrid" ? InclineFill::hybrid : InclineFill::dem;
    std::cerr << "fill-incline3d: " << fill << " fill...\n";
    beds[fill] = fill_incline(scene);
  }
  const InclineFillResult& h = beds["hybrid"];
  const InclineFillResult& d = beds["dem"];
  const double ratio = d.wall_seconds / h.wall_seconds;
  const double dphi = h.packing_fraction / d.packing_fraction - 1;
  const double dh = h.h_max_d - d.h_max_d;
  std::cout << fmt::format(
      "fill-incline3d ({} beads): DEM alone {:.1f} s, hybrid {:.1f} s (event-driven {:.1f} s to t = {:.3f} s, then "
      "DEM {:.1f} s), ratio {:.2f} (target >= 5)\n"
      "  packing fraction: DEM {:.4f}, hybrid {:.4f}, difference {:+.2f} % (target within 1 %)\n"
      "  h_max: DEM {:.2f} d, hybrid {:.2f} d, difference {:+.2f} d (target within 0.5 d)\n",
      d.beads, d.wall_seconds, h.wall_seconds, h.preparation["event_driven"]["wall_seconds"].get<double>(),
      h.preparation["event_driven"]["handover_time"].get<double>(),
      h.preparation["settle_wall_seconds"].get<double>(), ratio, d.packing_fraction, h.packing_fraction, 100 * dphi,
      d.h_max_d, h.h_max_d, dh);
  write_bench(out_dir, "fill-incline3d", 1,
              {{"scene", scene_path.string()},
               {"hybrid", bed_json(h)},
               {"dem", bed_json(d)},
               {"wall_ratio_dem_over_hybrid", ratio},
               {"packing_fraction_relative_difference", dphi},
               {"h_max_difference_d", dh},
               {"targets", {{"wall_ratio_min", 5.0}, {"packing_fraction_relative", 0.01}, {"h_max_d", 0.5}}}});
  return 0;
}

// ---- fill-tumbler2d (issue 4): the tumbler's hybrid fill against DEM alone ----
// The paper's 2D tumbler at d_t/d = 8 (experiments/tumbler2d/dt3mm.toml with
// scene.size_ratio = 8: D = 48.5 mm, d = 0.375 mm, ~6,850 disks), without its
// tracer, one thread: wall time from the random placement to the settled bed
// in the drum at rest, each fill once from the same placement (same seed);
// the settled beds' bulk packing fraction and fill level compared (the
// profile over the drum's horizontal chords, TumblerFillResult in
// scene/tumbler.hpp).
int bench_fill_tumbler(const std::string& out_dir) {
  const fs::path scene_path = fs::path(GRANSEG_SOURCE_DIR) / "experiments" / "tumbler2d" / "dt3mm.toml";
  const std::vector<std::string> sets = {"scene.size_ratio=8", "tracers.count=0", "run.threads=1"};
  SceneDescription scene = load_scene(scene_path.string(), sets);
  auto bed_json = [](const TumblerFillResult& r) {
    return nlohmann::json{{"wall_seconds", r.wall_seconds},
                          {"packing_fraction", r.packing_fraction},
                          {"fill_level", r.fill_level},
                          {"fill_level_d", r.fill_level_d},
                          {"surface_height_over_axis_d", r.surface_height_d},
                          {"beads", r.beads},
                          {"wall_beads", r.wall_beads},
                          {"beads_outside_drum", r.beads_outside_drum},
                          {"max_extent_over_R", r.max_extent_over_R},
                          {"mean_speed", r.mean_speed},
                          {"preparation", r.preparation}};
  };
  std::map<std::string, TumblerFillResult> beds;
  for (const char* fill : {"hybrid", "dem"}) {
    scene.tumbler.fill = std::string(fill) == "hybrid" ? TumblerFill::hybrid : TumblerFill::dem;
    std::cerr << "fill-tumbler2d: " << fill << " fill...\n";
    beds[fill] = fill_tumbler(scene);
  }
  const TumblerFillResult& h = beds["hybrid"];
  const TumblerFillResult& d = beds["dem"];
  const double ratio = d.wall_seconds / h.wall_seconds;
  const double dphi = h.packing_fraction / d.packing_fraction - 1;
  const double dh = h.fill_level_d - d.fill_level_d;
  const auto& ed = h.preparation["event_driven"];
  std::cout << fmt::format(
      "fill-tumbler2d ({} disks): DEM alone {:.1f} s (settled at t = {:.3f} s), hybrid {:.1f} s (event-driven "
      "{:.2f} s to t = {:.3f} s, then DEM {:.1f} s to t = {:.3f} s), ratio {:.2f} (target >= 5)\n"
      "  packing fraction: DEM {:.4f}, hybrid {:.4f}, difference {:+.2f} % (target within 1 %)\n"
      "  fill level: DEM {:.2f} d, hybrid {:.2f} d, difference {:+.2f} d (target within 0.5 d)\n",
      d.beads, d.wall_seconds, d.preparation["settle_time"].get<double>(), h.wall_seconds,
      ed["wall_seconds"].get<double>(), ed["handover_time"].get<double>(),
      h.preparation["settle_wall_seconds"].get<double>(), h.preparation["settle_time"].get<double>(), ratio,
      d.packing_fraction, h.packing_fraction, 100 * dphi, d.fill_level_d, h.fill_level_d, dh);
  write_bench(out_dir, "fill-tumbler2d", 1,
              {{"scene", scene_path.string()},
               {"set", sets},
               {"hybrid", bed_json(h)},
               {"dem", bed_json(d)},
               {"wall_ratio_dem_over_hybrid", ratio},
               {"packing_fraction_relative_difference", dphi},
               {"fill_level_difference_d", dh},
               {"targets", {{"wall_ratio_min", 5.0}, {"packing_fraction_relative", 0.01}, {"fill_level_d", 0.5}}}});
  return 0;
}

// `steps`: timed steps (DEM cases) or timed collisions (edmd-hs).
int bench_command(const std::string& name, const std::string& out_dir, std::uint64_t steps, int threads) {
  fs::create_directories(out_dir);
  if (name == "fill-incline3d") return bench_fill_incline(out_dir);
  if (name == "fill-tumbler2d") return bench_fill_tumbler(out_dir);
  if (name == "core-latency") {  // a fixed length: 5 rounds of 10^6 round trips, about 2 s here
    const CoreLatency r = measure_core_latency(1000000, 5);
    write_bench(out_dir, name, 2,
                {{"processors", {r.first_cpu, r.second_cpu}},
                 {"round_trips", r.round_trips},
                 {"rounds", r.rounds},
                 {"one_way_ns", r.one_way_ns_median},
                 {"one_way_ns_least", r.one_way_ns_min},
                 {"one_way_ns_greatest", r.one_way_ns_max}});
    return 0;
  }
  if (name == "memory") {  // a fixed length: four sizes, 5 rounds of about 1 GB each, and six chases; some 4 s here
    nlohmann::json sizes = nlohmann::json::array();
    std::string line = "memory (triad, one core, median of 5 rounds):";
    for (const std::size_t mib : {3, 24, 96, 768}) {
      const TriadBandwidth t = measure_triad(mib << 20, 5, std::size_t(1) << 30);
      sizes.push_back({{"mib", mib},
                       {"bytes", t.bytes},
                       {"gb_per_s", t.gb_per_s_median},
                       {"gb_per_s_least", t.gb_per_s_min},
                       {"gb_per_s_greatest", t.gb_per_s_max},
                       {"rounds", t.rounds}});
      line += fmt::format(" {} MiB {:.1f} GB/s;", mib, t.gb_per_s_median);
    }
    // Pages any TLB holds, and twice the 4,096 entries of this host's
    // (memory_bandwidth.hpp).
    nlohmann::json chases = nlohmann::json::array();
    line += " page chase:";
    for (const std::size_t pages : {1024, 8192}) {
      const PageChase c = measure_page_chase(pages, 5000000);
      chases.push_back({{"pages", pages},
                        {"packed_ns", c.packed_ns},
                        {"small_pages_ns", c.small_pages_ns},
                        {"huge_advised_ns", c.huge_advised_ns}});
      line += fmt::format(" {} pages {:.1f} ns ({:.1f} huge advised, {:.1f} packed);", pages, c.small_pages_ns,
                          c.huge_advised_ns, c.packed_ns);
    }
    std::cerr << line << "\n";
    // Flat keys too, for bench/run_all.sh (which reads the first number under a key).
    nlohmann::json js = {{"triad", sizes}, {"page_chase", chases}};
    for (const auto& e : sizes) js[fmt::format("triad_{}mib_gb_per_s", e["mib"].get<std::size_t>())] = e["gb_per_s"];
    for (const auto& e : chases) {
      const std::size_t pages = e["pages"];
      js[fmt::format("page_chase_{}_pages_ns", pages)] = e["small_pages_ns"];
      js[fmt::format("page_chase_{}_pages_huge_advised_ns", pages)] = e["huge_advised_ns"];
      js[fmt::format("page_chase_{}_lines_packed_ns", pages)] = e["packed_ns"];
    }
    write_bench(out_dir, name, 1, js);
    return 0;
  }
  if (name == "edmd-hs" || name == "edmd-hs-rough") {
    // edmd-hs-rough: the same spheres with spin and Walton's rule (every contact sticking).
    const EdmdBenchResult r = bench_edmd_hs(steps, name == "edmd-hs-rough");
    write_bench(out_dir, name, 1,
                {{"atoms", r.beads},
                 {"packing_fraction", r.packing_fraction},
                 {"warmup_collisions", r.warmup_collisions},
                 {"collisions", r.collisions},
                 {"loop_seconds", r.seconds},
                 {"collisions_per_second", r.collisions_per_second},
                 {"energy_drift", r.energy_drift}});
    return 0;
  }
  const fs::path scene_path = fs::path(GRANSEG_SOURCE_DIR) / "experiments" / "bench" / (name + ".toml");
  if (!fs::exists(scene_path))
    throw InputError(scene_path.string(), "",
                     "no such benchmark '" + name +
                         "' (known: core-latency, memory, edmd-hs, edmd-hs-rough, fill-incline3d, fill-tumbler2d and the scene files of experiments/bench/)");
  SceneDescription scene = load_scene(scene_path.string(), {});
  scene.run.threads = threads;
  if (scene.type == SceneType::tumbler) {
    // The drum is filled and settled each time (seconds), then the rotation
    // is timed after a warm-up.
    write_bench(out_dir, name, threads, timing_json(time_tumbler_flow(scene, 2000, steps)));
    return 0;
  }
  const std::string data_path = (fs::path(out_dir) / (name + ".data")).string();
  bool prepared_here = false;  // then the peak memory includes the preparation
  if (!fs::exists(data_path)) {
    std::cerr << "preparing the settled bed (once; kept in " << data_path << ")\n";
    prepared_here = true;
    RunHooks hooks;
    hooks.progress = print_progress;
    write_lammps_data(data_path, prepare_incline(scene, hooks));
    std::fputc('\n', stderr);
  }
  scene.initial.lammps_data = data_path;
  scene.initial.frozen_types = {2};
  scene.initial.tracer_types = {3};
  nlohmann::json js = timing_json(time_incline_flow(scene, 200, steps));
  js["data_file"] = data_path;
  js["prepared_in_this_run"] = prepared_here;
  write_bench(out_dir, name, threads, js);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // The pair list and its contact histories are rebuilt as new arrays of
  // tens of MB every few hundred steps. glibc raises its mmap threshold to
  // the size of the last large block freed, so after the first rebuild these
  // come from the heap, whose freed pages stay resident: on the 70,000-bead
  // incline the peak RSS then grows from 39 MB after 30 steps to 69 MB after
  // 5,000. A fixed threshold keeps every block above 1 MiB mmapped and
  // returned on free.
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
  // The blocks below that (a 2D bed's list and histories, the bead arrays a
  // reorder permutes) live in the heap, and glibc gives its free top back to
  // the system past 128 KiB: the next build faulted every page in again.
  // Kept up to 64 MiB instead, the 8,304-disk tumbler's builds took 0.21
  // s of 5,000 steps against 0.42 s (peak RSS 11.5 against 11.7-11.9 MB);
  // the thin incline's 0.074 against 0.090 s.
  mallopt(M_TRIM_THRESHOLD, 64 << 20);
  CLI::App app{"granseg: soft-sphere DEM for size segregation in dry granular flows"};
  app.require_subcommand(1);

  std::string scene_path, out_dir, data_path, bench_name, bench_out = "results/bench";
  std::vector<std::string> sets;
  RunOptions run_options;
  std::uint64_t bench_steps = 5000;
  int bench_threads = 1;

  auto* run = app.add_subcommand("run", "run a scene and write its results");
  run->add_option("scene", scene_path, "scene file (TOML)")->required();
  run->add_option("--out", out_dir, "results directory")->required();
  run->add_option("--set", sets, "override a scene key: dotted.key=value (repeatable)");
  run->add_flag("--overwrite", run_options.overwrite,
                "replace an existing results directory, or discard an interrupted run's DIR.partial");
  run->add_flag("--resume", run_options.resume,
                "continue the interrupted run in DIR.partial from its last checkpoint (give the same scene file and "
                "--set options: a different scene is refused, naming the key); with no checkpoint there, start over. "
                "With a finished run in DIR and a longer run.duration, extend it from its final checkpoint");
  run->add_option("--stop-after-steps", run_options.stop_after_steps,
                  "testing: stop with exit status 3, like a kill, at the first snapshot or checkpoint at or after "
                  "flow step N")
      ->group("");  // hidden
  run->add_flag("--stop-in-settling", run_options.stop_in_settling,
                "testing: stop with exit status 3, like a kill, at the first checkpoint of the settling")
      ->group("");  // hidden
  run->footer(
      "An interrupted incline or tumbler run leaves DIR.partial with its last checkpoint (scene key "
      "run.checkpoint_interval, of the settling's time and of the flow's); run the same command again with "
      "--resume to continue it: the results are those of an uninterrupted run. A finished run keeps its end state as DIR/final_checkpoint.bin: the same "
      "command with --resume --set run.duration=LONGER extends it (DIR is replaced once the longer run has "
      "finished), with the results of a run given the longer duration from the start. Exit status: 0 done; 2 "
      "bad input, or a checkpoint that cannot be resumed; 1 other failure.");

  std::string peek_run;
  bool peek_overwrite = false;
  auto* peek = app.add_subcommand("peek", "the results so far of a run in progress, into another folder");
  peek->add_option("run", peek_run, "the run's folder (granseg run --out DIR), whose DIR.partial holds a checkpoint")
      ->required();
  peek->add_option("--out", out_dir, "where the interim results go")->required();
  peek->add_flag("--overwrite", peek_overwrite, "replace an existing --out folder");
  peek->footer(
      "Writes the tables and summary.json that the run would give had its duration ended at its last flow "
      "checkpoint (an incline's tracer depths, a tumbler's passages so far), from a copy of that checkpoint: the "
      "run is only read and may go on running. summary.json says \"interim\" (granseg record refuses it). "
      "Exit status: 0 done; 2 no run in progress there, a run still settling, or bad input; 1 other failure.");

  auto* prepare = app.add_subcommand("prepare", "build a scene's initial state and write it as LAMMPS data");
  prepare->add_option("scene", scene_path, "scene file (TOML)")->required();
  prepare->add_option("--data", data_path, "LAMMPS data file to write")->required();
  prepare->add_option("--set", sets, "override a scene key: dotted.key=value (repeatable)");

  std::string tile_in, tile_out;
  std::vector<int> tile_times;
  auto* tile = app.add_subcommand("tile", "repeat a settled periodic bed (LAMMPS data) along x and y");
  tile->add_option("data", tile_in, "LAMMPS data file to repeat")->required()->check(CLI::ExistingFile);
  tile->add_option("--times", tile_times, "copies along x and along y")->required()->expected(2)->check(
      CLI::Range(1, 1000));
  tile->add_option("--out", tile_out, "LAMMPS data file to write")->required();

  auto* bench = app.add_subcommand("bench", "time a benchmark case");
  bench->add_option("case", bench_name,
                    "benchmark: edmd-hs (edmd-hs-rough: with Walton friction and spin), fill-incline3d or "
                    "fill-tumbler2d (hybrid against DEM fill), core-latency (a cache line between two cores), memory (one core's bandwidth by array size), or a "
                    "scene of experiments/bench/ (incline3d-thin, incline3d-scale, tumbler2d, ...)")
      ->required();
  bench->add_option("--out", bench_out, "where the settled state and the figures go");
  bench->add_option("--steps", bench_steps, "timed steps (edmd-hs: timed collisions, use ~5e6)");
  bench->add_option("--threads", bench_threads, "threads of the DEM step")->check(CLI::Range(1, 64));

  app.add_subcommand("keys", "list every scene key with its default, range and meaning");
  auto* compacity = add_compacity_command(app);
  auto* sweep = add_sweep_command(app);
  auto* pack = add_pack_command(app);
  auto* record = add_record_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (*run) return run_command(scene_path, out_dir, sets, run_options);
    if (*peek) return peek_command(peek_run, out_dir, peek_overwrite);
    if (*prepare) return prepare_command(scene_path, data_path, sets);
    if (*tile) {
      LammpsData tiled;
      try {
        tiled = tile_periodic(read_lammps_data(tile_in), tile_times[0], tile_times[1]);
      } catch (const std::invalid_argument& e) {
        throw InputError(tile_in, "", e.what());
      }
      write_lammps_data(tile_out, tiled);
      std::cout << "wrote " << tiled.atoms.size() << " atoms to " << tile_out << "\n";
      return 0;
    }
    if (*bench) return bench_command(bench_name, bench_out, bench_steps, bench_threads);
    if (*compacity) return run_compacity_command(*compacity);
    if (*sweep) return run_sweep_command(*sweep);
    if (*pack) return run_pack_command(*pack);
    if (*record) return run_record_command(*record);
    std::cout << scene_schema_markdown();
    return 0;
  } catch (const StopRequested& stop) {
    std::cerr << "\ngranseg: stopped at " << stop.where << "\n";
    return 3;
  } catch (const InputError& e) {
    std::cerr << "granseg: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "granseg: error: " << e.what() << "\n";
    return 1;
  }
}
