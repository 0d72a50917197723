// Conservation and history bookkeeping of the DEM step, 2D and 3D:
// momentum across periodic images, contact history across neighbour-list
// rebuilds and periodic wrapping, and the wall bead's infinite mass.
#define BOOST_TEST_MODULE dem_conservation
#include <boost/test/unit_test.hpp>

#include "dims.hpp"
#include <chrono>
#include <random>
#include <set>

#include "dem/dem_system.hpp"
#include "scene/model_factory.hpp"

using namespace granseg;

namespace {

template <int D>
using System = DemSystem<D, ConstantCollisionTime, true>;

// A dense periodic gas (every direction periodic), random velocities and spins.
template <int D>
System<D> periodic_gas(std::uint64_t seed, double skin_in_d) {
  SceneDescription s;
  s.dimension = D;
  System<D> sys;
  configure_contact(sys, s);
  sys.set_skin(skin_in_d * s.beads.diameter);
  const double d = s.beads.diameter;
  const int per_side = D == 2 ? 12 : 6;
  for (int k = 0; k < D; ++k) sys.box.hi[k] = per_side * 1.02 * d, sys.box.periodic[k] = true;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  int n = 0;
  const int total = D == 2 ? per_side * per_side : per_side * per_side * per_side;
  for (int c = 0; c < total; ++c) {
    typename Dim<D>::Vec x;
    int rest = c;
    for (int k = 0; k < D; ++k, rest /= per_side) x[k] = (rest % per_side + 0.5) * 1.02 * d;
    const double r = 0.5 * d * (1 + 0.05 * u(rng));
    sys.p.add(x, r, bead_mass<D>(s, r), BeadType::flowing, ++n);
    for (int k = 0; k < D; ++k) sys.p.v.back()[k] = 0.5 * u(rng);
    if constexpr (D == 2) sys.p.w.back() = 50 * u(rng);
    else sys.p.w.back() = 50 * typename Dim<D>::Vec(u(rng), u(rng), u(rng));
  }
  sys.reset();
  return sys;
}

template <int D>
typename Dim<D>::Vec momentum(const System<D>& sys) {
  typename Dim<D>::Vec m = Dim<D>::Vec::Zero();
  for (std::size_t i = 0; i < sys.p.size(); ++i) m += sys.p.mass[i] * sys.p.v[i];
  return m;
}
}  // namespace

BOOST_AUTO_TEST_CASE_TEMPLATE(momentum_conserved_across_periodic_images, T, Dims) {
  constexpr int D = T::value;
  auto sys = periodic_gas<D>(3, 0.1);
  const auto p0 = momentum<D>(sys);
  double scale = 0;
  for (std::size_t i = 0; i < sys.p.size(); ++i) scale += sys.p.mass[i] * sys.p.v[i].norm();
  int crossings = 0;
  for (int k = 0; k < 20000; ++k) sys.step();
  for (const auto& im : sys.p.image)
    for (int c : im) crossings += c != 0;
  BOOST_TEST(crossings > 0);  // the test must exercise the periodic images
  BOOST_TEST((momentum<D>(sys) - p0).norm() / scale < 1e-13);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(history_survives_rebuilds_and_wrapping, T, Dims) {
  constexpr int D = T::value;
  // Same beads, skins of 0.3 d and 0.003 d: the second rebuilds the list
  // (and wraps positions) every few steps. Pairs not in contact carry no
  // force, so if history is carried across rebuilds the runs agree to
  // round-off; a lost tangential history would change forces at O(1).
  auto a = periodic_gas<D>(5, 0.3);
  auto b = periodic_gas<D>(5, 0.003);
  for (int k = 0; k < 4000; ++k) a.step(), b.step();
  BOOST_TEST(b.rebuilds() > 20 * a.rebuilds());
  double worst = 0;
  for (std::size_t i = 0; i < a.p.size(); ++i) {
    worst = std::max(worst, (a.unwrapped(i) - b.unwrapped(i)).norm());
    worst = std::max(worst, (a.p.v[i] - b.p.v[i]).norm());
  }
  BOOST_TEST_MESSAGE("D=" << D << " rebuilds " << a.rebuilds() << " vs " << b.rebuilds() << ", worst difference " << worst);
  BOOST_TEST(worst < 1e-9);

  // Control: dropping the history at every rebuild is detected.
  auto c = periodic_gas<D>(5, 0.003);
  for (int k = 0; k < 4000; ++k) {
    const auto before = c.rebuilds();
    c.step();
    if (c.rebuilds() != before) c.pairs.clear_state();
  }
  double control = 0;
  for (std::size_t i = 0; i < a.p.size(); ++i) control = std::max(control, (a.p.v[i] - c.p.v[i]).norm());
  BOOST_TEST(control > 1e3 * std::max(worst, 1e-12));
}

BOOST_AUTO_TEST_CASE_TEMPLATE(translation_across_the_boundary_changes_nothing, T, Dims) {
  constexpr int D = T::value;
  // The same gas shifted by a fraction of the box: beads cross the periodic
  // boundary at other times, and with other pairs of images, but the physics
  // must be the same.
  auto a = periodic_gas<D>(9, 0.1);
  auto b = periodic_gas<D>(9, 0.1);
  const double shift = 0.37 * b.box.length(0);
  for (auto& x : b.p.x) x[0] += shift;
  b.reset();
  for (int k = 0; k < 3000; ++k) a.step(), b.step();
  double worst = 0;
  for (std::size_t i = 0; i < a.p.size(); ++i) {
    auto ub = b.unwrapped(i);
    ub[0] -= shift;
    worst = std::max(worst, (a.unwrapped(i) - ub).norm());
  }
  BOOST_TEST_MESSAGE("D=" << D << " worst position difference " << worst);
  BOOST_TEST(worst < 1e-9);
}

namespace {
// Pairs that touch (minimal periodic image) and are in neither of the
// system's pair blocks.
template <int D>
int touching_pairs_not_listed(const System<D>& sys) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> listed;
  for (const auto* block : {&sys.pairs.small, &sys.pairs.large})
    for (const auto& pr : block->pairs) listed.insert({pr.i, pr.j});
  int missing = 0;
  for (std::uint32_t i = 0; i < sys.p.size(); ++i)
    for (std::uint32_t j = i + 1; j < sys.p.size(); ++j) {
      if (sys.p.inv_mass[i] == 0.0 && sys.p.inv_mass[j] == 0.0) continue;  // wall pairs are never listed
      typename Dim<D>::Vec dx = sys.p.x[i] - sys.p.x[j];
      for (int k = 0; k < D; ++k) {
        const double L = sys.box.length(k);
        dx[k] -= L * std::round(dx[k] / L);
      }
      const double reach = sys.p.radius[i] + sys.p.radius[j];
      if (dx.squaredNorm() < reach * reach && !listed.count({i, j})) ++missing;
    }
  return missing;
}
}  // namespace

// The pair list is rebuilt before any pair not in it can touch: in a
// periodic box 4 d long a bead runs head-on at a wall bead, a skin every 5
// steps, bouncing off it from either side, and at every step no pair that
// touches is missing from the list (brute force over every pair, the
// minimal periodic image). With the rebuild called at a displacement of
// two skins instead of half a skin it found 21.
BOOST_AUTO_TEST_CASE_TEMPLATE(a_bead_running_at_a_wall_bead_meets_it_listed, T, Dims) {
  constexpr int D = T::value;
  SceneDescription s;
  s.dimension = D;
  System<D> sys;
  configure_contact(sys, s);
  sys.gravity.setZero();
  const double d = s.beads.diameter;
  sys.set_skin(0.1 * d);
  for (int k = 0; k < D; ++k) sys.box.hi[k] = 4.0 * d, sys.box.periodic[k] = true;
  typename Dim<D>::Vec x = Dim<D>::Vec::Constant(2.0 * d);
  x[0] = 0.5 * d;
  sys.p.add(x, 0.5 * d, bead_mass<D>(s, 0.5 * d), BeadType::flowing, 1);
  sys.p.freeze(0);
  x[0] = 2.5 * d;
  sys.p.add(x, 0.5 * d, bead_mass<D>(s, 0.5 * d), BeadType::flowing, 2);
  sys.p.v.back()[0] = 0.2 * sys.pairs.skin / s.time_step();  // a skin in 5 steps
  sys.reset();
  int missing = 0, touching = 0;
  for (int k = 0; k < 3000; ++k) {
    sys.step();
    missing += touching_pairs_not_listed<D>(sys);
    for (const auto& st : sys.pairs.small.state) touching += st.overlap > 0.0;
  }
  BOOST_TEST_MESSAGE("D=" << D << " rebuilds " << sys.rebuilds() << ", contact steps " << touching);
  BOOST_TEST(missing == 0);
  BOOST_TEST(touching > 100);  // it does meet the wall bead, many times
}

BOOST_AUTO_TEST_CASE_TEMPLATE(wall_beads_never_move, T, Dims) {
  constexpr int D = T::value;
  auto sys = periodic_gas<D>(11, 0.1);
  for (std::size_t i = 0; i < sys.p.size(); i += 3) sys.p.freeze(i);
  sys.reset();
  std::vector<typename Dim<D>::Vec> x0;
  for (std::size_t i = 0; i < sys.p.size(); i += 3) x0.push_back(sys.unwrapped(i));
  for (int k = 0; k < 5000; ++k) sys.step();
  double moved = 0;
  for (std::size_t i = 0, n = 0; i < sys.p.size(); i += 3, ++n) moved = std::max(moved, (sys.unwrapped(i) - x0[n]).norm());
  BOOST_TEST(moved == 0.0);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(reordering_beads_changes_nothing, T, Dims) {
  constexpr int D = T::value;
  // Reordering (by cell) at every list build renumbers beads and pairs; matched
  // by id, the trajectories must equal those of the unsorted run (the order
  // of force sums changes, so agreement is to round-off).
  auto a = periodic_gas<D>(13, 0.01);
  auto b = periodic_gas<D>(13, 0.01);
  b.sort_every_builds = 1;
  for (int k = 0; k < 3000; ++k) a.step(), b.step();
  BOOST_TEST(b.reorders > 10);
  std::vector<std::size_t> index_of(a.p.size() + 1);
  for (std::size_t i = 0; i < b.p.size(); ++i) index_of[b.p.id[i]] = i;
  bool permuted = false;
  double worst = 0;
  for (std::size_t i = 0; i < a.p.size(); ++i) {
    const std::size_t k = index_of[a.p.id[i]];
    permuted |= k != i;
    worst = std::max(worst, (a.unwrapped(i) - b.unwrapped(k)).norm());
  }
  BOOST_TEST(permuted);
  // What the reordering is for: partners near in memory. In row-major cell
  // order a pair not across a periodic face spans about a plane of cells, a
  // row and a cell (measured: 46 of these 216 beads in 3D, 13 of 144 in 2D);
  // a Morton order's pairs across its coarsest split span about half the
  // beads (108 and 54).
  std::size_t span = 0;
  for (const auto& pr : b.pairs.small.pairs)
    if (pr.image == ImageShifts<D>::none) span = std::max<std::size_t>(span, pr.j - pr.i);
  BOOST_TEST(span < b.p.size() / 4);
  BOOST_TEST_MESSAGE("D=" << D << " reorders " << b.reorders << ", worst difference " << worst << ", widest pair "
                          << span << " of " << b.p.size() << " beads");
  BOOST_TEST(worst < 1e-9);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(health_check_names_the_broken_bead_or_pair, T, Dims) {
  constexpr int D = T::value;
  auto sys = periodic_gas<D>(17, 0.1);
  for (int k = 0; k < 100; ++k) sys.step();
  const auto healthy = sys.health_check();
  BOOST_TEST(healthy.problem.empty());
  BOOST_TEST(healthy.largest_overlap >= 0.0);
  BOOST_TEST(healthy.largest_overlap < sys.max_overlap);
  // A deep overlap: put bead 1 at half a radius from bead 0 and evaluate
  // forces; its overlap is about 1.5 radii, and the limit is what decides.
  auto deep = periodic_gas<D>(17, 0.1);
  deep.p.x[1] = deep.p.x[0];
  deep.p.x[1][0] += 0.5 * deep.p.radius[0];
  deep.reset();
  deep.step();
  const auto h = deep.health_check();
  BOOST_TEST(h.largest_overlap > 1.3);
  BOOST_TEST(h.largest_overlap < 1.6);
  const std::string& overlap = h.problem;
  BOOST_TEST(overlap.find("beads id 1 (flowing, radius ") != std::string::npos, overlap);
  BOOST_TEST(overlap.find(" and id 2 (flowing, radius ") != std::string::npos, overlap);
  BOOST_TEST(overlap.find(" m/s) overlap by ") != std::string::npos, overlap);
  BOOST_TEST(overlap.find("(limit 25%, run.max_overlap)") != std::string::npos, overlap);
  deep.max_overlap = 1.1 * h.largest_overlap;
  BOOST_TEST(deep.health_check().problem.empty());
  BOOST_TEST(deep.health_check().largest_overlap == h.largest_overlap);
  // A non-finite velocity.
  sys.p.v[5][0] = std::numeric_limits<double>::quiet_NaN();
  const std::string nan = sys.health_check().problem;
  BOOST_TEST(nan.find("bead id 6") != std::string::npos, nan);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(two_threads_agree_with_one_to_round_off, T, Dims) {
  constexpr int D = T::value;
  // Threads own ranges of beads; forces on beads of another range are
  // spilled and added after the join in a fixed order. So two threads repeat
  // themselves bit for bit, and differ from one thread only by the order of
  // force sums (round-off), with momentum still conserved. The repeat times
  // the parts of its steps (time_phases), which must leave it bitwise the
  // same; so must waiting at the first barrier on every step (overlap_phases
  // off) rather than only on those that rebuild the list.
  auto one = periodic_gas<D>(21, 0.1);
  auto two = periodic_gas<D>(21, 0.1);
  auto again = periodic_gas<D>(21, 0.1);
  auto waiting = periodic_gas<D>(21, 0.1);
  two.threads = again.threads = waiting.threads = 2;
  again.time_phases = true;
  waiting.overlap_phases = false;
  const auto p0 = momentum<D>(two);
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < 3000; ++k) one.step(), two.step(), again.step(), waiting.step();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // One entry a thread, each part timed, none longer than the whole loop.
  BOOST_TEST_REQUIRE(again.phases().size() == 2u);
  for (const StepPhases& ph : again.phases()) {
    const double parts[] = {ph.integrate, ph.wait_positions, ph.rebuild, ph.forces, ph.wait_forces, ph.finish};
    double sum = 0;
    for (double x : parts) {
      BOOST_TEST(x >= 0.0);
      sum += x;
    }
    BOOST_TEST(ph.forces > 0.0);
    BOOST_TEST(ph.integrate > 0.0);
    BOOST_TEST(sum <= wall);
  }
  BOOST_TEST(two.phases().empty());  // not timed
  double worst = 0, repeat = 0, waited = 0;
  for (std::size_t i = 0; i < one.p.size(); ++i) {
    worst = std::max(worst, (one.unwrapped(i) - two.unwrapped(i)).norm());
    repeat = std::max(repeat, (two.unwrapped(i) - again.unwrapped(i)).norm());
    waited = std::max(waited, (two.unwrapped(i) - waiting.unwrapped(i)).norm());
  }
  BOOST_TEST_MESSAGE("D=" << D << " one vs two threads " << worst << ", two vs two " << repeat << ", overlapped on "
                          << two.overlapped_steps << " of 3000 steps (" << two.rebuilds() << " rebuilds)");
  BOOST_TEST(repeat == 0.0);
  BOOST_TEST(waited == 0.0);
  BOOST_TEST(waiting.overlapped_steps == 0u);
  // Every step overlapped but the first (no prediction after the reset)
  // and those that rebuilt the list (rebuilds() counts the reset's too).
  BOOST_TEST(two.overlapped_steps + two.rebuilds() >= 3000u);
  BOOST_TEST(two.overlapped_steps + two.rebuilds() <= 3001u);
  BOOST_TEST(worst < 1e-9);
  double scale = 0;
  for (std::size_t i = 0; i < two.p.size(); ++i) scale += two.p.mass[i] * two.p.v[i].norm();
  BOOST_TEST((momentum<D>(two) - p0).norm() / scale < 1e-13);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(systems_run_from_the_threads_of_a_callers_parallel_loop, T, Dims) {
  constexpr int D = T::value;
  // The validation's flow study makes, resets and steps two systems at once
  // from the threads of its own parallel loop. Each must run as it would
  // alone on one thread: the rebuild's team constructs would otherwise bind
  // to the caller's team (a crash, before they were made conditional), and
  // a system asked for two threads would spin-wait for a second thread that
  // a nested region does not get, so there it runs on one.
  constexpr int steps = 600;
  std::vector<std::vector<typename Dim<D>::Vec>> alone(2), together(2);
  std::size_t rebuilds[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    auto sys = periodic_gas<D>(31 + k, 0.1);
    for (int s = 0; s < steps; ++s) sys.step();
    for (std::size_t i = 0; i < sys.p.size(); ++i) alone[k].push_back(sys.unwrapped(i));
  }
  int team = 0;
#pragma omp parallel num_threads(2)
  {
    const int k = omp_get_thread_num();
#pragma omp single
    team = omp_get_num_threads();
    auto sys = periodic_gas<D>(31 + k, 0.1);
    sys.threads = 2;
    for (int s = 0; s < steps; ++s) sys.step();
    for (std::size_t i = 0; i < sys.p.size(); ++i) together[k].push_back(sys.unwrapped(i));
    rebuilds[k] = sys.rebuilds();
  }
  BOOST_TEST_REQUIRE(team == 2);
  for (int k = 0; k < 2; ++k) {
    BOOST_TEST(rebuilds[k] > 2u);  // the steps rebuilt the list, not only the reset
    BOOST_TEST_REQUIRE(together[k].size() == alone[k].size());
    double worst = 0;
    for (std::size_t i = 0; i < alone[k].size(); ++i) worst = std::max(worst, (alone[k][i] - together[k][i]).norm());
    BOOST_TEST(worst == 0.0);
  }
}

BOOST_AUTO_TEST_CASE_TEMPLATE(advance_is_bitwise_the_steps_one_at_a_time, T, Dims) {
  constexpr int D = T::value;
  // advance(n) does each step's second half kick and the next step's half
  // kick and drift in one pass over the beads; the state it ends in must be
  // bitwise that of n calls to step(), on one thread and on two, across
  // list rebuilds (a thin skin), reorders and beads freezing on the sticky
  // plane under gravity (the incline's bottom).
  for (int threads : {1, 2}) {
    auto stepped = periodic_gas<D>(41, 0.01);
    auto advanced = periodic_gas<D>(41, 0.01);
    for (auto* sys : {&stepped, &advanced}) {
      sys->threads = threads;
      sys->sticky_plane = true;
      sys->sort_every_builds = 5;
      sys->gravity[Dim<D>::vertical] = -9.81;
      sys->reset();
    }
    const std::uint64_t chunks[] = {1, 2, 7, 256, 1734};  // 2,000 steps
    std::uint64_t total = 0;
    for (std::uint64_t n : chunks) {
      advanced.advance(n);
      for (std::uint64_t k = 0; k < n; ++k) stepped.step();
      total += n;
      BOOST_TEST_REQUIRE(advanced.steps == total);
    }
    std::size_t frozen = 0;
    bool same = stepped.p.size() == advanced.p.size();
    for (std::size_t i = 0; same && i < stepped.p.size(); ++i) {
      same = stepped.p.id[i] == advanced.p.id[i] && stepped.p.x[i] == advanced.p.x[i] &&
             stepped.p.v[i] == advanced.p.v[i] && stepped.p.w[i] == advanced.p.w[i] &&
             stepped.p.f[i] == advanced.p.f[i] && stepped.p.image[i] == advanced.p.image[i];
      frozen += advanced.p.type[i] == BeadType::wall;
    }
    BOOST_TEST(same, "threads " << threads);
    const auto a = stepped.energy_dissipated(), b = advanced.energy_dissipated();
    BOOST_TEST(a.normal_damping == b.normal_damping);
    BOOST_TEST(a.friction == b.friction);
    BOOST_TEST(a.frozen == b.frozen);
    BOOST_TEST(stepped.rebuilds() == advanced.rebuilds());
    BOOST_TEST(stepped.reorders == advanced.reorders);
    // What the test must exercise: rebuilds, reorders, freezing.
    BOOST_TEST(advanced.rebuilds() > 20u);
    BOOST_TEST(advanced.reorders > 2u);
    BOOST_TEST(frozen > 0u);
    BOOST_TEST(b.frozen > 0.0);
    BOOST_TEST_MESSAGE("D=" << D << " threads " << threads << ": " << advanced.rebuilds() << " rebuilds, "
                            << advanced.reorders << " reorders, " << frozen << " beads frozen");
  }
}

// The span that decides the force loop's prefetch of partners
// (DemSystem::decide_partner_prefetch): two planes of reorder()'s cells, a
// plane lying across the longest axis; with no reordering, the whole bed.
// It does not depend on the processor; the decision (span over half the
// L2 cache) does, so the test only asks it of beds far below any L2.
BOOST_AUTO_TEST_CASE(partner_prefetch_weighs_two_planes_of_the_reorder) {
  const auto lattice = [](int nx, int ny, int nz, bool sort) {
    SceneDescription s;
    s.dimension = 3;
    System<3> sys;
    configure_contact(sys, s);
    sys.set_skin(0.1 * s.beads.diameter);
    sys.sort_every_builds = sort ? 1 : 0;
    const double d = s.beads.diameter, a = 1.02 * d;
    const int n[3] = {nx, ny, nz};
    for (int k = 0; k < 3; ++k) sys.box.hi[k] = n[k] * a, sys.box.periodic[k] = true;
    int id = 0;
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j)
        for (int k = 0; k < nz; ++k) {
          const double r = 0.5 * d;
          sys.p.add(Dim<3>::Vec((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a), r, bead_mass<3>(s, r),
                    BeadType::flowing, ++id);
        }
    sys.reset();
    return sys;
  };
  const auto narrow = lattice(24, 8, 4, true);  // planes of 8 x 4 cells across x
  const auto longer = lattice(48, 8, 4, true);  // the same planes, twice as many
  const auto wide = lattice(24, 24, 4, true);   // planes of 24 x 4 cells across y
  const auto unsorted = lattice(24, 8, 4, false);
  BOOST_TEST(narrow.partner_span_bytes() > 0.0);
  BOOST_TEST(longer.partner_span_bytes() / narrow.partner_span_bytes() == 1.0, boost::test_tools::tolerance(0.1));
  BOOST_TEST(wide.partner_span_bytes() / narrow.partner_span_bytes() == 3.0, boost::test_tools::tolerance(0.1));
  BOOST_TEST(unsorted.partner_span_bytes() / narrow.partner_span_bytes() == 12.0, boost::test_tools::tolerance(0.1));
  BOOST_TEST(narrow.partner_span_bytes() < 64.0 * 1024);  // far below any L2
  BOOST_TEST(!narrow.prefetches_partners());
}
