// What a scene run hands back: a summary, named tables, and hooks through
// which the caller sees progress and snapshots. The engine writes no files;
// the caller (app/) turns these into summary.json, CSV and .vtp files.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "dem/step_phases.hpp"

namespace granseg {

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

struct NamedTable {
  std::string name;  // file stem, e.g. "tracers"
  Table table;
};

struct RunOutput {
  nlohmann::json summary;
  std::vector<NamedTable> tables;
};

// Bead state in 3D coordinates (2D scenes put their vertical axis in z, y = 0).
struct Snapshot {
  double time = 0;
  std::uint64_t step = 0;  // flow steps done
  std::vector<std::array<double, 3>> x, v, omega;
  std::vector<double> radius;
  std::vector<int> type;
  std::vector<std::int64_t> id;
};

struct Progress {
  std::string phase;       // "settling" or "flow"
  double sim_time = 0;     // within the phase [s]
  double phase_time = 0;   // the phase's planned length [s] (settling: its maximum)
  double steps_per_second = 0;
  double eta_seconds = 0;  // for the phase
  std::string detail;      // e.g. the first tracer's height, to watch a long run
};

// Where in a run a checkpoint was taken: in the preparation's settling
// (before the tracers are released) or in the flow.
enum class CheckpointStage : std::uint32_t { flow = 0, settling = 1 };

// Everything the run needs to continue exactly from here, as an in-memory
// archive (header and layout: io/checkpoint.hpp). Handed out every
// run.checkpoint_interval of settling time, at the start of the flow and
// every run.checkpoint_interval of flow; passing `state` back to the scene's
// run function continues the run bitwise as if never interrupted.
struct Checkpoint {
  std::vector<std::byte> state;
  std::uint64_t step = 0;         // flow steps done (0 while settling)
  std::uint64_t total_steps = 0;  // flow steps planned
  double time = 0;                // simulated flow time [s]; while settling, the settling's clock
  CheckpointStage stage = CheckpointStage::flow;
};

// A hook may throw to stop the run (the exception leaves the run function);
// the checkpoints handed out before stay valid.
struct RunHooks {
  std::function<void(const Progress&)> progress;
  std::function<void(const Snapshot&)> snapshot;
  std::function<void(const Checkpoint&)> checkpoint;
};

// A timed flow without observers (the benchmarks): particle-steps per second.
struct FlowTiming {
  std::size_t particles = 0;
  std::uint64_t steps = 0;
  double seconds = 0;
  double particle_steps_per_second = 0;
  std::size_t rebuilds = 0;
  // At the end of the timed steps: the pairs listed (within reach and skin)
  // and those in contact, both blocks, so that costs per pair compare
  // between scenes.
  std::size_t listed_pairs = 0, contacts = 0;
  bool prefetch_partners = false;  // DemSystem::prefetches_partners at the end,
  double partner_span_bytes = 0.0;  // and the span it weighed
  std::vector<StepPhases> phases;  // each thread's time in the parts of the timed steps
};

}  // namespace granseg
