#include "io/scene_schema.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace granseg {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

Range closed(double lo, double hi) { return {lo, hi, false, false, {}, {}}; }
Range open(double lo, double hi) { return {lo, hi, true, true, {}, {}}; }
Range left_open(double lo, double hi) { return {lo, hi, true, false, {}, {}}; }   // (lo, hi]
Range right_open(double lo, double hi) { return {lo, hi, false, true, {}, {}}; }  // [lo, hi)
Range or_sentinel(Range r, double value, std::string_view meaning) {
  r.sentinel = value;
  r.sentinel_meaning = meaning;
  return r;
}

// Each builder takes `field`, a generic lambda returning a reference to the
// SceneDescription member, so one accessor serves both get (const) and set.
template <class Field>
SchemaKey real(std::string_view key, Field field, Range range, std::string_view meaning,
               std::string_view reason = {}) {
  return {key, KeyType::real, range, {}, meaning, reason,
          [field](const SceneDescription& s) -> KeyValue { return field(s); },
          [field](SceneDescription& s, const KeyValue& v) { field(s) = std::get<double>(v); },
          {}};
}

template <class Field>
SchemaKey integer(std::string_view key, Field field, Range range, std::string_view meaning,
                  std::string_view reason = {}) {
  return {key, KeyType::integer, range, {}, meaning, reason,
          [field](const SceneDescription& s) -> KeyValue { return static_cast<std::int64_t>(field(s)); },
          [field](SceneDescription& s, const KeyValue& v) {
            using T = std::remove_cvref_t<decltype(field(s))>;
            field(s) = static_cast<T>(std::get<std::int64_t>(v));  // range checked: fits T
          },
          {}};
}

template <class Field>
SchemaKey boolean(std::string_view key, Field field, std::string_view meaning) {
  return {key, KeyType::boolean, {}, {}, meaning, {},
          [field](const SceneDescription& s) -> KeyValue { return static_cast<bool>(field(s)); },
          [field](SceneDescription& s, const KeyValue& v) { field(s) = std::get<bool>(v); },
          {}};
}

// `type` is KeyType::string or KeyType::path.
template <class Field>
SchemaKey text(std::string_view key, KeyType type, Field field, std::string_view meaning) {
  return {key, type, {}, {}, meaning, {},
          [field](const SceneDescription& s) -> KeyValue { return std::string(field(s)); },
          [field](SceneDescription& s, const KeyValue& v) { field(s) = std::get<std::string>(v); },
          {}};
}

// `choices` lists the enumerators' names in declaration order.
template <class Field>
SchemaKey enumeration(std::string_view key, Field field, std::vector<std::string_view> choices,
                      std::string_view meaning) {
  return {key, KeyType::enumeration, {}, choices, meaning, {},
          [field, choices](const SceneDescription& s) -> KeyValue {
            return std::string(choices.at(static_cast<std::size_t>(field(s))));
          },
          [field, choices](SceneDescription& s, const KeyValue& v) {
            using E = std::remove_cvref_t<decltype(field(s))>;
            const auto it = std::find(choices.begin(), choices.end(), std::get<std::string>(v));
            field(s) = static_cast<E>(it - choices.begin());
          },
          {}};
}

template <class Field>
SchemaKey integer_array(std::string_view key, Field field, Range element_range, std::string_view meaning) {
  return {key, KeyType::integer_array, element_range, {}, meaning, {},
          [field](const SceneDescription& s) -> KeyValue {
            return std::vector<std::int64_t>(field(s).begin(), field(s).end());
          },
          [field](SceneDescription& s, const KeyValue& v) {
            const auto& values = std::get<std::vector<std::int64_t>>(v);
            field(s).assign(values.begin(), values.end());
          },
          {}};
}

SchemaKey resolved_by(SchemaKey key, std::function<KeyValue(const SceneDescription&)> resolve) {
  key.resolve = std::move(resolve);
  return key;
}

std::vector<SchemaKey> make_schema() {
  return {
      enumeration("scene.type", [](auto& s) -> auto& { return s.type; }, {"incline", "binary_collision", "tumbler"},
                  "what to simulate: flow down a rough periodic incline, one two-bead collision, or a "
                  "half-filled rotating tumbler"),
      integer("scene.dimension", [](auto& s) -> auto& { return s.dimension; }, closed(2, 3),
              "2 (disks) or 3 (spheres)"),
      real("scene.slope_deg", [](auto& s) -> auto& { return s.slope_deg; }, right_open(0, 60),
           "incline angle from the horizontal [deg]"),
      real("scene.size_ratio", [](auto& s) -> auto& { return s.tracers.size_ratio; }, closed(0.1, 100),
           "tracer diameter over the small-bead diameter, d_t / d"),

      enumeration("contact.model", [](auto& s) -> auto& { return s.contact.model; },
                  {"constant_collision_time", "constant_stiffness"},
                  "normal law: per-pair constant collision time (the paper) or one k_n for all pairs "
                  "(LAMMPS gran/hooke/history)"),
      real("contact.restitution", [](auto& s) -> auto& { return s.contact.restitution; }, left_open(0, 1),
           "normal coefficient of restitution e"),
      real("contact.collision_time", [](auto& s) -> auto& { return s.contact.collision_time; },
           left_open(0, 1), "binary collision time t_c [s]"),
      real("contact.friction", [](auto& s) -> auto& { return s.contact.friction; }, closed(0, 10),
           "Coulomb friction coefficient mu; 0 = frictionless"),
      resolved_by(real("contact.stiffness_ratio", [](auto& s) -> auto& { return s.contact.stiffness_ratio; },
                       or_sentinel(closed(0, 1), -1, "2/7 in 3D, 1/3 in 2D"),
                       "tangential over normal stiffness k_s / k_n"),
                  [](const SceneDescription& s) -> KeyValue { return s.stiffness_ratio(); }),
      real("contact.kn", [](auto& s) -> auto& { return s.contact.kn; },
           or_sentinel(open(0, inf), -1, "derived from t_c for two mean small beads"),
           "constant_stiffness only: normal stiffness k_n [N/m]"),
      real("contact.gamma_n", [](auto& s) -> auto& { return s.contact.gamma_n; },
           or_sentinel(right_open(0, inf), -1, "2|ln e|/t_c"),
           "constant_stiffness only: normal damping gamma_n [1/s]"),

      integer("integration.steps_per_collision", [](auto& s) -> auto& { return s.integration.steps_per_collision; },
              closed(10, 100000), "time steps per collision time: dt = contact.collision_time / this",
              "below 10 steps per contact, velocity Verlet's error on the restitution coefficient exceeds "
              "~1% and the scheme nears its stability limit"),
      real("integration.skin", [](auto& s) -> auto& { return s.integration.skin; }, left_open(0, 2),
           "Verlet-list skin, in d; may change on --resume (the list is rebuilt with it; the run then differs at "
           "round-off)"),

      real("material.density", [](auto& s) -> auto& { return s.material.density; }, open(0, inf),
           "bead material density [kg/m^3]"),
      real("material.gravity", [](auto& s) -> auto& { return s.material.gravity; }, closed(0, 1000),
           "gravitational acceleration [m/s^2]"),

      real("beads.diameter", [](auto& s) -> auto& { return s.beads.diameter; }, left_open(0, 1),
           "mean small-bead diameter d [m]"),
      real("beads.polydispersity", [](auto& s) -> auto& { return s.beads.polydispersity; }, right_open(0, 0.5),
           "small-bead diameters are uniform in d*(1 +- this)"),
      real("beads.disk_thickness", [](auto& s) -> auto& { return s.beads.disk_thickness; }, open(0, inf),
           "2D only: disk thickness for the mass, in d"),

      real("incline.length", [](auto& s) -> auto& { return s.incline.length; }, closed(2, 10000),
           "periodic extent along the flow (x), in d"),
      real("incline.width", [](auto& s) -> auto& { return s.incline.width; }, closed(2, 10000),
           "periodic extent across the flow (y), in d; 3D only"),
      integer("incline.beads", [](auto& s) -> auto& { return s.incline.beads; }, closed(0, 1e8),
              "bed bead count; 0 = estimate it from incline.thickness"),
      real("incline.thickness", [](auto& s) -> auto& { return s.incline.thickness; }, left_open(0, 100),
           "target flow thickness h_max [m], used when incline.beads = 0"),
      real("incline.packing_estimate", [](auto& s) -> auto& { return s.incline.packing_estimate; },
           or_sentinel(open(0, 1), -1, "0.55 in 3D, 0.78 in 2D, base layer included"),
           "packing fraction for estimating the bead count from incline.thickness"),
      real("incline.fill_height_factor", [](auto& s) -> auto& { return s.incline.fill_height_factor; },
           closed(1, 100), "height of the random-placement box over the target thickness"),
      real("incline.settle_max_time", [](auto& s) -> auto& { return s.incline.settle_max_time; },
           left_open(0, 1000), "give up settling the bed after this [s]"),
      real("incline.settle_kinetic_energy", [](auto& s) -> auto& { return s.incline.settle_kinetic_energy; },
           open(0, inf), "the bed is settled below this kinetic energy per bead [J]"),
      real("incline.start_surface_velocity", [](auto& s) -> auto& { return s.incline.start_surface_velocity; },
           closed(0, 100),
           "0 = the flow starts from rest (the paper); > 0: every moving bead starts with v_x = u_s [1 - (1 - "
           "z/h)^(3/2)] (Bagnold's profile; z its centre's height, h the highest moving bead's top) of this "
           "surface velocity u_s [m/s]"),
      enumeration("incline.fill", [](auto& s) -> auto& { return s.incline.fill; }, {"dem", "hybrid"},
                  "how the random placement falls into a bed: dem (DEM throughout) or hybrid (event-driven hard "
                  "spheres with the same e and the TC model at t_c until the collision rate per falling bead "
                  "reaches 0.1 / t_c, then DEM to the settled state)"),

      real("tumbler.inner_diameter", [](auto& s) -> auto& { return s.tumbler.inner_diameter; }, left_open(0, 10),
           "diameter D inside the wall [m]; wall-bead centres on D + d, the drum with its wall D + 2d"),
      real("tumbler.rpm", [](auto& s) -> auto& { return s.tumbler.rpm; }, closed(0, 1000),
           "rotation speed [turns per minute]; x turns towards z"),
      real("tumbler.fill_fraction", [](auto& s) -> auto& { return s.tumbler.fill_fraction; }, closed(0.05, 0.9),
           "fraction of the inner area (3D: volume) filled by the settled bed"),
      real("tumbler.packing_estimate", [](auto& s) -> auto& { return s.tumbler.packing_estimate; },
           or_sentinel(left_open(0, 0.95), -1, "0.82 in 2D, 0.60 in 3D"),
           "packing fraction of the bed for the bead count"),
      real("tumbler.axial_length", [](auto& s) -> auto& { return s.tumbler.axial_length; }, closed(2, 1000),
           "3D: periodic length along the axis y, in d (rounded to a whole number of wall rings)"),
      enumeration("tumbler.tracer_start", [](auto& s) -> auto& { return s.tumbler.tracer_start; },
                  {"random", "point"},
                  "where the tracer starts in the settled bed: at random inside it, or at (tracer_x, tracer_z)"),
      real("tumbler.tracer_x", [](auto& s) -> auto& { return s.tumbler.tracer_x; }, closed(-5, 5),
           "tracer_start = point: tracer centre x relative to the axis [m]"),
      real("tumbler.tracer_z", [](auto& s) -> auto& { return s.tumbler.tracer_z; }, closed(-5, 5),
           "tracer_start = point: tracer centre z relative to the axis [m]"),
      real("tumbler.settle_max_time", [](auto& s) -> auto& { return s.tumbler.settle_max_time; },
           left_open(0, 100), "settling under gravity before the rotation starts lasts at most this [s]"),
      real("tumbler.settle_speed", [](auto& s) -> auto& { return s.tumbler.settle_speed; }, open(0, inf),
           "the bed is settled when the mean bead speed is below this [m/s] (after at least 0.1 s)"),
      enumeration("tumbler.fill", [](auto& s) -> auto& { return s.tumbler.fill; }, {"dem", "hybrid"},
                  "how the random placement falls into a bed in the drum at rest: dem (DEM throughout) or hybrid "
                  "(event-driven hard spheres bouncing off the wall beads, same e and the TC model at t_c, until "
                  "the collision rate per falling bead reaches 0.1 / t_c, then DEM to the settled state)"),
      real("tumbler.map_after_turns", [](auto& s) -> auto& { return s.tumbler.map_after_turns; },
           right_open(0, 1e6), "velocity maps average the samples taken after this many turns"),
      integer("tumbler.map_bins", [](auto& s) -> auto& { return s.tumbler.map_bins; }, closed(4, 2000),
              "velocity-map bins along x and along z, over the drum with its wall (D + 2d)"),

      integer("tracers.count", [](auto& s) -> auto& { return s.tracers.count; }, closed(0, 1e6),
              "number of tracers, used when tracers.volume_fraction = 0"),
      real("tracers.volume_fraction", [](auto& s) -> auto& { return s.tracers.volume_fraction; }, closed(0, 0.5),
           "tracer volume fraction of the flowing volume; > 0 overrides tracers.count"),
      real("tracers.diameter", [](auto& s) -> auto& { return s.tracers.diameter; },
           or_sentinel(left_open(0, 1), -1, "scene.size_ratio * beads.diameter"),
           "tracer diameter d_t [m]; when set, beads.diameter follows as d_t / scene.size_ratio (a series at "
           "one tracer size, as the paper's tumblers with 3 mm and 4.85 mm tracers)"),
      enumeration("tracers.release", [](auto& s) -> auto& { return s.tracers.release; },
                  {"surface", "bottom", "random"}, "where the tracers start: at the surface, on the bottom, "
                                                   "or at random depths"),

      real("collision.diameter_ratio", [](auto& s) -> auto& { return s.collision.diameter_ratio; },
           closed(1e-3, 1e3), "d_2 / d_1, with d_1 = beads.diameter"),
      real("collision.density_ratio", [](auto& s) -> auto& { return s.collision.density_ratio; },
           closed(1e-6, 1e6), "rho_2 / rho_1"),
      boolean("collision.second_is_wall", [](auto& s) -> auto& { return s.collision.second_is_wall; },
              "bead 2 is a frozen wall bead (infinite mass)"),
      real("collision.speed", [](auto& s) -> auto& { return s.collision.speed; }, left_open(0, 1e3),
           "approach speed [m/s]"),
      real("collision.impact_angle_deg", [](auto& s) -> auto& { return s.collision.impact_angle_deg; },
           right_open(0, 90), "impact angle, 0 = head-on [deg]"),

      real("run.duration", [](auto& s) -> auto& { return s.run.duration; }, left_open(0, 1e6),
           "simulated flow time after the tilt [s]"),
      integer("run.seed", [](auto& s) -> auto& { return s.run.seed; }, right_open(0, inf),
              "random seed"),
      real("run.sample_interval", [](auto& s) -> auto& { return s.run.sample_interval; }, open(0, inf),
           "observables are sampled every this [s]; at least one time step"),
      real("run.snapshot_interval", [](auto& s) -> auto& { return s.run.snapshot_interval; },
           right_open(0, inf), "ParaView snapshot every this [s]; 0 = none"),
      real("run.profile_bin", [](auto& s) -> auto& { return s.run.profile_bin; }, left_open(0, 100),
           "depth-profile bin width, in d"),
      real("run.progress_interval", [](auto& s) -> auto& { return s.run.progress_interval; }, open(0, inf),
           "a progress line every this many wall-clock seconds"),
      real("run.checkpoint_interval", [](auto& s) -> auto& { return s.run.checkpoint_interval; },
           right_open(0, inf),
           "checkpoint for --resume: every this [s] of settling, at the start of the flow, then at the first "
           "sample after every this [s] of flow; 0 = none"),
      integer("run.threads", [](auto& s) -> auto& { return s.run.threads; }, closed(1, 64),
              "threads of the DEM step; a run is reproducible for a given count, and counts differ at round-off"),
      real("run.max_overlap", [](auto& s) -> auto& { return s.run.max_overlap; }, left_open(0, 1),
           "the run stops when a contact overlaps by more than this fraction of the smaller radius (a sound "
           "run: ~0.01); summary.json gives the largest overlap seen"),

      text("initial.lammps_data", KeyType::path, [](auto& s) -> auto& { return s.initial.lammps_data; },
           "start from this LAMMPS data file (atom_style sphere); empty = build the scene"),
      integer_array("initial.frozen_types", [](auto& s) -> auto& { return s.initial.frozen_types; },
                    right_open(1, inf), "LAMMPS atom types that are frozen wall beads"),
      integer_array("initial.tracer_types", [](auto& s) -> auto& { return s.initial.tracer_types; },
                    right_open(1, inf), "LAMMPS atom types that are tracers"),
  };
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// Integral values print without a fraction, so integer ranges read [10, 100000].
std::string format_number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == std::trunc(v) && std::abs(v) < 1e15) return fmt::format("{:.0f}", v);
  return fmt::format("{}", v);
}

std::string join(const std::vector<std::string_view>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + std::string(n);
  return out;
}

}  // namespace

bool Range::contains(double v) const {
  if (sentinel && v == *sentinel) return true;
  const bool above_lo = lo_open ? v > lo : v >= lo;
  const bool below_hi = hi_open ? v < hi : v <= hi;
  return above_lo && below_hi;  // false for NaN
}

std::string Range::to_string() const {
  std::string out = fmt::format("{}{}, {}{}", lo_open ? '(' : '[', format_number(lo), format_number(hi),
                                hi_open ? ')' : ']');
  if (sentinel) out += fmt::format(" or {} ({})", format_number(*sentinel), sentinel_meaning);
  return out;
}

std::string SchemaKey::type_name() const {
  switch (type) {
    case KeyType::real: return "number";
    case KeyType::integer: return "integer";
    case KeyType::boolean: return "bool";
    case KeyType::string: return "string";
    case KeyType::path: return "path";
    case KeyType::enumeration: return "enum";
    case KeyType::integer_array: return "integer array";
  }
  return {};
}

std::string SchemaKey::allowed_text() const {
  switch (type) {
    case KeyType::real:
    case KeyType::integer: return range.to_string();
    case KeyType::integer_array: return "elements in " + range.to_string();
    case KeyType::enumeration: return join(choices);
    case KeyType::boolean: return "true, false";
    case KeyType::string: return "any";
    case KeyType::path: return "a path, relative to the scene file's folder (with --set: to the working directory)";
  }
  return {};
}

const std::vector<SchemaKey>& scene_schema() {
  static const std::vector<SchemaKey> schema = make_schema();
  return schema;
}

const SchemaKey* find_schema_key(std::string_view dotted_key) {
  const auto& schema = scene_schema();
  const auto it = std::find_if(schema.begin(), schema.end(), [&](const SchemaKey& k) { return k.key == dotted_key; });
  return it == schema.end() ? nullptr : &*it;
}

std::vector<std::string_view> schema_tables() {
  std::vector<std::string_view> tables;
  for (const auto& k : scene_schema())
    if (std::find(tables.begin(), tables.end(), k.table()) == tables.end()) tables.push_back(k.table());
  return tables;
}

bool is_schema_table(std::string_view table) {
  const auto tables = schema_tables();
  return std::find(tables.begin(), tables.end(), table) != tables.end();
}

std::string closest_schema_key(std::string_view unknown) {
  const auto dot = unknown.rfind('.');
  const std::string_view name = dot == std::string_view::npos ? unknown : unknown.substr(dot + 1);
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(3, name.size() / 2) + 1;  // farther is no suggestion
  for (const auto& k : scene_schema()) {
    // A right name under the wrong table (or no table) counts as one edit.
    const std::size_t d = std::min(edit_distance(unknown, k.key), edit_distance(name, k.name()) + 1);
    if (d < best_distance) {
      best_distance = d;
      best = std::string(k.key);
    }
  }
  return best;
}

std::string closest_schema_table(std::string_view unknown) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, unknown.size() / 2) + 1;
  for (const auto table : schema_tables()) {
    const std::size_t d = edit_distance(unknown, table);
    if (d < best_distance) {
      best_distance = d;
      best = std::string(table);
    }
  }
  return best;
}

std::optional<std::string> schema_violation(const SchemaKey& key, const KeyValue& value) {
  const auto out_of_range = [&](double v) -> std::optional<std::string> {
    if (key.range.contains(v)) return std::nullopt;
    std::string message = fmt::format("{} is out of range; allowed {}", format_number(v), key.allowed_text());
    if (!key.range_reason.empty()) message += fmt::format(": {}", key.range_reason);
    return message;
  };
  switch (key.type) {
    case KeyType::real: return out_of_range(std::get<double>(value));
    case KeyType::integer: return out_of_range(static_cast<double>(std::get<std::int64_t>(value)));
    case KeyType::integer_array:
      for (const auto element : std::get<std::vector<std::int64_t>>(value))
        if (auto message = out_of_range(static_cast<double>(element))) return message;
      return std::nullopt;
    case KeyType::enumeration: {
      const auto& name = std::get<std::string>(value);
      if (std::find(key.choices.begin(), key.choices.end(), name) != key.choices.end()) return std::nullopt;
      return fmt::format("unknown name '{}'; allowed: {}", name, join(key.choices));
    }
    case KeyType::boolean:
    case KeyType::string:
    case KeyType::path: return std::nullopt;
  }
  return std::nullopt;
}

std::string format_key_value(const KeyValue& value) {
  struct Formatter {
    std::string operator()(double v) const { return fmt::format("{}", v); }
    std::string operator()(std::int64_t v) const { return fmt::format("{}", v); }
    std::string operator()(bool v) const { return v ? "true" : "false"; }
    std::string operator()(const std::string& v) const {
      std::string quoted = "\"";
      for (const char c : v) {
        if (c == '"' || c == '\\') quoted += '\\';
        quoted += c;
      }
      return quoted + '"';
    }
    std::string operator()(const std::vector<std::int64_t>& v) const { return fmt::format("[{}]", fmt::join(v, ", ")); }
  };
  return std::visit(Formatter{}, value);
}

std::string scene_schema_markdown() {
  std::string out =
      "| key | type | default | allowed | meaning |\n"
      "|-----|------|---------|---------|---------|\n";
  const auto cell = [](std::string_view text) {  // a '|' inside a cell would end it
    std::string escaped;
    for (const char c : text) escaped += c == '|' ? std::string("\\|") : std::string(1, c);
    return escaped;
  };
  for (const auto& k : scene_schema())
    out += fmt::format("| `{}` | {} | `{}` | {} | {} |\n", k.key, k.type_name(), format_key_value(k.default_value()),
                       cell(k.allowed_text()), cell(k.meaning));
  return out;
}

}  // namespace granseg
