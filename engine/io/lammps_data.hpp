// LAMMPS data files, atom_style sphere, as LAMMPS's write_data writes them:
// plain records, independent of the engine's particle containers.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace granseg {

struct ParticleRecord {
  std::int64_t id = 0;
  int type = 1;
  double diameter = 0, density = 0;
  std::array<double, 3> x{}, v{}, omega{};
  std::array<int, 3> image{};  // periodic image flags

  bool operator==(const ParticleRecord&) const = default;
};

struct LammpsData {
  std::string title;  // the file's first line
  std::array<double, 3> lo{}, hi{};
  int atom_types = 1;
  std::vector<ParticleRecord> atoms;  // in file order
  bool has_velocities = false;        // a Velocities section was read (else v, omega are zero)

  bool operator==(const LammpsData&) const = default;
};

// Reads the header counts and box, the "Atoms # sphere" section
// (id type diameter density x y z [ix iy iz]) and the optional "Velocities"
// section (id vx vy vz wx wy wz); other sections (Masses, ...) are skipped.
// Triclinic boxes are rejected. Throws InputError naming the line.
LammpsData read_lammps_data(const std::string& path);

// Writes every double with 17 significant digits, so reading the file back
// gives the same values bit for bit. Writes path.tmp, then renames it over
// path, so a reader never sees half a file. Throws std::runtime_error on I/O failure.
void write_lammps_data(const std::string& path, const LammpsData& data);

// The state repeated nx times along x and ny times along y, periodic axes of
// a bed whose beads all lie inside the box: copy (a, b) is shifted by
// (a Lx, b Ly) and its ids by (a + b nx) times the largest id; image flags are
// reset (every copy lies inside the larger box). A settled periodic bed tiles
// into a larger settled bed with no seam. Throws std::invalid_argument for a
// count below 1 or a bead outside the box.
LammpsData tile_periodic(const LammpsData& data, int nx, int ny);

}  // namespace granseg
