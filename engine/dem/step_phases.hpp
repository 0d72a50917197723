// The parts of a DEM step, timed per thread (DemSystem::time_phases).
#pragma once

namespace granseg {

// Wall-clock seconds a thread spent in each part of DemSystem::step() (when
// its time_phases is on): what limits a step on several threads, since each
// barrier waits for the slowest thread. The waits are the time a thread sat at a
// barrier for the others; `rebuild` is the list rebuild done by one thread,
// the others waiting for it, so it counts on every thread.
struct StepPhases {
  double integrate = 0;       // first half kick and drift (within advance(), done with the last
                              // step's second half kick, in its `finish`, on all but the first)
  double wait_positions = 0;  // barrier: every position is needed by the forces (on a step
                              // overlapped, DemSystem::step: the wait for the others' beads
                              // before the boundary pairs)
  double rebuild = 0;         // list rebuild and thread split, when due
  double forces = 0;          // the pairs this thread leads (both parts when overlapped)
  double wait_forces = 0;     // barrier: every force is needed by the second kick
  double finish = 0;          // spilled forces, corrections, second half kick (and the next
                              // step's first half and drift, within advance())
  StepPhases& operator+=(const StepPhases& o) {
    integrate += o.integrate, wait_positions += o.wait_positions, rebuild += o.rebuild;
    forces += o.forces, wait_forces += o.wait_forces, finish += o.finish;
    return *this;
  }
};

}  // namespace granseg
