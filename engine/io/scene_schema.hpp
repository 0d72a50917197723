// The scene-file schema as data: one entry per dotted key with its type,
// allowed range or names, meaning and how to read/write its SceneDescription
// field. The scene-file reader, `granseg keys` and the resolved-scene dump all
// walk this one table, so a key is added in exactly one place.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "scene/description.hpp"

namespace granseg {

// `path` is a string resolved relative to the scene file's folder when read from it.
enum class KeyType { real, integer, boolean, string, path, enumeration, integer_array };

// A key's value. Enumerations travel as their name (the string alternative).
using KeyValue = std::variant<double, std::int64_t, bool, std::string, std::vector<std::int64_t>>;

// Allowed interval for numbers (for integer arrays: for every element), plus
// an optional out-of-range value with a special meaning, such as -1 = derived.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = true;
  bool hi_open = true;
  std::optional<double> sentinel;
  std::string_view sentinel_meaning;

  bool contains(double v) const;
  std::string to_string() const;  // "(0, 1]", "[10, 100000]", "[0, 1] or -1 (...)"
};

struct SchemaKey {
  std::string_view key;  // "table.name"
  KeyType type;
  Range range;                             // real, integer, integer_array
  std::vector<std::string_view> choices;   // enumeration names, in enum order
  std::string_view meaning;
  std::string_view range_reason;           // why the range is what it is, if not obvious
  std::function<KeyValue(const SceneDescription&)> get;
  std::function<void(SceneDescription&, const KeyValue&)> set;  // value already checked
  // The value the engine will use, where a sentinel defers to a rule (e.g.
  // stiffness_ratio -1 -> the dimension's default). Empty: same as get.
  std::function<KeyValue(const SceneDescription&)> resolve;

  std::string_view table() const { return key.substr(0, key.find('.')); }
  std::string_view name() const { return key.substr(key.find('.') + 1); }
  std::string type_name() const;        // "number", "integer", "enum", ...
  std::string allowed_text() const;     // range or names, as printed in messages
  KeyValue default_value() const { return get(SceneDescription{}); }
};

const std::vector<SchemaKey>& scene_schema();
const SchemaKey* find_schema_key(std::string_view dotted_key);
bool is_schema_table(std::string_view table);
std::vector<std::string_view> schema_tables();  // in schema order

// The known key (or, for a table name, the known table) closest to a
// misspelling by edit distance; empty when nothing is close.
std::string closest_schema_key(std::string_view unknown);
std::string closest_schema_table(std::string_view unknown);

// Why the value is not allowed for the key (range, enum name), or nullopt.
std::optional<std::string> schema_violation(const SchemaKey&, const KeyValue&);

std::string format_key_value(const KeyValue&);  // as it would be written in TOML

// A Markdown table of every key: type, default, allowed values, meaning.
std::string scene_schema_markdown();

}  // namespace granseg
