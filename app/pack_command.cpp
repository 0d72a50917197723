#include "pack_command.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <unistd.h>
#include <vector>

#include <fmt/format.h>

#include "analysis/compacity.hpp"
#include "core/particles.hpp"
#include "event/packing.hpp"
#include "core/build_info.hpp"
#include "io/input_error.hpp"
#include "io/lammps_data.hpp"
#include "io/vtp_writer.hpp"

namespace fs = std::filesystem;

namespace granseg {
namespace {

struct Options {
  int dimension = 3;
  std::size_t beads = 1000;
  double fraction = 0;  // 0: grow until jammed
  bool jam = false;
  std::string sizes = "mono";
  double ratio = 0;  // 0: not given
  double large_fraction = 0.5;
  double growth_rate = 0.01;
  double jam_pressure = 1e9;
  std::uint64_t seed = 1;
  double diameter = 1.0;
  double density = 1308.0;
  std::string out, data;
  bool overwrite = false;
  bool voronoi = false;
};
Options options;

SizeDistribution size_distribution(const CLI::App& sub) {
  SizeDistribution d;
  const bool ratio_given = sub.count("--ratio") > 0;
  if (options.sizes == "mono") {
    if (ratio_given) throw InputError("--ratio", "", "applies to --sizes uniform or bidisperse, not mono");
    if (sub.count("--large-fraction")) throw InputError("--large-fraction", "", "applies to --sizes bidisperse only");
    return d;
  }
  if (!ratio_given)
    throw InputError("--ratio", "",
                     "required with --sizes " + options.sizes + ": largest over smallest diameter, (1, 10]");
  d.ratio = options.ratio;
  if (options.sizes == "uniform") {
    if (sub.count("--large-fraction")) throw InputError("--large-fraction", "", "applies to --sizes bidisperse only");
    d.kind = SizeDistribution::Kind::uniform;
  } else {
    d.kind = SizeDistribution::Kind::bidisperse;
    d.large_fraction = options.large_fraction;
  }
  return d;
}

// The box must span 3 cells of the largest diameter (event/cell_grid.hpp)
// up to the largest packing fraction the run can reach.
template <int D>
void check_box_size(const LsStart<D>& start) {
  const double phi_max = options.fraction > 0 ? options.fraction : 1.0;  // jamming: below 1 whatever the sizes
  double solid = 0;
  for (double d : start.d) solid += Dim<D>::measure(0.5 * d);
  const double L = start.box.length(0);
  const double s_max = std::pow(phi_max * std::pow(L, D) / solid, 1.0 / D);
  const double spans = L / (s_max * *std::max_element(start.d.begin(), start.d.end()));
  if (spans < 3) {
    const double needed = std::ceil(options.beads * std::pow(3.0 / spans, D));
    throw InputError("--beads", "",
                     fmt::format("{} beads of this size distribution make a box of {:.2f} largest diameters at "
                                 "packing fraction {}; it must span at least 3: use at least {} beads",
                                 options.beads, spans, phi_max, needed));
  }
}

void check_output(const std::string& path, const char* option) {
  if (fs::exists(path) && !options.overwrite)
    throw InputError(option, "", "'" + path + "' exists; use --overwrite to replace it");
}

// Progress on stderr, at most every 2 s: redrawn in place on a terminal.
class ProgressLine {
 public:
  void operator()(const LsWindow& w) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::seconds(2)) return;
    last_ = now;
    static const bool tty = isatty(fileno(stderr));
    std::fprintf(stderr, "%s[pack] phi = %.5f | reduced pressure %.3g | %.3g collisions%s", tty ? "\r" : "",
                 w.packing_fraction, w.reduced_pressure, double(w.collisions), tty ? "   " : "\n");
    std::fflush(stderr);
    shown_ = true;
  }
  ~ProgressLine() {
    if (shown_) std::fputc('\n', stderr);
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  bool shown_ = false;
};

// Radical-Voronoi check of the packing (analysis/compacity.hpp): the cells
// of a fully periodic box tile it, so their volumes sum to the box's and the
// global compacity is the packing fraction.
template <int D>
void report_voronoi(const std::vector<std::array<double, 3>>& x, const std::vector<double>& radius,
                    const std::array<double, 3>& hi, double mean_diameter) {
  CellInput in;
  in.dimension = D;
  in.x = x;
  in.radius = radius;
  for (int k = 0; k < D; ++k) in.hi[k] = hi[k], in.periodic[k] = true;
  in.reach = mean_diameter;
  const PowerCells cells = power_cells(in);
  double cell_sum = 0, solid = 0, box = 1;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (cells.status[i] == CellStatus::closed) cell_sum += cells.volume[i], solid += Dim<D>::measure(radius[i]);
  for (int k = 0; k < D; ++k) box *= hi[k];
  const std::size_t closed = cells.count[static_cast<int>(CellStatus::closed)];
  std::cout << fmt::format("radical Voronoi: {} of {} cells closed, their volumes sum to {:.9f} of the box, "
                           "compacity {:.5f} ({:.2f} s)\n",
                           closed, x.size(), cell_sum / box, solid / cell_sum, cells.seconds);
}

template <int D>
int pack(const CLI::App& sub) {
  const SizeDistribution dist = size_distribution(sub);
  if (options.out.size() < 5 || options.out.substr(options.out.size() - 4) != ".vtp")
    throw InputError("--out", "", "'" + options.out + "': the snapshot file must end in .vtp");
  check_output(options.out, "--out");
  if (!options.data.empty()) check_output(options.data, "--data");
  const double reference = options.fraction > 0 ? options.fraction : (D == 3 ? 0.64 : 0.84);
  const LsStart<D> start = ls_random_start<D>(draw_diameters(dist, options.beads, options.seed), reference,
                                              options.seed + 1);
  check_box_size(start);

  LsSettings settings;
  settings.growth_rate = options.growth_rate;
  settings.target_fraction = options.fraction;
  settings.jam_pressure = options.jam_pressure;
  LsPacking<D> packing(start.x, start.d, start.box, settings, options.seed + 2);
  const auto t0 = std::chrono::steady_clock::now();
  LsStop stop;
  {
    ProgressLine progress;
    stop = packing.run(progress);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double phi = packing.packing_fraction();
  const double collisions = double(packing.counters().collisions);
  if (stop == LsStop::collision_limit)
    throw std::runtime_error(fmt::format("no jamming after {:.3g} collisions ({} per bead; phi = {:.5f}); nothing "
                                         "written",
                                         collisions, settings.collision_limit, phi));
  if (options.fraction > 0 && stop == LsStop::jammed)
    throw std::runtime_error(fmt::format("jammed at phi = {:.5f}, below the target --fraction {}; nothing written "
                                         "(ask for less, or use --jam)",
                                         phi, options.fraction));
  const double gap = packing.min_relative_gap();
  if (gap < -1e-9)
    throw std::runtime_error(fmt::format("beads overlap by {:.3g} of a diameter: nothing written", -gap));

  // Lengths scaled so that the mean diameter is --diameter; 2D in the (x, z)
  // plane of the snapshots (y = 0), as the DEM scenes write them.
  const double unit = options.diameter / packing.scale();  // the relative diameters have mean 1
  const std::size_t n = packing.size();
  std::vector<std::array<double, 3>> x(n);
  std::vector<double> radius(n);
  std::vector<std::int32_t> type(n, BeadType::flowing), id(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto p = packing.position(i);
    if constexpr (D == 3) x[i] = {unit * p[0], unit * p[1], unit * p[2]};
    else x[i] = {unit * p[0], 0.0, unit * p[1]};
    radius[i] = 0.5 * unit * packing.diameter(i);
    id[i] = static_cast<std::int32_t>(i + 1);
  }
  std::array<double, 3> hi{};
  for (int k = 0; k < D; ++k) hi[k] = unit * packing.box().length(k);

  const std::string what = fmt::format("{}D, {} {} {} (seed {}, growth rate {})", D, n, options.sizes,
                                       D == 3 ? "spheres" : "disks", options.seed, options.growth_rate);
  std::cout << fmt::format("packed {}: {} at phi = {:.6f}, reduced pressure {:.3g}, {:.3g} collisions in "
                           "{:.1f} s ({:.3g} per s)\n",
                           what, to_string(stop), phi, packing.reduced_pressure(), collisions, seconds,
                           collisions / seconds);
  if (options.voronoi) {
    // The tessellation in the packing's own plane: 2D cells from (x, z).
    std::vector<std::array<double, 3>> plane = x;
    std::array<double, 3> plane_hi = hi;
    if constexpr (D == 2) {
      for (auto& p : plane) p = {p[0], p[2], 0.0};
    }
    report_voronoi<D>(plane, radius, plane_hi, options.diameter);
  }

  for (const std::string& file : {options.out, options.data})
    if (auto parent = fs::path(file).parent_path(); !file.empty() && !parent.empty()) fs::create_directories(parent);
  if (!options.data.empty()) {
    LammpsData data;
    data.title = fmt::format("granseg pack: {}, {} at phi = {:.6f} (git {})", what, to_string(stop), phi,
                             build_info::git_revision);
    data.atom_types = 1;
    for (int k = 0; k < 3; ++k) data.lo[k] = 0, data.hi[k] = hi[k];
    if constexpr (D == 2) {
      // LAMMPS's 2D plane is (x, y); the disks sit in a slab one diameter thick.
      data.lo[2] = -0.5 * options.diameter, data.hi[2] = 0.5 * options.diameter;
    }
    for (std::size_t i = 0; i < n; ++i) {
      ParticleRecord r;
      r.id = id[i];
      r.type = BeadType::flowing;
      r.diameter = 2 * radius[i];
      r.density = options.density;
      r.x = D == 3 ? x[i] : std::array<double, 3>{x[i][0], x[i][2], 0.0};
      data.atoms.push_back(r);
    }
    write_lammps_data(options.data, data);
  }
  write_vtp(options.out, x, {scalar_array("radius", radius), int_array("type", type), int_array("id", id)});
  std::cout << "wrote " << options.out << (options.data.empty() ? "" : " and " + options.data) << " (box "
            << fmt::format("{:.6g}", hi[0]) << (D == 3 ? " cubed" : " squared") << ", periodic)\n";
  return 0;
}

}  // namespace

CLI::App* add_pack_command(CLI::App& app) {
  auto* sub =
      app.add_subcommand("pack", "random packing of disks or spheres in a periodic box (Lubachevsky-Stillinger)");
  auto& o = options;
  sub->add_option("--dim", o.dimension, "2 (disks) or 3 (spheres)")->check(CLI::IsMember({2, 3}));
  sub->add_option("--beads,-n", o.beads, "number of beads")->check(CLI::Range(std::size_t(2), std::size_t(10000000)));
  auto* fraction = sub->add_option("--fraction", o.fraction, "stop at this packing fraction, (0, 1)")
                       ->check(CLI::Range(1e-6, 0.999999));
  sub->add_flag("--jam", o.jam, "grow until jammed (the default)")->excludes(fraction);
  sub->add_option("--sizes", o.sizes, "size distribution: mono, uniform (diameters uniform over [d, ratio d]) or "
                                      "bidisperse (d and ratio d)")
      ->check(CLI::IsMember({"mono", "uniform", "bidisperse"}));
  sub->add_option("--ratio", o.ratio, "largest over smallest diameter, (1, 10]")->check(CLI::Range(1.0 + 1e-9, 10.0));
  sub->add_option("--large-fraction", o.large_fraction, "bidisperse: number fraction of large beads, [0, 1]")
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--growth-rate", o.growth_rate,
                  "diameter growth rate in final mean diameters per unit time at thermal speed 1, [1e-5, 1]; "
                  "slower packs denser (3D mono: 0.62 at 0.1, 0.644 at 0.01)")
      ->check(CLI::Range(1e-5, 1.0));
  sub->add_option("--jam-pressure", o.jam_pressure,
                  "jammed once the reduced pressure PV/(NkT) exceeds this, [1e3, 1e12]")
      ->check(CLI::Range(1e3, 1e12));
  sub->add_option("--seed", o.seed, "random seed (positions, sizes, velocities)");
  sub->add_option("--diameter", o.diameter, "mean bead diameter of the output, > 0 (the length unit)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--density", o.density, "bead density written to the LAMMPS data file, > 0 [kg/m^3]")
      ->check(CLI::PositiveNumber);
  sub->add_option("--out", o.out, "VTP snapshot to write (radius, type, id)")->required();
  sub->add_option("--data", o.data, "LAMMPS data file to write too (atom_style sphere, beads at rest)");
  sub->add_flag("--overwrite", o.overwrite, "replace existing output files");
  sub->add_flag("--voronoi", o.voronoi, "check the radical Voronoi cells: they must tile the box");
  sub->footer(
      "Stops at --fraction, or when jammed: the reduced pressure of the collision virial exceeds --jam-pressure. "
      "Nothing is written when the target is beyond jamming or the run fails. Exit status: 0 done; 2 bad input "
      "(names the option and its range); 1 other failure.");
  return sub;
}

int run_pack_command(const CLI::App& sub) {
  return options.dimension == 2 ? pack<2>(sub) : pack<3>(sub);
}

}  // namespace granseg
