// Checkpoints, 2D and 3D: a DEM system saved mid-run and restored into a
// fresh one continues bitwise as the uninterrupted run; an incline resumed
// from a mid-flow or a settling checkpoint gives the uninterrupted run's
// summary and tables; bad archives and changed scenes are refused.
#define BOOST_TEST_MODULE checkpoint
#include <boost/test/unit_test.hpp>

#include "dims.hpp"
#include "small_bed.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include "dem/dem_system.hpp"
#include "io/checkpoint.hpp"
#include "io/input_error.hpp"
#include "io/scene_file.hpp"
#include "scene/incline.hpp"
#include "scene/model_factory.hpp"

using namespace granseg;

namespace {

template <int D>
using System = DemSystem<D, ConstantCollisionTime, true>;

// A dense periodic gas with friction (every direction periodic), some wall
// beads, one large bead (the large-pair block) and bead reordering at
// every list build, so that every part of the state is exercised.
template <int D>
System<D> periodic_gas(std::uint64_t seed) {
  SceneDescription s;
  s.dimension = D;
  System<D> sys;
  configure_contact(sys, s);
  sys.set_skin(0.02 * s.beads.diameter);
  sys.sort_every_builds = 1;
  sys.gravity[D - 1] = -1.0;
  const double d = s.beads.diameter;
  const int per_side = D == 2 ? 12 : 6;
  for (int k = 0; k < D; ++k) sys.box.hi[k] = per_side * 1.02 * d, sys.box.periodic[k] = true;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const int total = D == 2 ? per_side * per_side : per_side * per_side * per_side;
  const int mid = per_side / 2;
  for (int c = 0; c < total; ++c) {
    typename Dim<D>::Vec x;
    int rest = c;
    bool near_mid = true;
    for (int k = 0; k < D; ++k, rest /= per_side) {
      x[k] = (rest % per_side + 0.5) * 1.02 * d;
      near_mid = near_mid && std::abs(rest % per_side - mid) <= 1;
    }
    if (near_mid) continue;  // room for the large bead
    const double r = 0.5 * d * (1 + 0.05 * u(rng));
    sys.p.add(x, r, bead_mass<D>(s, r), c % 7 == 0 ? BeadType::wall : BeadType::flowing, c + 1);
    if (c % 7 == 0) continue;
    for (int k = 0; k < D; ++k) sys.p.v.back()[k] = 0.5 * u(rng);
    if constexpr (D == 2) sys.p.w.back() = 50 * u(rng);
    else sys.p.w.back() = 50 * typename Dim<D>::Vec(u(rng), u(rng), u(rng));
  }
  typename Dim<D>::Vec centre;
  for (int k = 0; k < D; ++k) centre[k] = (mid + 0.5) * 1.02 * d;
  sys.p.add(centre, 0.9 * d, bead_mass<D>(s, 0.9 * d), BeadType::tracer, total + 1);
  for (int k = 0; k < D; ++k) sys.p.v.back()[k] = 0.3;
  sys.reset();
  return sys;
}

template <class T, class A>
bool same_bytes(const std::vector<T, A>& a, const std::vector<T, A>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

template <int D>
void require_identical(const System<D>& a, const System<D>& b) {
  BOOST_TEST(same_bytes(a.p.x, b.p.x));
  BOOST_TEST(same_bytes(a.p.v, b.p.v));
  BOOST_TEST(same_bytes(a.p.f, b.p.f));
  BOOST_TEST(same_bytes(a.p.w, b.p.w));
  BOOST_TEST(same_bytes(a.p.torque, b.p.torque));
  BOOST_TEST(same_bytes(a.p.radius, b.p.radius));
  BOOST_TEST(same_bytes(a.p.mass, b.p.mass));
  BOOST_TEST(same_bytes(a.p.inv_mass, b.p.inv_mass));
  BOOST_TEST(same_bytes(a.p.inv_inertia, b.p.inv_inertia));
  BOOST_TEST(same_bytes(a.p.id, b.p.id));
  BOOST_TEST(same_bytes(a.p.type, b.p.type));
  BOOST_TEST(same_bytes(a.p.image, b.p.image));
  for (int which = 0; which < 2; ++which) {
    const auto& ba = which ? a.pairs.large : a.pairs.small;
    const auto& bb = which ? b.pairs.large : b.pairs.small;
    BOOST_TEST(same_bytes(ba.pairs, bb.pairs));
    BOOST_REQUIRE(ba.state.size() == bb.state.size());
    bool states = true;
    for (std::size_t k = 0; k < ba.state.size(); ++k)
      states = states && std::memcmp(&ba.state[k].overlap, &bb.state[k].overlap, sizeof(double)) == 0 &&
               std::memcmp(&ba.state[k].fn, &bb.state[k].fn, sizeof(double)) == 0 &&
               std::memcmp(ba.state[k].zeta.data(), bb.state[k].zeta.data(), D * sizeof(double)) == 0;
    BOOST_TEST(states);
  }
  BOOST_TEST(a.steps == b.steps);
  BOOST_TEST(std::memcmp(&a.time, &b.time, sizeof(double)) == 0);
  BOOST_TEST(a.reorders == b.reorders);
  BOOST_TEST(a.rebuilds() == b.rebuilds());
  // Everything else, private arrays included: the saved archives agree byte for byte.
  ArchiveWriter wa, wb;
  a.save(wa);
  b.save(wb);
  BOOST_TEST((wa.bytes() == wb.bytes()));
}

template <class T>
std::vector<T> column(const Table& t, std::size_t c) {
  std::vector<T> out;
  for (const auto& row : t.rows) out.push_back(row.at(c));
  return out;
}

// The summary without the fields that depend on the wall clock or on the
// interruption itself.
nlohmann::json comparable(nlohmann::json js) {
  js.erase("wall_seconds");
  js.erase("particle_steps_per_second");
  js.erase("resumed_at_steps");
  js["preparation"].erase("settle_wall_seconds");
  js["preparation"].erase("settle_resumed_at_times");
  return js;
}

bool identical_tables(const RunOutput& a, const RunOutput& b) {
  if (a.tables.size() != b.tables.size()) return false;
  for (std::size_t k = 0; k < a.tables.size(); ++k) {
    const auto& ta = a.tables[k].table;
    const auto& tb = b.tables[k].table;
    if (a.tables[k].name != b.tables[k].name || ta.columns != tb.columns || ta.rows.size() != tb.rows.size())
      return false;
    for (std::size_t r = 0; r < ta.rows.size(); ++r)
      if (!same_bytes(ta.rows[r], tb.rows[r])) return false;  // bitwise, NaN included
  }
  return true;
}

template <int D>
SceneDescription checkpointed_bed() {
  SceneDescription s = small_bed<D>();
  s.run.duration = 0.06;
  s.run.checkpoint_interval = 0.02;
  return s;
}

struct Interrupted {};

bool in_flow(const Checkpoint& c) { return c.stage == CheckpointStage::flow; }

// Runs s until its first flow checkpoint (taken at the start of the flow)
// and stops there, as a kill would.
Checkpoint first_checkpoint(const SceneDescription& s) {
  std::vector<Checkpoint> checkpoints;
  RunHooks hooks;
  hooks.checkpoint = [&](const Checkpoint& c) {
    if (!in_flow(c)) return;
    checkpoints.push_back(c);
    throw Interrupted{};
  };
  BOOST_CHECK_THROW(run_incline(s, hooks), Interrupted);
  BOOST_REQUIRE(checkpoints.size() == 1u);
  return checkpoints[0];
}

}  // namespace

// Saves a system halfway, restores it into a fresh one and continues: the
// same state as the run never stopped, on `threads` threads (the split of the
// beads between threads must be made the same way after a restore).
template <int D>
void restored_system_continues_bitwise_on(int threads) {
  const int steps = 3000;
  auto straight = periodic_gas<D>(7);
  straight.threads = threads;
  std::size_t large_pairs = 0;
  for (int k = 0; k < steps; ++k) {
    straight.step();
    large_pairs = std::max(large_pairs, straight.pairs.large.pairs.size());
  }

  auto first = periodic_gas<D>(7);
  first.threads = threads;
  for (int k = 0; k < steps / 2; ++k) first.step();
  ArchiveWriter ar;
  first.save(ar);
  const ByteBuffer saved = ar.take();
  System<D> resumed;  // fresh: no contact model, box or skin set
  ArchiveReader in(saved);
  resumed.restore(in);
  BOOST_TEST(in.at_end());
  require_identical<D>(first, resumed);  // the restore itself is exact
  resumed.threads = threads;  // a run setting, not state
  for (int k = 0; k < steps / 2; ++k) resumed.step();

  if (threads > 1) BOOST_TEST(straight.pairs.small.pairs.size() > 64u * threads);  // the step did split
  BOOST_TEST(straight.reorders > 5);  // the schedule of reorders crossed the checkpoint
  BOOST_TEST(large_pairs > 0);  // the large-bead block took part
  std::size_t in_contact = 0;
  for (const auto& st : straight.pairs.small.state) in_contact += st.overlap > 0 && st.zeta.squaredNorm() > 0;
  BOOST_TEST(in_contact > 10);  // tangential history is part of the state compared
  BOOST_TEST_MESSAGE("D=" << D << ", " << threads << " thread(s): checkpoint " << saved.size() << " bytes, " << straight.p.size() << " beads, "
                          << straight.reorders << " reorders, " << in_contact << " frictional contacts");
  require_identical<D>(straight, resumed);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(restored_system_continues_bitwise, T, Dims) {
  restored_system_continues_bitwise_on<T::value>(1);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(restored_system_continues_bitwise_on_two_threads, T, Dims) {
  restored_system_continues_bitwise_on<T::value>(2);
}

// Restored with another skin (integration.skin may change on resume), a
// system continues with the same contacts: the list is rebuilt at once, and
// the run then differs from the uninterrupted one at round-off only (the
// builds and reorders move, and with them the order of the force sums).
template <int D>
void restored_with_another_skin_continues_to_round_off_on(int threads) {
  const int steps = 3000;
  auto straight = periodic_gas<D>(7);
  straight.threads = threads;
  for (int k = 0; k < steps / 2; ++k) straight.step();
  ArchiveWriter ar;
  straight.save(ar);
  const ByteBuffer saved = ar.take();
  System<D> resumed;
  ArchiveReader in(saved);
  resumed.restore(in);
  resumed.threads = threads;
  const double skin = straight.pairs.skin;
  const std::size_t builds = resumed.rebuilds();
  resumed.change_skin(3 * skin);
  BOOST_TEST(resumed.rebuilds() == builds + 1);  // rebuilt at once
  BOOST_TEST(resumed.pairs.small.pairs.size() > straight.pairs.small.pairs.size());
  for (int k = 0; k < steps / 2; ++k) straight.step(), resumed.step();

  BOOST_TEST(resumed.rebuilds() - builds < straight.rebuilds() - builds);  // the schedule moved
  // Same beads (matched by id: the reorders differ), to round-off; the bed
  // moves by about a diameter over these steps.
  std::map<std::int64_t, std::size_t> at;
  for (std::size_t i = 0; i < resumed.p.size(); ++i) at[resumed.p.id[i]] = i;
  const double d = 2 * straight.p.radius[0];
  double worst = 0.0, moved = 0.0;
  for (std::size_t i = 0; i < straight.p.size(); ++i) {
    const std::size_t j = at.at(straight.p.id[i]);
    worst = std::max(worst, (straight.unwrapped(i) - resumed.unwrapped(j)).norm());
    moved = std::max(moved, straight.p.v[i].norm() * straight.dt * steps / 2);
  }
  BOOST_TEST_MESSAGE("D=" << D << ", " << threads << " thread(s): largest difference " << worst / d << " d after "
                          << steps / 2 << " steps with a 3x skin; fastest bead would move " << moved / d << " d");
  BOOST_TEST(worst < 1e-9 * d);
  BOOST_TEST(moved > 0.01 * d);  // the comparison is not of beads at rest
  std::size_t contacts_a = 0, contacts_b = 0;
  for (const auto& st : straight.pairs.small.state) contacts_a += st.overlap > 0;
  for (const auto& st : resumed.pairs.small.state) contacts_b += st.overlap > 0;
  BOOST_TEST(contacts_a == contacts_b);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(restored_system_with_another_skin_continues_to_round_off, T, Dims) {
  restored_with_another_skin_continues_to_round_off_on<T::value>(1);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(restored_system_with_another_skin_continues_to_round_off_on_two_threads, T, Dims) {
  restored_with_another_skin_continues_to_round_off_on<T::value>(2);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(bad_archives_are_refused, T, Dims) {
  constexpr int D = T::value;
  auto sys = periodic_gas<D>(3);
  for (int k = 0; k < 100; ++k) sys.step();
  ArchiveWriter ar;
  sys.save(ar);
  const ByteBuffer saved = ar.take();
  // Truncated anywhere: an ArchiveError, never a crash or a silent half-state.
  for (const double cut : {0.0, 0.001, 0.3, 0.7, 0.999}) {
    const ByteBuffer part(saved.begin(), saved.begin() + std::ptrdiff_t(cut * double(saved.size())));
    System<D> fresh;
    ArchiveReader in(part);
    BOOST_CHECK_THROW(fresh.restore(in), ArchiveError);
  }
  // Another engine type (no friction) refuses the state.
  DemSystem<D, ConstantCollisionTime, false> frictionless;
  ArchiveReader in(saved);
  BOOST_CHECK_THROW(frictionless.restore(in), ArchiveError);
}

template <int D>
void resumed_incline_equals_uninterrupted_on(int threads) {
  SceneDescription s = checkpointed_bed<D>();
  s.run.threads = threads;
  // The uninterrupted run, without checkpoint hooks.
  const RunOutput straight = run_incline(s, {});

  // The same run, checkpointing and "killed" just after its second mid-flow checkpoint.
  std::vector<Checkpoint> checkpoints;
  RunHooks hooks;
  hooks.checkpoint = [&](const Checkpoint& c) {
    if (!in_flow(c)) return;
    checkpoints.push_back(c);
    if (checkpoints.size() == 3) throw Interrupted{};
  };
  BOOST_CHECK_THROW(run_incline(s, hooks), Interrupted);
  BOOST_REQUIRE(checkpoints.size() == 3);
  BOOST_TEST(checkpoints[0].step == 0u);  // at the start of the flow
  BOOST_TEST(checkpoints[2].step == 2 * std::uint64_t(std::llround(0.02 / s.time_step())));
  BOOST_TEST(checkpoints[2].total_steps == std::uint64_t(std::llround(s.run.duration / s.time_step())));

  // Resumed (changing only keys that may change), and resumed again from
  // one of its own checkpoints: both give the uninterrupted results.
  SceneDescription again = s;
  again.run.progress_interval = 7;
  std::vector<Checkpoint> later;
  RunHooks hooks2;
  hooks2.checkpoint = [&](const Checkpoint& c) { later.push_back(c); };
  const RunOutput resumed = run_incline(again, hooks2, checkpoints[1].state);
  BOOST_REQUIRE(!later.empty());
  BOOST_TEST(later.front().step == checkpoints[2].step);  // the schedule goes on where it was
  const RunOutput resumed_twice = run_incline(s, {}, later.front().state);

  BOOST_TEST_MESSAGE("D=" << D << " checkpoint " << checkpoints[2].state.size() << " bytes at step "
                          << checkpoints[2].step);
  BOOST_TEST(comparable(resumed.summary) == comparable(straight.summary));
  BOOST_TEST(comparable(resumed_twice.summary) == comparable(straight.summary));
  BOOST_TEST(identical_tables(resumed, straight));
  BOOST_TEST(identical_tables(resumed_twice, straight));
  BOOST_TEST(resumed.summary["resumed_at_steps"] == nlohmann::json::array({checkpoints[1].step}));
  BOOST_TEST(resumed_twice.summary["resumed_at_steps"].size() == 2u);
  BOOST_TEST(straight.summary["resumed_at_steps"].empty());
  // The largest overlap is kept across the resume (it is in comparable(), too).
  BOOST_TEST(straight.summary["largest_overlap"]["over_smaller_radius"].get<double>() > 0.0);
  BOOST_TEST(straight.summary["largest_overlap"]["over_smaller_radius"].get<double>() < 0.05);
  BOOST_TEST(straight.summary["largest_overlap"]["tracked_from_time"].get<double>() == 0.0);
  // The preparation's record is carried over, its wall time included.
  BOOST_TEST(resumed.summary["preparation"] == resumed_twice.summary["preparation"]);
}

BOOST_AUTO_TEST_CASE_TEMPLATE(resumed_incline_equals_uninterrupted, T, Dims) {
  resumed_incline_equals_uninterrupted_on<T::value>(1);
}

// Two threads split the beads by the cost of their pairs at the last list
// build (DemSystem::split_beads); a resumed run must split them the same way.
BOOST_AUTO_TEST_CASE_TEMPLATE(resumed_incline_equals_uninterrupted_on_two_threads, T, Dims) {
  resumed_incline_equals_uninterrupted_on<T::value>(2);
}

// Settling is checkpointed too, every run.checkpoint_interval of its time: a
// run stopped there resumes from its last settling checkpoint to the
// uninterrupted run's results, with the same checkpoints after it; the
// settling's record says when it was resumed.
template <int D>
void resumed_in_its_settling_equals_uninterrupted() {
  const SceneDescription s = checkpointed_bed<D>();
  std::vector<Checkpoint> all;
  RunHooks record_all;
  record_all.checkpoint = [&](const Checkpoint& c) { all.push_back(c); };
  const RunOutput straight = run_incline(s, record_all);
  const auto settling = std::count_if(all.begin(), all.end(), [](const Checkpoint& c) { return !in_flow(c); });
  BOOST_TEST_MESSAGE("D=" << D << ": " << settling << " settling checkpoints, settled at t = "
                          << straight.summary["preparation"]["settle_time"]);
  BOOST_REQUIRE(settling >= 3);
  BOOST_REQUIRE(std::is_partitioned(all.begin(), all.end(), [](const Checkpoint& c) { return !in_flow(c); }));
  for (std::ptrdiff_t k = 0; k < settling; ++k) {
    BOOST_TEST(all[k].step == 0u);
    BOOST_TEST(all[k].total_steps == all.back().total_steps);
    if (k > 0) BOOST_TEST(std::abs(all[k].time - all[k - 1].time - s.run.checkpoint_interval) < 0.5 * 0.01);
  }

  // Stopped at its second settling checkpoint, and resumed from it.
  std::vector<Checkpoint> before;
  RunHooks hooks;
  hooks.checkpoint = [&](const Checkpoint& c) {
    before.push_back(c);
    if (before.size() == 2) throw Interrupted{};
  };
  BOOST_CHECK_THROW(run_incline(s, hooks), Interrupted);
  BOOST_REQUIRE(before.size() == 2u);
  BOOST_TEST(!in_flow(before[1]));
  std::vector<Checkpoint> after;
  RunHooks hooks2;
  hooks2.checkpoint = [&](const Checkpoint& c) { after.push_back(c); };
  const RunOutput resumed = run_incline(s, hooks2, before[1].state);

  BOOST_TEST(comparable(resumed.summary) == comparable(straight.summary));
  BOOST_TEST(identical_tables(resumed, straight));
  BOOST_REQUIRE(after.size() + 2 == all.size());  // the schedule goes on where it was
  for (std::size_t k = 0; k < after.size(); ++k) {
    BOOST_TEST((after[k].stage == all[k + 2].stage));
    BOOST_TEST(after[k].step == all[k + 2].step);
    BOOST_TEST(after[k].time == all[k + 2].time);
  }
  BOOST_TEST(resumed.summary["preparation"]["settle_resumed_at_times"] == nlohmann::json::array({before[1].time}));
  BOOST_TEST(straight.summary["preparation"]["settle_resumed_at_times"].empty());
  BOOST_TEST(resumed.summary["resumed_at_steps"].empty());  // its flow was never interrupted
}

BOOST_AUTO_TEST_CASE_TEMPLATE(incline_resumed_in_its_settling_equals_uninterrupted, T, Dims) {
  resumed_in_its_settling_equals_uninterrupted<T::value>();
}

// An incline resumed with another skin is not refused and runs its course
// with fewer list builds (the command line's summary then gives the skin it
// ended with, as it does the thread count). Its round-off differences grow,
// as a dense flow's do, to a decorrelated flow of the same statistics: 0.4 %
// apart in mean velocity after 0.04 s here (to round-off: the test above).
BOOST_AUTO_TEST_CASE(incline_resumed_with_another_skin_matches_to_round_off) {
  const SceneDescription s = checkpointed_bed<3>();
  const RunOutput straight = run_incline(s, {});
  SceneDescription wider = s;
  wider.integration.skin = 2 * s.integration.skin;
  const RunOutput resumed = run_incline(wider, {}, first_checkpoint(s).state);
  BOOST_TEST(resumed.summary["steps"] == straight.summary["steps"]);
  BOOST_TEST(resumed.summary["neighbour_rebuilds"].get<double>() <
             straight.summary["neighbour_rebuilds"].get<double>());
  BOOST_TEST(resumed.summary["mean_velocity"].get<double>() ==
             straight.summary["mean_velocity"].get<double>(), boost::test_tools::tolerance(0.05));
}

BOOST_AUTO_TEST_CASE(resume_with_another_scene_is_refused) {
  const SceneDescription s = checkpointed_bed<2>();
  const std::vector<Checkpoint> checkpoints{first_checkpoint(s)};
  const auto refused_key = [&](SceneDescription changed) -> std::string {
    try {
      run_incline(changed, {}, checkpoints[0].state);
    } catch (const InputError& e) {
      BOOST_TEST_MESSAGE(e.what());
      return e.key;
    }
    return "(accepted)";
  };
  SceneDescription other = s;
  other.slope_deg = 26;
  BOOST_TEST(refused_key(other) == "scene.slope_deg");
  other = s;
  other.contact.restitution = 0.8;
  other.run.seed = 9;
  BOOST_TEST(refused_key(other) == "contact.restitution");  // the first in schema order
  // A 3D scene given a 2D checkpoint: refused on the scene, before any state is read.
  other = s;
  other.dimension = 3;
  BOOST_TEST(refused_key(other) == "scene.dimension");
}

// A finished run keeps its end state; resumed with a longer run.duration it
// gives, bitwise, the run that had the longer duration from the start. One
// that would end before the checkpoint is refused, naming run.duration.
BOOST_AUTO_TEST_CASE(finished_incline_extends_to_the_longer_run) {
  SceneDescription s = checkpointed_bed<2>();
  s.run.duration = 0.07;  // not a multiple of the checkpoint interval: the end needs its own checkpoint
  SceneDescription longer = s;
  longer.run.duration = 0.11;
  const RunOutput straight = run_incline(longer, {});

  std::vector<Checkpoint> checkpoints;
  RunHooks hooks;
  hooks.checkpoint = [&](const Checkpoint& c) {
    if (in_flow(c)) checkpoints.push_back(c);
  };
  const RunOutput finished = run_incline(s, hooks);
  BOOST_REQUIRE(checkpoints.size() == 5u);  // at 0, 0.02, 0.04, 0.06 s and at the end
  const Checkpoint& end = checkpoints.back();
  BOOST_TEST(end.step == std::uint64_t(std::llround(s.run.duration / s.time_step())));
  BOOST_TEST(!identical_tables(finished, straight));

  const RunOutput extended = run_incline(longer, {}, end.state);
  BOOST_TEST(comparable(extended.summary) == comparable(straight.summary));
  BOOST_TEST(identical_tables(extended, straight));
  BOOST_TEST(extended.summary["resumed_at_steps"] == nlohmann::json::array({end.step}));

  SceneDescription shorter = s;
  shorter.run.duration = 0.05;
  BOOST_CHECK_EXCEPTION(run_incline(shorter, {}, end.state), InputError, [](const InputError& e) {
    BOOST_TEST_MESSAGE(e.what());
    return e.key == "run.duration";
  });
  // Shorter, but not before a mid-flow checkpoint: a run interrupted early may still be given a shorter end.
  shorter.run.duration = 0.045;
  const RunOutput cut = run_incline(shorter, {}, checkpoints[2].state);
  BOOST_TEST(cut.summary["steps"] == std::uint64_t(std::llround(0.045 / s.time_step())));
}

// Checkpoints of the older format versions still resume to the same
// results: version 3 (the long runs of 2026-12 were started with it), with
// no stage, and version 2, written before the largest overlap was kept,
// whose overlap is then tracked from the checkpoint's time on (the summary
// says so).
BOOST_AUTO_TEST_CASE(version_2_and_3_checkpoints_resume) {
  const SceneDescription s = checkpointed_bed<2>();
  const RunOutput straight = run_incline(s, {});
  std::vector<Checkpoint> checkpoints;
  RunHooks hooks;
  hooks.checkpoint = [&](const Checkpoint& c) {
    if (!in_flow(c)) return;
    checkpoints.push_back(c);
    if (checkpoints.size() == 2) throw Interrupted{};
  };
  BOOST_CHECK_THROW(run_incline(s, hooks), Interrupted);
  BOOST_REQUIRE(checkpoints.size() == 2u);
  std::vector<std::byte> older = checkpoints[1].state;
  const auto before_tag = [&](const std::string& tag) {
    const auto found = std::search(older.begin(), older.end(), tag.begin(), tag.end(),
                                   [](std::byte b, char c) { return b == std::byte(c); });
    BOOST_REQUIRE(found != older.end());
    return found - std::ptrdiff_t(sizeof(std::uint64_t));
  };
  const auto set_version = [&](std::uint32_t v) {
    std::memcpy(older.data() + std::strlen("GRANSEGCKPT"), &v, sizeof v);
  };
  // Version 4 less its stage (a u32 just before the scene's section,
  // "#Incline" after its u64 length) is version 3.
  const auto stage_end = before_tag("#Incline");
  older.erase(stage_end - std::ptrdiff_t(sizeof(std::uint32_t)), stage_end);
  set_version(3);
  const RunOutput from_v3 = run_incline(s, {}, older);
  BOOST_TEST(comparable(from_v3.summary) == comparable(straight.summary));
  BOOST_TEST(identical_tables(from_v3, straight));

  // Version 3 less its overlap record (three doubles just before the
  // engine's section, "#DemSystem") is version 2.
  const auto record_end = before_tag("#DemSystem");
  older.erase(record_end - std::ptrdiff_t(3 * sizeof(double)), record_end);
  set_version(2);
  const RunOutput resumed = run_incline(s, {}, older);
  BOOST_TEST(identical_tables(resumed, straight));
  const auto& overlap = resumed.summary["largest_overlap"];
  BOOST_TEST(overlap["tracked_from_time"].get<double>() == checkpoints[1].time);
  BOOST_TEST(overlap["tracked_from_time"].get<double>() > 0.0);
  BOOST_TEST(overlap["over_smaller_radius"].get<double>() > 0.0);
  BOOST_TEST(overlap["over_smaller_radius"].get<double>() <=
             straight.summary["largest_overlap"]["over_smaller_radius"].get<double>());
}

BOOST_AUTO_TEST_CASE(checkpoint_files_detect_damage) {
  const SceneDescription s = checkpointed_bed<2>();
  const std::vector<Checkpoint> checkpoints{first_checkpoint(s)};
  const auto dir = std::filesystem::temp_directory_path() / "granseg_test_checkpoint";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "checkpoint.bin").string();
  const nlohmann::json driver = {{"snapshots", nlohmann::json::array({{0.0, "snapshots/state_000000.vtp"}})}};
  write_checkpoint_file(path, checkpoints[0].state, driver);
  BOOST_TEST(!std::filesystem::exists(path + ".tmp"));

  const CheckpointFile back = read_checkpoint_file(path);
  BOOST_TEST((back.archive == checkpoints[0].state));
  BOOST_TEST(back.driver == driver);
  BOOST_TEST(back.header.dimension == 2);
  BOOST_TEST(back.header.flow_step == 0u);

  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const auto refused_because = [&](const std::string& content) -> std::string {
    const std::string bad = (dir / "bad.bin").string();
    std::ofstream(bad, std::ios::binary) << content;
    try {
      read_checkpoint_file(bad);
    } catch (const InputError& e) {
      BOOST_TEST_MESSAGE(e.what());
      return e.what();
    }
    return "(accepted)";
  };
  const auto mentions = [](const std::string& message, const std::string& word) {
    return message.find(word) != std::string::npos;
  };
  BOOST_TEST(mentions(refused_because(bytes.substr(0, bytes.size() / 2)), "truncated"));
  BOOST_TEST(mentions(refused_because(bytes.substr(0, bytes.size() - 1)), "truncated"));
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;
  BOOST_TEST(mentions(refused_because(flipped), "corrupt"));
  BOOST_TEST(mentions(refused_because("hello, world\n"), "not a granseg checkpoint"));
  BOOST_TEST(mentions(refused_because(""), "not a granseg checkpoint"));
  std::filesystem::remove_all(dir);
}

// A kill while a checkpoint is being written leaves the partial bytes in
// checkpoint.bin.tmp (the writer renames only a complete file): the previous
// checkpoint still reads back whole, and the next write replaces the debris.
BOOST_AUTO_TEST_CASE(kill_during_a_checkpoint_write_keeps_the_previous_one) {
  const SceneDescription s = checkpointed_bed<2>();
  const Checkpoint c = first_checkpoint(s);
  const auto dir = std::filesystem::temp_directory_path() / "granseg_test_checkpoint_kill";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "checkpoint.bin").string();
  write_checkpoint_file(path, c.state, {});
  {
    std::ofstream debris(path + ".tmp", std::ios::binary);
    debris << std::string(c.state.size() / 3, '\x5a');  // half-written next checkpoint
  }
  BOOST_TEST((read_checkpoint_file(path).archive == c.state));
  write_checkpoint_file(path, c.state, {{"again", true}});
  BOOST_TEST(!std::filesystem::exists(path + ".tmp"));
  BOOST_TEST(read_checkpoint_file(path).driver.at("again").get<bool>());
  std::filesystem::remove_all(dir);
}

// Reproducibility: the same scene and seed give bitwise the same results on
// one thread; another seed gives another bed.
BOOST_AUTO_TEST_CASE(same_seed_same_results_other_seed_differs) {
  SceneDescription s = checkpointed_bed<2>();
  const RunOutput a = run_incline(s, {}), b = run_incline(s, {});
  BOOST_TEST(identical_tables(a, b));
  s.run.seed += 1;
  BOOST_TEST(!identical_tables(a, run_incline(s, {})));
}

// A resumed run may change its output intervals, its thread count, its
// list skin and its health limit, not its physics.
BOOST_AUTO_TEST_CASE(resume_allows_intervals_threads_and_skin_only) {
  granseg::SceneDescription a = granseg::parse_scene("[scene]\ntype = \"incline\"\ndimension = 2\n", "a.toml");
  granseg::SceneDescription b = a;
  b.run.threads = 2;
  b.integration.skin = 2 * a.integration.skin;  // the pairs listed, not the contacts
  b.run.checkpoint_interval = 2 * a.run.checkpoint_interval;
  b.run.max_overlap = 2 * a.run.max_overlap;  // decides only whether the run stops
  BOOST_TEST(!granseg::first_scene_difference(granseg::resolved_scene_json(b), granseg::resolved_scene_json(a)));
  b.slope_deg = a.slope_deg + 1;
  const auto diff = granseg::first_scene_difference(granseg::resolved_scene_json(b), granseg::resolved_scene_json(a));
  BOOST_TEST_REQUIRE(diff.has_value());
  BOOST_TEST(diff->key == "scene.slope_deg");
}

// A checkpoint written before a key existed resumes with that key at its
// default (the behaviour of the code that wrote it), and only then.
BOOST_AUTO_TEST_CASE(a_key_added_since_the_checkpoint_counts_as_its_default) {
  granseg::SceneDescription a = granseg::parse_scene("[scene]\ntype = \"incline\"\ndimension = 2\n", "a.toml");
  nlohmann::json old = granseg::resolved_scene_json(a);
  old["incline"].erase("fill");
  old["contact"].erase("stiffness_ratio");  // resolved per dimension: 1/3 for disks
  BOOST_TEST(!granseg::first_scene_difference(granseg::resolved_scene_json(a), old));
  granseg::SceneDescription b = a;
  b.incline.fill = granseg::InclineFill::hybrid;
  const auto diff = granseg::first_scene_difference(granseg::resolved_scene_json(b), old);
  BOOST_TEST_REQUIRE(diff.has_value());
  BOOST_TEST(diff->key == "incline.fill");
  b = a;
  b.contact.stiffness_ratio = 0.5;
  BOOST_TEST(granseg::first_scene_difference(granseg::resolved_scene_json(b), old).value().key == "contact.stiffness_ratio");
  // An empty document is no scene: every key differs, the first is reported.
  BOOST_TEST(granseg::first_scene_difference(granseg::resolved_scene_json(a), nlohmann::json::object()).has_value());
}
