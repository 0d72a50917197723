// granseg-validate: runs a validation tier and writes its report.
//   granseg-validate --tier default|paper --out DIR [--reference-dir DIR] [--record DIR]
// Prints one line per claim and a final "N passed, M failed" line.
// Exit status: 0 every claim passes, 1 a claim fails (or the report cannot be
// written), 2 bad arguments or an unreadable or malformed reference file.
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "claims.hpp"
#include "io/input_error.hpp"
#include "record.hpp"
#include "reference.hpp"
#include "report.hpp"
#include "runner.hpp"

using namespace granseg;
using namespace granseg::validation;
namespace fs = std::filesystem;

namespace {

std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_./=:,+@") ==
                        std::string::npos)
    return s;
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

void print_claim(const ClaimResult& c) {
  const std::string unit = c.reference->unit.empty() ? "" : " " + c.reference->unit;
  std::string line = fmt::format("{:<7} {:<24} measured {:.6g}{} expected {:.6g}{} |dev| {:.2g} (tolerance {:.2g}) {:.3f} s",
                                 to_string(c.status), c.id, c.measured, unit, c.expected, unit, std::abs(c.deviation),
                                 c.allowed_deviation, c.run_seconds);
  if (!c.note.empty()) line += (c.status == Status::not_run ? " not run: " : " error: ") + c.note;
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"granseg-validate: run a validation tier, write validation.json, report.md/.html and figures"};
  std::string tier_name, out_dir, reference_dir = GRANSEG_REFERENCE_DIR;
  app.add_option("--tier", tier_name, "default (closed-form contact checks, seconds) or paper (paper-scale cases)")
      ->required()
      ->check(CLI::IsMember({"default", "paper"}));
  app.add_option("--out", out_dir, "results folder (created if missing)")->required();
  app.add_option("--reference-dir", reference_dir, "folder of the reference TOML files")->capture_default_str();
  std::string record = GRANSEG_RECORD_DIR;
  app.add_option("--record", record, "results of record the paper tier reads (granseg record files runs there)")
      ->capture_default_str();
  std::string only;
  app.add_option("--only", only, "run only the claims whose id contains this text (the report then lists just those)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  std::string rerun;
  for (int i = 0; i < argc; ++i) rerun += (i ? " " : "") + shell_quote(argv[i]);
  const Tier tier = tier_name == "paper" ? Tier::paper : Tier::default_tier;
  set_record_dir(record);
  std::vector<Claim> tier_claims = claims(tier);
  if (!only.empty())
    std::erase_if(tier_claims, [&](const Claim& c) { return c.id.find(only) == std::string::npos; });

  // The paper tier writes beside the default one, not over it.
  const std::string tier_out = tier == Tier::paper ? (fs::path(out_dir) / "paper").string() : out_dir;

  ReferenceSet refs;
  const std::string reference_path = reference_dir;
  try {
    refs = load_reference_folder(reference_dir);
    for (const Claim& c : tier_claims) require(refs, c.reference_id, reference_dir);
  } catch (const InputError& e) {
    std::fprintf(stderr, "granseg-validate: %s\n", e.what());
    return 2;
  }

  std::printf("granseg-validate: %s tier, %zu claims, references %s%s\n", to_string(tier), tier_claims.size(),
              reference_path.c_str(), tier == Tier::paper ? (", record " + record).c_str() : "");
  if (tier_claims.empty())
    std::printf("the %s tier has no cases yet: nothing is claimed or passed\n", to_string(tier));
  std::fflush(stdout);

  TierResult result;
  try {
    result = run_claims(tier, tier_claims, refs, reference_path, print_claim);
  } catch (const InputError& e) {
    std::fprintf(stderr, "granseg-validate: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granseg-validate: %s\n", e.what());
    return 1;
  }
  try {
    const ReportOutcome report = write_report(result, {tier_out, GRANSEG_REPORT_DIR, rerun});
    for (const FigureOutcome& f : report.figures)
      std::printf("figure %s: %s\n", f.name.c_str(), f.drawn ? "drawn" : f.note.c_str());
    std::printf("report: %s/report.md (%.2f s)\n", tier_out.c_str(), result.run_seconds);
  } catch (const std::exception& e) {
    std::fflush(stdout);
    std::fprintf(stderr, "granseg-validate: the report was not written, %s holds no validation.json: %s\n",
                 tier_out.c_str(), e.what());
    return 1;
  }

  std::string summary = fmt::format("{} passed, {} failed", result.count(Status::pass), result.count(Status::fail));
  if (const int n = result.count(Status::not_run)) summary += fmt::format(", {} not-run", n);
  std::printf("%s\n", summary.c_str());
  return result.count(Status::fail) > 0 ? 1 : 0;
}
