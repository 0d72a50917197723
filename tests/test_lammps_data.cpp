#define BOOST_TEST_MODULE lammps_data
#include <boost/test/unit_test.hpp>

#include <array>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>

#include <fmt/format.h>

#include "io/input_error.hpp"
#include "io/lammps_data.hpp"

using namespace granseg;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path = fs::temp_directory_path() / fmt::format("granseg_lammps_{}", std::random_device{}());
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }

  std::string write(const std::string& name, const std::string& text) const {
    const auto file = (path / name).string();
    std::ofstream(file) << text;
    return file;
  }
};

// A valid two-atom file around the lines given for its Atoms section.
std::string two_atoms(const std::string& atom_lines) {
  return "title\n\n2 atoms\n2 atom types\n\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms # sphere\n\n" + atom_lines;
}

InputError read_error(const std::string& path) {
  try {
    read_lammps_data(path);
  } catch (const InputError& e) {
    BOOST_TEST_MESSAGE(e.what());
    return e;
  }
  BOOST_FAIL("expected an InputError");
  throw std::logic_error("BOOST_FAIL returned");
}

bool has(const InputError& e, std::string_view part) { return std::string_view(e.what()).find(part) != std::string_view::npos; }

}  // namespace

BOOST_AUTO_TEST_CASE(round_trip_is_exact) {
  TempDir dir;
  LammpsData data;
  data.title = "round trip";
  data.lo = {-0.1, 0.0, 1.0 / 3.0};
  data.hi = {0.30000000000000004, 2.0 / 3.0, 1e300};
  data.atom_types = 3;
  data.has_velocities = true;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uniform(-1, 1);
  for (const std::int64_t id : {std::int64_t{5}, std::int64_t{1}, std::int64_t{1000000000000}}) {  // file order kept, ids need not be sorted
    ParticleRecord a;
    a.id = id;
    a.type = static_cast<int>(id % 3) + 1;
    a.diameter = 0.006 * (1 + 0.05 * uniform(rng));
    a.density = 1308 + uniform(rng);
    for (int d = 0; d < 3; ++d) {
      a.x[d] = uniform(rng);
      a.v[d] = uniform(rng) * 1e-7;
      a.omega[d] = uniform(rng) * 1e5;
      a.image[d] = d - 1;
    }
    data.atoms.push_back(a);
  }
  const auto path = (dir.path / "out.data").string();
  write_lammps_data(path, data);
  BOOST_TEST(!fs::exists(path + ".tmp"));
  BOOST_TEST((read_lammps_data(path) == data));

  data.has_velocities = false;  // then v and omega read back as zero
  for (auto& a : data.atoms) a.v = a.omega = {};
  write_lammps_data(path, data);
  BOOST_TEST((read_lammps_data(path) == data));
}

BOOST_AUTO_TEST_CASE(reads_a_file_written_by_lammps) {
  const auto data = read_lammps_data(GRANSEG_TEST_DATA_DIR "/lammps_written_sphere.data");
  BOOST_TEST(data.title.starts_with("LAMMPS data file via write_data"));
  BOOST_TEST(data.atoms.size() == 5u);
  BOOST_TEST(data.atom_types == 2);
  BOOST_TEST(data.has_velocities);
  BOOST_TEST((data.lo == std::array<double, 3>{0, 0, 0}));
  BOOST_TEST((data.hi == std::array<double, 3>{0.06, 0.03, 0.05}));

  const auto& third = data.atoms[2];
  BOOST_TEST(third.id == 3);
  BOOST_TEST(third.type == 2);
  BOOST_TEST(third.diameter == 0.0123456789012345);
  BOOST_TEST(third.density == 2500.0);

  const auto& fourth = data.atoms[3];
  BOOST_TEST(fourth.x[0] == 0.0498765432109876);
  BOOST_TEST((fourth.image == std::array<int, 3>{1, -1, 0}));

  const auto& second = data.atoms[1];
  BOOST_TEST(second.diameter == 0.006);
  BOOST_TEST(second.density == 1308.0);
  BOOST_TEST((second.x == std::array<double, 3>{0.02, 0.015, 0.01}));
  BOOST_TEST((second.v == std::array<double, 3>{-1.25, 0.5, 0}));
  BOOST_TEST((second.omega == std::array<double, 3>{1.5, -2, 0.25}));
}

BOOST_AUTO_TEST_CASE(skips_other_sections_comments_and_missing_image_flags) {
  TempDir dir;
  const auto path = dir.write("masses.data",
                              "# a comment as the title\n\n"
                              "2 atoms  # count\n"
                              "2 atom types\n"
                              "0 1 xlo xhi\n0 2 ylo yhi\n0 3 zlo zhi\n\n"
                              "Masses\n\n1 1.0\n2 8.0\n\n"
                              "Atoms # sphere\n\n"
                              "2 2 0.2 1000 0.5 0.5 0.5  # no image flags\n"
                              "1 1 0.1 1000 0.1 0.2 0.3 0 0 -2\n");
  const auto data = read_lammps_data(path);
  BOOST_TEST(data.atoms.size() == 2u);
  BOOST_TEST(data.atoms[0].id == 2);
  BOOST_TEST((data.atoms[0].image == std::array<int, 3>{0, 0, 0}));
  BOOST_TEST(data.atoms[1].image[2] == -2);
  BOOST_TEST(!data.has_velocities);
  BOOST_TEST(data.hi[2] == 3.0);
}

BOOST_AUTO_TEST_CASE(malformed_atom_line_names_the_line) {
  TempDir dir;
  // Line 13 is the second atom: its y is not a number.
  const auto path = dir.write("bad.data", two_atoms("1 1 0.1 1000 0.1 0.2 0.3\n2 1 0.1 1000 0.1 abc 0.3\n"));
  const auto e = read_error(path);
  BOOST_TEST(e.file == path);
  BOOST_TEST(has(e, path + ": line 13: coordinate 'abc' is not a valid number"));
}

BOOST_AUTO_TEST_CASE(structural_errors_are_reported) {
  TempDir dir;
  BOOST_TEST(has(read_error(dir.write("a.data", two_atoms("1 1 0.1 1000 0.1 0.2\n2 1 0.1 1000 0.1 0.2 0.3\n"))),
                 "line 12: an Atoms line has 7 or 10 values"));
  BOOST_TEST(has(read_error(dir.write("b.data", two_atoms("1 1 0.1 1000 0.1 0.2 0.3\n"))),
                 "the Atoms section has 1 atoms but the header says 2"));
  BOOST_TEST(has(read_error(dir.write("c.data", two_atoms("1 3 0.1 1000 0.1 0.2 0.3\n2 1 0.1 1000 0 0 0\n"))),
                 "line 12: atom type 3 is outside 1..2"));
  BOOST_TEST(has(read_error(dir.write("d.data", two_atoms("1 1 0.1 1000 0.1 0.2 0.3\n1 1 0.1 1000 0 0 0\n"))),
                 "line 13: atom id 1 appears twice"));
  BOOST_TEST(has(read_error(dir.write("e.data", two_atoms("1 1 0 1000 0.1 0.2 0.3\n2 1 0.1 1000 0 0 0\n"))),
                 "diameter and density must be positive"));
  BOOST_TEST(has(read_error(dir.write("f.data", "t\n\n1 atoms\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n"
                                                "0.1 0 0 xy xz yz\n")),
                 "line 7: triclinic boxes"));
  BOOST_TEST(has(read_error(dir.write("g.data", "t\n\n1 atoms\n\nAtoms # atomic\n\n1 1 0 0 0\n")),
                 "line 5: atom style 'atomic' is not supported"));
  BOOST_TEST(has(read_error(dir.write("h.data", two_atoms("1 1 0.1 1000 0 0 0\n2 1 0.1 1000 0 0 0\n") +
                                                    "\nVelocities\n\n1 0 0 0 0 0 0\n3 0 0 0 0 0 0\n")),
                 "line 18: velocity for atom id 3, which is not in Atoms"));
  BOOST_TEST(has(read_error(dir.write("i.data", "t\n\n1 bonds\n")), "line 3: unsupported header line '1 bonds'"));
  BOOST_TEST(has(read_error(dir.write("j.data", "t\n\n0 1 xlo xhi\n")), "the header has no 'N atoms' line"));
  BOOST_TEST(has(read_error((dir.path / "missing.data").string()), "cannot open the LAMMPS data file"));
}

BOOST_AUTO_TEST_CASE(tiling_repeats_the_bed_along_x_and_y) {
  granseg::LammpsData d;
  d.lo = {0, 0, 0}, d.hi = {2, 3, 5};
  d.atom_types = 2;
  d.atoms = {{.id = 4, .type = 1, .diameter = 0.5, .density = 1, .x = {0.5, 0.25, 1}, .v = {1, 2, 3}},
             {.id = 7, .type = 2, .diameter = 0.4, .density = 1, .x = {1.9, 2.9, 0.2}, .image = {1, -1, 0}}};
  const granseg::LammpsData t = granseg::tile_periodic(d, 2, 3);
  BOOST_TEST(t.atoms.size() == 12u);
  BOOST_TEST(t.hi[0] == 4.0);
  BOOST_TEST(t.hi[1] == 9.0);
  BOOST_TEST(t.hi[2] == 5.0);
  std::set<std::int64_t> ids;
  for (const auto& a : t.atoms) {
    ids.insert(a.id);
    BOOST_TEST((a.image == std::array<int, 3>{}));
    BOOST_TEST((a.x[0] >= t.lo[0] && a.x[0] < t.hi[0] && a.x[1] >= t.lo[1] && a.x[1] < t.hi[1]));
  }
  BOOST_TEST(ids.size() == 12u);  // no id twice
  // Copy (a, b) = (1, 2) of the first atom: shifted by (2, 6), velocity and size kept.
  const auto& c = t.atoms[(2 * 2 + 1) * 2];
  BOOST_TEST(c.x[0] == 2.5);
  BOOST_TEST(c.x[1] == 6.25);
  BOOST_TEST(c.x[2] == 1.0);
  BOOST_TEST(c.v[1] == 2.0);
  BOOST_TEST(c.diameter == 0.5);
  BOOST_CHECK_THROW(granseg::tile_periodic(d, 0, 1), std::invalid_argument);
  d.atoms[0].x[0] = 2.0;  // on the upper face: outside the half-open box
  BOOST_CHECK_THROW(granseg::tile_periodic(d, 2, 2), std::invalid_argument);
}
