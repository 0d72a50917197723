#include "record.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/input_error.hpp"

namespace granseg::validation {
namespace fs = std::filesystem;
namespace {

std::string g_record_dir = std::string(GRANSEG_SOURCE_DIR) + "/results/record";

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw InputError(p.string(), "", "cannot be read");
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception& e) {
    throw InputError(p.string(), "", std::string("is not readable JSON: ") + e.what());
  }
}

}  // namespace

nlohmann::json RecordedRun::scene(const std::string& table, const std::string& key) const {
  const auto s = summary.find("scene");
  if (s == summary.end() || !s->contains(table) || !(*s)[table].contains(key)) return nullptr;
  return (*s)[table][key];
}

nlohmann::json RecordedRun::tracer() const {
  const auto t = summary.find("tracers");
  if (t == summary.end() || !t->is_array() || t->empty()) return nullptr;
  return t->front();
}

nlohmann::json RecordedRun::origin() const {
  // The revisions of a run resumed by other builds: the one that started it
  // ("?" when its checkpoints predate the record), each resume's.
  nlohmann::json revisions = nlohmann::json::array();
  if (const auto r = summary.find("resumes"); r != summary.end() && r->is_array() && !r->empty()) {
    const auto s = summary.find("started_by");
    revisions.push_back(s != summary.end() && s->is_string() ? s->get<std::string>() : std::string("?"));
    for (const auto& resume : *r) revisions.push_back(resume.value("git_revision", std::string("?")));
  }
  return {{"name", name},
          {"git_revision", summary.value("git_revision", std::string("?"))},
          {"revisions", revisions},
          {"finished_at", summary.value("finished_at", std::string("?"))},
          {"filed_at", record.value("filed_at", std::string("?"))},
          {"dir", dir}};
}

std::string revision_text(const nlohmann::json& origin) {
  std::string text = "granseg " + origin.value("git_revision", std::string("?"));
  const auto r = origin.find("revisions");
  if (r == origin.end() || !r->is_array() || r->empty()) return text;
  bool others = false;
  for (const auto& rev : *r) others = others || rev != origin.value("git_revision", std::string("?"));
  if (!others) return text;
  text += " (started by " + r->front().get<std::string>() + ", resumed by ";
  for (std::size_t k = 1; k < r->size(); ++k) text += (k > 1 ? ", " : "") + (*r)[k].get<std::string>();
  return text + ")";
}

std::vector<RecordedRun> load_record(const std::string& dir) {
  std::vector<RecordedRun> runs;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return runs;
  std::vector<fs::path> folders;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (!e.is_directory() || name.starts_with(".") || name.ends_with(".partial")) continue;
    folders.push_back(e.path());
  }
  std::sort(folders.begin(), folders.end());
  for (const auto& f : folders) {
    for (const char* need : {"summary.json", "record.json"})
      if (!fs::exists(f / need))
        throw InputError(f.string(), "",
                         std::string("is not a filed run: it has no ") + need + " (file runs with granseg record)");
    RecordedRun r;
    r.name = f.filename().string();
    r.dir = f.string();
    r.summary = read_json(f / "summary.json");
    r.record = read_json(f / "record.json");
    if (!r.summary.is_object() || !r.summary.contains("scene"))
      throw InputError((f / "summary.json").string(), "", "has no \"scene\": not a granseg run's summary");
    runs.push_back(std::move(r));
  }
  return runs;
}

void set_record_dir(std::string dir) { g_record_dir = std::move(dir); }
const std::string& record_dir() { return g_record_dir; }

int CsvData::column(const std::string& name) const {
  auto it = std::find(columns.begin(), columns.end(), name);
  return it == columns.end() ? -1 : int(it - columns.begin());
}

CsvData read_run_csv(const RecordedRun& run, const std::string& file) {
  CsvData out;
  std::ifstream in(fs::path(run.dir) / file);
  if (!in) return out;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line.starts_with("#")) continue;
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    if (out.columns.empty()) {
      out.columns = fields;
      continue;
    }
    std::vector<double> row;
    for (const auto& f : fields) {
      char* end = nullptr;
      const double v = std::strtod(f.c_str(), &end);
      row.push_back(end == f.c_str() ? std::nan("") : v);
    }
    out.rows.push_back(std::move(row));
  }
  return out;
}

}  // namespace granseg::validation
