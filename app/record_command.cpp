#include "record_command.hpp"

#include <cstdio>
#include <iostream>
#include <string>

#include <fmt/format.h>

#include "io/run_record.hpp"

namespace granseg {
namespace {

RecordOptions options;

}  // namespace

CLI::App* add_record_command(CLI::App& app) {
  options.into = std::string(GRANSEG_SOURCE_DIR) + "/results/record";
  auto* sub = app.add_subcommand("record", "file a finished run's small outputs into the results of record");
  sub->add_option("run", options.run_dir, "the finished run's folder (granseg run --out DIR)")->required();
  sub->add_option("--name", options.name, "case name in the record (letters, digits, . _ -), e.g. tumbler2d-dt16-4.85mm")
      ->required();
  sub->add_option("--into", options.into, "the record folder")->capture_default_str();
  sub->add_option("--machine", options.machine,
                  "the machine that ran it, when the run's summary.json does not say (older runs)");
  sub->add_option("--max-rows", options.max_rows, "data rows kept per CSV table (larger tables are subsampled)")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t(2), std::size_t(1000000)));
  sub->add_option("--max-file-bytes", options.max_file_bytes, "a filed file larger than this is left out")
      ->capture_default_str();
  sub->add_flag("--overwrite", options.overwrite, "replace an existing record of that name");
  sub->footer(
      "Copies summary.json verbatim and the CSV tables (subsampled above --max-rows, with a '#' line saying so), "
      "writes scene.toml (the scene as run) and record.json (how it was filed), into INTO/NAME.partial, then "
      "renames it INTO/NAME. Refuses an unfinished run (DIR.partial, a checkpoint, no summary.json) and the "
      "interim results of granseg peek: exit status 2.");
  return sub;
}

int run_record_command(const CLI::App&) {
  const RecordOutcome out = file_run_into_record(options);
  std::size_t subsampled = 0;
  for (const auto& f : out.record["files"]) subsampled += f.value("every", 1) > 1;
  std::cout << fmt::format("filed {} into {} ({} files, {} subsampled, {} left out; see record.json)\n",
                           options.run_dir, out.dir, out.record["files"].size(), subsampled,
                           out.record["left_out"].size());
  return 0;
}

}  // namespace granseg
