// `granseg pack`: a random packing of disks or spheres in a periodic box by
// Lubachevsky-Stillinger growth (engine/event/packing.hpp), to a target
// packing fraction or to jamming, written as a VTP snapshot and, on request,
// as a LAMMPS data file (the box and the beads, at rest).
#pragma once

#include <CLI/CLI.hpp>

namespace granseg {

// Registers the subcommand; run it once parsed (exit status: 0 done, 2 bad
// input, 1 the packing failed; errors are thrown, as for the others).
CLI::App* add_pack_command(CLI::App& app);
int run_pack_command(const CLI::App& sub);

}  // namespace granseg
