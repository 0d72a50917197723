// Random packings by Lubachevsky-Stillinger growth (engine/event/packing.hpp)
// against the literature's jamming packing fractions
// (reference_data/packing.toml): equal spheres at random close packing and
// the 50:50 disk mixture of diameter ratio 1.4. Each packing must be free of
// overlaps, and its radical-Voronoi cells must tile the periodic box (their
// compacity is the packing fraction); a packing that fails either is a
// failed claim, whatever its packing fraction.
#include "claims.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "analysis/compacity.hpp"
#include "event/packing.hpp"

namespace granseg::validation {
namespace {

struct PackingCase {
  int beads = 2000;
  SizeDistribution sizes;
  double rate = 0.01;
  double jam_pressure = 1e9;
  std::uint64_t seed = 1;
};

template <int D>
Measurement jammed_fraction(const Reference& ref, const PackingCase& c) {
  const double reference_fraction = D == 3 ? 0.64 : 0.84;  // sets the box: s = 1 near the end
  auto start = ls_random_start<D>(draw_diameters(c.sizes, c.beads, c.seed), reference_fraction, c.seed + 1);
  LsSettings s;
  s.growth_rate = c.rate;
  s.jam_pressure = c.jam_pressure;
  LsPacking<D> p(start.x, start.d, start.box, s, c.seed + 2);
  const auto t0 = std::chrono::steady_clock::now();
  const LsStop stop = p.run();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (stop != LsStop::jammed) throw std::runtime_error(fmt::format("the packing stopped: {}", to_string(stop)));
  const double gap = p.min_relative_gap();
  if (gap < -1e-9) throw std::runtime_error(fmt::format("beads overlap by {:.3g} of a contact distance", -gap));

  CellInput in;
  in.dimension = D;
  in.reach = 1.0;  // mean diameter 1: every cell of a jammed packing lies within r + d
  for (int k = 0; k < D; ++k) in.hi[k] = p.box().length(k), in.periodic[k] = true;
  double solid = 0, box = 1;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto x = p.position(i);
    in.x.push_back({x[0], x[1], D == 3 ? x[2] : 0.0});
    in.radius.push_back(0.5 * p.diameter(i));
  }
  const PowerCells cells = power_cells(in);
  double cell_sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (cells.status[i] == CellStatus::closed) cell_sum += cells.volume[i], solid += Dim<D>::measure(in.radius[i]);
  for (int k = 0; k < D; ++k) box *= in.hi[k];
  if (std::abs(cell_sum / box - 1) > 1e-9)
    throw std::runtime_error(fmt::format("the closed radical-Voronoi cells cover {:.12f} of the box", cell_sum / box));

  nlohmann::json details = {{"dimension", D},
                            {"beads", c.beads},
                            {"growth_rate", c.rate},
                            {"jam_pressure", c.jam_pressure},
                            {"seed", c.seed},
                            {"reduced_pressure", p.reduced_pressure()},
                            {"collisions", p.counters().collisions},
                            {"wall_seconds", seconds},
                            {"min_relative_gap", gap},
                            {"voronoi_cells_over_box", cell_sum / box},
                            {"voronoi_compacity", solid / cell_sum}};
  return Measurement{*ref.value, p.packing_fraction(), details};
}

}  // namespace

void add_packing_claims(Tier tier, std::vector<Claim>& out) {
  if (tier != Tier::default_tier) return;
  out.push_back({"packing-rcp-spheres",
                 "2000 equal spheres, LS growth at rate 0.01 to jamming (Z > 1e9): random close packing",
                 "rcp_spheres", "", [](const Reference& ref) { return jammed_fraction<3>(ref, PackingCase{}); }});
  PackingCase disks;
  disks.sizes.kind = SizeDistribution::Kind::bidisperse;
  disks.sizes.ratio = 1.4;
  disks.sizes.large_fraction = 0.5;
  out.push_back({"packing-bidisperse-disks",
                 "2000 disks 50:50 of diameters 1 and 1.4, LS growth at rate 0.01 to jamming (Z > 1e9)",
                 "jamming_bidisperse_disks", "",
                 [disks](const Reference& ref) { return jammed_fraction<2>(ref, disks); }});
}

}  // namespace granseg::validation
