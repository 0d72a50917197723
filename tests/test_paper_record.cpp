// The results of record and the paper tier that reads them: `granseg record`
// files a finished run (small files, subsampled tables, atomically) and
// refuses an unfinished one; a paper-tier claim passes or fails against
// paper.toml on a record that holds its case, and is not-run (never pass)
// on an empty record or one whose runs are not the paper's scene. The
// records here are synthetic, written by the tests into temporary folders
// (results/record/ holds real runs only).
#define BOOST_TEST_MODULE paper_record
#include <boost/test/unit_test.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "claims.hpp"
#include "io/input_error.hpp"
#include "io/run_record.hpp"
#include "record.hpp"
#include "reference.hpp"
#include "report.hpp"
#include "runner.hpp"

using namespace granseg;
using namespace granseg::validation;
namespace fs = std::filesystem;

namespace {

const fs::path work = fs::temp_directory_path() / "granseg_test_paper_record";

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

struct Cli {
  int status;
  std::string output;
};
Cli run_granseg(const std::string& args) {
  fs::create_directories(work);
  const fs::path log = work / "output.txt";
  const int raw = std::system((std::string(GRANSEG_BINARY) + " " + args + " >" + log.string() + " 2>&1").c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read(log)};
}

// ---- a synthetic record ------------------------------------------------------

constexpr double kR = 0.02425;  // D/2 of the paper's drum

void file_case(const fs::path& record, const std::string& name, const nlohmann::json& summary) {
  nlohmann::json s = summary;
  s["git_revision"] = "testrev0";
  s["finished_at"] = "2026-01-02T03:04:05Z";
  write(record / name / "summary.json", s.dump(2));
  write(record / name / "record.json", nlohmann::json{{"schema", 1}, {"name", name}, {"filed_at", "2026-01-03T00:00:00Z"}}.dump());
}

nlohmann::json tumbler(int dim, double ratio, double tracer_d, double rt_over_r, double std_over_r, int kept,
                       bool converged = true, double rpm = 15) {
  return {{"scene",
           {{"scene", {{"type", "tumbler"}, {"dimension", dim}, {"size_ratio", ratio}}},
            {"beads", {{"diameter", tracer_d / ratio}}},
            {"tumbler", {{"inner_diameter", 0.0485}, {"rpm", rpm}, {"fill_fraction", 0.5}}},
            {"tracers", {{"count", 1}, {"volume_fraction", 0.0}}}}},
          {"R", kR},
          {"tracers",
           {{{"id", 7},
             {"diameter", tracer_d},
             {"size_ratio", ratio},
             {"R_t", rt_over_r * kR},
             {"R_t_std", std_over_r * kR},
             {"kept_passages", kept},
             {"converged", converged}}}}};
}

nlohmann::json incline(double ratio, double h, bool converged = true, double slope = 23) {
  return {{"scene",
           {{"scene", {{"type", "incline"}, {"dimension", 3}, {"size_ratio", ratio}, {"slope_deg", slope}}},
            {"beads", {{"diameter", 0.006}}},
            {"incline", {{"thickness", 0.112}, {"length", 20}, {"width", 20}}},
            {"tracers", {{"count", 1}, {"volume_fraction", 0.0}, {"release", "surface"}}}}},
          {"h_max", 0.112},
          {"tracers",
           {{{"id", 3},
             {"diameter", 0.006 * ratio},
             {"size_ratio", ratio},
             {"h", h},
             {"h_std", 0.002},
             {"converged", converged},
             {"transient_end_time", 1.0}}}}};
}

// A 2D incline run of the paper's scene (20 deg, d = 6 mm): 160 d long below
// d_t/d = 8 and 300 d from it unless `length` says otherwise; h_max measured
// as the nominal thickness.
nlohmann::json incline2d(double ratio, double h, double thickness = 0.12, bool converged = true, double length = 0) {
  nlohmann::json s = incline(ratio, h, converged, 20);
  s["scene"]["scene"]["dimension"] = 2;
  s["scene"]["incline"] = {{"thickness", thickness}, {"length", length != 0 ? length : ratio >= 8 ? 300 : 160}};
  s["h_max"] = thickness;
  return s;
}

fs::path fresh_record(const std::string& name) {
  const fs::path dir = work / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Runs the paper tier's claims with this id (they read record_dir()).
ClaimResult run_claim(const fs::path& record, const std::string& id, TierResult* keep = nullptr) {
  set_record_dir(record.string());
  static const ReferenceSet refs = load_reference_folder(GRANSEG_REFERENCE_DIR);
  std::vector<Claim> chosen;
  for (const Claim& c : claims(Tier::paper))
    if (c.id == id) chosen.push_back(c);
  BOOST_REQUIRE_MESSAGE(chosen.size() == 1, "no paper claim " << id);
  TierResult r = run_claims(Tier::paper, chosen, refs, GRANSEG_REFERENCE_DIR, nullptr);
  ClaimResult out = r.claims.at(0);
  if (keep) *keep = std::move(r);
  return out;
}

bool from_record(const std::string& id) {
  return id.starts_with("tumbler") || id.starts_with("nath3d") || id.starts_with("incline2d");
}

}  // namespace

BOOST_AUTO_TEST_CASE(an_empty_or_missing_record_leaves_every_record_claim_not_run) {
  const fs::path empty = fresh_record("empty");
  set_record_dir(empty.string());
  const ReferenceSet refs = load_reference_folder(GRANSEG_REFERENCE_DIR);
  std::vector<Claim> chosen;
  for (const Claim& c : claims(Tier::paper))
    if (from_record(c.id)) chosen.push_back(c);
  BOOST_REQUIRE(chosen.size() >= 10u);
  for (const fs::path& dir : {empty, work / "no-such-record"}) {
    set_record_dir(dir.string());
    const TierResult r = run_claims(Tier::paper, chosen, refs, GRANSEG_REFERENCE_DIR, nullptr);
    for (const ClaimResult& c : r.claims) {
      BOOST_TEST((c.status == Status::not_run), c.id << ": " << to_string(c.status));
      BOOST_TEST(c.note.find("holds no") != std::string::npos, c.note);
    }
  }
}

BOOST_AUTO_TEST_CASE(a_recorded_tumbler_passes_or_fails_against_the_paper) {
  // tumbler2d_rt_over_r_asymptote_3mm: 0.55 +- 0.005, plus twice R_t's standard error (0.004 / sqrt 4 = 0.002).
  const fs::path rec = fresh_record("tumbler-pass");
  file_case(rec, "t2d-dt16-3mm", tumbler(2, 16, 0.003, 0.557, 0.004, 4));
  TierResult tier;
  const ClaimResult pass = run_claim(rec, "tumbler2d-rt-asymptote", &tier);
  BOOST_TEST((pass.status == Status::pass), pass.note);
  BOOST_TEST(pass.measured == 0.557, boost::test_tools::tolerance(1e-12));
  BOOST_TEST(pass.added_tolerance == 0.004, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(pass.details.at("of_record").at(0).at("name") == "t2d-dt16-3mm");

  const fs::path miss = fresh_record("tumbler-fail");
  file_case(miss, "t2d-dt16-3mm", tumbler(2, 16, 0.003, 0.60, 0.004, 4));
  BOOST_TEST((run_claim(miss, "tumbler2d-rt-asymptote").status == Status::fail));
  // Just outside: 0.55 + 0.005 + 0.004 = 0.559 < 0.5595.
  file_case(miss, "t2d-dt16-3mm", tumbler(2, 16, 0.003, 0.5595, 0.004, 4));
  BOOST_TEST((run_claim(miss, "tumbler2d-rt-asymptote").status == Status::fail));

  // The 4.85 mm series against the 3 mm asymptote gets the paper's 4 % size-effect bound too.
  const fs::path other = fresh_record("tumbler-485");
  file_case(other, "t2d-dt16-4.85mm", tumbler(2, 16, 0.00485, 0.53, 0.004, 4));
  const ClaimResult c485 = run_claim(other, "tumbler2d-rt-asymptote");
  BOOST_TEST((c485.status == Status::pass), c485.note);
  BOOST_TEST(c485.added_tolerance == 0.004 + 0.04 * 0.53, boost::test_tools::tolerance(1e-9));

  // The periphery: (R - d_t/2 - R_t)/d within half a disk.
  const fs::path edge = fresh_record("tumbler-periphery");
  const double at_wall = (kR - 0.0015) / kR;
  file_case(edge, "t2d-dt2", tumbler(2, 2, 0.003, at_wall - 0.2 * 0.0015 / kR, 0.001, 5));
  BOOST_TEST((run_claim(edge, "tumbler2d-periphery-small-ratios").status == Status::pass));
  file_case(edge, "t2d-dt2", tumbler(2, 2, 0.003, 0.6, 0.001, 5));
  BOOST_TEST((run_claim(edge, "tumbler2d-periphery-small-ratios").status == Status::fail));

  // The report says the result is of record, with its revision and date; its figure draws the record.
  set_record_dir(rec.string());
  const fs::path out = work / "report";
  fs::remove_all(out);
  write_report(tier, {out.string(), GRANSEG_REPORT_DIR, "test"});
  const std::string md = read(out / "report.md");
  BOOST_TEST(md.find("origin: of record: t2d-dt16-3mm (granseg testrev0, finished 2026-01-02T03:04:05Z)") !=
                 std::string::npos, md);
  const std::string csv = read(out / "tumbler_rt.csv");
  BOOST_TEST(csv.find("\n1,16,0.557") != std::string::npos, csv);  // the point drawn, series 1 (2D, 3 mm)
  // It lists the references no claim checks, and not those a claim checks.
  const auto js = nlohmann::json::parse(read(out / "validation.json"));
  const auto& unchecked = js.at("unchecked_references");
  const auto listed = [&](const std::string& id) {
    return std::find(unchecked.begin(), unchecked.end(), id) != unchecked.end();
  };
  BOOST_TEST(listed("incline2d_dt20_beads_below"));  // no claim counts the disks under a 2D incline tracer
  BOOST_TEST(!listed("tumbler2d_rt_over_r_asymptote_3mm"));
  BOOST_TEST(!listed("restitution"));  // a default-tier claim's
  BOOST_TEST(md.find("`incline2d_dt20_beads_below`") != std::string::npos);
}

// A run of record resumed by other builds names them all: the report's
// origin says which granseg started it and which went on with it.
BOOST_AUTO_TEST_CASE(a_run_resumed_by_other_builds_names_their_revisions) {
  RecordedRun run;
  run.summary = {{"git_revision", "bbb"}, {"finished_at", "2026-12-30T00:00:00Z"}};
  run.record = nlohmann::json::object();
  BOOST_TEST(revision_text(run.origin()) == "granseg bbb");  // never resumed
  run.summary["started_by"] = "bbb";
  run.summary["resumes"] = nlohmann::json::array({{{"git_revision", "bbb"}, {"flow_step", 100}}});
  BOOST_TEST(revision_text(run.origin()) == "granseg bbb");  // resumed by the build that started it
  run.summary["started_by"] = nullptr;  // its checkpoints were written before the start was kept
  run.summary["resumes"].push_back({{"git_revision", "ccc"}, {"flow_step", 200}});
  run.summary["git_revision"] = "ccc";
  BOOST_TEST(run.origin()["revisions"] == nlohmann::json::array({"?", "bbb", "ccc"}));
  BOOST_TEST(revision_text(run.origin()) == "granseg ccc (started by ?, resumed by bbb, ccc)");
}

BOOST_AUTO_TEST_CASE(the_axial_length_claims_pair_runs_that_differ_only_in_the_axial_length) {
  // tumbler3d_axial_length_rt: |difference| within 0.02 plus twice the combined standard error
  // (0.002 / sqrt 4 for each run: 2 hypot(0.001, 0.001) = 0.00283).
  auto drum = [](double length, double rt_over_r, double layer_d, double ratio = 4) {
    nlohmann::json s = tumbler(3, ratio, 0.0097, rt_over_r, 0.002, 4);
    s["scene"]["tumbler"]["axial_length"] = length;
    s["scene"]["run"] = {{"duration", length}};  // the run's own settings may differ
    s["flowing_layer_thickness_d"] = layer_d;
    return s;
  };
  const fs::path rec = fresh_record("axial");
  file_case(rec, "t3d-L10", drum(10, 0.803, 3.3));
  BOOST_TEST((run_claim(rec, "tumbler3d-axial-length-rt").status == Status::not_run));  // one length only
  file_case(rec, "t3d-L20", drum(20, 0.815, 3.9));
  file_case(rec, "t3d-L20-other-ratio", drum(20, 0.5, 9.0, 8));  // another scene: never paired
  const ClaimResult rt = run_claim(rec, "tumbler3d-axial-length-rt");
  BOOST_TEST((rt.status == Status::pass), rt.note);
  BOOST_TEST(rt.expected == 0.0);
  BOOST_TEST(rt.measured == 0.012, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(rt.added_tolerance == 2 * std::hypot(0.001, 0.001), boost::test_tools::tolerance(1e-9));
  BOOST_TEST(rt.details.at("pairs").size() == 1u);
  const ClaimResult flow = run_claim(rec, "tumbler3d-axial-length-flow");
  BOOST_TEST((flow.status == Status::pass), flow.note);
  BOOST_TEST(flow.measured == 0.6, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(flow.added_tolerance == 0.0);

  file_case(rec, "t3d-L20", drum(20, 0.85, 5.0));
  BOOST_TEST((run_claim(rec, "tumbler3d-axial-length-rt").status == Status::fail));
  BOOST_TEST((run_claim(rec, "tumbler3d-axial-length-flow").status == Status::fail));
}

BOOST_AUTO_TEST_CASE(the_periphery_gap_of_a_recorded_2d_tumbler_is_finite_and_in_small_disks) {
  // Shaped as results/record/tumbler2d-dt3mm-ratio2 (a 3 mm tracer among 1.5 mm disks, 10 kept passages), with
  // the first tracer's results repeated at the top level and the unused tables of the resolved scene, as the
  // tumbler writes them: gap (R - d_t/2 - R_t)/d = 0.398 d, against 0 +- (0.5 + 2 SE = 0.400).
  constexpr double rt = 0.02215302072933031, sd = 0.0009490573982005125;
  nlohmann::json s = tumbler(2, 2, 0.003, rt / kR, sd / kR, 10);
  s["scene"]["beads"].update({{"disk_thickness", 1.0}, {"polydispersity", 0.05}});
  s["scene"]["scene"]["slope_deg"] = 23.0;
  s["scene"]["incline"] = {{"length", 20.0}, {"width", 20.0}, {"thickness", 0.112}};
  s["scene"]["tracers"]["release"] = "surface";
  s["scene"]["tumbler"].update({{"axial_length", 10.0}, {"tracer_start", "point"}, {"tracer_z", -0.006}});
  s["tracers"][0].update({{"R_t_over_R", rt / kR}, {"R_t_std_over_R", sd / kR}, {"passages", 16},
                          {"transient_passages", 6}, {"periphery_R_t_over_R", (kR - 0.0015) / kR}});
  for (const char* k : {"R_t", "R_t_std", "R_t_over_R", "R_t_std_over_R", "kept_passages", "passages", "converged"})
    s[k] = s["tracers"][0][k];
  s["rpm"] = 15.0;
  const fs::path rec = fresh_record("tumbler-periphery-of-record");
  file_case(rec, "tumbler2d-dt3mm-ratio2", s);
  const ClaimResult c = run_claim(rec, "tumbler2d-periphery-small-ratios");
  BOOST_TEST((c.status == Status::pass), to_string(c.status) << ": " << c.note);
  BOOST_TEST(std::isfinite(c.measured));
  BOOST_TEST(c.measured == (kR - 0.0015 - rt) / 0.0015, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(c.measured == 0.398, boost::test_tools::tolerance(1e-3));
  BOOST_TEST(c.added_tolerance == 2 * sd / std::sqrt(10.0) / 0.0015, boost::test_tools::tolerance(1e-9));
  BOOST_TEST(c.allowed_deviation == 0.5 + c.added_tolerance, boost::test_tools::tolerance(1e-12));
  const auto& run = c.details.at("runs").at(0);
  BOOST_TEST(run.at("value").is_number());
  BOOST_TEST(run.at("standard_error").is_number());
  BOOST_TEST(run.at("within") == true);
}

BOOST_AUTO_TEST_CASE(the_revolutions_to_steady_state_are_read_from_the_passages) {
  // tumbler2d_revolutions_to_steady_dt16: 4.5 +- 0.5 turns, plus the turns between the last passage dropped as
  // transient and the first kept. Passages as results/record/tumbler2d-3mm-size_ratio-16 has them.
  const auto passages = [](int first_kept) {
    const double turns[] = {0.25, 0.84, 1.41, 1.97, 2.51, 3.04, 3.56, 4.11, 4.65, 5.19, 5.75};
    std::string csv = "tracer,passage,t,turns,R_ti,R_ti_over_R,kept\n";
    for (int k = 0; k < 11; ++k)
      csv += fmt::format("7,{},{},{},0.016,0.66,{}\n", k, 4 * turns[k], turns[k], k >= first_kept ? 1 : 0);
    return csv;
  };
  nlohmann::json s = tumbler(2, 16, 0.003, 0.66, 0.036, 8);
  s["scene"]["tumbler"]["tracer_start"] = "random";
  const fs::path rec = fresh_record("revolutions");
  file_case(rec, "t2d-dt16", s);
  const ClaimResult none = run_claim(rec, "tumbler2d-revolutions-to-steady");  // no passages.csv
  BOOST_TEST((none.status == Status::not_run), none.note);
  BOOST_TEST(none.note.find("passages.csv") != std::string::npos, none.note);

  write(rec / "t2d-dt16" / "passages.csv", passages(3));  // converged from turn 1.97: far from 4-5
  const ClaimResult early = run_claim(rec, "tumbler2d-revolutions-to-steady");
  BOOST_TEST((early.status == Status::fail), early.note);
  BOOST_TEST(early.measured == 1.97);
  BOOST_TEST(early.added_tolerance == 1.97 - 1.41, boost::test_tools::tolerance(1e-12));

  write(rec / "t2d-dt16" / "passages.csv", passages(8));  // from turn 4.65, the last dropped at 4.11
  const ClaimResult paper = run_claim(rec, "tumbler2d-revolutions-to-steady");
  BOOST_TEST((paper.status == Status::pass), paper.note);
  BOOST_TEST(paper.measured == 4.65);

  s["scene"]["tumbler"]["tracer_start"] = "point";  // not the paper's start
  file_case(rec, "t2d-dt16", s);
  const ClaimResult placed = run_claim(rec, "tumbler2d-revolutions-to-steady");
  BOOST_TEST((placed.status == Status::not_run), placed.note);
  BOOST_TEST(placed.note.find("not placed at random") != std::string::npos, placed.note);
}

BOOST_AUTO_TEST_CASE(the_flowing_layer_at_ratio_2_is_read_from_the_3mm_series) {
  // tumbler3d_flow_thickness_dt2: about 8 d (+- 0.5); only the 3 mm tracer's d (1.5 mm) counts.
  const fs::path rec = fresh_record("flow-thickness");
  nlohmann::json other = tumbler(2, 2, 0.00485, 0.83, 0.01, 8);
  other["flowing_layer_thickness_d"] = 8.0;
  file_case(rec, "t2d-dt2-4.85mm", other);
  const ClaimResult none = run_claim(rec, "tumbler-flow-thickness-dt2");
  BOOST_TEST((none.status == Status::not_run), none.note);
  BOOST_TEST(none.note.find("not the 3 mm series") != std::string::npos, none.note);
  nlohmann::json s = tumbler(2, 2, 0.003, 0.9, 0.01, 8);
  s["flowing_layer_thickness_d"] = 7.8;
  file_case(rec, "t2d-dt2-3mm", s);
  const ClaimResult near = run_claim(rec, "tumbler-flow-thickness-dt2");
  BOOST_TEST((near.status == Status::pass), near.note);
  BOOST_TEST(near.measured == 7.8);
  s["flowing_layer_thickness_d"] = 5.2;
  file_case(rec, "t2d-dt2-3mm", s);
  BOOST_TEST((run_claim(rec, "tumbler-flow-thickness-dt2").status == Status::fail));
}

BOOST_AUTO_TEST_CASE(the_flowing_layer_at_ratio_25_is_read_from_the_4_85mm_series) {
  // tumbler3d_flow_thickness_dt25: about 34 d (+- 0.5); only the 4.85 mm tracer's d (0.194 mm) counts.
  const fs::path rec = fresh_record("flow-thickness-25");
  nlohmann::json other = tumbler(2, 25, 0.003, 0.57, 0.01, 8);
  other["flowing_layer_thickness_d"] = 34.0;
  file_case(rec, "t2d-dt25-3mm", other);
  const ClaimResult none = run_claim(rec, "tumbler-flow-thickness-dt25");
  BOOST_TEST((none.status == Status::not_run), none.note);
  BOOST_TEST(none.note.find("not the 4.85 mm series") != std::string::npos, none.note);
  nlohmann::json s = tumbler(2, 25, 0.00485, 0.57, 0.01, 8);
  s["flowing_layer_thickness_d"] = 33.8;
  file_case(rec, "t2d-dt25-4.85mm", s);
  const ClaimResult near = run_claim(rec, "tumbler-flow-thickness-dt25");
  BOOST_TEST((near.status == Status::pass), near.note);
  BOOST_TEST(near.measured == 33.8);
  s["flowing_layer_thickness_d"] = 33.4;
  file_case(rec, "t2d-dt25-4.85mm", s);
  BOOST_TEST((run_claim(rec, "tumbler-flow-thickness-dt25").status == Status::fail));
}

BOOST_AUTO_TEST_CASE(the_tracer_size_effects_pair_runs_at_the_same_ratio) {
  // tumbler2d_tracer_size_effect_upto6mm: |R_t(other) - R_t(3 mm)| / R_t(3 mm) within 0.04 of 0;
  // tumbler2d_tracer_size_effect_9p7mm: the 9.7 mm tracer's against a tracer up to 6 mm, 0.04 +- 0.005,
  // at d_t/d = 25 or 40 only. R_t std 0.001 R over 8 passages: about 0.0017 added to each tolerance.
  const fs::path rec = fresh_record("tracer-size");
  file_case(rec, "t2d-dt25-3mm", tumbler(2, 25, 0.003, 0.57, 0.001, 8));
  const ClaimResult alone = run_claim(rec, "tumbler2d-tracer-size-effect-9p7mm");
  BOOST_TEST((alone.status == Status::not_run), alone.note);
  BOOST_TEST(alone.note.find("the 9.7 mm one") != std::string::npos, alone.note);

  file_case(rec, "t2d-dt25-4.85mm", tumbler(2, 25, 0.00485, 0.58, 0.001, 8));
  const ClaimResult small = run_claim(rec, "tumbler2d-tracer-size-effect");
  BOOST_TEST((small.status == Status::pass), small.note);
  BOOST_TEST(small.measured == 0.01 / 0.57, boost::test_tools::tolerance(1e-9));
  fs::remove_all(rec / "t2d-dt25-4.85mm");

  file_case(rec, "t2d-dt25-9.7mm", tumbler(2, 25, 0.0097, 0.57 * 1.04, 0.001, 8));
  const ClaimResult paper = run_claim(rec, "tumbler2d-tracer-size-effect-9p7mm");
  BOOST_TEST((paper.status == Status::pass), paper.note);
  BOOST_TEST(paper.measured == 0.04, boost::test_tools::tolerance(1e-9));
  // Above 6 mm: not one of the "almost identical" tracers.
  const ClaimResult upto6 = run_claim(rec, "tumbler2d-tracer-size-effect");
  BOOST_TEST((upto6.status == Status::not_run), upto6.note);

  file_case(rec, "t2d-dt25-9.7mm", tumbler(2, 25, 0.0097, 0.57, 0.001, 8));  // no effect: fail
  const ClaimResult none = run_claim(rec, "tumbler2d-tracer-size-effect-9p7mm");
  BOOST_TEST((none.status == Status::fail), none.note);
  BOOST_TEST(none.measured == 0.0);

  fs::remove_all(rec / "t2d-dt25-9.7mm");
  file_case(rec, "t2d-dt30-3mm", tumbler(2, 30, 0.003, 0.57, 0.001, 8));
  file_case(rec, "t2d-dt30-9.7mm", tumbler(2, 30, 0.0097, 0.57 * 1.04, 0.001, 8));  // not the paper's 25 or 40
  const ClaimResult other = run_claim(rec, "tumbler2d-tracer-size-effect-9p7mm");
  BOOST_TEST((other.status == Status::not_run), other.note);
}

// A 2D tumbler run of the 3 mm series whose tracer crosses the layer's middle
// (x = 0) down-slope (towards -x at 15 rpm) `crossings` times, its bottom
// `gap` small disks above the layer's bottom (+- 0.05 d between crossings);
// a flat surface through the axis, a layer 6 mm thick.
void file_layer_crossings(const fs::path& rec, const std::string& name, double ratio, double gap, int crossings = 3,
                          double thickness_d = NAN) {
  const double dt = 0.003, d = dt / ratio, thickness = 0.006;
  nlohmann::json s = tumbler(2, ratio, dt, 0.6, 0.02, 8);
  s.update({{"flowing_layer_thickness", thickness}, {"surface_height_at_axis", 0.0}, {"surface_angle_deg", 0.0},
            {"rpm", 15.0}});
  if (std::isfinite(thickness_d)) s["flowing_layer_thickness_d"] = thickness_d;
  s["tracers"][0]["convergence_time"] = 0.0;
  file_case(rec, name, s);
  std::string csv = "t,tracer,x,z,r,r_over_R\n";
  for (int k = 0; k < 3; ++k) {
    const double depth = thickness - 0.5 * dt - (gap + 0.05 * (k - 1)) * d;
    for (int m = 0; m <= 4; ++m)  // from x = +2 mm to -2 mm, or, past `crossings`, staying at x > 0
      csv += fmt::format("{},7,{},{},0,0\n", k + 0.01 * m, k < crossings ? 0.002 - 0.001 * m : 0.002 + 0.001 * m,
                         -depth);
  }
  write(rec / name / "tracers.csv", csv);
}

BOOST_AUTO_TEST_CASE(at_ratio_20_the_layer_thickness_and_the_disks_below_the_tracer_are_read_from_its_run) {
  // tumbler2d_dt20_flow_thickness: 25 d (+- 0.5); tumbler2d_dt20_beads_below: 6 (+- 0.5).
  const fs::path rec = fresh_record("dt20");
  file_layer_crossings(rec, "t2d-16", 16, 6.0, 3, 25.0);  // not 20: no case for either claim
  for (const char* id : {"tumbler2d-dt20-flow-thickness", "tumbler2d-dt20-beads-below"}) {
    const ClaimResult none = run_claim(rec, id);
    BOOST_TEST((none.status == Status::not_run), none.note);
  }
  file_layer_crossings(rec, "t2d-20", 20, 6.2, 3, 25.3);
  const ClaimResult thick = run_claim(rec, "tumbler2d-dt20-flow-thickness");
  BOOST_TEST((thick.status == Status::pass), thick.note);
  BOOST_TEST(thick.measured == 25.3);
  const ClaimResult below = run_claim(rec, "tumbler2d-dt20-beads-below");
  BOOST_TEST((below.status == Status::pass), below.note);
  BOOST_TEST(below.measured == 6.2, boost::test_tools::tolerance(1e-6));
  file_layer_crossings(rec, "t2d-20", 20, 3.0, 3, 33.0);
  BOOST_TEST((run_claim(rec, "tumbler2d-dt20-flow-thickness").status == Status::fail));
  const ClaimResult deep = run_claim(rec, "tumbler2d-dt20-beads-below");
  BOOST_TEST((deep.status == Status::fail), deep.note);
  BOOST_TEST(deep.measured == 3.0, boost::test_tools::tolerance(1e-6));
  file_layer_crossings(rec, "t2d-20", 20, 6.0, 0, 25.0);  // its tracer never crosses the middle
  const ClaimResult uncrossed = run_claim(rec, "tumbler2d-dt20-beads-below");
  BOOST_TEST((uncrossed.status == Status::not_run), uncrossed.note);
  BOOST_TEST(uncrossed.note.find("never crosses") != std::string::npos, uncrossed.note);
}

BOOST_AUTO_TEST_CASE(the_reverse_onset_is_the_first_ratio_whose_tracer_touches_the_layers_bottom) {
  // tumbler2d_reverse_onset_ratio: in (20, 40] (30 +- 10); each run's tracer crosses the layer's middle three
  // times, `gap` small disks above its bottom (file_layer_crossings).
  const fs::path rec = fresh_record("reverse-onset");
  const auto file = [&](const std::string& name, double ratio, double gap) {
    file_layer_crossings(rec, name, ratio, gap);
  };
  file("t2d-16", 16, 5.0);
  const ClaimResult clear_only = run_claim(rec, "tumbler2d-reverse-onset-ratio");
  BOOST_TEST((clear_only.status == Status::not_run), clear_only.note);
  BOOST_TEST(clear_only.note.find("above 16") != std::string::npos, clear_only.note);
  file("t2d-24", 24, 0.2);
  const ClaimResult onset = run_claim(rec, "tumbler2d-reverse-onset-ratio");
  BOOST_TEST((onset.status == Status::pass), onset.note);
  BOOST_TEST(onset.measured == 24.0);
  const auto& curve = onset.details.at("curve");
  BOOST_TEST_REQUIRE(curve.size() == 2u);
  BOOST_TEST(curve.at(0).at("crossings") == 3);
  BOOST_TEST(curve.at(0).at("bottom_gap_d").get<double>() == 5.0, boost::test_tools::tolerance(1e-6));
  BOOST_TEST(curve.at(1).at("touching_bottom") == true);
  file("t2d-16", 16, 0.3);  // touching already at 16, clear below at 12: onset 16, outside (20, 40]
  file("t2d-12", 12, 4.0);
  file("t2d-24", 24, 0.2);
  const ClaimResult early = run_claim(rec, "tumbler2d-reverse-onset-ratio");
  BOOST_TEST((early.status == Status::fail), early.note);
  BOOST_TEST(early.measured == 16.0);
}

BOOST_AUTO_TEST_CASE(runs_that_are_not_the_papers_case_are_left_out_and_the_claim_is_not_run) {
  const fs::path rec = fresh_record("left-out");
  file_case(rec, "slow-drum", tumbler(2, 16, 0.003, 0.55, 0.004, 4, true, 10));
  file_case(rec, "short-run", tumbler(2, 20, 0.003, 0.55, 0.004, 2, false));
  const ClaimResult c = run_claim(rec, "tumbler2d-rt-asymptote");
  BOOST_TEST((c.status == Status::not_run));
  BOOST_TEST(c.note.find("slow-drum: tumbler.rpm = 10") != std::string::npos, c.note);
  BOOST_TEST(c.note.find("short-run: R_t not converged") != std::string::npos, c.note);
  BOOST_TEST(c.details.at("left_out").size() == 2u);
}

BOOST_AUTO_TEST_CASE(the_beads_below_an_incline_tracer_are_the_gap_under_it_in_small_beads) {
  // incline3d_dt8_beads_below and incline3d_thin_beads_below_largest: about 4 (+- 0.5) small beads between the
  // tracer and the plane z = 0, counted as (h - d_t/2)/d; d = 6 mm, no trajectory (nothing added).
  const fs::path rec = fresh_record("beads-below");
  file_case(rec, "nath3d-size_ratio-8", incline(8, 0.05));  // (0.05 - 0.024) / 0.006 = 4.33
  const ClaimResult at8 = run_claim(rec, "nath3d-dt8-beads-below");
  BOOST_TEST((at8.status == Status::pass), at8.note);
  BOOST_TEST(at8.measured == 26.0 / 6.0, boost::test_tools::tolerance(1e-12));
  file_case(rec, "nath3d-size_ratio-8", incline(8, 0.04));  // 2.67
  BOOST_TEST((run_claim(rec, "nath3d-dt8-beads-below").status == Status::fail));
  BOOST_TEST((run_claim(rec, "nath3d-largest-beads-below").status == Status::not_run));

  file_case(rec, "nath3d-size_ratio-10", incline(10, 0.054));  // 4.0
  file_case(rec, "nath3d-size_ratio-12", incline(12, 0.0585));  // 3.75
  const ClaimResult largest = run_claim(rec, "nath3d-largest-beads-below");
  BOOST_TEST((largest.status == Status::pass), largest.note);
  BOOST_TEST(largest.measured == 3.75, boost::test_tools::tolerance(1e-9));  // the worst of the two
  BOOST_TEST(largest.details.at("runs").size() == 2u);
  file_case(rec, "nath3d-size_ratio-12", incline(12, 0.066));  // 5.0
  BOOST_TEST((run_claim(rec, "nath3d-largest-beads-below").status == Status::fail));
}

BOOST_AUTO_TEST_CASE(the_base_compacity_counts_runs_whose_tracer_did_not_converge) {
  // incline3d_base_compacity: 0.57 +- 0.005, the base's areal compacity; the tracer's equilibrium is not needed.
  const fs::path rec = fresh_record("base");
  nlohmann::json s = incline(4, 0.09, false);
  s["base_areal_compacity"] = 0.572;
  file_case(rec, "nath3d-size_ratio-4", s);
  const ClaimResult near = run_claim(rec, "nath3d-base-compacity");
  BOOST_TEST((near.status == Status::pass), near.note);
  BOOST_TEST(near.measured == 0.572);
  s["base_areal_compacity"] = 0.536;
  file_case(rec, "nath3d-size_ratio-4", s);
  BOOST_TEST((run_claim(rec, "nath3d-base-compacity").status == Status::fail));
  const ClaimResult h = run_claim(rec, "nath3d-max-ratio");  // while the claims on h still need the equilibrium
  BOOST_TEST((h.status == Status::not_run), h.note);
  BOOST_TEST(h.note.find("had not converged") != std::string::npos, h.note);
}

BOOST_AUTO_TEST_CASE(a_recorded_incline_curve_passes_or_fails_against_the_paper) {
  // incline3d_dt8_h: 0.05 +- 0.005 m; a trajectory in tracers.csv gives the batch-means error added.
  const fs::path rec = fresh_record("nath3d");
  file_case(rec, "nath3d-size_ratio-8", incline(8, 0.053));
  BOOST_TEST((run_claim(rec, "nath3d-dt8-h").status == Status::pass));
  file_case(rec, "nath3d-size_ratio-8", incline(8, 0.07));
  BOOST_TEST((run_claim(rec, "nath3d-dt8-h").status == Status::fail));
  std::string traj = "# subsampled by granseg record: ...\nt,tracer,x,y,z\n";
  for (int i = 0; i < 400; ++i) traj += std::to_string(0.01 * i) + ",3,0,0," + std::to_string(i % 2 ? 0.0561 : 0.0559) + "\n";
  write(rec / "nath3d-size_ratio-8" / "tracers.csv", traj);
  file_case(rec, "nath3d-size_ratio-8", incline(8, 0.056));
  const ClaimResult c = run_claim(rec, "nath3d-dt8-h");
  BOOST_TEST((c.status == Status::fail));  // 0.006 off, and the added error is tiny
  BOOST_TEST(c.added_tolerance < 1e-5);
  BOOST_TEST(c.details.at("runs").at(0).at("standard_error").is_number());

  // The maximum: 1.5 in [1.5, 1.8], bracketed by 1.2 and 3.
  const fs::path curve = fresh_record("nath3d-curve");
  file_case(curve, "a-1.5", incline(1.5, 0.100));
  file_case(curve, "b-3", incline(3, 0.090));
  const ClaimResult unbracketed = run_claim(curve, "nath3d-max-ratio");
  BOOST_TEST((unbracketed.status == Status::not_run), unbracketed.note);
  file_case(curve, "c-1.2", incline(1.2, 0.095));
  const ClaimResult peak = run_claim(curve, "nath3d-max-ratio");
  BOOST_TEST((peak.status == Status::pass), peak.note);
  BOOST_TEST(peak.measured == 1.5);
  file_case(curve, "b-3", incline(3, 0.105));  // the curve peaks at 3 instead
  BOOST_TEST((run_claim(curve, "nath3d-max-ratio").status == Status::fail));
  // A run on another slope is not the paper's.
  file_case(curve, "d-8-20deg", incline(8, 0.05, true, 20));
  BOOST_TEST((run_claim(curve, "nath3d-dt8-h").status == Status::not_run));
}

BOOST_AUTO_TEST_CASE(the_incline_transition_and_saturation_ratios_are_placed_only_to_within_the_tolerance) {
  // incline3d_thin_transition_start_ratio: 4 +- 0.5. Inside: h < h_max - d_t/2 - h_std (0.112, h_std 0.002).
  const fs::path rec = fresh_record("nath3d-transition");
  file_case(rec, "at-2", incline(2, 0.108));  // touching height 0.106: at the surface
  file_case(rec, "at-4-drifting", incline(4, 0.080, false));  // inside, but left out: the note says why
  const ClaimResult surface_only = run_claim(rec, "nath3d-transition-ratio");
  BOOST_TEST((surface_only.status == Status::not_run), surface_only.note);
  BOOST_TEST(surface_only.note.find("left out at-4-drifting: the tracer had not converged") != std::string::npos,
             surface_only.note);
  fs::remove_all(rec / "at-4-drifting");
  file_case(rec, "at-4", incline(4, 0.080));  // 0.080 < 0.112 - 0.012 - 0.002: inside
  const ClaimResult coarse = run_claim(rec, "nath3d-transition-ratio");
  BOOST_TEST((coarse.status == Status::not_run), coarse.note);  // between 2 and 4: one unit apart at most
  BOOST_TEST(coarse.note.find("needs a ratio in between") != std::string::npos, coarse.note);
  file_case(rec, "at-3-drifting", incline(3, 0.1025, false));  // not converged: left out, and the note says so
  const ClaimResult drifting = run_claim(rec, "nath3d-transition-ratio");
  BOOST_TEST((drifting.status == Status::not_run), drifting.note);
  BOOST_TEST(drifting.note.find("left out at-3-drifting: the tracer had not converged") != std::string::npos, drifting.note);
  fs::remove_all(rec / "at-3-drifting");
  file_case(rec, "at-3", incline(3, 0.1025));  // touching 0.103, less h_std 0.101: at the surface
  const ClaimResult placed = run_claim(rec, "nath3d-transition-ratio");
  BOOST_TEST((placed.status == Status::pass), placed.note);
  BOOST_TEST(placed.measured == 4.0);
  file_case(rec, "at-3", incline(3, 0.095));  // inside from 3: one unit early
  const ClaimResult early = run_claim(rec, "nath3d-transition-ratio");
  BOOST_TEST((early.status == Status::fail), early.note);
  BOOST_TEST(early.measured == 3.0);

  // incline3d_thin_saturation_ratio: 6 +- 0.5; saturated: h within d = 6 mm of the lowest h of record.
  const fs::path sat = fresh_record("nath3d-saturation");
  file_case(sat, "at-4", incline(4, 0.080));
  file_case(sat, "at-6", incline(6, 0.058));
  const ClaimResult last = run_claim(sat, "nath3d-saturation-ratio");
  BOOST_TEST((last.status == Status::not_run), last.note);  // the lowest is the largest ratio: it may still fall
  file_case(sat, "at-8", incline(8, 0.055));
  file_case(sat, "at-10", incline(10, 0.057));
  const ClaimResult gap = run_claim(sat, "nath3d-saturation-ratio");
  BOOST_TEST((gap.status == Status::not_run), gap.note);  // saturated from 6, but 4 is two units below
  file_case(sat, "at-5", incline(5, 0.065));  // 0.065 > 0.055 + 0.006: not yet
  const ClaimResult sat6 = run_claim(sat, "nath3d-saturation-ratio");
  BOOST_TEST((sat6.status == Status::pass), sat6.note);
  BOOST_TEST(sat6.measured == 6.0);
  file_case(sat, "at-5", incline(5, 0.060));  // saturated one unit early
  const ClaimResult sat5 = run_claim(sat, "nath3d-saturation-ratio");
  BOOST_TEST((sat5.status == Status::fail), sat5.note);
  BOOST_TEST(sat5.measured == 5.0);
}

BOOST_AUTO_TEST_CASE(the_2d_incline_claims_read_each_flow_thickness_and_the_papers_domain) {
  // incline2d_max_ratio: 2.5 +- 0.5 (h largest at 2-3), for each of h_max = 0.12, 0.24, 0.36 m.
  const fs::path rec = fresh_record("incline2d");
  file_case(rec, "r1.5", incline2d(1.5, 0.116));
  file_case(rec, "r2", incline2d(2, 0.119));
  file_case(rec, "r4", incline2d(4, 0.112));
  const ClaimResult peak = run_claim(rec, "incline2d-h012-max-ratio");
  BOOST_TEST((peak.status == Status::pass), peak.note);
  BOOST_TEST(peak.measured == 2.0);
  const ClaimResult thick = run_claim(rec, "incline2d-h036-max-ratio");  // no 0.36 m run: not run, never pass
  BOOST_TEST((thick.status == Status::not_run), thick.note);
  BOOST_TEST(thick.note.find("h_max = 0.36 m") != std::string::npos, thick.note);
  file_case(rec, "r4", incline2d(4, 0.121));  // the curve peaks at 4 instead
  BOOST_TEST((run_claim(rec, "incline2d-h012-max-ratio").status == Status::fail));
  file_case(rec, "r4", incline2d(4, 0.112));

  // The paper's domain is 300 d long from d_t/d = 8: a shorter one is left out, naming the key.
  file_case(rec, "r8-short", incline2d(8, 0.09, 0.12, true, 160));
  const ClaimResult shortened = run_claim(rec, "incline2d-h012-transition-ratio");
  BOOST_TEST(shortened.note.find("left out r8-short: domain 160 d long") != std::string::npos, shortened.note);
  fs::remove_all(rec / "r8-short");

  // incline2d_transition_start_ratio: 6 +- 1. Inside: h < h_max - d_t/2 - h_std; at 6 the flush height is 0.102.
  file_case(rec, "r6", incline2d(6, 0.090));  // inside from 6, the surface at 4: placed within 2
  const ClaimResult start = run_claim(rec, "incline2d-h012-transition-ratio");
  BOOST_TEST((start.status == Status::pass), start.note);
  BOOST_TEST(start.measured == 6.0);

  // incline2d_thin_surface_limit_ratio: 5 +- 0.5, the crossing of h with h_max - d_t/2, placed within 1.
  const ClaimResult coarse = run_claim(rec, "incline2d-h012-surface-limit-ratio");
  BOOST_TEST((coarse.status == Status::not_run), coarse.note);  // 4 above the line, 6 below: two units apart
  file_case(rec, "r5", incline2d(5, 0.103));  // gap 0.103 - (0.12 - 0.015) = -0.002; at 4: 0.112 - 0.108 = +0.004
  const ClaimResult crossing = run_claim(rec, "incline2d-h012-surface-limit-ratio");
  BOOST_TEST((crossing.status == Status::pass), crossing.note);
  BOOST_TEST(crossing.measured == 4.0 + 0.004 / 0.006, boost::test_tools::tolerance(1e-9));

  // incline2d_asymptote_h_over_hmax: 0.5 +- 0.05 from d_t/d = 10; incline2d_saturation_ratio: 12.5 +- 2.5.
  BOOST_TEST((run_claim(rec, "incline2d-h012-asymptote").status == Status::not_run));
  file_case(rec, "r8", incline2d(8, 0.075));
  file_case(rec, "r10", incline2d(10, 0.061));
  file_case(rec, "r12", incline2d(12, 0.058));
  const ClaimResult half = run_claim(rec, "incline2d-h012-asymptote");
  BOOST_TEST((half.status == Status::pass), half.note);
  BOOST_TEST(half.measured == 0.058 / 0.12, boost::test_tools::tolerance(1e-9));  // the furthest of 10 and 12
  const ClaimResult saturated = run_claim(rec, "incline2d-h012-saturation-ratio");
  BOOST_TEST((saturated.status == Status::pass), saturated.note);
  BOOST_TEST(saturated.measured == 10.0);
  file_case(rec, "r12", incline2d(12, 0.040));  // still falling at 12: the lowest is the largest ratio
  BOOST_TEST((run_claim(rec, "incline2d-h012-saturation-ratio").status == Status::not_run));
  BOOST_TEST((run_claim(rec, "incline2d-h012-asymptote").status == Status::fail));

  // A run of the 0.24 m flow is not one of the 0.12 m flow's: a point of
  // another curve, not listed; a flow of none of the paper's thicknesses is
  // left out, naming the key.
  const fs::path other = fresh_record("incline2d-h024");
  file_case(other, "r2-h024", incline2d(2, 0.23, 0.24));
  const ClaimResult thin = run_claim(other, "incline2d-h012-max-ratio");
  BOOST_TEST((thin.status == Status::not_run), thin.note);
  BOOST_TEST(thin.note.find("r2-h024") == std::string::npos, thin.note);
  file_case(other, "r1.5-h024", incline2d(1.5, 0.22, 0.24));
  file_case(other, "r3-h024", incline2d(3, 0.225, 0.24));
  file_case(other, "r4-h024", incline2d(4, 0.215, 0.24));
  const ClaimResult own = run_claim(other, "incline2d-h024-max-ratio");  // its own curve's: used
  BOOST_TEST((own.status == Status::pass), own.note);
  BOOST_TEST(own.measured == 2.0);
  file_case(other, "r2-h030", incline2d(2, 0.29, 0.30));
  const ClaimResult odd = run_claim(other, "incline2d-h012-max-ratio");
  BOOST_TEST(odd.note.find("left out r2-h030: incline.thickness = 0.3 (this claim's flow: 0.12 m)") != std::string::npos,
             odd.note);
}

BOOST_AUTO_TEST_CASE(a_damaged_record_fails_the_claims_instead_of_looking_empty) {
  const fs::path rec = fresh_record("damaged");
  write(rec / "half-filed" / "summary.json", "{}");
  const ClaimResult c = run_claim(rec, "tumbler2d-rt-asymptote");
  BOOST_TEST((c.status == Status::fail));
  BOOST_TEST(c.note.find("record.json") != std::string::npos, c.note);
  // A filing in progress (NAME.partial) is not read.
  fs::remove_all(rec / "half-filed");
  write(rec / "x.partial" / "summary.json", "{}");
  BOOST_TEST((run_claim(rec, "tumbler2d-rt-asymptote").status == Status::not_run));
}

BOOST_AUTO_TEST_CASE(a_report_that_cannot_be_written_leaves_no_partial_or_stale_validation_json) {
  const fs::path rec = fresh_record("report-failure");
  file_case(rec, "t2d-dt2", tumbler(2, 2, 0.003, 0.9135, 0.039, 10));
  TierResult tier;
  run_claim(rec, "tumbler2d-periphery-small-ratios", &tier);
  const fs::path out = work / "report-failure-out";
  fs::remove_all(out);
  write_report(tier, {out.string(), GRANSEG_REPORT_DIR, "test"});
  BOOST_REQUIRE(fs::exists(out / "validation.json"));

  // A string that is not UTF-8 (a 3-byte character cut after 2 bytes, then '^': nlohmann's "invalid UTF-8 byte
  // at index 2: 0x5E") cannot be serialised: the writer says where it is, and leaves neither validation.json.tmp
  // nor the last run's validation.json and report.
  tier.claims.at(0).details["runs"].at(0)["reason"] = std::string("\xE2\x88^2 d");
  std::string what;
  try {
    write_report(tier, {out.string(), GRANSEG_REPORT_DIR, "test"});
  } catch (const std::exception& e) {
    what = e.what();
  }
  BOOST_TEST(what.find((out / "validation.json").string()) != std::string::npos, what);
  BOOST_TEST(what.find("/claims/0/details/runs/0/reason") != std::string::npos, what);
  BOOST_TEST(what.find("not valid UTF-8") != std::string::npos, what);
  for (const char* f : {"validation.json", "validation.json.tmp", "report.md", "report.html"})
    BOOST_TEST(!fs::exists(out / f), f);

  // Valid again: the report is written whole.
  tier.claims.at(0).details["runs"].at(0)["reason"] = "\u221a2 d";
  write_report(tier, {out.string(), GRANSEG_REPORT_DIR, "test"});
  BOOST_TEST(nlohmann::json::parse(read(out / "validation.json"))["claims"][0]["id"] ==
             "tumbler2d-periphery-small-ratios");
  BOOST_TEST(!fs::exists(out / "validation.json.tmp"));
}

// ---- granseg record ----------------------------------------------------------------

BOOST_AUTO_TEST_CASE(granseg_record_files_a_finished_run_and_refuses_an_unfinished_one) {
  const fs::path scene = work / "tiny.toml";
  write(scene,
        "[scene]\ntype = \"incline\"\ndimension = 2\nslope_deg = 22.0\nsize_ratio = 2.0\n[incline]\nlength = 12\n"
        "thickness = 0.04\n[tracers]\ncount = 1\nrelease = \"bottom\"\n[run]\nduration = 0.05\n"
        "sample_interval = 0.002\nsnapshot_interval = 0.025\n");
  const fs::path run = work / "tiny-run", into = work / "record";
  fs::remove_all(run);
  fs::remove_all(into);
  const Cli ran = run_granseg("run " + scene.string() + " --out " + run.string());
  BOOST_REQUIRE_MESSAGE(ran.status == 0, ran.output);

  // Unfinished: DIR.partial, DIR when only DIR.partial exists, a checkpoint, no summary.json.
  fs::remove_all(work / "going.partial");
  fs::create_directories(work / "going.partial");
  fs::copy_file(run / "summary.json", work / "going.partial" / "summary.json");
  for (const std::string& dir : {(work / "going.partial").string(), (work / "going").string()}) {
    const Cli r = run_granseg("record " + dir + " --name going --into " + into.string());
    BOOST_TEST(r.status == 2, r.output);
    BOOST_TEST(r.output.find("finished") != std::string::npos, r.output);
  }
  fs::create_directories(work / "no-summary");
  const Cli none = run_granseg("record " + (work / "no-summary").string() + " --name x --into " + into.string());
  BOOST_TEST(none.status == 2);
  BOOST_TEST(none.output.find("summary.json") != std::string::npos, none.output);
  BOOST_TEST(!fs::exists(into / "going"));
  BOOST_TEST(!fs::exists(into / "x"));

  // Finished: small files only, long tables subsampled and saying so.
  const Cli filed = run_granseg("record " + run.string() + " --name tiny --into " + into.string() + " --max-rows 10");
  BOOST_REQUIRE_MESSAGE(filed.status == 0, filed.output);
  const fs::path c = into / "tiny";
  for (const char* f : {"summary.json", "scene.toml", "record.json", "tracers.csv", "flow.csv", "profiles.csv"})
    BOOST_TEST(fs::exists(c / f), f);
  BOOST_TEST(!fs::exists(c / "snapshots"));
  BOOST_TEST(!fs::exists(c / "snapshots.pvd"));
  BOOST_TEST(!fs::exists(into / "tiny.partial"));
  BOOST_TEST(read(c / "summary.json") == read(run / "summary.json"));
  const std::string tracers = read(c / "tracers.csv");
  BOOST_TEST(tracers.starts_with("# subsampled by granseg record"), tracers.substr(0, 80));
  std::size_t rows = 0;
  for (char ch : tracers) rows += ch == '\n';
  BOOST_TEST(rows - 2 <= 11u);  // header and note; at most max_rows + the last row
  const auto record = nlohmann::json::parse(read(c / "record.json"));
  BOOST_TEST(record["source_run"].get<std::string>().find("tiny-run") != std::string::npos);
  BOOST_TEST(record["machine_source"].get<std::string>().find("summary.json") != std::string::npos);
  bool pvd_left_out = false;
  for (const auto& l : record["left_out"]) pvd_left_out |= l["name"] == "snapshots.pvd";
  BOOST_TEST(pvd_left_out);
  for (const auto& f : record["files"])
    if (f["name"] == "scene.toml") BOOST_TEST(f["check"].get<std::string>().starts_with("read back: the same"));
  // The record reads back; the same name again needs --overwrite.
  BOOST_TEST(load_record(into.string()).size() == 1u);
  BOOST_TEST(run_granseg("record " + run.string() + " --name tiny --into " + into.string()).status == 2);
  BOOST_TEST(run_granseg("record " + run.string() + " --name tiny --into " + into.string() + " --overwrite").status == 0);
  // scene.toml is the scene as run.
  const Cli again = run_granseg("run " + (c / "scene.toml").string() + " --out " + (work / "rerun").string() + " --overwrite");
  BOOST_REQUIRE_MESSAGE(again.status == 0, again.output);
  BOOST_TEST(nlohmann::json::parse(read(work / "rerun" / "summary.json"))["scene"] ==
             nlohmann::json::parse(read(run / "summary.json"))["scene"]);
}
