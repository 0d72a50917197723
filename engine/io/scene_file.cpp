#include "io/scene_file.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include "io/input_error.hpp"
#include "io/scene_schema.hpp"
#include "scene/model_factory.hpp"
#include "scene/planned_size.hpp"

namespace granseg {
namespace {

constexpr std::string_view override_source = "--set";

// What a key accepts, for "expected ..., got ..." messages.
std::string expected_text(const SchemaKey& key) {
  switch (key.type) {
    case KeyType::real: return "a number in " + key.allowed_text();
    case KeyType::integer: return "an integer in " + key.allowed_text();
    case KeyType::boolean: return "true or false";
    case KeyType::string: return "a string";
    case KeyType::path: return "a path (string)";
    case KeyType::enumeration: return "one of: " + key.allowed_text();
    case KeyType::integer_array: return "an array of integers, " + key.allowed_text();
  }
  return {};
}

std::string toml_type_text(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return fmt::format("the string \"{}\"", *node.value<std::string>());
    case toml::node_type::integer: return fmt::format("the integer {}", *node.value<std::int64_t>());
    case toml::node_type::floating_point: return fmt::format("the number {}", *node.value<double>());
    case toml::node_type::boolean: return *node.value<bool>() ? "true" : "false";
    case toml::node_type::date:
    case toml::node_type::time:
    case toml::node_type::date_time: return "a date/time";
    case toml::node_type::none: break;
  }
  return "nothing";
}

std::string at_line(const toml::node& node) { return fmt::format(" (line {})", node.source().begin.line); }

// A TOML float with an integral value (1e6) is accepted where an integer is expected.
std::optional<std::int64_t> integral(double v) {
  if (v != std::trunc(v) || std::abs(v) >= 9.2e18) return std::nullopt;
  return static_cast<std::int64_t>(v);
}

// The node's value in the key's type, or why it is the wrong type.
std::optional<KeyValue> from_toml(const SchemaKey& key, const toml::node& node) {
  switch (key.type) {
    case KeyType::real:
      if (node.is_floating_point() || node.is_integer()) return *node.value<double>();
      return std::nullopt;
    case KeyType::integer:
      if (node.is_integer()) return *node.value<std::int64_t>();
      if (node.is_floating_point())
        if (auto v = integral(*node.value<double>())) return *v;
      return std::nullopt;
    case KeyType::boolean:
      if (node.is_boolean()) return *node.value<bool>();
      return std::nullopt;
    case KeyType::string:
    case KeyType::path:
    case KeyType::enumeration:
      if (node.is_string()) return *node.value<std::string>();
      return std::nullopt;
    case KeyType::integer_array: {
      const auto* array = node.as_array();
      if (!array) return std::nullopt;
      std::vector<std::int64_t> values;
      for (const auto& element : *array) {
        if (!element.is_integer()) return std::nullopt;
        values.push_back(*element.value<std::int64_t>());
      }
      return values;
    }
  }
  return std::nullopt;
}

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

std::string_view unquote(std::string_view s) {
  if (s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front())
    return s.substr(1, s.size() - 2);
  return s;
}

template <class T>
std::optional<T> parse_number(std::string_view s) {
  T v{};
  const auto [end, error] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (error != std::errc{} || end != s.data() + s.size()) return std::nullopt;
  return v;
}

// An override's value text in the key's type, or nullopt when it does not parse.
std::optional<KeyValue> from_text(const SchemaKey& key, std::string_view text) {
  text = trim(text);
  switch (key.type) {
    case KeyType::real:
      if (auto v = parse_number<double>(text)) return *v;
      return std::nullopt;
    case KeyType::integer:
      if (auto v = parse_number<std::int64_t>(text)) return *v;
      if (auto v = parse_number<double>(text))
        if (auto i = integral(*v)) return *i;
      return std::nullopt;
    case KeyType::boolean:
      if (text == "true") return true;
      if (text == "false") return false;
      return std::nullopt;
    case KeyType::string:
    case KeyType::path:
    case KeyType::enumeration: return std::string(unquote(text));
    case KeyType::integer_array: {  // "[1, 2]" or "1,2"; "" or "[]" is empty
      if (text.size() >= 2 && text.front() == '[' && text.back() == ']') text = trim(text.substr(1, text.size() - 2));
      std::vector<std::int64_t> values;
      while (!text.empty()) {
        const auto comma = text.find(',');
        const auto v = parse_number<std::int64_t>(trim(text.substr(0, comma)));
        if (!v) return std::nullopt;
        values.push_back(*v);
        text = comma == std::string_view::npos ? std::string_view{} : trim(text.substr(comma + 1));
        if (comma != std::string_view::npos && text.empty()) return std::nullopt;  // trailing comma
      }
      return values;
    }
  }
  return std::nullopt;
}

[[noreturn]] void unknown_key(const std::string& file, const std::string& key, const std::string& where) {
  const std::string closest = closest_schema_key(key);
  throw InputError(file, key, fmt::format("unknown key{}; {}`granseg keys` lists every key", where,
                                          closest.empty() ? "" : fmt::format("did you mean '{}'? ", closest)));
}

// Which source last set each key, so a cross-key error blames the file or --set.
class Origins {
 public:
  explicit Origins(std::string fallback) : fallback_(std::move(fallback)) {}
  void set(std::string_view key, std::string source) { sources_[std::string(key)] = std::move(source); }
  bool has(std::string_view key) const { return sources_.count(std::string(key)) != 0; }
  const std::string& of(std::string_view key) const {
    const auto it = sources_.find(std::string(key));
    return it == sources_.end() ? fallback_ : it->second;
  }

 private:
  std::string fallback_;
  std::map<std::string, std::string> sources_;
};

void assign(SceneDescription& scene, const SchemaKey& key, const KeyValue& value, const std::string& source,
            const std::string& where, Origins& origins) {
  if (auto problem = schema_violation(key, value)) throw InputError(source, std::string(key.key), *problem + where);
  key.set(scene, value);
  origins.set(key.key, source);
}

void apply_toml(SceneDescription& scene, const toml::table& root, const std::string& source, Origins& origins) {
  const auto scene_folder = std::filesystem::path(source).parent_path();
  for (const auto& [table_name, table_node] : root) {
    const std::string table(table_name.str());
    const auto* entries = table_node.as_table();
    if (!is_schema_table(table)) {
      if (!entries) unknown_key(source, table, at_line(table_node));
      const std::string closest = closest_schema_table(table);
      throw InputError(source, "", fmt::format("unknown table [{}]{}; {}known tables: {}", table, at_line(table_node),
                                               closest.empty() ? "" : fmt::format("did you mean [{}]? ", closest),
                                               fmt::join(schema_tables(), ", ")));
    }
    if (!entries)
      throw InputError(source, table, fmt::format("expected a table [{}], got {}{}", table,
                                                  toml_type_text(table_node), at_line(table_node)));
    for (const auto& [name, node] : *entries) {
      const std::string dotted = table + "." + std::string(name.str());
      const SchemaKey* key = find_schema_key(dotted);
      if (!key) unknown_key(source, dotted, at_line(node));
      auto value = from_toml(*key, node);
      if (!value)
        throw InputError(source, dotted, fmt::format("expected {}, got {}{}", expected_text(*key),
                                                     toml_type_text(node), at_line(node)));
      if (key->type == KeyType::path) {
        auto& path = std::get<std::string>(*value);
        if (!path.empty() && std::filesystem::path(path).is_relative())
          path = (scene_folder / path).lexically_normal().string();
      }
      assign(scene, *key, *value, source, at_line(node), origins);
    }
  }
}

void apply_override(SceneDescription& scene, const std::string& assignment, Origins& origins) {
  const std::string source(override_source);
  const auto equals = assignment.find('=');
  const std::string dotted(trim(std::string_view(assignment).substr(0, equals)));
  if (equals == std::string::npos || dotted.empty())
    throw InputError(source, "", fmt::format("malformed override '{}'; expected dotted.key=value", assignment));
  const SchemaKey* key = find_schema_key(dotted);
  if (!key) unknown_key(source, dotted, "");
  const std::string text = assignment.substr(equals + 1);
  const auto value = from_text(*key, text);
  if (!value) throw InputError(source, dotted, fmt::format("expected {}, got '{}'", expected_text(*key), text));
  assign(scene, *key, *value, source, "", origins);
}

// Rules that involve more than one key; each names the key it blames.
// The stability limit (README, "Time step"): at least 10 time steps per
// contact for the pair whose contact is shortest. With the paper's constant
// collision time every pair's contact lasts contact.collision_time, which the
// schema's integration.steps_per_collision >= 10 covers. With one stiffness
// for all pairs the lightest pair, two beads of the smallest diameter,
// collides fastest: t = pi / sqrt(k_n/m_eff - gamma_n^2/4).
void check_constant_stiffness_step(const SceneDescription& s, const Origins& origins) {
  const double r_min = 0.5 * s.beads.diameter * (1.0 - s.beads.polydispersity);
  const double m_eff = 0.5 * (s.dimension == 3 ? bead_mass<3>(s, r_min) : bead_mass<2>(s, r_min));
  const ConstantStiffness model =
      s.dimension == 3 ? make_constant_stiffness<3>(s) : make_constant_stiffness<2>(s);
  const double omega2 = model.kn / m_eff - 0.25 * model.gamma_n * model.gamma_n;
  if (!(omega2 > 0)) return;  // overdamped: no oscillation to resolve
  const double t_min = std::numbers::pi / std::sqrt(omega2);
  const double steps = t_min / s.time_step();
  if (steps >= 10.0) return;
  const double kn_max = m_eff * (std::pow(std::numbers::pi / (10.0 * s.time_step()), 2) +
                                 0.25 * model.gamma_n * model.gamma_n);
  throw InputError(origins.of("contact.kn"), "contact.kn",
                   fmt::format("k_n = {:.6g} N/m makes the lightest pair (two beads of diameter {:.6g} m) collide "
                               "in {:.4g} s, only {:.3g} time steps of {:.4g} s; the stability limit is 10 steps per "
                               "contact: allowed k_n <= {:.6g} N/m here, or raise "
                               "integration.steps_per_collision to {}",
                               model.kn, 2.0 * r_min, t_min, steps, s.time_step(), kn_max,
                               int(std::ceil(10.0 * s.integration.steps_per_collision / steps))));
}

// The tumbler's geometry: the tracer fits well inside the drum (and in 3D
// inside the periodic length), a point start is inside the drum, and the
// beads are small enough to fill it.
void check_tumbler(const SceneDescription& s, const Origins& origins) {
  const auto& t = s.tumbler;
  const double d = s.beads.diameter, R = 0.5 * t.inner_diameter;
  if (d > 0.25 * t.inner_diameter)
    throw InputError(origins.of("beads.diameter"), "beads.diameter",
                     fmt::format("{} m is too large for tumbler.inner_diameter = {} m; allowed (0, {}] "
                                 "(a quarter of the drum diameter)",
                                 d, t.inner_diameter, 0.25 * t.inner_diameter));
  // The hybrid fill's event-driven stage needs the periodic length to hold
  // 3 cells as wide as its largest bead (the tracers come after it).
  const int rings = planned_tumbler_rings(s);
  const double widest = 1.0 + s.beads.polydispersity;  // in d
  if (s.dimension == 3 && t.fill == TumblerFill::hybrid && rings < 3.0 * widest * (1 + 1e-9))
    throw InputError(origins.of("tumbler.axial_length"), "tumbler.axial_length",
                     fmt::format("{} d ({} wall rings) is too short for tumbler.fill = \"hybrid\": its "
                                 "event-driven stage needs the periodic length to span 3 of the widest beads "
                                 "({:.6g} d); allowed [{}, 1000], or tumbler.fill = \"dem\"",
                                 t.axial_length, rings, widest, std::ceil(3.0 * widest * (1 + 1e-9))));
  const bool has_tracers = s.tracers.count > 0 || s.tracers.volume_fraction > 0;
  if (!has_tracers) return;
  const double rt = 0.5 * s.tracers.size_ratio * d;
  if (2 * rt > 0.5 * t.inner_diameter)
    throw InputError(origins.of("scene.size_ratio"), "scene.size_ratio",
                     fmt::format("tracer diameter {} * beads.diameter = {:.6g} m is more than half of "
                                 "tumbler.inner_diameter = {} m; scene.size_ratio must be at most {:.6g} here",
                                 s.tracers.size_ratio, 2 * rt, t.inner_diameter, 0.5 * t.inner_diameter / d));
  if (s.dimension == 3 && s.tracers.size_ratio >= 0.5 * t.axial_length)
    throw InputError(origins.of("tumbler.axial_length"), "tumbler.axial_length",
                     fmt::format("{} d is too short for a tracer of {} d: it would touch its own periodic "
                                 "image; allowed ({}, 1000]",
                                 t.axial_length, s.tracers.size_ratio, 2 * s.tracers.size_ratio));
  if (t.tracer_start == TracerStart::point) {
    if (s.tracers.count != 1 || s.tracers.volume_fraction > 0)
      throw InputError(origins.of("tumbler.tracer_start"), "tumbler.tracer_start",
                       "'point' places one tracer: tracers.count must be 1 and tracers.volume_fraction 0");
    const double r = std::hypot(t.tracer_x, t.tracer_z);
    if (r + rt >= R)
      throw InputError(origins.of("tumbler.tracer_x"), "tumbler.tracer_x",
                       fmt::format("the tracer at (tracer_x, tracer_z) = ({}, {}) m is {:.6g} m from the axis; "
                                   "with its radius {:.6g} m it must stay inside R = {:.6g} m: allowed "
                                   "sqrt(x^2 + z^2) < {:.6g} m",
                                   t.tracer_x, t.tracer_z, r, rt, R, R - rt));
  }
}

// tracers.diameter fixes the tracer and makes the small beads follow from
// the size ratio. A beads.diameter given as well must agree with it (a
// resolved scene, as a run writes it, holds both).
void derive_bead_diameter(SceneDescription& s, const Origins& origins, bool beads_given) {
  if (s.tracers.diameter <= 0) return;
  const double d = s.tracers.diameter / s.tracers.size_ratio;
  if (beads_given && std::abs(s.beads.diameter - d) > 1e-9 * d)
    throw InputError(origins.of("beads.diameter"), "beads.diameter",
                     fmt::format("{} m disagrees with tracers.diameter / scene.size_ratio = {} / {} = {:.6g} m; "
                                 "set one of beads.diameter and tracers.diameter, not both",
                                 s.beads.diameter, s.tracers.diameter, s.tracers.size_ratio, d));
  if (d > 1.0)
    throw InputError(origins.of("tracers.diameter"), "tracers.diameter",
                     fmt::format("{} m over scene.size_ratio = {} gives beads of {:.6g} m; beads.diameter allowed "
                                 "(0, 1] m",
                                 s.tracers.diameter, s.tracers.size_ratio, d));
  s.beads.diameter = d;
}

void check_across_keys(const SceneDescription& s, const Origins& origins) {
  const bool has_tracers = s.tracers.count > 0 || s.tracers.volume_fraction > 0;
  if (s.type == SceneType::incline && has_tracers) {
    // The pair list pairs each bead with the nearest image of another, so a
    // pair's search distance (radii + skin) must stay below half the periodic
    // extent: for a tracer and a small bead, d_t < L - d_max - 2 skin; for two
    // tracers, d_t < L/2 - skin.
    const bool width_shorter = s.dimension == 3 && s.incline.width < s.incline.length;
    const std::string_view extent_key = width_shorter ? "incline.width" : "incline.length";
    const double extent = width_shorter ? s.incline.width : s.incline.length;  // in d
    const bool one_tracer = s.tracers.volume_fraction == 0 && s.tracers.count == 1;
    const double limit = one_tracer ? extent - (1.0 + s.beads.polydispersity) - 2.0 * s.integration.skin
                                    : 0.5 * extent - s.integration.skin;
    if (s.tracers.size_ratio >= limit)
      throw InputError(origins.of("scene.size_ratio"), "scene.size_ratio",
                       fmt::format("a tracer of {} d must be narrower than {:.4g} d, or {} reaches past half the "
                                   "periodic extent {} = {} d (it would meet two images of one bead); "
                                   "allowed (0, {:.4g}) here, or widen {}",
                                   s.tracers.size_ratio, limit,
                                   one_tracer ? "its contact with a small bead" : "a tracer-tracer contact",
                                   extent_key, extent, limit, extent_key));
  }
  if (s.type == SceneType::tumbler) check_tumbler(s, origins);
  if (s.contact.model == NormalModel::constant_stiffness) check_constant_stiffness_step(s, origins);
  if (s.run.sample_interval < s.time_step())
    throw InputError(origins.of("run.sample_interval"), "run.sample_interval",
                     fmt::format("{} s is shorter than the time step {} s (contact.collision_time / "
                                 "integration.steps_per_collision); allowed [{}, inf)",
                                 s.run.sample_interval, s.time_step(), s.time_step()));
  for (const auto& [key, types] : {std::pair{"initial.frozen_types", &s.initial.frozen_types},
                                    std::pair{"initial.tracer_types", &s.initial.tracer_types}})
    if (!types->empty() && s.initial.lammps_data.empty())
      throw InputError(origins.of(key), key,
                       "atom types refer to a LAMMPS data file, but initial.lammps_data is empty");
}

nlohmann::json to_json(const KeyValue& value) {
  return std::visit([](const auto& v) { return nlohmann::json(v); }, value);
}

}  // namespace

SceneDescription load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", fmt::format("cannot open the scene file: {}", std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_scene(text.str(), path, overrides);
}

SceneDescription parse_scene(std::string_view toml_text, const std::string& source_name,
                             const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source_name);
  } catch (const toml::parse_error& e) {
    throw InputError(source_name, "", fmt::format("TOML syntax error at line {}, column {}: {}",
                                                  e.source().begin.line, e.source().begin.column, e.description()));
  }
  SceneDescription scene;
  scene.source = source_name;
  Origins origins(source_name);
  apply_toml(scene, root, source_name, origins);
  for (const auto& assignment : overrides) apply_override(scene, assignment, origins);
  derive_bead_diameter(scene, origins, origins.has("beads.diameter"));
  check_across_keys(scene, origins);
  return scene;
}

void check_scene(const SceneDescription& scene) {
  for (const auto& key : scene_schema())
    if (auto problem = schema_violation(key, key.get(scene))) throw InputError(scene.source, std::string(key.key), *problem);
  SceneDescription derived = scene;  // built in code: beads.diameter must already agree
  derive_bead_diameter(derived, Origins(scene.source), true);
  check_across_keys(scene, Origins(scene.source));
}

nlohmann::json resolved_scene_json(const SceneDescription& scene) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& key : scene_schema())
    out[std::string(key.table())][std::string(key.name())] = to_json(key.resolve ? key.resolve(scene) : key.get(scene));
  return out;
}

// JSON scalars and arrays of scalars are valid TOML values as nlohmann
// writes them (shortest round-trip numbers, basic-string escapes).
std::string scene_file_text(const nlohmann::json& resolved, const std::string& header) {
  std::string out = header;
  for (const auto& [table, keys] : resolved.items()) {
    if (!keys.is_object()) continue;
    out += "\n[" + table + "]\n";
    for (const auto& [key, value] : keys.items()) out += key + " = " + value.dump() + "\n";
  }
  return out;
}

}  // namespace granseg
