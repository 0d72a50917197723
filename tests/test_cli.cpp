// The granseg command line end to end: results files of a run, and bad input
// refused with exit status 2, a message naming file and key, and no results
// directory left behind.
#define BOOST_TEST_MODULE cli
#include <boost/test/unit_test.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {
struct Result {
  int status;
  std::string output;
};

// One folder per test process, emptied first and removed at the end: two
// checkouts testing at once, or a run killed half-way, leave nothing that the
// next run would find (an interrupted DIR.partial is refused without --resume).
const fs::path work = fs::temp_directory_path() / ("granseg_test_cli_" + std::to_string(::getpid()));
struct WorkFolder {
  WorkFolder() { fs::remove_all(work); }
  ~WorkFolder() { fs::remove_all(work); }
};

// A shell command line ending in a granseg command, and what it printed.
Result shell(const std::string& command) {
  fs::create_directories(work);
  const fs::path log = work / "output.txt";
  const std::string cmd = command + " >" + log.string() + " 2>&1";
  const int raw = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, ss.str()};
}
Result granseg(const std::string& args) { return shell(std::string(GRANSEG_BINARY) + " " + args); }

fs::path write_file(const std::string& name, const std::string& text) {
  fs::create_directories(work);
  const fs::path p = work / name;
  std::ofstream(p) << text;
  return p;
}

const std::string tiny_incline = R"(
[scene]
type = "incline"
dimension = 2
slope_deg = 22.0
size_ratio = 2.0
[incline]
length = 12
thickness = 0.04
[tracers]
count = 1
release = "bottom"
[run]
duration = 0.05
sample_interval = 0.005
snapshot_interval = 0.025
)";

void check_refused(const Result& r, const std::vector<std::string>& must_mention, const fs::path& out) {
  BOOST_TEST(r.status == 2, "status " << r.status << ": " << r.output);
  for (const auto& word : must_mention) BOOST_TEST(r.output.find(word) != std::string::npos, "'" << word << "' missing in: " << r.output);
  BOOST_TEST(!fs::exists(out));
  BOOST_TEST(!fs::exists(out.string() + ".partial"));
}
}  // namespace

BOOST_TEST_GLOBAL_FIXTURE(WorkFolder);

BOOST_AUTO_TEST_CASE(binary_collision_writes_summary) {
  const fs::path out = work / "collision";
  fs::remove_all(out);
  const auto r = granseg(std::string("run ") + GRANSEG_SOURCE_DIR "/experiments/binary_collision.toml --out " +
                         out.string() + " --set contact.restitution=0.6");
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.output);
  const auto js = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  BOOST_TEST(std::abs(js["restitution"].get<double>() - 0.6) < 1e-3);
  BOOST_TEST(std::abs(js["contact_time"].get<double>() / 1e-4 - 1.0) < 5e-3);
  BOOST_TEST(js.contains("tangential_restitution"));
  BOOST_TEST(js["scene"]["contact"]["restitution"].get<double>() == 0.6);
  BOOST_TEST(js.contains("git_revision"));
}

BOOST_AUTO_TEST_CASE(incline_writes_every_result) {
  const fs::path scene = write_file("tiny.toml", tiny_incline);
  const fs::path out = work / "incline";
  fs::remove_all(out);
  const auto r = granseg("run " + scene.string() + " --out " + out.string());
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.output);
  const auto js = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  for (const char* key : {"h_max", "mean_velocity", "steps", "particles", "wall_seconds", "particle_steps_per_second",
                          "git_revision", "scene", "tracers"})
    BOOST_TEST(js.contains(key), key);
  BOOST_REQUIRE(js["tracers"].size() == 1);
  for (const char* key : {"h", "h_std", "v_sink", "settling_distance_d"}) BOOST_TEST(js["tracers"][0].contains(key), key);
  for (const char* file : {"tracers.csv", "profiles.csv", "flow.csv", "snapshots.pvd", "snapshots/state_000000.vtp"})
    BOOST_TEST(fs::exists(out / file), file);
  // An existing results directory is not overwritten unless asked.
  const auto again = granseg("run " + scene.string() + " --out " + out.string());
  BOOST_TEST(again.status == 2);
  BOOST_TEST(fs::exists(out / "summary.json"));
}

BOOST_AUTO_TEST_CASE(unknown_key_is_refused) {
  const fs::path scene = write_file("typo.toml", tiny_incline + "[contact]\nrestitutoin = 0.5\n");
  const fs::path out = work / "typo";
  check_refused(granseg("run " + scene.string() + " --out " + out.string()), {"typo.toml", "contact.restitutoin", "restitution"}, out);
}

BOOST_AUTO_TEST_CASE(out_of_range_values_are_refused) {
  const fs::path scene = write_file("ok.toml", tiny_incline);
  const fs::path out = work / "range";
  check_refused(granseg("run " + scene.string() + " --out " + out.string() + " --set contact.restitution=1.5"),
                {"--set", "contact.restitution", "(0, 1]"}, out);
  check_refused(granseg("run " + scene.string() + " --out " + out.string() + " --set contact.friction=-0.1"),
                {"contact.friction"}, out);
  check_refused(granseg("run " + scene.string() + " --out " + out.string() + " --set integration.steps_per_collision=3"),
                {"integration.steps_per_collision"}, out);
  // One tracer on a 12 d periodic length: narrower than 12 - 1.05 - 2 x 0.1 = 10.75 d.
  check_refused(granseg("run " + scene.string() + " --out " + out.string() + " --set scene.size_ratio=11"),
                {"scene.size_ratio", "10.75"}, out);
  check_refused(granseg("run " + scene.string() + " --out " + out.string() + " --set run.duration=fast"),
                {"run.duration"}, out);
}

BOOST_AUTO_TEST_CASE(overlapping_initial_beads_are_refused) {
  const fs::path data = write_file("overlap.data",
                                   "LAMMPS data file\n\n3 atoms\n3 atom types\n\n0 0.06 xlo xhi\n0 0.06 ylo yhi\n"
                                   "0 0.1 zlo zhi\n\nAtoms # sphere\n\n"
                                   "1 2 0.006 1308 0.01 0.01 0.003 0 0 0\n"
                                   "2 1 0.006 1308 0.01 0.01 0.020 0 0 0\n"
                                   "3 1 0.006 1308 0.01 0.01 0.023 0 0 0\n");
  const fs::path scene = write_file("from_data.toml",
                                    "[scene]\ntype = \"incline\"\ndimension = 3\n[tracers]\ncount = 0\n"
                                    "[initial]\nlammps_data = \"overlap.data\"\nfrozen_types = [2]\n");
  const fs::path out = work / "overlap";
  check_refused(granseg("run " + scene.string() + " --out " + out.string()), {"overlap.data", "atoms 2 and 3", "overlap"}, out);
}

namespace {
std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// summary.json less what depends on the wall clock or on the interruption.
nlohmann::json comparable_summary(const fs::path& dir) {
  auto js = nlohmann::json::parse(std::ifstream(dir / "summary.json"));
  for (const char* key :
       {"wall_seconds", "particle_steps_per_second", "finished_at", "resumed_at_steps", "resumes", "started_by"})
    js.erase(key);
  js["preparation"].erase("settle_wall_seconds");
  js["preparation"].erase("settle_resumed_at_times");
  return js;
}

bool mentions(const std::string& text, const std::string& word) {
  const bool found = text.find(word) != std::string::npos;
  if (!found) BOOST_TEST_MESSAGE("'" << word << "' missing in: " << text);
  return found;
}
}  // namespace

BOOST_AUTO_TEST_CASE(killed_run_resumes_to_the_uninterrupted_results) {
  const fs::path scene = write_file("resume.toml", tiny_incline);
  // Checkpoints at flow steps 0, 10000, 20000; snapshots at 0, 12500, 25000.
  const std::string args = "run " + scene.string() + " --set run.checkpoint_interval=0.02 --out ";
  const fs::path straight = work / "straight", resumed = work / "resumed";
  const fs::path partial = resumed.string() + ".partial";
  for (const auto& p : {straight, resumed, partial}) fs::remove_all(p);
  const auto r0 = granseg(args + straight.string());
  BOOST_REQUIRE_MESSAGE(r0.status == 0, r0.output);
  BOOST_TEST(!fs::exists(straight / "checkpoint.bin"));  // a finished run has nothing to resume...
  BOOST_TEST(fs::exists(straight / "final_checkpoint.bin"));  // ...but keeps its end, to be extended

  // "Killed" at the snapshot of step 12500, after the checkpoint of step 10000.
  const auto r1 = granseg(args + resumed.string() + " --stop-after-steps 11000");
  BOOST_TEST(r1.status == 3, r1.output);
  BOOST_TEST(!fs::exists(resumed));
  BOOST_TEST(fs::exists(partial / "checkpoint.bin"));
  BOOST_TEST(fs::exists(partial / "snapshots/state_000001.vtp"));  // written after the checkpoint

  // Without --resume the interrupted run is neither lost nor silently restarted.
  const auto r2 = granseg(args + resumed.string());
  BOOST_TEST(r2.status == 2, r2.output);
  BOOST_TEST(mentions(r2.output, "--resume"));
  BOOST_TEST(fs::exists(partial / "checkpoint.bin"));

  // A changed scene is refused, naming the key; the checkpoint stays.
  const auto r3 = granseg(args + resumed.string() + " --resume --set scene.slope_deg=23");
  BOOST_TEST(r3.status == 2, r3.output);
  BOOST_TEST(mentions(r3.output, "scene.slope_deg"));
  BOOST_TEST(fs::exists(partial / "checkpoint.bin"));

  // Resumed with no more checkpoints (the interval may change): the results are
  // the same, and the checkpoint of step 10000, stale by then, is not kept as the end state.
  const auto r4 = granseg(args + resumed.string() + " --resume --set run.checkpoint_interval=0");
  BOOST_REQUIRE_MESSAGE(r4.status == 0, r4.output);
  BOOST_TEST(mentions(r4.output, "resuming"));
  BOOST_TEST(!fs::exists(partial));
  BOOST_TEST(!fs::exists(resumed / "checkpoint.bin"));
  BOOST_TEST(!fs::exists(resumed / "final_checkpoint.bin"));
  auto same_but_interval = [](nlohmann::json js) {
    js["scene"]["run"].erase("checkpoint_interval");
    return js;
  };
  BOOST_TEST(same_but_interval(comparable_summary(resumed)) == same_but_interval(comparable_summary(straight)));
  const auto js = nlohmann::json::parse(std::ifstream(resumed / "summary.json"));
  BOOST_TEST(js["resumed_at_steps"] == nlohmann::json::array({10000}));
  // The resume is in the summary: where, by which granseg, what it changed.
  BOOST_TEST_REQUIRE(js["resumes"].size() == 1u);
  const auto& resume = js["resumes"][0];
  BOOST_TEST(resume["stage"] == "flow");
  BOOST_TEST(resume["flow_step"] == 10000);
  BOOST_TEST(resume["git_revision"] == js["git_revision"]);
  BOOST_TEST(js["started_by"] == js["git_revision"]);  // this build started it too
  BOOST_TEST(resume["changed"] ==
             nlohmann::json({{"run.checkpoint_interval", {{"checkpoint", 0.02}, {"now", 0.0}}}}));
  BOOST_TEST(nlohmann::json::parse(std::ifstream(straight / "summary.json"))["resumes"].empty());
  for (const char* file : {"tracers.csv", "profiles.csv", "flow.csv", "snapshots.pvd", "snapshots/state_000000.vtp",
                           "snapshots/state_000001.vtp", "snapshots/state_000002.vtp"})
    BOOST_TEST((read_text(resumed / file) == read_text(straight / file)), file);
  std::size_t snapshots = 0;
  for ([[maybe_unused]] const auto& f : fs::directory_iterator(resumed / "snapshots")) ++snapshots;
  BOOST_TEST(snapshots == 3u);
}

// A finished run is extended by --resume with a longer run.duration, to the
// results of the longer run; its results directory stays whole until then.
BOOST_AUTO_TEST_CASE(finished_run_extends_with_a_longer_duration) {
  const fs::path scene = write_file("extend.toml", tiny_incline);
  // 0.05 s = 25000 flow steps; checkpoints every 10000 and at the end.
  const std::string args = "run " + scene.string() + " --set run.checkpoint_interval=0.02 --out ";
  const fs::path straight = work / "straight_longer", extended = work / "extended";
  const fs::path partial = extended.string() + ".partial";
  for (const auto& p : {straight, extended, partial}) fs::remove_all(p);
  const auto r0 = granseg(args + straight.string() + " --set run.duration=0.07");
  BOOST_REQUIRE_MESSAGE(r0.status == 0, r0.output);
  const auto r1 = granseg(args + extended.string());
  BOOST_REQUIRE_MESSAGE(r1.status == 0, r1.output);
  BOOST_REQUIRE(fs::exists(extended / "final_checkpoint.bin"));
  const std::string short_summary = read_text(extended / "summary.json");

  // The same duration, or a shorter one, is nothing to extend: refused, the run left as it was.
  for (const char* duration : {"", " --set run.duration=0.03"}) {
    const auto r = granseg(args + extended.string() + " --resume" + duration);
    BOOST_TEST(r.status == 2, r.output);
    BOOST_TEST(mentions(r.output, "run.duration"));
    BOOST_TEST(!fs::exists(partial));
    BOOST_TEST((read_text(extended / "summary.json") == short_summary));
  }
  // Another scene is refused as on any resume.
  const auto r2 = granseg(args + extended.string() + " --resume --set run.duration=0.07 --set scene.slope_deg=23");
  BOOST_TEST(r2.status == 2, r2.output);
  BOOST_TEST(mentions(r2.output, "scene.slope_deg"));
  BOOST_TEST(!fs::exists(partial));

  // "Killed" at the extension's end checkpoint (step 35000), before its results are written:
  // the finished run is still there, whole, and the extension goes on with --resume.
  const std::string longer = " --resume --set run.duration=0.07";
  const auto r3 = granseg(args + extended.string() + longer + " --stop-after-steps 31000");
  BOOST_TEST(r3.status == 3, r3.output);
  BOOST_TEST(mentions(r3.output, "extending"));
  BOOST_TEST((read_text(extended / "summary.json") == short_summary));
  BOOST_TEST(fs::exists(partial / "checkpoint.bin"));
  const auto r4 = granseg(args + extended.string() + longer);
  BOOST_REQUIRE_MESSAGE(r4.status == 0, r4.output);
  BOOST_TEST(!fs::exists(partial));
  BOOST_TEST(fs::exists(extended / "final_checkpoint.bin"));
  BOOST_TEST(comparable_summary(extended) == comparable_summary(straight));
  const auto js = nlohmann::json::parse(std::ifstream(extended / "summary.json"));
  BOOST_TEST(js["resumed_at_steps"] == nlohmann::json::array({25000, 35000}));
  BOOST_TEST_REQUIRE(js["resumes"].size() == 2u);  // the extension, and its resume after the kill
  BOOST_TEST(js["resumes"][0]["changed"] == nlohmann::json({{"run.duration", {{"checkpoint", 0.05}, {"now", 0.07}}}}));
  BOOST_TEST(js["resumes"][1]["changed"] == nlohmann::json::object());
  for (const char* file : {"tracers.csv", "profiles.csv", "flow.csv", "snapshots.pvd", "snapshots/state_000002.vtp"})
    BOOST_TEST((read_text(extended / file) == read_text(straight / file)), file);
}

// Killed while settling, a run resumes from its settling checkpoint to the
// uninterrupted results.
BOOST_AUTO_TEST_CASE(run_killed_while_settling_resumes_to_the_uninterrupted_results) {
  const fs::path scene = write_file("settling.toml", tiny_incline);
  const std::string args = "run " + scene.string() + " --set run.checkpoint_interval=0.02 --out ";
  const fs::path straight = work / "settled", resumed = work / "settling";
  const fs::path partial = resumed.string() + ".partial";
  for (const auto& p : {straight, resumed, partial}) fs::remove_all(p);
  const auto r0 = granseg(args + straight.string());
  BOOST_REQUIRE_MESSAGE(r0.status == 0, r0.output);

  const auto r1 = granseg(args + resumed.string() + " --stop-in-settling");
  BOOST_TEST(r1.status == 3, r1.output);
  BOOST_TEST(mentions(r1.output, "of the settling"));
  BOOST_TEST(!fs::exists(resumed));
  BOOST_TEST(fs::exists(partial / "checkpoint.bin"));
  BOOST_TEST(!fs::exists(partial / "snapshots"));  // none before the flow

  const auto r2 = granseg(args + resumed.string() + " --resume");
  BOOST_REQUIRE_MESSAGE(r2.status == 0, r2.output);
  BOOST_TEST(mentions(r2.output, "in its settling"));
  BOOST_TEST(!fs::exists(partial));
  BOOST_TEST(comparable_summary(resumed) == comparable_summary(straight));
  for (const char* file : {"tracers.csv", "profiles.csv", "flow.csv", "snapshots.pvd", "snapshots/state_000001.vtp"})
    BOOST_TEST((read_text(resumed / file) == read_text(straight / file)), file);
  const auto js = nlohmann::json::parse(std::ifstream(resumed / "summary.json"));
  BOOST_TEST(js["preparation"]["settle_resumed_at_times"].size() == 1u);
  BOOST_TEST_REQUIRE(js["resumes"].size() == 1u);
  BOOST_TEST(js["resumes"][0]["stage"] == "settling");
  BOOST_TEST(js["resumes"][0]["flow_step"] == 0);
}

// granseg peek: the results so far of a run in progress, from a copy of its
// last checkpoint, are those of a run whose duration ends there; the run
// itself is left as it was and goes on to its own results.
BOOST_AUTO_TEST_CASE(peek_gives_the_results_so_far_and_leaves_the_run_alone) {
  const fs::path scene = write_file("peek.toml", tiny_incline);
  const std::string args = "run " + scene.string() + " --set run.checkpoint_interval=0.02 --out ";
  const fs::path running = work / "running", peeked = work / "peeked", upto = work / "up_to_checkpoint";
  const fs::path full = work / "full", partial = running.string() + ".partial";
  for (const auto& p : {running, peeked, upto, full, partial}) fs::remove_all(p);

  // Nothing to peek at: no run there, a finished run, a run still settling.
  const auto none = granseg("peek " + running.string() + " --out " + peeked.string());
  BOOST_TEST(none.status == 2, none.output);
  BOOST_TEST(mentions(none.output, "no run in progress"));
  const auto r0 = granseg(args + full.string());
  BOOST_REQUIRE_MESSAGE(r0.status == 0, r0.output);
  const auto finished = granseg("peek " + full.string() + " --out " + peeked.string());
  BOOST_TEST(finished.status == 2, finished.output);
  BOOST_TEST(mentions(finished.output, "has finished"));
  const auto r1 = granseg(args + running.string() + " --stop-in-settling");
  BOOST_TEST(r1.status == 3, r1.output);
  const auto settling = granseg("peek " + running.string() + " --out " + peeked.string());
  BOOST_TEST(settling.status == 2, settling.output);
  BOOST_TEST(mentions(settling.output, "settling"));
  BOOST_TEST(!fs::exists(peeked));

  // "Killed" after the flow checkpoint of step 10000 (t = 0.02 s).
  const auto r2 = granseg(args + running.string() + " --resume --stop-after-steps 11000");
  BOOST_TEST(r2.status == 3, r2.output);
  const std::string checkpoint = read_text(partial / "checkpoint.bin");
  const auto r3 = granseg("peek " + running.string() + " --out " + peeked.string());
  BOOST_REQUIRE_MESSAGE(r3.status == 0, r3.output);
  BOOST_TEST(mentions(r3.output, "t = 0.02 s of 0.05 s"));
  BOOST_TEST((read_text(partial / "checkpoint.bin") == checkpoint));
  BOOST_TEST(!fs::exists(peeked.string() + ".partial"));
  BOOST_TEST(!fs::exists(peeked / "final_checkpoint.bin"));

  // The same as a run of 0.02 s, but for the note that says what it is.
  const auto r4 = granseg(args + upto.string() + " --set run.duration=0.02");
  BOOST_REQUIRE_MESSAGE(r4.status == 0, r4.output);
  auto js = comparable_summary(peeked);
  BOOST_TEST_REQUIRE(js.contains("interim"));
  BOOST_TEST(js["interim"]["planned_duration"] == 0.05);
  BOOST_TEST(js["interim"]["of"] == fs::absolute(running).lexically_normal().string());
  js.erase("interim");
  BOOST_TEST(js == comparable_summary(upto));
  for (const char* file : {"tracers.csv", "profiles.csv", "flow.csv"})
    BOOST_TEST((read_text(peeked / file) == read_text(upto / file)), file);
  const auto again = granseg("peek " + running.string() + " --out " + peeked.string());
  BOOST_TEST(again.status == 2, again.output);
  BOOST_TEST(mentions(again.output, "--overwrite"));

  // Interim results are not a run of record.
  const auto rec = granseg("record " + peeked.string() + " --name peeked --into " + (work / "record").string());
  BOOST_TEST(rec.status == 2, rec.output);
  BOOST_TEST(mentions(rec.output, "interim"));
  BOOST_TEST(!fs::exists(work / "record" / "peeked"));

  // The run goes on to the results of an uninterrupted one.
  const auto r5 = granseg(args + running.string() + " --resume");
  BOOST_REQUIRE_MESSAGE(r5.status == 0, r5.output);
  BOOST_TEST(comparable_summary(running) == comparable_summary(full));
  for (const char* file : {"tracers.csv", "profiles.csv", "flow.csv"})
    BOOST_TEST((read_text(running / file) == read_text(full / file)), file);
}

BOOST_AUTO_TEST_CASE(damaged_checkpoints_are_refused) {
  const fs::path scene = write_file("damaged.toml", tiny_incline);
  const std::string args = "run " + scene.string() + " --set run.checkpoint_interval=0.02 --out ";
  const fs::path out = work / "damaged";
  const fs::path partial = out.string() + ".partial", checkpoint = partial / "checkpoint.bin";
  fs::remove_all(out);
  fs::remove_all(partial);
  const auto r0 = granseg(args + out.string() + " --stop-after-steps 1");
  BOOST_REQUIRE_MESSAGE(r0.status == 3, r0.output);
  const std::string good = read_text(checkpoint);
  BOOST_REQUIRE(good.size() > 1000);

  const auto refused = [&](const std::string& content, const std::string& why) {
    std::ofstream(checkpoint, std::ios::binary | std::ios::trunc) << content;
    const auto r = granseg(args + out.string() + " --resume");
    BOOST_TEST(r.status == 2, r.output);
    BOOST_TEST(mentions(r.output, "checkpoint.bin"));
    BOOST_TEST(mentions(r.output, why));
    BOOST_TEST(!fs::exists(out));
    BOOST_TEST(fs::exists(checkpoint));  // left for the user to inspect or discard
  };
  refused(good.substr(0, good.size() / 2), "truncated");
  std::string flipped = good;
  flipped[good.size() / 3] ^= 0x01;
  refused(flipped, "corrupt");
  refused("not a checkpoint at all\n", "not a granseg checkpoint");

  // --overwrite discards the interrupted run and starts over.
  const auto r1 = granseg(args + out.string() + " --overwrite");
  BOOST_TEST(r1.status == 0, r1.output);
  BOOST_TEST(!fs::exists(partial));
  // --resume with nothing to resume runs from the start.
  const fs::path fresh = work / "fresh";
  fs::remove_all(fresh);
  const auto r2 = granseg(args + fresh.string() + " --resume");
  BOOST_TEST(r2.status == 0, r2.output);
  BOOST_TEST(comparable_summary(fresh) == comparable_summary(out));
}

// A sweep runs each case once: a second call finds them finished and runs
// nothing; --list shows their state; --slurm writes one array task per case.
BOOST_AUTO_TEST_CASE(sweep_runs_each_case_once_and_resumes) {
  const fs::path scene = fs::path(GRANSEG_SOURCE_DIR) / "experiments" / "binary_collision.toml";
  const fs::path sweep = write_file("sweep.toml", "scene = \"" + scene.string() +
                                                      "\"\n[vary]\n\"contact.restitution\" = [0.5, 0.9]\n");
  const fs::path out = work / "sweep";
  fs::remove_all(out);
  auto r = granseg("sweep " + sweep.string() + " --out " + out.string() + " --jobs 2");
  BOOST_TEST_MESSAGE(r.output);
  BOOST_TEST(r.status == 0);
  BOOST_TEST(fs::exists(out / "restitution-0.5" / "summary.json"));
  BOOST_TEST(fs::exists(out / "restitution-0.9" / "summary.json"));
  r = granseg("sweep " + sweep.string() + " --out " + out.string());
  BOOST_TEST(r.output.find("2 finished, 0 to run") != std::string::npos);
  r = granseg("sweep " + sweep.string() + " --out " + out.string() + " --list");
  BOOST_TEST(r.output.find("finished     restitution-0.9") != std::string::npos);
  r = granseg("sweep " + sweep.string() + " --out " + out.string() + " --slurm");
  BOOST_TEST(r.status == 0);
  std::ifstream slurm(out / "sweep.slurm");
  std::stringstream text;
  text << slurm.rdbuf();
  BOOST_TEST(text.str().find("#SBATCH --array=0-1") != std::string::npos);
  r = granseg("sweep " + write_file("bad_sweep.toml", "scene = \"nowhere.toml\"\n").string() + " --out " +
              out.string());
  BOOST_TEST(r.status == 2);
  BOOST_TEST(r.output.find("bad_sweep.toml") != std::string::npos);
}

// A sweep given a longer run.duration extends its finished cases (each from
// its final checkpoint) instead of taking them as done.
BOOST_AUTO_TEST_CASE(sweep_extends_finished_cases_to_a_longer_duration) {
  const fs::path scene = write_file("sweep_incline.toml", tiny_incline);
  const auto sweep_file = [&](const std::string& name, const std::string& duration) {
    return write_file(name, "scene = \"" + scene.string() + "\"\n[set]\n\"run.checkpoint_interval\" = 0.02\n" +
                                duration + "[vary]\n\"scene.size_ratio\" = [2.0]\n");
  };
  const fs::path out = work / "sweep_extend";
  fs::remove_all(out);
  auto r = granseg("sweep " + sweep_file("short.toml", "").string() + " --out " + out.string());
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.output);
  const fs::path longer = sweep_file("long.toml", "\"run.duration\" = 0.07\n");
  r = granseg("sweep " + longer.string() + " --out " + out.string() + " --list");
  BOOST_TEST(mentions(r.output, "shorter      size_ratio-2"));
  r = granseg("sweep " + longer.string() + " --out " + out.string());
  BOOST_TEST(r.status == 0, r.output);
  BOOST_TEST(mentions(r.output, "0 finished, 1 to run"));
  BOOST_TEST(mentions(r.output, "(extending)"));
  const auto js = nlohmann::json::parse(std::ifstream(out / "size_ratio-2" / "summary.json"));
  BOOST_TEST(js["scene"]["run"]["duration"] == 0.07);
  BOOST_TEST(js["resumed_at_steps"] == nlohmann::json::array({25000}));
  r = granseg("sweep " + longer.string() + " --out " + out.string());
  BOOST_TEST(mentions(r.output, "1 finished, 0 to run"));
}

// `sweep --list` says where an interrupted case stands: its last checkpoint's time.
BOOST_AUTO_TEST_CASE(sweep_lists_where_an_interrupted_case_stands) {
  const fs::path scene = write_file("sweep_list.toml", tiny_incline);
  const fs::path sweep = write_file("list.toml", "scene = \"" + scene.string() +
                                                     "\"\n[set]\n\"run.checkpoint_interval\" = 0.02\n"
                                                     "[vary]\n\"scene.size_ratio\" = [2.0, 3.0]\n");
  const fs::path out = work / "sweep_list";
  fs::remove_all(out);
  const auto r0 = granseg("run " + scene.string() + " --out " + (out / "size_ratio-2").string() +
                          " --set run.checkpoint_interval=0.02 --set scene.size_ratio=2 --stop-after-steps 11000");
  BOOST_TEST(r0.status == 3, r0.output);
  const auto r = granseg("sweep " + sweep.string() + " --out " + out.string() + " --list");
  BOOST_TEST(r.status == 0, r.output);
  BOOST_TEST(mentions(r.output, "interrupted  size_ratio-2"));
  BOOST_TEST(mentions(r.output, "(t = 0.02 s of 0.05 s)"));
  BOOST_TEST(mentions(r.output, "pending      size_ratio-3"));
}

// `granseg pack`: a jammed bidisperse disk packing written as VTP and LAMMPS
// data; the data file read back (by hand: this file keeps to the command
// line) has the 300 disks, no overlaps across the periodic box, and the
// snapshot as many points.
BOOST_AUTO_TEST_CASE(pack_writes_a_jammed_packing) {
  const fs::path vtp = work / "pack.vtp", data = work / "pack.data";
  fs::remove(vtp), fs::remove(data);
  const auto r = granseg("pack --dim 2 -n 300 --sizes bidisperse --ratio 1.4 --growth-rate 0.03 --jam-pressure 1e4 "
                         "--diameter 0.003 --out " + vtp.string() + " --data " + data.string());
  BOOST_REQUIRE_MESSAGE(r.status == 0, r.output);
  BOOST_TEST(r.output.find("jammed at phi") != std::string::npos, r.output);
  std::stringstream snapshot;
  snapshot << std::ifstream(vtp).rdbuf();
  BOOST_TEST(snapshot.str().find("NumberOfPoints=\"300\"") != std::string::npos);
  std::ifstream in(data);
  std::string line;
  double L = 0;
  struct Disk { double d, x, y; };
  std::vector<Disk> disks;
  while (std::getline(in, line)) {
    if (line.find("xlo xhi") != std::string::npos) {
      double lo, hi;
      std::istringstream(line) >> lo >> hi;
      L = hi - lo;
    }
    if (line.rfind("Atoms", 0) == 0) {
      std::getline(in, line);  // blank
      while (std::getline(in, line) && !line.empty()) {
        std::istringstream row(line);
        long id, type;
        double d, density, x, y;
        row >> id >> type >> d >> density >> x >> y;
        disks.push_back({d, x, y});
      }
    }
  }
  BOOST_TEST_REQUIRE(disks.size() == 300u);
  BOOST_TEST_REQUIRE(L > 0);
  double solid = 0, worst = 1e9;
  for (std::size_t i = 0; i < disks.size(); ++i) {
    solid += 0.25 * 3.141592653589793 * disks[i].d * disks[i].d;
    for (std::size_t j = i + 1; j < disks.size(); ++j) {
      double dx = disks[j].x - disks[i].x, dy = disks[j].y - disks[i].y;
      dx -= L * std::round(dx / L), dy -= L * std::round(dy / L);
      const double sigma = 0.5 * (disks[i].d + disks[j].d);
      worst = std::min(worst, (std::hypot(dx, dy) - sigma) / sigma);
    }
  }
  BOOST_TEST(worst > -1e-9);
  BOOST_TEST(solid / (L * L) > 0.8);  // jammed, not dilute (measured 0.84)
}

BOOST_AUTO_TEST_CASE(pack_refuses_bad_options) {
  const fs::path vtp = work / "refused.vtp";
  fs::remove(vtp);
  const std::string out = " --out " + vtp.string();
  check_refused(granseg("pack --fraction 1.5" + out), {"--fraction", "0.999999"}, vtp);
  check_refused(granseg("pack --sizes uniform" + out), {"--ratio", "(1, 10]"}, vtp);
  check_refused(granseg("pack -n 20" + out), {"--beads", "at least 52"}, vtp);
  // Beyond jamming: the run fails (status 1) and writes nothing.
  const auto r = granseg("pack -n 100 --growth-rate 0.1 --fraction 0.72" + out);
  BOOST_TEST(r.status == 1, r.output);
  BOOST_TEST(r.output.find("below the target") != std::string::npos, r.output);
  BOOST_TEST(!fs::exists(vtp));
}

// bench/run_all.sh reads triad_<size>mib_gb_per_s and page_chase_<n>_pages_ns
// around its 70k-over-8k pairs: four sizes, each its three arrays' bytes and
// a finite bandwidth within its rounds' least and greatest.
BOOST_AUTO_TEST_CASE(memory_probe_writes_the_triad_bandwidth_of_each_size) {
  const fs::path out = work / "memory";
  const auto r = granseg("bench memory --out " + out.string());
  BOOST_TEST_REQUIRE(r.status == 0, r.output);
  const auto js = nlohmann::json::parse(std::ifstream(out / "memory-granseg.json"));
  BOOST_TEST_REQUIRE(js.at("triad").size() == 4u);
  for (const auto& t : js.at("triad")) {
    const std::size_t mib = t.at("mib");
    const std::size_t n = (mib << 20) / (3 * sizeof(double));
    BOOST_TEST(t.at("bytes").get<std::size_t>() == 3 * n * sizeof(double));
    const double rate = t.at("gb_per_s");
    BOOST_TEST((std::isfinite(rate) && rate > 0.0), "gb_per_s " << rate);
    BOOST_TEST(t.at("gb_per_s_least").get<double>() <= rate);
    BOOST_TEST(t.at("gb_per_s_greatest").get<double>() >= rate);
    BOOST_TEST(js.at(fmt::format("triad_{}mib_gb_per_s", mib)).get<double>() == rate);
  }
  // And the page chase at 1,024 and 8,192 pages, each of its three layouts
  // a finite time a step, under its flat keys too. A step is a load that
  // waits on the one before, at least four cycles on any processor (0.67
  // ns at 6 GHz): a chase timed below 0.25 ns a step was not run (as when
  // the compiler drops a loop whose result nothing reads).
  BOOST_TEST_REQUIRE(js.at("page_chase").size() == 2u);
  for (const auto& c : js.at("page_chase")) {
    const std::size_t pages = c.at("pages");
    BOOST_TEST((pages == 1024u || pages == 8192u), "pages " << pages);
    for (const char* key : {"packed_ns", "small_pages_ns", "huge_advised_ns"}) {
      const double ns = c.at(key);
      BOOST_TEST((std::isfinite(ns) && ns > 0.25), key << " " << ns);
    }
    BOOST_TEST(js.at(fmt::format("page_chase_{}_pages_ns", pages)).get<double>() == c.at("small_pages_ns").get<double>());
    BOOST_TEST(js.at(fmt::format("page_chase_{}_pages_huge_advised_ns", pages)).get<double>() ==
               c.at("huge_advised_ns").get<double>());
    BOOST_TEST(js.at(fmt::format("page_chase_{}_lines_packed_ns", pages)).get<double>() ==
               c.at("packed_ns").get<double>());
  }
}

// bench/run_all.sh reads one_way_ns into summary.json's machine: on two
// processors the case measures, and confined to one (taskset) it refuses
// with the reason.
BOOST_AUTO_TEST_CASE(core_latency_measures_two_processors_and_refuses_one) {
  const fs::path out = work / "core-latency";
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  BOOST_TEST_REQUIRE(sched_getaffinity(0, sizeof allowed, &allowed) == 0);
  if (CPU_COUNT(&allowed) >= 2) {
    const auto two = granseg("bench core-latency --out " + out.string());
    BOOST_TEST_REQUIRE(two.status == 0, two.output);
    const auto js = nlohmann::json::parse(std::ifstream(out / "core-latency-granseg-2threads.json"));
    const double ns = js.at("one_way_ns");
    BOOST_TEST((std::isfinite(ns) && ns > 0.0 && ns < 1e6), "one_way_ns " << ns);
    BOOST_TEST(js.at("one_way_ns_least").get<double>() <= ns);
    BOOST_TEST(js.at("one_way_ns_greatest").get<double>() >= ns);
    BOOST_TEST_REQUIRE(js.at("processors").size() == 2u);
    BOOST_TEST(js.at("processors")[0] != js.at("processors")[1]);
  }
  const auto one = shell("taskset -c 0 " + std::string(GRANSEG_BINARY) + " bench core-latency --out " + out.string());
  BOOST_TEST(one.status == 1, one.output);
  BOOST_TEST(one.output.find("needs two processors") != std::string::npos, one.output);
}
