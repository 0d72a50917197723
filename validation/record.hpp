// Reading the results of record (results/record/NAME/, filed by `granseg
// record`, layout in io/run_record.hpp and results/record/README.md) for the
// paper tier's claims and figures.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace granseg::validation {

struct RecordedRun {
  std::string name;            // the case name (folder name)
  std::string dir;             // its folder
  nlohmann::json summary;      // summary.json
  nlohmann::json record;       // record.json

  // summary.json's resolved scene value scene[table][key] (null if absent).
  nlohmann::json scene(const std::string& table, const std::string& key) const;
  // The first tracer's entry of summary.json "tracers" (null if none).
  nlohmann::json tracer() const;
  // Where the result comes from, for the report: {"name", "git_revision",
  // "revisions", "finished_at", "filed_at", "dir"}; "revisions" is empty for
  // a run never resumed, else the starting revision ("?" when unknown) and
  // each resume's.
  nlohmann::json origin() const;
};

// "granseg 7bf878b22469", or for a run resumed by other builds "granseg
// 7bf878b22469 (started by ?, resumed by 3a04f6b4e2b1, 7bf878b22469)".
std::string revision_text(const nlohmann::json& origin);

// Every filed run under `dir`, in name order. A missing folder is an empty
// record. Hidden folders and NAME.partial (a filing in progress) are skipped;
// any other folder must hold readable summary.json and record.json
// (InputError naming it otherwise: a damaged record fails the claims that
// read it, it is never taken as empty).
std::vector<RecordedRun> load_record(const std::string& dir);

// The record folder the paper tier reads: granseg-validate --record DIR,
// by default the source tree's results/record.
void set_record_dir(std::string dir);
const std::string& record_dir();

// A CSV table of a filed run, columns by name; lines starting with '#' (the
// subsampling note) are skipped, "nan" read as NaN. An absent file gives no
// columns and no rows.
struct CsvData {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const;  // -1 when absent
};
CsvData read_run_csv(const RecordedRun& run, const std::string& file);

}  // namespace granseg::validation
