#include "sweep_command.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/input_error.hpp"
#include "io/scene_file.hpp"
#include "io/sweep_file.hpp"

extern char** environ;

namespace granseg {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string sweep_file, out_dir;
  int jobs = 0;  // 0: one per core
  bool slurm = false, list = false;
};
Options options;

enum class CaseState { finished, shorter, interrupted, pending };

// A case is finished when it has a summary from a run as long as the sweep
// now asks (`duration`, its resolved run.duration). A shorter finished
// incline or tumbler run is run again with --resume, which extends it from
// its final checkpoint (or says why it cannot, e.g. a run from before
// granseg kept one).
CaseState state_of(const fs::path& dir, double duration) {
  if (fs::exists(dir / "summary.json")) {
    try {
      const auto scene = nlohmann::json::parse(std::ifstream(dir / "summary.json")).at("scene");
      const std::string type = scene.at("scene").at("type");
      if ((type == "incline" || type == "tumbler") && scene.at("run").at("duration").get<double>() < duration)
        return CaseState::shorter;
    } catch (const nlohmann::json::exception&) {
      // not a summary this granseg can read: the case stands as it is
    }
    return CaseState::finished;
  }
  if (fs::exists(fs::path(dir.string() + ".partial"))) return CaseState::interrupted;
  return CaseState::pending;
}

const char* to_string(CaseState s) {
  switch (s) {
    case CaseState::finished: return "finished";
    case CaseState::shorter: return "shorter";
    case CaseState::interrupted: return "interrupted";
    case CaseState::pending: break;
  }
  return "pending";
}

// Where an interrupted case's last checkpoint is: " (settling, t = 0.4 s)",
// " (t = 4.8 s of 24 s)", or " (no checkpoint yet)".
std::string where_interrupted(const fs::path& dir) {
  const fs::path ckpt = fs::path(dir.string() + ".partial") / "checkpoint.bin";
  if (!fs::exists(ckpt)) return " (no checkpoint yet)";
  try {
    const CheckpointHeader h = read_checkpoint_file(ckpt.string()).header;
    if (h.stage == CheckpointStage::settling) return fmt::format(" (settling, t = {:.4g} s)", h.flow_time);
    const double dt = h.flow_step > 0 ? h.flow_time / double(h.flow_step) : 0.0;
    return fmt::format(" (t = {:.4g} s of {:.4g} s)", h.flow_time, dt * double(h.flow_steps));
  } catch (const std::exception& e) {
    return fmt::format(" (checkpoint unreadable: {})", e.what());
  }
}

// The run.duration each case will have (its scene with the case's --set).
std::vector<double> planned_durations(const Sweep& sw) {
  std::vector<double> d;
  for (const auto& c : sw.cases) d.push_back(load_scene(sw.scene, c.sets).run.duration);
  return d;
}

std::string self_executable() { return fs::read_symlink("/proc/self/exe").string(); }

std::vector<std::string> run_arguments(const std::string& exe, const Sweep& sw, const SweepCase& c,
                                       const fs::path& out) {
  std::vector<std::string> args = {exe, "run", fs::absolute(sw.scene).string(), "--out", (out / c.name).string(),
                                   "--resume"};
  for (const auto& s : c.sets) args.insert(args.end(), {"--set", s});
  return args;
}

// Starts one case with its output appended to DIR/NAME.log.
pid_t spawn_case(const std::vector<std::string>& args, const std::string& log) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int err = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) throw std::runtime_error(fmt::format("cannot start {}: {}", argv[0], std::strerror(err)));
  return pid;
}

// The last progress line a case wrote (its log's last non-empty line).
std::string last_line(const std::string& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line)) {
    const auto cr = line.find_last_of('\r');
    if (cr != std::string::npos) line = line.substr(cr + 1);
    if (!line.empty()) last = line;
  }
  return last;
}

void write_text(const std::string& path, const std::string& text) {
  write_atomically(path, [&](std::FILE* f) { std::fputs(text.c_str(), f); });
}

std::string shell_word(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// DIR/sweep.slurm runs case $SLURM_ARRAY_TASK_ID of DIR/cases.txt (one
// command line per case); resubmitting it resumes like a local rerun.
void write_slurm(const Sweep& sw, const fs::path& out) {
  const std::string exe = self_executable();
  std::string cases;
  for (const auto& c : sw.cases) {
    std::string line;
    for (const auto& a : run_arguments(exe, sw, c, fs::absolute(out))) {
      if (!line.empty()) line += ' ';
      line += shell_word(a);
    }
    cases += line + "\n";
  }
  write_text((out / "cases.txt").string(), cases);
  const std::string script = fmt::format(
      "#!/bin/bash\n"
      "# {} cases of {}; one granseg run per array task, resumable.\n"
      "#SBATCH --job-name=granseg-sweep\n"
      "#SBATCH --array=0-{}\n"
      "#SBATCH --cpus-per-task=1\n"
      "#SBATCH --output={}/slurm-%A_%a.log\n"
      "set -euo pipefail\n"
      "line=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" {})\n"
      "eval \"$line\"\n",
      sw.cases.size(), sw.file, sw.cases.size() - 1, fs::absolute(out).string(),
      shell_word((fs::absolute(out) / "cases.txt").string()));
  write_text((out / "sweep.slurm").string(), script);
}

int run(const Sweep& sw, const fs::path& out, int jobs) {
  const std::string exe = self_executable();
  std::vector<std::size_t> todo;
  std::size_t finished = 0;
  const std::vector<double> duration = planned_durations(sw);
  for (std::size_t k = 0; k < sw.cases.size(); ++k) {
    const CaseState st = state_of(out / sw.cases[k].name, duration[k]);
    if (st == CaseState::finished) ++finished;
    else todo.push_back(k);
  }
  std::printf("sweep %s: %zu cases, %zu finished, %zu to run, %d at a time; logs in %s/NAME.log\n",
              sw.file.c_str(), sw.cases.size(), finished, todo.size(), jobs, out.c_str());
  std::fflush(stdout);
  std::map<pid_t, std::pair<std::size_t, Clock::time_point>> running;
  std::size_t next = 0, failed = 0;
  auto last_report = Clock::now();
  while (next < todo.size() || !running.empty()) {
    while (next < todo.size() && running.size() < std::size_t(jobs)) {
      const SweepCase& c = sw.cases[todo[next]];
      const std::string log = (out / (c.name + ".log")).string();
      const CaseState st = state_of(out / c.name, duration[todo[next]]);
      running[spawn_case(run_arguments(exe, sw, c, out), log)] = {todo[next], Clock::now()};
      std::printf("started  %s%s\n", c.name.c_str(),
                  st == CaseState::interrupted ? " (resuming)" : st == CaseState::shorter ? " (extending)" : "");
      std::fflush(stdout);
      ++next;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid > 0 && running.count(pid)) {
      const auto [k, t0] = running[pid];
      running.erase(pid);
      const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
      failed += !ok;
      finished += ok;
      const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
      std::printf("%s %s in %.0f s [%zu/%zu finished]%s\n", ok ? "finished" : "FAILED  ", sw.cases[k].name.c_str(),
                  wall, finished, sw.cases.size(),
                  ok ? "" : fmt::format(" exit {}; see {}.log", WIFEXITED(status) ? WEXITSTATUS(status) : -1,
                                        (out / sw.cases[k].name).string()).c_str());
      std::fflush(stdout);
      continue;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    if (std::chrono::duration<double>(Clock::now() - last_report).count() > 60.0) {
      last_report = Clock::now();
      for (const auto& [p, entry] : running)
        std::printf("  %s: %s\n", sw.cases[entry.first].name.c_str(),
                    last_line((out / (sw.cases[entry.first].name + ".log")).string()).c_str());
      std::fflush(stdout);
    }
  }
  std::printf("sweep done: %zu finished, %zu failed\n", finished, failed);
  return failed ? 1 : 0;
}

}  // namespace

CLI::App* add_sweep_command(CLI::App& app) {
  auto* sub = app.add_subcommand("sweep", "run every case of a sweep file, several at a time, resumable");
  sub->add_option("sweep", options.sweep_file, "sweep file (TOML: scene, [set], [vary])")->required();
  sub->add_option("--out", options.out_dir, "results folder: one folder per case, NAME.log beside it")->required();
  sub->add_option("--jobs", options.jobs, "cases run at a time (default: one per core)")->check(CLI::Range(1, 256));
  sub->add_flag("--slurm", options.slurm, "write --out/sweep.slurm and cases.txt (a SLURM job array) and stop");
  sub->add_flag("--list", options.list,
                "list the cases and their state (finished; shorter: finished, but shorter than the sweep's "
                "run.duration, to be extended; interrupted, or running elsewhere, with its last checkpoint's "
                "time; pending) and stop");
  return sub;
}

int run_sweep_command(const CLI::App&) {
  const Sweep sw = load_sweep(options.sweep_file);
  const fs::path out = options.out_dir;
  if (options.list) {
    const std::vector<double> duration = planned_durations(sw);
    for (std::size_t k = 0; k < sw.cases.size(); ++k) {
      std::string sets;
      for (const auto& s : sw.cases[k].sets) sets += " " + s;
      const fs::path dir = out / sw.cases[k].name;
      const CaseState st = state_of(dir, duration[k]);
      std::printf("%-12s %s:%s%s\n", to_string(st), sw.cases[k].name.c_str(), sets.c_str(),
                  st == CaseState::interrupted ? where_interrupted(dir).c_str() : "");
    }
    return 0;
  }
  fs::create_directories(out);
  if (options.slurm) {
    write_slurm(sw, out);
    std::printf("wrote %s/sweep.slurm (%zu array tasks) and cases.txt: sbatch %s/sweep.slurm\n", out.c_str(),
                sw.cases.size(), out.c_str());
    return 0;
  }
  const int jobs = options.jobs > 0 ? options.jobs : std::max(1u, std::thread::hardware_concurrency());
  return run(sw, out, jobs);
}

}  // namespace granseg
