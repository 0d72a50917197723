#include "io/run_record.hpp"

#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include "core/build_info.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/input_error.hpp"
#include "io/results_files.hpp"
#include "io/scene_file.hpp"

namespace granseg {
namespace fs = std::filesystem;
namespace {

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return stamp;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const fs::path& p, const std::string& text) {
  write_atomically(p.string(), [&](std::FILE* out) { std::fwrite(text.data(), 1, text.size(), out); });
}

bool valid_name(const std::string& name) {
  if (name.empty() || name.size() > 120 || name.front() == '.') return false;
  if (name.size() > 8 && name.ends_with(".partial")) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
           c == '-';
  });
}

// The resolved scene (summary.json "scene") as a scene file.
std::string scene_toml(const nlohmann::json& scene, const std::string& run_dir) {
  const std::string header = fmt::format(
      "# The scene as run: the fully resolved scene of {}/summary.json (every key, with\n"
      "# the value the engine used), written back as a scene file by `granseg record`.\n"
      "# Rerun it with: granseg run scene.toml --out DIR\n",
      run_dir);
  return scene_file_text(scene, header);
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string first_field(const std::string& line) { return line.substr(0, line.find(',')); }

}  // namespace

nlohmann::json this_machine() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = 0;
  std::string cpu;
  std::ifstream info("/proc/cpuinfo");
  for (std::string line; cpu.empty() && std::getline(info, line);)
    if (line.starts_with("model name"))
      if (auto colon = line.find(':'); colon != std::string::npos) cpu = line.substr(line.find_first_not_of(" \t", colon + 1));
  return {{"host", std::string(host)}, {"cpu", cpu}, {"cores", std::thread::hardware_concurrency()}};
}

nlohmann::json subsample_csv(const std::string& from, const std::string& to, std::size_t max_rows) {
  const std::vector<std::string> all = lines_of(read_text(from));
  std::vector<std::string> comments, data;
  std::string header;
  for (const auto& line : all) {
    if (line.starts_with("#")) comments.push_back(line);
    else if (header.empty()) header = line;
    else if (!line.empty()) data.push_back(line);
  }
  const std::size_t n = data.size();
  max_rows = std::max<std::size_t>(max_rows, 2);
  if (n <= max_rows) {
    write_text(to, read_text(from));
    return {{"rows", n}, {"rows_in_run", n}, {"every", 1}};
  }
  // Groups of rows: one per time when the first column is t, else one per row.
  const bool by_time = first_field(header) == "t";
  std::vector<std::size_t> group_start;
  for (std::size_t i = 0; i < n; ++i)
    if (!by_time || i == 0 || first_field(data[i]) != first_field(data[i - 1])) group_start.push_back(i);
  const std::size_t groups = group_start.size();
  const double rows_per_group = double(n) / double(groups);
  std::size_t every = 1;
  auto kept_rows = [&](std::size_t k) {  // rows kept at stride k (groups 0, k, 2k, ... and the last)
    const std::size_t g = (groups - 1) / k + 1 + ((groups - 1) % k != 0);
    return std::size_t(g * rows_per_group + 0.5);
  };
  while (kept_rows(every) > max_rows && every < groups) ++every;
  std::vector<std::string> kept;
  for (std::size_t g = 0; g < groups; ++g) {
    if (g % every != 0 && g != groups - 1) continue;
    const std::size_t end = g + 1 < groups ? group_start[g + 1] : n;
    for (std::size_t i = group_start[g]; i < end; ++i) kept.push_back(data[i]);
  }
  std::string text;
  for (const auto& c : comments) text += c + "\n";
  text += fmt::format(
      "# subsampled by granseg record: one {} in {} of the run's {} rows, the first and the last kept: {} rows "
      "(see record.json)\n",
      by_time ? "time" : "row", every, n, kept.size());
  text += header + "\n";
  for (const auto& line : kept) text += line + "\n";
  write_text(to, text);
  return {{"rows", kept.size()}, {"rows_in_run", n}, {"every", every}, {"by", by_time ? "time" : "row"}};
}

RecordOutcome file_run_into_record(const RecordOptions& o) {
  std::string run = o.run_dir;
  while (run.size() > 1 && run.back() == '/') run.pop_back();
  const std::string unfinished =
      "is an unfinished run: granseg writes a run to DIR.partial and renames it DIR when it has finished; file the "
      "finished DIR";
  if (run.ends_with(".partial")) throw InputError(run, "", unfinished);
  if (!fs::exists(run)) {
    if (fs::exists(run + ".partial"))
      throw InputError(run, "", "has not finished: only " + run + ".partial exists (the run is going on, or was "
                                "interrupted: continue it with granseg run ... --resume); file it once it has finished");
    throw InputError(run, "", "no such run folder");
  }
  if (!fs::is_directory(run)) throw InputError(run, "", "is not a folder (give a run's --out folder)");
  if (fs::exists(fs::path(run) / "checkpoint.bin")) throw InputError(run, "", "holds checkpoint.bin: it " + unfinished);
  const fs::path summary_path = fs::path(run) / "summary.json";
  if (!fs::exists(summary_path))
    throw InputError(run, "", "holds no summary.json: not a finished granseg run (a run writes it last)");
  nlohmann::json summary;
  try {
    summary = nlohmann::json::parse(read_text(summary_path));
  } catch (const std::exception& e) {
    throw InputError(summary_path.string(), "", std::string("is not readable JSON: ") + e.what());
  }
  if (!summary.is_object() || !summary.contains("scene") || !summary.contains("git_revision"))
    throw InputError(summary_path.string(), "", "lacks \"scene\" or \"git_revision\": not a granseg run's summary");
  if (summary.contains("interim"))
    throw InputError(run, "", "holds the interim results of a run in progress (granseg peek), not a finished run: "
                              "file the run itself once it has finished");
  if (!valid_name(o.name))
    throw InputError("--name", "",
                     "'" + o.name + "' is not a case name: use letters, digits, '.', '_' and '-', not starting with '.' "
                     "nor ending in .partial");
  if (o.into.empty()) throw InputError("--into", "", "no record folder given");

  fs::create_directories(o.into);
  const fs::path dest = fs::path(o.into) / o.name;
  const fs::path staging = fs::path(o.into) / (o.name + ".partial");
  if (fs::exists(dest) && !o.overwrite)
    throw InputError(dest.string(), "", "exists already in the record; use --overwrite to replace it");
  fs::remove_all(staging);  // a filing interrupted earlier
  fs::create_directories(staging);

  nlohmann::json files = nlohmann::json::array(), left_out = nlohmann::json::array();
  std::vector<fs::directory_entry> entries(fs::directory_iterator(run), fs::directory_iterator{});
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.path() < b.path(); });
  for (const auto& entry : entries) {
    const std::string name = entry.path().filename().string();
    if (entry.is_directory()) {
      left_out.push_back({{"name", name + "/"}, {"reason", "a folder (snapshots): not a small result file"}});
      continue;
    }
    if (!entry.is_regular_file()) continue;
    const std::uintmax_t bytes = entry.file_size();
    const fs::path to = staging / name;
    if (name == "summary.json") {
      write_text(to, read_text(entry.path()));
      files.push_back({{"name", name}, {"bytes", bytes}, {"copied", "verbatim"}});
    } else if (entry.path().extension() == ".csv") {
      nlohmann::json f = subsample_csv(entry.path().string(), to.string(), o.max_rows);
      const std::uintmax_t filed = fs::file_size(to);
      if (filed > o.max_file_bytes) {
        fs::remove(to);
        left_out.push_back({{"name", name},
                            {"bytes", bytes},
                            {"reason", fmt::format("{} bytes after subsampling to {} rows, over the {} byte limit",
                                                   filed, f["rows"].get<std::size_t>(), o.max_file_bytes)}});
        continue;
      }
      f["name"] = name;
      f["bytes"] = filed;
      f["bytes_in_run"] = bytes;
      files.push_back(std::move(f));
    } else {
      left_out.push_back({{"name", name},
                          {"bytes", bytes},
                          {"reason", "not summary.json nor a CSV table (snapshots, logs and checkpoints are not filed)"}});
    }
  }

  // The scene as run, as a scene file, checked by reading it back.
  const std::string toml = scene_toml(summary.at("scene"), fs::absolute(run).lexically_normal().string());
  write_text(staging / "scene.toml", toml);
  std::string scene_check = "read back: the same resolved scene";
  try {
    const SceneDescription back = parse_scene(toml, (staging / "scene.toml").string());
    // Keys added since the run read back as their defaults, as on --resume.
    if (const auto d = first_scene_difference(resolved_scene_json(back), summary.at("scene")))
      scene_check = fmt::format("read back, but {} resolves to {} against {} in summary.json (its meaning changed since the run)",
                                d->key, d->here, d->checkpoint);
  } catch (const std::exception& e) {
    scene_check = std::string("does not read back with this granseg: ") + e.what();
  }
  files.push_back({{"name", "scene.toml"}, {"bytes", fs::file_size(staging / "scene.toml")}, {"check", scene_check}});

  nlohmann::json machine;
  std::string machine_source;
  if (!o.machine.empty()) {
    machine = o.machine;
    machine_source = "--machine, given when the run was filed";
  } else if (summary.contains("host")) {
    machine = summary["host"];
    machine_source = "summary.json (recorded by the run)";
  } else {
    machine = this_machine();
    machine_source = "the filing machine: the run does not record its machine (runs before the summary's \"host\"); "
                     "pass --machine when another machine ran it";
  }
  nlohmann::json record = {
      {"schema", 1},
      {"name", o.name},
      {"source_run", fs::absolute(run).lexically_normal().string()},
      {"filed_at", utc_now()},
      {"filed_by", {{"granseg_revision", build_info::git_revision}, {"machine", this_machine()}}},
      {"machine", machine},
      {"machine_source", machine_source},
      {"run_provenance",
       "the run's seed, git_revision, finished_at, wall_seconds, compiler and resolved scene are in summary.json"},
      {"limits", {{"max_rows", o.max_rows}, {"max_file_bytes", o.max_file_bytes}}},
      {"files", files},
      {"left_out", left_out}};
  write_json((staging / "record.json").string(), record);

  // Into place: NAME.partial -> NAME, an old NAME moved aside first.
  const fs::path old = fs::path(o.into) / (o.name + ".old.partial");
  if (fs::exists(dest)) {
    fs::remove_all(old);
    fs::rename(dest, old);
  }
  fs::rename(staging, dest);
  fs::remove_all(old);
  return {dest.string(), record};
}

}  // namespace granseg
