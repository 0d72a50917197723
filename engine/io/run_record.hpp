// Results of record: a finished paper-scale run's small outputs, filed under
// results/record/NAME/ so that the validation report can use them without
// rerunning hours of simulation (layout in results/record/README.md):
//
//   summary.json   the run's own, verbatim (seed, git revision, finished_at,
//                  wall_seconds, compiler, host, the fully resolved scene)
//   scene.toml     the resolved scene written back as a scene file:
//                  `granseg run scene.toml --out DIR` reruns the run
//   *.csv          the run's tables; one with more than max_rows data rows is
//                  subsampled (every k-th time, first and last kept), and
//                  says so in a first line starting with '#'
//   record.json    how it was filed: source folder, filing date and host,
//                  the machine that ran it, each file's rows kept of rows in
//                  the run, what was left out and why
//
// Only small files travel: summary.json and CSV tables; snapshots,
// checkpoints and anything over max_file_bytes after subsampling stay
// behind (listed in record.json). The record is assembled in NAME.partial
// beside NAME, every file written through path.tmp and renamed
// (io/atomic_file), and NAME.partial renamed to NAME last: an interrupted
// filing leaves no half-filed NAME.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

namespace granseg {

struct RecordOptions {
  std::string run_dir;  // a finished `granseg run --out` folder
  std::string name;     // case name: letters, digits, '.', '_', '-'; not starting with '.'
  std::string into;     // the record folder (results/record)
  std::string machine;  // what ran it, when the run does not say (empty: see this_machine())
  std::size_t max_rows = 4000;                    // data rows kept per CSV table
  std::uintmax_t max_file_bytes = 2u << 20;       // a filed file larger than this is left out
  bool overwrite = false;                         // replace an existing record of that name
};

struct RecordOutcome {
  std::string dir;        // INTO/NAME
  nlohmann::json record;  // what record.json holds
};

// Files a run. Throws InputError (naming RUN_DIR, NAME or INTO) for an
// unfinished run (RUN_DIR.partial, or a folder still holding checkpoint.bin),
// the interim results of a run in progress (granseg peek: "interim" in summary.json),
// a folder with no readable summary.json, a bad name, or an existing record
// without `overwrite`.
RecordOutcome file_run_into_record(const RecordOptions& options);

// This machine, as the record and a run's summary.json describe it:
// {"host": hostname, "cpu": model name from /proc/cpuinfo, "cores": N}.
nlohmann::json this_machine();

// Copies a CSV table keeping at most max_rows data rows. Lines starting with
// '#' are comments. A table whose first column is "t" is thinned by time
// (all rows of every k-th time, so several tracers stay together), others by
// row; the first and the last are always kept. Returns {"rows": kept,
// "rows_in_run": n, "every": k} (k = 1: copied whole).
nlohmann::json subsample_csv(const std::string& from, const std::string& to, std::size_t max_rows);

}  // namespace granseg
