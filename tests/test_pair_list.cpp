// Tests of neighbours/pair_list, 2D and 3D, on polydisperse beads periodic
// along x (and y in 3D) with wall beads and two large beads: the list holds
// exactly the pairs within reach that a brute-force search finds, sorted by
// (i, j), and a build in parts (the threads' shared pair search) makes the
// very list, bit for bit and with the same carried contact states, that a
// whole build makes.
#define BOOST_TEST_MODULE pair_list
#include <boost/test/unit_test.hpp>

#include "dims.hpp"

#include <cmath>
#include <cstring>
#include <random>
#include <set>
#include <tuple>

#include "dem/dem_system.hpp"
#include "neighbours/pair_list.hpp"

using namespace granseg;

namespace {

template <int D>
using List = PairList<D, NormalState>;

template <int D>
struct Scene {
  Particles<D> p;
  Box<D> box;
};

// About 400 (2D) or 700 (3D) beads of diameter 0.9-1.1 at random in a box
// of side 12, a tenth of them walls, and two beads of diameter 4.
template <int D>
Scene<D> random_scene(std::uint64_t seed) {
  Scene<D> s;
  for (int k = 0; k < D; ++k) s.box.lo[k] = 0.0, s.box.hi[k] = 12.0, s.box.periodic[k] = k < D - 1;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const int n = D == 2 ? 400 : 700;
  for (int c = 0; c < n + 2; ++c) {
    typename Dim<D>::Vec x;
    for (int k = 0; k < D; ++k) x[k] = 12.0 * u(rng);
    const double r = c >= n ? 2.0 : 0.5 * (0.9 + 0.2 * u(rng));
    s.p.add(x, r, 1.0, c % 10 == 0 ? BeadType::wall : BeadType::flowing, c + 1);
  }
  return s;
}

template <class Block>
bool same_pairs(const Block& a, const Block& b) {
  return a.pairs.size() == b.pairs.size() &&
         (a.pairs.empty() || std::memcmp(a.pairs.data(), b.pairs.data(), a.pairs.size() * sizeof(a.pairs[0])) == 0);
}

template <class Block>
bool same_states(const Block& a, const Block& b) {
  if (a.state.size() != b.state.size()) return false;
  for (std::size_t k = 0; k < a.state.size(); ++k)
    if (std::memcmp(&a.state[k].overlap, &b.state[k].overlap, sizeof(double)) != 0 ||
        std::memcmp(&a.state[k].fn, &b.state[k].fn, sizeof(double)) != 0)
      return false;
  return true;
}

template <int D>
void build_in_parts(List<D>& list, const Scene<D>& s, int parts) {
  list.begin_build(s.p, s.box, parts);
  for (int k = parts - 1; k >= 0; --k) list.list_small_part(s.p, s.box, k);  // in any order
  list.finish_build(s.p, s.box);
}

}  // namespace

BOOST_AUTO_TEST_CASE_TEMPLATE(lists_exactly_the_pairs_within_reach, T, Dims) {
  constexpr int D = T::value;
  const Scene<D> s = random_scene<D>(7);
  List<D> list;
  list.skin = 0.1;
  list.build(s.p, s.box);
  // Brute force over the nearest images.
  std::set<std::pair<std::uint32_t, std::uint32_t>> expected, listed;
  for (std::uint32_t i = 0; i < s.p.size(); ++i)
    for (std::uint32_t j = i + 1; j < s.p.size(); ++j) {
      if (s.p.is_wall(i) && s.p.is_wall(j)) continue;
      typename Dim<D>::Vec dx = s.p.x[i] - s.p.x[j];
      for (int k = 0; k < D; ++k)
        if (s.box.periodic[k]) dx[k] -= 12.0 * std::round(dx[k] / 12.0);
      const double cut = s.p.radius[i] + s.p.radius[j] + list.skin;
      if (dx.squaredNorm() < cut * cut) expected.insert({i, j});
    }
  for (const auto* block : {&list.small, &list.large})
    for (const auto& pr : block->pairs) {
      BOOST_TEST(pr.i < pr.j);
      const typename Dim<D>::Vec dx = s.p.x[pr.i] - (s.p.x[pr.j] + list.images.shift[pr.image]);
      const double cut = s.p.radius[pr.i] + s.p.radius[pr.j] + list.skin;
      BOOST_TEST(dx.squaredNorm() < cut * cut);
      BOOST_TEST(listed.insert({pr.i, pr.j}).second);  // listed once
    }
  BOOST_TEST(expected.size() > 500u);
  BOOST_TEST(list.large.pairs.size() > 10u);
  BOOST_TEST((listed == expected));
  // Each block sorted by (i, j): the force loop sums bead i's run of pairs,
  // and a rebuild carries the states across by a merge in that order.
  for (const auto* block : {&list.small, &list.large}) {
    bool sorted = true;
    for (std::size_t k = 1; k < block->pairs.size(); ++k) {
      const auto& a = block->pairs[k - 1];
      const auto& b = block->pairs[k];
      sorted = sorted && (a.i < b.i || (a.i == b.i && a.j < b.j));
    }
    BOOST_TEST(sorted);
  }
}

BOOST_AUTO_TEST_CASE_TEMPLATE(a_build_in_parts_is_the_whole_build_bit_for_bit, T, Dims) {
  constexpr int D = T::value;
  Scene<D> s = random_scene<D>(11);
  for (const int parts : {2, 3, 5}) {
    List<D> whole, split;
    whole.skin = split.skin = 0.1;
    whole.build(s.p, s.box);
    build_in_parts(split, s, parts);
    BOOST_TEST(same_pairs(whole.small, split.small));
    BOOST_TEST(same_pairs(whole.large, split.large));
    BOOST_TEST(split.builds == 1u);
    // Contact states on every third pair, the beads moved a little, and a
    // second build: the states carried across are the same too.
    for (auto* list : {&whole, &split})
      for (auto* block : {&list->small, &list->large})
        for (std::size_t k = 0; k < block->pairs.size(); k += 3) block->state[k] = {1e-3 * double(k + 1), double(k)};
    std::mt19937_64 rng(parts);
    std::normal_distribution<double> g(0, 0.02);
    Scene<D> moved = s;
    for (auto& x : moved.p.x)
      for (int k = 0; k < D; ++k) x[k] = std::clamp(x[k] + g(rng), 0.0, 12.0 - 1e-9);
    whole.build(moved.p, moved.box);
    build_in_parts(split, moved, parts);
    BOOST_TEST(same_pairs(whole.small, split.small));
    BOOST_TEST(same_pairs(whole.large, split.large));
    BOOST_TEST(same_states(whole.small, split.small));
    BOOST_TEST(same_states(whole.large, split.large));
    std::size_t carried = 0;
    for (const auto& st : split.small.state) carried += !st.is_default();
    BOOST_TEST(carried > 100u);
  }
}
