#include "io/results_files.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

namespace granseg {
namespace {

template <class WriteBody>
void write_atomically(const std::string& path, WriteBody&& body) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    if (!out) throw std::runtime_error("cannot write " + tmp);
    body(out);
    out.flush();
    if (!out) throw std::runtime_error("error while writing " + tmp);
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace

void write_csv(const std::string& path, const Table& table) {
  write_atomically(path, [&](std::ofstream& out) {
    for (std::size_t c = 0; c < table.columns.size(); ++c) out << (c ? "," : "") << table.columns[c];
    out << '\n';
    for (const auto& row : table.rows) {
      std::string line;
      for (std::size_t c = 0; c < row.size(); ++c) {
        if (c) line += ',';
        if (std::isfinite(row[c])) line += fmt::format("{:.10g}", row[c]);
        else line += "nan";
      }
      out << line << '\n';
    }
  });
}

void write_json(const std::string& path, const nlohmann::json& doc) {
  write_atomically(path, [&](std::ofstream& out) { out << doc.dump(2) << '\n'; });
}

}  // namespace granseg
