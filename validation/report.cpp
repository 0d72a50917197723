#include "report.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "core/build_info.hpp"
#include "io/results_files.hpp"
#include "io/markup.hpp"
#include "claims.hpp"
#include "figures.hpp"
#include "record.hpp"

extern char** environ;

namespace granseg::validation {
namespace fs = std::filesystem;
namespace {

std::string num(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : "nan"; }
nlohmann::json json_num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return stamp;
}

void write_text(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    out << text;
    out.flush();
    if (!out) {
      out.close();
      fs::remove(tmp);
      throw std::runtime_error("error while writing " + tmp);
    }
  }
  fs::rename(tmp, path);
}

std::string tolerance_text(const ClaimResult& c) {
  const Reference& ref = *c.reference;
  std::string t;
  if (ref.tolerance_type == ToleranceType::relative)
    t = fmt::format("{} relative (±{} {})", num(ref.tolerance), num(c.allowed_deviation - c.added_tolerance), ref.unit);
  else
    t = ref.unit.empty() ? fmt::format("±{}", num(ref.tolerance)) : fmt::format("±{} {}", num(ref.tolerance), ref.unit);
  if (c.added_tolerance > 0)
    t += fmt::format(" + {} statistical = ±{}{}", num(c.added_tolerance), num(c.allowed_deviation),
                     ref.unit.empty() ? "" : " " + ref.unit);
  return t;
}

// Paper tier: where a claim's result comes from, the runs of record it read
// (with their revision and date) or the run this report made itself.
std::string origin_text(const TierResult& r, const ClaimResult& c) {
  if (r.tier != Tier::paper) return "";
  if (!c.details.is_object() || !c.details.contains("record"))
    return fmt::format("just run by this report (granseg {}, {})", build_info::git_revision, utc_now());
  std::vector<std::string> parts;
  std::set<std::string> seen;
  if (c.details.contains("of_record") && c.details["of_record"].is_array())
    for (const auto& o : c.details["of_record"]) {
      const std::string name = o.value("name", std::string("?"));
      if (!seen.insert(name).second) continue;
      parts.push_back(
          fmt::format("{} ({}, finished {})", name, revision_text(o), o.value("finished_at", std::string("?"))));
    }
  if (parts.empty()) return "of record: none in " + c.details["record"].get<std::string>();
  std::string out = "of record: ";
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? "; " : "") + parts[i];
  return out;
}

// ---- figures ---------------------------------------------------------------

// Runs gnuplot on the template without a shell; its output goes to a log.
// Returns why it was not drawn, or an empty string.
std::string draw_figure(const std::string& csv, const std::string& stem, const std::string& templ) {
  const std::string partial = stem + ".partial";
  const std::string log = stem + ".gnuplot.log";
  for (const char* ext : {".png", ".svg"}) fs::remove(stem + ext);  // never leave a stale figure behind
  if (!fs::exists(templ)) return "the gnuplot template " + templ + " is missing";
  if (csv.find('\'') != std::string::npos || partial.find('\'') != std::string::npos)
    return "the output path contains a single quote, which gnuplot's -e strings cannot hold";

  const std::string vars = fmt::format("datafile='{}'; outbase='{}'", csv, partial);
  std::vector<std::string> args = {"gnuplot", "-e", vars, templ};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) {
    fs::remove(log);
    if (err == ENOENT) return "gnuplot is not installed (not found on PATH): the figure was not regenerated";
    return fmt::format("could not start gnuplot: {}", std::strerror(err));
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 && fs::exists(partial + ".png") &&
                  fs::exists(partial + ".svg");
  if (!ok) {
    for (const char* ext : {".png", ".svg"}) fs::remove(partial + ext);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
      return "gnuplot is not installed (not found on PATH): the figure was not regenerated";
    return "gnuplot failed; its messages are in " + log;
  }
  for (const char* ext : {".png", ".svg"}) fs::rename(partial + ext, stem + ext);
  fs::remove(log);
  return "";
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// ---- documents -------------------------------------------------------------

// The references of the folder that no claim of either tier checks (the
// statements granseg has no run or measurement for yet), by id: the paper
// tier's report lists them, so that it shows what it leaves unchecked as well
// as what it checks.
std::vector<Reference> unchecked_references(const TierResult& r) {
  if (r.reference_path.empty()) return {};
  std::set<std::string> checked;
  for (Tier t : {Tier::default_tier, Tier::paper})
    for (const Claim& c : claims(t)) checked.insert(c.reference_id);
  std::vector<Reference> out;
  for (const auto& [id, ref] : load_reference_folder(r.reference_path))
    if (!checked.count(id)) out.push_back(ref);
  return out;
}

nlohmann::json to_json(const TierResult& r, const ReportOutcome& fig, const ReportOptions& opt) {
  nlohmann::json claims = nlohmann::json::array();
  for (const auto& c : r.claims) {
    const Reference& ref = *c.reference;
    nlohmann::json j = {{"id", c.id},
                        {"description", c.description},
                        {"reference_id", ref.id},
                        {"quantity", ref.quantity},
                        {"unit", ref.unit},
                        {"source", ref.source},
                        {"kind", to_string(ref.kind)},
                        {"expected", json_num(c.expected)},
                        {"measured", json_num(c.measured)},
                        {"deviation", json_num(c.deviation)},
                        {"tolerance", json_num(c.allowed_deviation)},
                        {"tolerance_added", c.added_tolerance},
                        {"tolerance_spec",
                         {{"value", ref.tolerance}, {"type", to_string(ref.tolerance_type)}, {"reason", ref.tolerance_reason}}},
                        {"status", to_string(c.status)},
                        {"run_seconds", c.run_seconds},
                        {"details", c.details}};
    if (ref.kind == ReferenceKind::stated) {
      j["section"] = ref.section;
      j["quote"] = ref.quote;
    } else {
      j["derivation"] = ref.derivation;
    }
    if (!c.note.empty()) j["note"] = c.note;
    if (const std::string o = origin_text(r, c); !o.empty()) j["origin"] = o;
    claims.push_back(std::move(j));
  }
  nlohmann::json figures = nlohmann::json::array();
  for (const FigureOutcome& f : fig.figures) {
    nlohmann::json j = {{"name", f.name},
                        {"file", f.drawn ? f.name + ".png" : ""},
                        {"data", f.data_written ? f.name + ".csv" : ""},
                        {"drawn", f.drawn}};
    if (!f.note.empty()) j["note"] = f.note;
    figures.push_back(std::move(j));
  }
  nlohmann::json doc = {{"tier", to_string(r.tier)},
                        {"generated_at", utc_now()},
                        {"git_revision", build_info::git_revision},
                        {"compiler", build_info::compiler},
                        {"build_type", build_info::build_type},
                        {"reference_folder", r.reference_path},
                        {"rerun", opt.rerun_command},
                        {"run_seconds", r.run_seconds},
                        {"summary",
                         {{"passed", r.count(Status::pass)},
                          {"failed", r.count(Status::fail)},
                          {"not_run", r.count(Status::not_run)}}},
                        {"figures", figures},
                        {"claims", claims}};
  if (r.claims.empty()) doc["note"] = fmt::format("the {} tier has no cases yet", to_string(r.tier));
  if (r.tier == Tier::paper) {
    nlohmann::json unchecked = nlohmann::json::array();
    for (const Reference& ref : unchecked_references(r)) unchecked.push_back(ref.id);
    doc["unchecked_references"] = unchecked;
    doc["record_folder"] = record_dir();
    doc["figure_costs"] = costs_json(fig.figure_costs, fig.cores);
  }
  return doc;
}

// The references the claims used, in first-use order.
std::vector<const Reference*> used_references(const TierResult& r) {
  std::vector<const Reference*> out;
  for (const auto& c : r.claims)
    if (std::find(out.begin(), out.end(), c.reference) == out.end()) out.push_back(c.reference);
  return out;
}

std::string summary_line(const TierResult& r) {
  std::string s = fmt::format("{} passed, {} failed", r.count(Status::pass), r.count(Status::fail));
  if (int n = r.count(Status::not_run)) s += fmt::format(", {} not-run", n);
  return s;
}

std::string md_cell(std::string s) {
  std::string out;
  for (char ch : s) {
    if (ch == '|') out += "\\|";
    else if (ch == '\n') out += ' ';
    else out += ch;
  }
  return out;
}

std::string markdown(const TierResult& r, const ReportOutcome& fig, const ReportOptions& opt) {
  std::ostringstream md;
  md << "# granseg validation: " << to_string(r.tier) << " tier\n\n";
  md << fmt::format("Generated {} by granseg {} ({}, {}). References: `{}`.\n\n", utc_now(), build_info::git_revision,
                    build_info::compiler, build_info::build_type, r.reference_path.empty() ? "none" : r.reference_path);
  md << "**" << summary_line(r) << "** in " << fmt::format("{:.2f}", r.run_seconds) << " s.\n\n";
  if (r.tier == Tier::paper)
    md << fmt::format("Results of record are read from `{}` (`--record`); each claim's origin line says whether its "
                      "result is of record (with the run's revision and date) or was just run by this report.\n\n",
                      record_dir());
  if (r.claims.empty()) {
    md << fmt::format("The {} tier has no cases yet: nothing is claimed, so nothing passes.\n\n", to_string(r.tier));
  } else {
    md << "| claim | status | expected | measured | deviation | tolerance | kind | reference | s |\n";
    md << "|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& c : r.claims) {
      md << fmt::format("| `{}` {} | **{}** | {} | {} | {} | {} | {} | [{}](#{}) | {:.3f} |\n", c.id, md_cell(c.description),
                        to_string(c.status), num(c.expected), num(c.measured), num(c.deviation),
                        md_cell(tolerance_text(c)), to_string(c.reference->kind), c.reference->id, c.reference->id,
                        c.run_seconds);
      if (!c.note.empty())
        md << fmt::format("| | {}: {} | | | | | | | |\n", c.status == Status::not_run ? "not run" : "error", md_cell(c.note));
      if (const std::string o = origin_text(r, c); !o.empty()) md << fmt::format("| | origin: {} | | | | | | | |\n", md_cell(o));
    }
    md << "\nExpected: the closed form for the claim's inputs (analytic), the printed number (stated), or the ideal value of a requirement the project sets itself (target). "
          "Deviation: measured - expected. Where a claim runs several start phases (run.seed 1..8: where in a "
          "time step the contact begins), the measured value is the one furthest from the expected; all of them "
          "are in validation.json.\n\n";
  }
  const std::vector<Figure> specs = figures(r.tier);
  if (!specs.empty()) md << "## Figures\n\n";
  for (std::size_t k = 0; k < specs.size(); ++k) {
    const Figure& spec = specs[k];
    const FigureOutcome& f = fig.figures[k];
    md << "### " << spec.title << "\n\n";
    if (f.drawn)
      md << fmt::format("![{}]({}.png)\n\n{} Data: `{}.csv`; also `{}.svg`.\n\n", spec.title, f.name, spec.caption,
                        f.name, f.name);
    else
      md << "Not drawn: " << f.note << "." << (f.data_written ? fmt::format(" The data are in `{}.csv`.", f.name) : "")
         << "\n\n";
    if (spec.findings && f.data_written) md << spec.findings(r) << "\n";
  }
  if (r.tier == Tier::paper) md << costs_markdown(fig.figure_costs, fig.cores);
  if (!r.claims.empty()) {
    md << "## References\n\n";
    for (const Reference* ref : used_references(r)) {
      md << fmt::format("### {}\n\n", ref->id);
      md << fmt::format("- Quantity: {}{}\n", ref->quantity, ref->unit.empty() ? "" : " [" + ref->unit + "]");
      md << fmt::format("- Kind: {}\n- Source: {}\n", to_string(ref->kind), ref->source);
      if (ref->kind != ReferenceKind::stated) md << fmt::format("- {}: {}\n", ref->kind == ReferenceKind::target ? "Requirement" : "Derivation", ref->derivation);
      else {
        md << fmt::format("- Stated value: {} {} (section \"{}\")\n", num(*ref->value), ref->unit, ref->section);
        md << fmt::format("- Quote: \"{}\"\n", ref->quote);
        if (!ref->inputs_quote.empty()) md << fmt::format("- Inputs: {}\n", ref->inputs_quote);
      }
      md << fmt::format("- Tolerance: {} {}. {}\n\n", num(ref->tolerance), to_string(ref->tolerance_type),
                        ref->tolerance_reason);
    }
  }
  if (r.tier == Tier::paper) {
    const std::vector<Reference> unchecked = unchecked_references(r);
    md << "## Values no claim checks yet\n\n";
    md << fmt::format("{} references of `{}` have no claim in either tier (each reference's quantity says which "
                      "run or measurement it needs); they are listed so that this report shows what it leaves "
                      "unchecked as well as what it checks.\n\n",
                      unchecked.size(), r.reference_path);
    for (const Reference& ref : unchecked) {
      std::string q = ref.quantity;
      if (q.size() > 160) q = q.substr(0, 157) + "...";
      md << fmt::format("- `{}`: {}\n", ref.id, md_cell(q));
    }
    md << "\n";
  }
  md << "## How to rerun\n\n";
  md << "```\n" << opt.rerun_command << "\n```\n\n";
  md << "or `make validate` (default tier) / `make validate-paper` (paper tier) from the source tree. "
        "`--reference-dir DIR` reads the reference TOML files from another folder. Exit status: 0 all claims "
        "pass, 1 a claim fails, 2 bad arguments or an unreadable or malformed reference file.\n";
  return md.str();
}

std::string base64(const std::string& bytes) {
  static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (unsigned char)bytes[i] << 16 | (unsigned char)bytes[i + 1] << 8 | (unsigned char)bytes[i + 2];
    out += {abc[v >> 18 & 63], abc[v >> 12 & 63], abc[v >> 6 & 63], abc[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = (unsigned char)bytes[i] << 16;
    out += {abc[v >> 18 & 63], abc[v >> 12 & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (unsigned char)bytes[i] << 16 | (unsigned char)bytes[i + 1] << 8;
    out += {abc[v >> 18 & 63], abc[v >> 12 & 63], abc[v >> 6 & 63], '='};
  }
  return out;
}

std::string html(const TierResult& r, const ReportOutcome& fig, const ReportOptions& opt) {
  auto e = [](const std::string& text) { return markup_escape(text); };
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>granseg validation: "
    << to_string(r.tier) << " tier</title>\n"
    << "<style>body{font-family:sans-serif;max-width:80em;margin:2em auto;padding:0 1em}"
       "table{border-collapse:collapse}td,th{border:1px solid #bbb;padding:.25em .5em;vertical-align:top}"
       "th{background:#eee}.pass{color:#161;font-weight:bold}.fail{color:#b11;font-weight:bold}"
       ".not-run{color:#666;font-weight:bold}code,pre{background:#f4f4f4}</style></head><body>\n";
  h << "<h1>granseg validation: " << to_string(r.tier) << " tier</h1>\n";
  h << "<p>" << e(fmt::format("Generated {} by granseg {} ({}, {}). References: ", utc_now(), build_info::git_revision,
                              build_info::compiler, build_info::build_type))
    << "<code>" << e(r.reference_path.empty() ? "none" : r.reference_path) << "</code>.</p>\n";
  h << "<p><strong>" << summary_line(r) << "</strong> in " << fmt::format("{:.2f}", r.run_seconds) << " s.</p>\n";
  if (r.tier == Tier::paper)
    h << "<p>Results of record are read from <code>" << e(record_dir())
      << "</code> (<code>--record</code>); each claim's origin says whether its result is of record (with the run's "
         "revision and date) or was just run by this report.</p>\n";
  if (r.claims.empty()) {
    h << "<p>" << fmt::format("The {} tier has no cases yet: nothing is claimed, so nothing passes.", to_string(r.tier))
      << "</p>\n";
  } else {
    h << "<table><tr><th>claim</th><th>status</th><th>expected</th><th>measured</th><th>deviation</th>"
         "<th>tolerance</th><th>kind</th><th>reference</th><th>s</th></tr>\n";
    for (const auto& c : r.claims) {
      h << "<tr><td><code>" << e(c.id) << "</code><br>" << e(c.description);
      if (!c.note.empty()) h << "<br><em>" << (c.status == Status::not_run ? "not run: " : "error: ") << e(c.note) << "</em>";
      if (const std::string o = origin_text(r, c); !o.empty()) h << "<br><em>origin: " << e(o) << "</em>";
      h << "</td><td class=\"" << to_string(c.status) << "\">" << to_string(c.status) << "</td><td>" << num(c.expected)
        << "</td><td>" << num(c.measured) << "</td><td>" << num(c.deviation) << "</td><td>" << e(tolerance_text(c))
        << "</td><td>" << to_string(c.reference->kind) << "</td><td><a href=\"#" << e(c.reference->id) << "\">"
        << e(c.reference->id) << "</a></td><td>" << fmt::format("{:.3f}", c.run_seconds) << "</td></tr>\n";
    }
    h << "</table>\n<p>Expected: the closed form for the claim's inputs (analytic), the printed number (stated), or the ideal value of a requirement the project sets itself (target). "
         "Deviation: measured - expected. Where a claim runs several start phases (run.seed 1..8), the measured "
         "value is the one furthest from the expected; all of them are in validation.json.</p>\n";
  }
  const std::vector<Figure> specs = figures(r.tier);
  if (!specs.empty()) h << "<h2>Figures</h2>\n";
  for (std::size_t k = 0; k < specs.size(); ++k) {
    const Figure& spec = specs[k];
    const FigureOutcome& f = fig.figures[k];
    h << "<h3>" << e(spec.title) << "</h3>\n";
    if (f.drawn) {
      h << "<p><img alt=\"" << e(spec.title) << "\" style=\"max-width:100%\" src=\"data:image/png;base64,"
        << base64(read_bytes(opt.out_dir + "/" + f.name + ".png")) << "\"></p>\n<p>" << e(spec.caption)
        << " Data: <code>" << e(f.name) << ".csv</code>; also <a href=\"" << e(f.name) << ".svg\">" << e(f.name)
        << ".svg</a>.</p>\n";
    } else {
      h << "<p>Not drawn: " << e(f.note) << "."
        << (f.data_written ? " The data are in <code>" + e(f.name) + ".csv</code>." : std::string()) << "</p>\n";
    }
    if (spec.findings && f.data_written) h << "<pre>" << e(spec.findings(r)) << "</pre>\n";
  }
  if (r.tier == Tier::paper)
    h << "<h2>Cost of each figure on this machine</h2>\n<pre>" << e(costs_markdown(fig.figure_costs, fig.cores))
      << "</pre>\n";
  if (!r.claims.empty()) {
    h << "<h2>References</h2>\n";
    for (const Reference* ref : used_references(r)) {
      h << "<h3 id=\"" << e(ref->id) << "\">" << e(ref->id) << "</h3>\n<ul>\n";
      h << "<li>Quantity: " << e(ref->quantity) << (ref->unit.empty() ? "" : " [" + e(ref->unit) + "]") << "</li>\n";
      h << "<li>Kind: " << to_string(ref->kind) << "</li>\n<li>Source: " << e(ref->source) << "</li>\n";
      if (ref->kind != ReferenceKind::stated) h << "<li>" << (ref->kind == ReferenceKind::target ? "Requirement" : "Derivation") << ": " << e(ref->derivation) << "</li>\n";
      else {
        h << "<li>Stated value: " << num(*ref->value) << " " << e(ref->unit) << " (section &ldquo;" << e(ref->section)
          << "&rdquo;)</li>\n<li>Quote: &ldquo;" << e(ref->quote) << "&rdquo;</li>\n";
        if (!ref->inputs_quote.empty()) h << "<li>Inputs: " << e(ref->inputs_quote) << "</li>\n";
      }
      h << "<li>Tolerance: " << num(ref->tolerance) << " " << to_string(ref->tolerance_type) << ". "
        << e(ref->tolerance_reason) << "</li>\n</ul>\n";
    }
  }
  h << "<h2>How to rerun</h2>\n<pre>" << e(opt.rerun_command) << "</pre>\n"
    << "<p>or <code>make validate</code> (default tier) / <code>make validate-paper</code> (paper tier) from the "
       "source tree. <code>--reference-dir DIR</code> reads the reference TOML files from another folder. Exit "
       "status: 0 all claims pass, 1 a claim fails, 2 bad arguments or an unreadable or malformed reference "
       "file.</p>\n</body></html>\n";
  return h.str();
}

}  // namespace

ReportOutcome write_report(const TierResult& result, const ReportOptions& options) {
  fs::create_directories(options.out_dir);
  // Never a stale report behind: if writing fails below, the folder holds no
  // validation.json (and no report.md/.html) rather than the last run's.
  for (const char* doc : {"validation.json", "report.md", "report.html"}) fs::remove(options.out_dir + "/" + doc);
  ReportOutcome out;
  for (const Figure& spec : figures(result.tier)) {
    FigureOutcome f;
    f.name = spec.name;
    const std::string stem = options.out_dir + "/" + spec.name;
    const Table table = spec.data(result);
    if (table.rows.empty()) {
      for (const char* ext : {".csv", ".png", ".svg"}) fs::remove(stem + ext);  // no stale figure
      f.note = "no claim of this run feeds it";
    } else {
      write_csv(stem + ".csv", table);
      f.data_written = true;
      f.note = draw_figure(stem + ".csv", stem, options.report_dir + "/" + spec.template_file);
      f.drawn = f.note.empty();
    }
    out.figures.push_back(std::move(f));
  }
  if (result.tier == Tier::paper) {
    out.cores = std::max(1u, std::thread::hardware_concurrency());
    std::vector<RecordedRun> runs;
    try {
      runs = load_record(record_dir());
    } catch (const std::exception&) {
      // A damaged record fails the claims that read it (they say why); the
      // costs are then projected from the benchmarks alone.
    }
    const std::string src = GRANSEG_SOURCE_DIR;
    out.figure_costs = figure_costs(src + "/experiments/sweeps", runs,
                                    measured_throughputs(runs, src + "/results/bench", src + "/experiments/bench"), out.cores);
  }
  // validation.json first: the documents for people are written only beside it.
  write_json(options.out_dir + "/validation.json", to_json(result, out, options));
  write_text(options.out_dir + "/report.md", markdown(result, out, options));
  write_text(options.out_dir + "/report.html", html(result, out, options));
  return out;
}

}  // namespace granseg::validation
