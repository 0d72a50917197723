// The validation harness itself: a claim that misses fails, a claim with
// nothing to measure is not-run (never pass), a NaN fails, and references are
// read from every file of a folder with duplicates refused; the report's
// cost of each figure uses the runs of record that are its cases.
#define BOOST_TEST_MODULE validation_harness
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "claims.hpp"
#include "figure_cost.hpp"
#include "io/scene_file.hpp"
#include "scene/planned_size.hpp"
#include "io/input_error.hpp"
#include "reference.hpp"
#include "runner.hpp"

using namespace granseg;
using namespace granseg::validation;
namespace fs = std::filesystem;

namespace {

ReferenceSet one_reference(double tolerance) {
  Reference r;
  r.id = "x";
  r.kind = ReferenceKind::analytic;
  r.tolerance = tolerance;
  r.tolerance_type = ToleranceType::absolute;
  return {{"x", r}};
}

Claim claim_measuring(std::function<Measurement(const Reference&)> f) { return {"c", "test claim", "x", "", f}; }

Status status_of(const Claim& c, const ReferenceSet& refs) {
  return run_claims(Tier::default_tier, {c}, refs, "test", nullptr).claims.at(0).status;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

const char* kEntry = R"(schema = 1
[[reference]]
id = "%s"
kind = "analytic"
quantity = "q"
source = "s"
derivation = "d"
tolerance = 1e-3
tolerance_type = "absolute"
tolerance_reason = "r"
)";

std::string entry(const std::string& id) {
  std::string s = kEntry;
  s.replace(s.find("%s"), 2, id);
  return s;
}

}  // namespace

BOOST_AUTO_TEST_CASE(within_tolerance_passes_outside_fails) {
  const auto refs = one_reference(0.1);
  BOOST_TEST((status_of(claim_measuring([](const Reference&) { return Measurement{1.0, 1.05, {}}; }), refs) ==
              Status::pass));
  BOOST_TEST((status_of(claim_measuring([](const Reference&) { return Measurement{1.0, 1.2, {}}; }), refs) ==
              Status::fail));
  BOOST_TEST((status_of(claim_measuring([](const Reference&) { return Measurement{1.0, std::nan(""), {}}; }), refs) ==
              Status::fail));
}

BOOST_AUTO_TEST_CASE(nothing_to_measure_is_not_run_and_an_exception_fails) {
  const auto refs = one_reference(0.1);
  const auto r = run_claims(Tier::default_tier,
                            {claim_measuring([](const Reference&) -> Measurement { throw NotRun("no result of record"); })},
                            refs, "test", nullptr);
  BOOST_TEST((r.claims.at(0).status == Status::not_run));
  BOOST_TEST(r.claims.at(0).note == "no result of record");
  const auto kept = run_claims(Tier::default_tier,
                               {claim_measuring([](const Reference&) -> Measurement {
                                 throw NotRun("unresolved", {{"study", 42}});
                               })},
                               refs, "test", nullptr);
  BOOST_TEST(kept.claims.at(0).details.at("study").get<int>() == 42);  // the figures still get the data
  BOOST_TEST(r.count(Status::pass) == 0);
  BOOST_TEST((status_of(claim_measuring([](const Reference&) -> Measurement { throw std::runtime_error("boom"); }),
                        refs) == Status::fail));
}

BOOST_AUTO_TEST_CASE(reference_folder_reads_every_file_and_refuses_duplicates) {
  const fs::path dir = fs::temp_directory_path() / "granseg_test_refs";
  fs::remove_all(dir);
  fs::create_directories(dir);
  write(dir / "a.toml", entry("alpha"));
  write(dir / "b.toml", entry("beta"));
  write(dir / "notes.txt", "not a reference file");
  const ReferenceSet refs = load_reference_folder(dir.string());
  BOOST_TEST(refs.size() == 2u);
  BOOST_TEST(refs.at("beta").file == (dir / "b.toml").string());
  write(dir / "c.toml", entry("alpha"));
  try {
    load_reference_folder(dir.string());
    BOOST_FAIL("a duplicate id was accepted");
  } catch (const InputError& e) {
    BOOST_TEST(std::string(e.what()).find("c.toml") != std::string::npos);
    BOOST_TEST(std::string(e.what()).find("a.toml") != std::string::npos);
  }
  fs::remove_all(dir);
}

BOOST_AUTO_TEST_CASE(every_claim_of_the_shipped_tiers_has_its_reference) {
  const ReferenceSet refs = load_reference_folder(GRANSEG_REFERENCE_DIR);
  for (Tier t : {Tier::default_tier, Tier::paper})
    for (const Claim& c : claims(t)) BOOST_TEST(refs.count(c.reference_id) == 1u, c.id << " -> " << c.reference_id);
}

// A make bench result counts at the median of its case's one-thread paired
// runs of as many steps (paired-runs.txt), as make bench's own projection
// does, and at its single run's rate where there are none.
BOOST_AUTO_TEST_CASE(bench_throughput_is_the_median_of_its_paired_runs) {
  const fs::path dir = fs::temp_directory_path() / "granseg_bench_throughput";
  fs::remove_all(dir);
  fs::create_directories(dir);
  write(dir / "incline3d-thin-granseg.json",
        R"({"case":"incline3d-thin","threads":1,"steps":5000,"atoms":7824,"particle_steps_per_second":1e7})");
  const std::string scenes = (fs::path(GRANSEG_REFERENCE_DIR).parent_path() / "experiments/bench").string();
  const auto single = measured_throughputs({}, dir.string(), scenes);
  BOOST_REQUIRE_EQUAL(single.size(), 1u);
  BOOST_TEST(single[0].rate == 1e7);
  BOOST_TEST(single[0].source == "bench incline3d-thin");
  write(dir / "paired-runs.txt",
        "incline3d-thin 5000 2 9e7\nincline3d-thin 5000 1 4e7\nincline3d-thin 1000 1 9e7\n"
        "lammps:incline3d-thin 5000 1 9e7\nincline3d-thin 5000 1 2e7\nincline3d-thin 5000 1 3e7\n"
        "incline3d-thin 5000 1\n");
  const auto paired = measured_throughputs({}, dir.string(), scenes);
  BOOST_REQUIRE_EQUAL(paired.size(), 1u);
  BOOST_TEST(paired[0].rate == 3e7);
  BOOST_TEST(paired[0].source == "bench incline3d-thin (median of 3 paired runs)");
  BOOST_TEST(paired[0].particles == 7824u);
  fs::remove_all(dir);
}

// A sweep of two cases, one of them of record: that case is measured (its
// wall time), the other projected at the recorded run's throughput; a run of
// another scene (one key differs) is not taken for a case; without a
// one-thread measurement the total is unknown, never a number.
BOOST_AUTO_TEST_CASE(figure_cost_measures_cases_of_record_and_projects_the_rest) {
  const fs::path dir = fs::temp_directory_path() / "granseg_figure_cost" / "experiments" / "sweeps";
  fs::remove_all(dir.parent_path().parent_path());
  fs::create_directories(dir);
  const std::string scene = (fs::path(GRANSEG_REFERENCE_DIR).parent_path() / "experiments/tumbler2d/dt3mm.toml").string();
  write(dir / "drum.toml", "scene = \"" + scene + "\"\n[vary]\n\"scene.size_ratio\" = [2, 4]\n");
  auto run_of = [&](const std::string& name, std::vector<std::string> sets, double rate, double wall) {
    RecordedRun r;
    r.name = name;
    const SceneDescription s = load_scene(scene, sets);
    r.summary = {{"scene", resolved_scene_json(s)},
                 {"particle_steps_per_second", rate},
                 {"particles", planned_size(s).particles()},
                 {"wall_seconds", wall}};
    r.summary["scene"]["run"]["threads"] = 1;
    return r;
  };
  const RecordedRun of_record = run_of("drum2", {"scene.size_ratio=2"}, 1e7, 100.0);
  const RecordedRun other = run_of("drum4-slow", {"scene.size_ratio=4", "tumbler.rpm=10"}, 2e7, 50.0);
  const std::vector<RecordedRun> record{of_record, other};
  const auto costs = figure_costs(dir.string(), record, measured_throughputs(record, "/nonexistent", "/nonexistent"), 2);
  BOOST_REQUIRE_EQUAL(costs.size(), 1u);
  const SweepCost& c = costs[0];
  BOOST_TEST(c.error.empty(), c.error);
  BOOST_TEST(c.sweep == "experiments/sweeps/drum.toml");
  BOOST_TEST(c.kind == "tumbler 2D");
  BOOST_REQUIRE_EQUAL(c.cases.size(), 2u);
  BOOST_TEST(c.cases[0].record_name == "drum2");
  BOOST_TEST(c.cases[0].measured_seconds == 100.0);
  BOOST_TEST(c.cases[1].record_name.empty());  // rpm differs: not this case
  BOOST_TEST(c.cases_of_record == 1);
  // Case 4 is nearer in size to the 4-ratio run (2e7), whatever its scene.
  const double projected = double(c.cases[1].particles) * double(c.cases[1].flow_steps) / 2e7;
  BOOST_TEST(c.cases[1].projected_seconds == projected, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(c.complete_projection);
  BOOST_TEST(c.remaining_hours == projected / 3600, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(c.all_hours == std::max(100.0, projected) / 3600, boost::test_tools::tolerance(1e-12));  // two cores
  BOOST_TEST(c.measured_hours == 100.0 / 3600, boost::test_tools::tolerance(1e-12));
  // The planned sizes follow the drum's scaling (~0.41 (D/d)^2 disks).
  BOOST_TEST(c.cases[1].particles > 3 * c.cases[0].particles);

  // No one-thread measurement of the kind: unknown, not zero.
  RecordedRun unthreaded = of_record;
  unthreaded.summary["scene"]["run"].erase("threads");
  const std::vector<RecordedRun> old{unthreaded};
  const auto none = figure_costs(dir.string(), old, measured_throughputs(old, "/nonexistent", "/nonexistent"), 2);
  BOOST_TEST(!none[0].complete_projection);
  BOOST_TEST(none[0].cases[0].record_name == "drum2");  // still the case of record, measured
  BOOST_TEST(costs_markdown(none, 2).find("| unknown |") != std::string::npos);
  fs::remove_all(dir.parent_path().parent_path());
}
