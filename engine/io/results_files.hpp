// Writers for a run's results: tables as CSV, documents as JSON. Each file is
// written beside its final name and renamed into place, so a reader never
// sees half a file.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "scene/run_output.hpp"

namespace granseg {

void write_csv(const std::string& path, const Table& table);
void write_json(const std::string& path, const nlohmann::json& doc);

}  // namespace granseg
