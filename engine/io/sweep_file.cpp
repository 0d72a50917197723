#include "io/sweep_file.hpp"

#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "io/input_error.hpp"
#include "io/toml_file.hpp"

namespace granseg {
namespace {

namespace fs = std::filesystem;

std::string line_of(const toml::node& n) { return fmt::format(" (line {})", n.source().begin.line); }

// The value as --set writes it, or empty if it is of no allowed type.
std::string as_text(const toml::node& n) {
  if (auto s = n.value_exact<std::string>()) return *s;
  if (auto i = n.value_exact<std::int64_t>()) return std::to_string(*i);
  if (auto d = n.value_exact<double>()) return fmt::format("{}", *d);
  if (auto b = n.value_exact<bool>()) return *b ? "true" : "false";
  return {};
}

// A folder-name fragment: the key's last part, a dash, the value; characters
// other than letters, digits, '.', '+' and '-' become '_'.
std::string fragment(const std::string& key, const std::string& value) {
  std::string out = key.substr(key.rfind('.') + 1) + "-" + value;
  for (char& c : out)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '+' && c != '-') c = '_';
  return out;
}

// key=value texts of a [set] table (prefix names it in errors).
std::vector<std::string> set_entries(const std::string& path, const toml::node* set, const std::string& prefix) {
  std::vector<std::string> out;
  if (!set) return out;
  if (!set->is_table()) throw InputError(path, prefix, "must be a table of key = value" + line_of(*set));
  for (const auto& [k, node] : *set->as_table()) {
    const std::string v = as_text(node);
    if (v.empty() && !node.is_string())
      throw InputError(path, prefix + "." + std::string(k.str()), "must be a number, a string or a boolean" + line_of(node));
    out.push_back(std::string(k.str()) + "=" + v);
  }
  return out;
}

bool sets_key(const std::vector<std::string>& sets, const std::string& key) {
  for (const auto& s : sets)
    if (s.starts_with(key + "=")) return true;
  return false;
}

// Every combination of a [vary] table's values on top of `cases`, key by
// key: the last key varies fastest.
void combine(const std::string& path, const toml::node* vary, const std::string& prefix,
             std::vector<SweepCase>& cases) {
  if (!vary) return;
  if (!vary->is_table()) throw InputError(path, prefix, "must be a table of key = [values]" + line_of(*vary));
  for (const auto& [k, node] : *vary->as_table()) {
    const std::string key(k.str());
    if (!cases.empty() && sets_key(cases.front().sets, key))
      throw InputError(path, prefix + "." + key, "is also set ([set] or an outer [vary]); give it in one of them");
    const toml::array* values = node.as_array();
    if (!values || values->empty())
      throw InputError(path, prefix + "." + key, "must be a non-empty array of values" + line_of(node));
    std::vector<SweepCase> next;
    for (const SweepCase& c : cases)
      for (const auto& v : *values) {
        const std::string text = as_text(v);
        if (text.empty() && !v.is_string())
          throw InputError(path, prefix + "." + key, "values must be numbers, strings or booleans" + line_of(v));
        SweepCase d = c;
        if (!d.name.empty()) d.name += '_';
        d.name += fragment(key, text);
        d.sets.push_back(key + "=" + text);
        next.push_back(std::move(d));
      }
    cases = std::move(next);
  }
}

}  // namespace

Sweep load_sweep(const std::string& path) {
  const toml::table root = read_toml_file(path, "sweep file");
  for (const auto& [k, node] : root)
    if (k.str() != "scene" && k.str() != "set" && k.str() != "vary" && k.str() != "group")
      throw InputError(path, std::string(k.str()),
                       "unknown key" + line_of(node) + "; allowed: scene, [set], [vary], [[group]]");

  Sweep sw;
  sw.file = path;
  const auto scene = root["scene"].value<std::string>();
  if (!scene || scene->empty()) throw InputError(path, "scene", "missing: the path of the scene file to sweep");
  sw.scene = (fs::path(path).parent_path() / *scene).lexically_normal().string();
  if (!fs::exists(sw.scene)) throw InputError(path, "scene", "no scene file at " + sw.scene);

  const std::vector<std::string> shared = set_entries(path, root.get("set"), "set");
  std::vector<SweepCase> top = {SweepCase{"", shared}};
  combine(path, root.get("vary"), "vary", top);
  if (const toml::node* groups = root.get("group")) {
    // Each [[group]] adds its own [set] and [vary] to every top-level case.
    const toml::array* list = groups->as_array();
    if (!list || list->empty() || !list->is_array_of_tables())
      throw InputError(path, "group", "must be one or more [[group]] tables" + line_of(*groups));
    for (std::size_t g = 0; g < list->size(); ++g) {
      const toml::table& t = *list->get(g)->as_table();
      const std::string prefix = fmt::format("group[{}]", g + 1);
      for (const auto& [k, node] : t)
        if (k.str() != "set" && k.str() != "vary")
          throw InputError(path, prefix + "." + std::string(k.str()), "unknown key" + line_of(node) + "; allowed: [set], [vary]");
      std::vector<SweepCase> cases = top;
      const std::vector<std::string> own = set_entries(path, t.get("set"), prefix + ".set");
      for (SweepCase& c : cases)
        for (const std::string& e : own) {
          const std::string key = e.substr(0, e.find('='));
          if (sets_key(c.sets, key))
            throw InputError(path, prefix + ".set." + key, "is also set or varied outside the group; give it in one place");
          c.sets.push_back(e);
        }
      combine(path, t.get("vary"), prefix + ".vary", cases);
      sw.cases.insert(sw.cases.end(), cases.begin(), cases.end());
    }
  } else {
    sw.cases = std::move(top);
  }
  for (SweepCase& c : sw.cases)
    if (c.name.empty()) c.name = "case";
  std::set<std::string> names;
  for (const auto& c : sw.cases)
    if (!names.insert(c.name).second)
      throw InputError(path, "vary", "two cases would share the folder '" + c.name + "': give distinct values");
  return sw;
}

}  // namespace granseg
