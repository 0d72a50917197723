#include "figure_cost.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <queue>
#include <set>
#include <sstream>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "io/checkpoint.hpp"
#include "io/scene_file.hpp"
#include "io/sweep_file.hpp"
#include "observables/series_analysis.hpp"
#include "scene/planned_size.hpp"

namespace granseg::validation {
namespace fs = std::filesystem;
namespace {

// Keys that change how a run reports, not what it simulates: those a
// resumed run may change, and the snapshots.
bool ignored_key(const std::string& table, const std::string& key) {
  return key_may_change_on_resume(table + "." + key) || (table == "run" && key == "snapshot_interval");
}

bool same_value(const nlohmann::json& a, const nlohmann::json& b) {
  if (a.is_number() && b.is_number()) {
    const double x = a.get<double>(), y = b.get<double>();
    return std::abs(x - y) <= 1e-9 * std::max(std::abs(x), std::abs(y));
  }
  return a == b;
}

// A run of record is the case when every key both resolved scenes hold agrees
// (keys added to the schema after the run was made are not in its summary).
bool same_scene(const nlohmann::json& planned, const nlohmann::json& recorded) {
  if (!recorded.is_object()) return false;
  for (const auto& [table, keys] : planned.items()) {
    if (!keys.is_object() || !recorded.contains(table)) continue;
    for (const auto& [key, value] : keys.items())
      if (!ignored_key(table, key) && recorded[table].contains(key) && !same_value(value, recorded[table][key]))
        return false;
  }
  return true;
}

std::string kind_of(const nlohmann::json& scene) {
  const nlohmann::json s = scene.is_object() ? scene.value("scene", nlohmann::json()) : nlohmann::json();
  if (!s.is_object() || !s["type"].is_string() || !s["dimension"].is_number()) return "";
  return fmt::format("{} {}D", s["type"].get<std::string>(), s["dimension"].get<int>());
}

std::string model_of(const nlohmann::json& scene) {
  const nlohmann::json c = scene.is_object() ? scene.value("contact", nlohmann::json()) : nlohmann::json();
  return c.is_object() && c["model"].is_string() ? c["model"].get<std::string>() : "";
}

// The kind's measurement nearest in particle count (on a log scale: the
// cost per particle-step changes with the bed's size through the cache),
// with the same normal-force model where there is one (the source then says
// which model it was measured with).
Throughput nearest(const std::vector<Throughput>& all, const std::string& kind, const std::string& model,
                   std::size_t particles) {
  for (const bool same_model : {true, false}) {
    Throughput best;
    double distance = INFINITY;
    for (const Throughput& t : all)
      if (t.kind == kind && (!same_model || t.model == model) && t.particles > 0 && particles > 0) {
        const double dist = std::abs(std::log(double(t.particles) / double(particles)));
        if (dist < distance) distance = dist, best = t;
      }
    if (best.rate > 0) {
      if (!same_model) best.source += " (contact model " + best.model + ")";
      return best;
    }
  }
  return {};
}

// Longest processing time first on `cores` cores: the sweep runner's
// --jobs keeps every core busy with the next case in file order, so this is
// a lower bound within 4/3 of the runner's own schedule.
double makespan(std::vector<double> jobs, int cores) {
  std::sort(jobs.rbegin(), jobs.rend());
  std::priority_queue<double, std::vector<double>, std::greater<double>> load;
  for (int k = 0; k < std::max(1, cores); ++k) load.push(0.0);
  for (double j : jobs) {
    const double t = load.top();
    load.pop();
    load.push(t + j);
  }
  double end = 0;
  while (!load.empty()) end = std::max(end, load.top()), load.pop();
  return end;
}

std::string hours(double h) { return h <= 0 ? "0" : h < 10 ? fmt::format("{:.2f}", h) : fmt::format("{:.0f}", h); }

// The median rate of the one-thread paired runs of `name` at `steps` steps
// that make bench kept in bench_dir/paired-runs.txt ("CASE STEPS THREADS
// RATE" lines), and how many there were (0: none, or no file).
std::pair<double, std::size_t> paired_median(const fs::path& bench_dir, const std::string& name, long steps) {
  std::ifstream in(bench_dir / "paired-runs.txt");
  std::vector<double> rates;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream row(line);
    std::string c;
    long st = 0, threads = 0;
    double rate = 0.0;
    if (row >> c >> st >> threads >> rate && c == name && st == steps && threads == 1 && rate > 0)
      rates.push_back(rate);
  }
  if (rates.empty()) return {0.0, 0};
  return {median_of(rates), rates.size()};
}

}  // namespace

std::vector<Throughput> measured_throughputs(const std::vector<RecordedRun>& record, const std::string& bench_dir,
                                             const std::string& bench_scenes_dir) {
  std::vector<Throughput> out;
  for (const RecordedRun& run : record) {
    const nlohmann::json sc = run.summary.value("scene", nlohmann::json());
    const double rate = run.summary.value("particle_steps_per_second", 0.0);
    const nlohmann::json threads = sc.is_object() ? sc.value("run", nlohmann::json::object()).value("threads", nlohmann::json()) : nlohmann::json();
    if (rate > 0 && threads == 1)
      out.push_back({kind_of(sc), model_of(sc), rate, run.summary.value("particles", std::size_t(0)), "record " + run.name});
  }
  if (!fs::is_directory(bench_dir)) return out;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(bench_dir))
    if (e.path().filename().string().ends_with("-granseg.json")) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    try {
      const nlohmann::json j = nlohmann::json::parse(std::ifstream(f));
      const std::string name = j.value("case", std::string());
      const fs::path scene = fs::path(bench_scenes_dir) / (name + ".toml");
      if (j.value("threads", 0) != 1 || !j.contains("particle_steps_per_second") || !fs::exists(scene)) continue;
      // The large-tracer cases (a tracer of 20 or 60 d, or its bed with the
      // tracer cut out, CASE-none) measure what a tracer costs, not a bed's
      // throughput: a fifth of their bed is the tracer or its hole.
      const SceneDescription bench_scene = load_scene(scene.string());
      if (name.ends_with("-none") || bench_scene.tracers.count > 0 || bench_scene.tracers.volume_fraction > 0) continue;
      const nlohmann::json resolved = resolved_scene_json(bench_scene);
      // The median of the case's paired runs where make bench made some (as
      // its own projection does): a single run carries its minute of the host.
      const auto [median, runs] = paired_median(bench_dir, name, j.value("steps", 0L));
      const double rate = runs ? median : j["particle_steps_per_second"].get<double>();
      const std::string source = runs ? fmt::format("bench {} (median of {} paired runs)", name, runs) : "bench " + name;
      out.push_back({kind_of(resolved), model_of(resolved), rate, j.value("atoms", std::size_t(0)), source});
    } catch (const std::exception&) {
      // Not a benchmark result of this code (or a half-written one): not a measurement.
    }
  }
  return out;
}

std::vector<SweepCost> figure_costs(const std::string& sweeps_dir, const std::vector<RecordedRun>& record,
                                    const std::vector<Throughput>& throughputs, int cores) {
  std::vector<fs::path> files;
  if (fs::is_directory(sweeps_dir))
    for (const auto& e : fs::directory_iterator(sweeps_dir))
      if (e.path().extension() == ".toml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<SweepCost> out;
  for (const fs::path& file : files) {
    SweepCost sc;
    sc.sweep = file.lexically_relative(fs::path(sweeps_dir).parent_path().parent_path()).string();
    try {
      const Sweep sweep = load_sweep(file.string());
      std::vector<double> all, remaining;
      sc.complete_projection = true;
      for (const SweepCase& c : sweep.cases) {
        const SceneDescription scene = load_scene(sweep.scene, c.sets);
        const nlohmann::json resolved = resolved_scene_json(scene);
        if (sc.kind.empty()) sc.kind = kind_of(resolved);
        const PlannedSize plan = planned_size(scene);
        CaseCost cc;
        cc.name = c.name;
        cc.particles = plan.particles();
        cc.flow_steps = plan.flow_steps;
        cc.throughput = nearest(throughputs, sc.kind, model_of(resolved), cc.particles);
        if (cc.throughput.rate > 0) cc.projected_seconds = double(cc.particles) * double(cc.flow_steps) / cc.throughput.rate;
        for (const RecordedRun& run : record)
          if (same_scene(resolved, run.summary.value("scene", nlohmann::json()))) {
            cc.record_name = run.name;
            cc.measured_seconds = run.summary.value("wall_seconds", 0.0);
            break;
          }
        if (!cc.record_name.empty()) {
          ++sc.cases_of_record;
          sc.measured_hours += cc.measured_seconds / 3600;
          all.push_back(cc.measured_seconds);
        } else {
          if (!(cc.throughput.rate > 0)) sc.complete_projection = false;
          all.push_back(cc.projected_seconds);
          remaining.push_back(cc.projected_seconds);
        }
        sc.cases.push_back(std::move(cc));
      }
      sc.all_hours = makespan(all, cores) / 3600;
      sc.remaining_hours = makespan(remaining, cores) / 3600;
    } catch (const std::exception& e) {
      sc.error = e.what();
    }
    out.push_back(std::move(sc));
  }
  return out;
}

nlohmann::json costs_json(const std::vector<SweepCost>& costs, int cores) {
  auto or_null = [](bool ok, double v) { return ok ? nlohmann::json(v) : nlohmann::json(); };
  nlohmann::json sweeps = nlohmann::json::array();
  for (const SweepCost& s : costs) {
    nlohmann::json cases = nlohmann::json::array();
    for (const CaseCost& c : s.cases) {
      const bool rated = c.throughput.rate > 0, recorded = !c.record_name.empty();
      cases.push_back({{"name", c.name},
                       {"planned_particles", c.particles},
                       {"flow_steps", c.flow_steps},
                       {"throughput", or_null(rated, c.throughput.rate)},
                       {"throughput_from", rated ? nlohmann::json(c.throughput.source) : nlohmann::json()},
                       {"projected_seconds", or_null(rated, c.projected_seconds)},
                       {"of_record", recorded ? nlohmann::json(c.record_name) : nlohmann::json()},
                       {"measured_seconds", or_null(recorded, c.measured_seconds)}});
    }
    sweeps.push_back({{"sweep", s.sweep},
                      {"kind", s.kind},
                      {"error", s.error.empty() ? nlohmann::json() : nlohmann::json(s.error)},
                      {"wall_hours_all_cases", or_null(s.error.empty() && s.complete_projection, s.all_hours)},
                      {"wall_hours_still_to_run", or_null(s.error.empty() && s.complete_projection, s.remaining_hours)},
                      {"cases_of_record", s.cases_of_record},
                      {"measured_wall_hours", s.measured_hours},
                      {"cases", cases}});
  }
  return {{"cores", cores}, {"sweeps", sweeps}};
}

std::string costs_markdown(const std::vector<SweepCost>& costs, int cores) {
  std::string md = fmt::format(
      "## Cost of each figure on this machine\n\n"
      "Each figure's sweep file (`experiments/sweeps/`, README \"Sweeps\"): its cases' planned particles and flow "
      "steps, at the one-thread throughput measured here for the same kind of scene nearest in size (a run of "
      "record that says it ran on one thread, or a `make bench` result in results/bench/), one case per core on "
      "{} cores, longest first; preparation not counted (a few percent). The runs of record shared the machine "
      "with other work, so their throughputs vary by up to 2x: read the projections as within a factor of 2. "
      "Measured: the wall time of the cases already of record, as they ran (preparation included); the total "
      "counts those as measured.\n\n"
      "| sweep | kind | cases | particles per case | flow steps per case | throughput used [particle-steps/s] | "
      "wall h, all cases | of record | measured wall h | wall h still to run |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n",
      cores);
  auto range = [](auto a, auto b, const char* f) {
    return a == b ? fmt::format(fmt::runtime(f), a) : fmt::format(fmt::runtime(f), a) + "-" + fmt::format(fmt::runtime(f), b);
  };
  for (const SweepCost& s : costs) {
    if (!s.error.empty()) {
      md += fmt::format("| `{}` | cannot be read: {} | | | | | | | | |\n", s.sweep, s.error);
      continue;
    }
    std::size_t pmin = SIZE_MAX, pmax = 0;
    std::uint64_t smin = UINT64_MAX, smax = 0;
    double rmin = INFINITY, rmax = 0;
    std::set<std::string> sources;
    for (const CaseCost& c : s.cases) {
      pmin = std::min(pmin, c.particles), pmax = std::max(pmax, c.particles);
      smin = std::min(smin, c.flow_steps), smax = std::max(smax, c.flow_steps);
      if (c.record_name.empty() && c.throughput.rate > 0) {
        rmin = std::min(rmin, c.throughput.rate), rmax = std::max(rmax, c.throughput.rate);
        sources.insert(c.throughput.source);
      }
    }
    const bool still = s.cases_of_record < int(s.cases.size());
    const std::string rate = !still ? "(all of record)"
                             : rmax > 0 ? fmt::format("{} ({})", range(rmin, rmax, "{:.3g}"), fmt::join(sources, "; ")) +
                                              (s.complete_projection ? "" : " (some cases: none)")
                                        : std::string("none measured for this kind");
    const std::string unknown = "unknown";
    md += fmt::format("| `{}` | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", s.sweep, s.kind, s.cases.size(),
                      range(pmin, pmax, "{}"), range(smin, smax, "{}"), rate,
                      s.complete_projection ? hours(s.all_hours) : unknown, s.cases_of_record, hours(s.measured_hours),
                      s.complete_projection ? hours(s.remaining_hours) : unknown);
  }
  md += "\nPer case (planned particles, the throughput used and where it was measured, the projection, and the "
        "run of record where there is one) in `validation.json` under `figure_costs`.\n\n";
  return md;
}

}  // namespace granseg::validation
