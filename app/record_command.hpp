// `granseg record RUN_DIR --name NAME [--into DIR]`: files a finished run's
// small outputs into the results of record (io/run_record.hpp,
// results/record/README.md).
#pragma once

#include <CLI/CLI.hpp>

namespace granseg {

CLI::App* add_record_command(CLI::App& app);
// Exit status: 0 filed; 2 bad input (an unfinished run, no summary.json, a
// bad name, an existing record without --overwrite).
int run_record_command(const CLI::App& sub);

}  // namespace granseg
