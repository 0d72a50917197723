#include "io/results_files.hpp"

#include <cmath>

#include <fmt/format.h>

#include "io/atomic_file.hpp"

namespace granseg {

void write_csv(const std::string& path, const Table& table) {
  write_atomically(path, [&](std::FILE* out) {
    for (std::size_t c = 0; c < table.columns.size(); ++c) fmt::print(out, "{}{}", c ? "," : "", table.columns[c]);
    fmt::print(out, "\n");
    for (const auto& row : table.rows) {
      for (std::size_t c = 0; c < row.size(); ++c) {
        if (std::isfinite(row[c])) fmt::print(out, "{}{:.10g}", c ? "," : "", row[c]);
        else fmt::print(out, "{}nan", c ? "," : "");
      }
      fmt::print(out, "\n");
    }
  });
}

void write_json(const std::string& path, const nlohmann::json& doc) {
  write_atomically(path, [&](std::FILE* out) { fmt::print(out, "{}\n", doc.dump(2)); });
}

}  // namespace granseg
