// What regenerating each figure costs on this machine: every sweep file of
// experiments/sweeps/ (one per paper figure, README "Sweeps"), each case's
// planned particles and flow steps (scene/planned_size.hpp) at a one-thread
// throughput measured on this machine for the same kind of scene, and the
// wall time of the cases that are already of record.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "record.hpp"

namespace granseg::validation {

// A measured one-thread throughput: a run of record or a benchmark.
struct Throughput {
  std::string kind;          // "incline 3D", "tumbler 2D", ...
  std::string model;         // contact.model
  double rate = 0.0;         // particle-steps per second
  std::size_t particles = 0;
  std::string source;        // "record NAME" or "bench CASE"
};

struct CaseCost {
  std::string name;              // the sweep's case folder name
  std::size_t particles = 0;     // planned (walls and tracers included, as the runs count them)
  std::uint64_t flow_steps = 0;
  Throughput throughput;         // the kind's measurement nearest in particles, same contact model if any (rate 0: none)
  double projected_seconds = 0.0;  // particles * flow_steps / rate (0 when there is no rate)
  std::string record_name;       // the run of record that is this case, if any
  double measured_seconds = 0.0;   // its wall_seconds (preparation included)
};

struct SweepCost {
  std::string sweep;             // path relative to the source tree
  std::string kind;
  std::string error;             // the sweep or a case's scene could not be read
  std::vector<CaseCost> cases;
  bool complete_projection = false;  // every case not of record has a throughput
  double all_hours = 0.0;        // every case (measured where of record), longest first on `cores` cores
  double remaining_hours = 0.0;  // the cases not of record, likewise
  int cases_of_record = 0;
  double measured_hours = 0.0;   // the cases of record, summed (one core each)
};

// The one-thread throughputs measured here: the runs of record whose
// resolved scene says run.threads = 1 (older summaries do not say, and are
// not used), and the one-thread benchmarks in bench_dir (CASE-granseg.json
// of make bench, kind read from experiments/bench/CASE.toml) other than the
// large-tracer cases, each at the median of its one-thread paired runs of as
// many steps where bench_dir/paired-runs.txt has some, else at its own rate.
std::vector<Throughput> measured_throughputs(const std::vector<RecordedRun>& record, const std::string& bench_dir,
                                             const std::string& bench_scenes_dir);

// One entry per sweep file under sweeps_dir, in name order.
std::vector<SweepCost> figure_costs(const std::string& sweeps_dir, const std::vector<RecordedRun>& record,
                                    const std::vector<Throughput>& throughputs, int cores);

nlohmann::json costs_json(const std::vector<SweepCost>& costs, int cores);
std::string costs_markdown(const std::vector<SweepCost>& costs, int cores);

}  // namespace granseg::validation
