// Scene "incline": the paper's rough incline, 2D and 3D.
//  1. Beads placed at random fall on a sticky plane; those touching z = 0
//     freeze and form the rough base (paper, "The numerical method").
//  2. Tracers are released at the surface, the bottom or at random.
//  3. Gravity is tilted by the slope and the bed flows, periodic along x
//     (and y in 3D); observables are sampled every run.sample_interval.
#pragma once

#include <cstddef>
#include <span>

#include "io/lammps_data.hpp"
#include "scene/description.hpp"
#include "scene/run_output.hpp"

namespace granseg {

// Prepares the bed (or reads it), then flows it. With `resume_from` (a
// Checkpoint's state from an earlier run of the same scene) it skips the
// preparation and continues the flow from the checkpoint: the output is then
// that of the uninterrupted run, wall-clock fields aside. Throws InputError
// when the checkpoint is of another scene (naming the first differing key)
// and ArchiveError when it cannot be read.
RunOutput run_incline(const SceneDescription& s, const RunHooks& hooks, std::span<const std::byte> resume_from = {});

// Steps 1 and 2 only (or the state of initial.lammps_data with tracers
// released), as a LAMMPS data file's content: for side-by-side runs.
LammpsData prepare_incline(const SceneDescription& s, const RunHooks& hooks);

// The bed that steps 1 and 2 prepare (random placement, fill by
// incline.fill, tracers), measured: for the fill benchmark.
struct InclineFillResult {
  nlohmann::json preparation;          // as in a run's summary.json
  double wall_seconds = 0.0;           // placement to settled bed (tracers included)
  double h_max = 0.0, h_max_d = 0.0;   // free surface (observables/series_analysis.hpp)
  double packing_fraction = 0.0;       // bulk packing fraction of the settled bed
  double kinetic_energy_per_bead = 0.0;
  std::size_t beads = 0, base_beads = 0;
};
InclineFillResult fill_incline(const SceneDescription& s);

// Flows the prepared state of `s` for `steps` steps without observers and
// returns particle-steps per second of the timed part (after `warmup` steps).
// (FlowTiming: scene/run_output.hpp.)
FlowTiming time_incline_flow(const SceneDescription& s, std::uint64_t warmup, std::uint64_t steps);

}  // namespace granseg
