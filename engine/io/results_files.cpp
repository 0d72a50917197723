#include "io/results_files.hpp"

#include <cmath>
#include <stdexcept>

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

namespace {

// Where `j` holds a string (a value or a key) that is not valid UTF-8, for
// the message ("the string at /claims/0/note (...) is not valid UTF-8", the
// string shown with its bad bytes replaced); "" when there is none.
std::string invalid_utf8(const nlohmann::json& j, const std::string& at) {
  auto bad = [](const std::string& s) {
    try {
      (void)nlohmann::json(s).dump();
      return false;
    } catch (const nlohmann::json::type_error&) {
      return true;
    }
  };
  auto shown = [](const std::string& s) {
    return nlohmann::json(s.substr(0, 60)).dump(-1, ' ', true, nlohmann::json::error_handler_t::replace);
  };
  if (j.is_string() && bad(j.get_ref<const std::string&>()))
    return fmt::format("the string at {} ({}) is not valid UTF-8", at.empty() ? "/" : at,
                       shown(j.get_ref<const std::string&>()));
  if (!j.is_structured()) return "";
  for (const auto& item : j.items()) {
    if (bad(item.key())) return fmt::format("a key of {} ({}) is not valid UTF-8", at.empty() ? "/" : at, shown(item.key()));
    if (std::string why = invalid_utf8(item.value(), at + "/" + item.key()); !why.empty()) return why;
  }
  return "";
}

}  // namespace

void write_json(const std::string& path, const nlohmann::json& doc) {
  // Serialised before the file is opened: a document that cannot be written
  // leaves no file, and the message says which string is at fault.
  std::string text;
  try {
    text = doc.dump(2);
  } catch (const nlohmann::json::type_error& e) {
    const std::string why = invalid_utf8(doc, "");
    throw std::runtime_error(fmt::format("cannot write {}: {}{}", path, why.empty() ? "" : why + ": ", e.what()));
  }
  write_atomically(path, [&](std::FILE* out) { fmt::print(out, "{}\n", text); });
}

}  // namespace granseg
