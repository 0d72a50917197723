#define BOOST_TEST_MODULE scene_file
#include <boost/test/unit_test.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include <fmt/format.h>

#include "io/input_error.hpp"
#include "io/scene_file.hpp"
#include "io/scene_schema.hpp"
#include "io/sweep_file.hpp"

using namespace granseg;
namespace fs = std::filesystem;

namespace {

SceneDescription parse(std::string_view text, const std::vector<std::string>& overrides = {}) {
  return parse_scene(text, "scene.toml", overrides);
}

template <class F>
InputError expect_input_error(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    BOOST_TEST_MESSAGE(e.what());
    return e;
  }
  BOOST_FAIL("expected an InputError");
  throw std::logic_error("BOOST_FAIL returned");
}

bool has(const InputError& e, std::string_view part) {
  const bool found = std::string_view(e.what()).find(part) != std::string_view::npos;
  if (!found) BOOST_TEST_MESSAGE("'" << part << "' not in: " << e.what());
  return found;
}

// A valid value for the key that differs from its default.
KeyValue other_value(const SchemaKey& key) {
  const KeyValue default_value = key.default_value();
  switch (key.type) {
    case KeyType::real:
    case KeyType::integer: {
      const Range& r = key.range;
      const bool bounded = std::isfinite(r.hi);
      for (const double fraction : {0.25, 0.75}) {
        double v = bounded ? r.lo + fraction * (r.hi - r.lo) : r.lo + 4 * fraction + 0.5;
        if (key.type == KeyType::integer) {
          const KeyValue candidate = static_cast<std::int64_t>(std::floor(v));
          if (r.contains(std::floor(v)) && candidate != default_value) return candidate;
        } else if (r.contains(v) && KeyValue(v) != default_value) {
          return v;
        }
      }
      break;
    }
    case KeyType::boolean: return !std::get<bool>(default_value);
    case KeyType::string:
    case KeyType::path: return std::string("some/start.data");
    case KeyType::enumeration:
      for (const auto choice : key.choices)
        if (KeyValue(std::string(choice)) != default_value) return std::string(choice);
      break;
    case KeyType::integer_array: return std::vector<std::int64_t>{1, 3};
  }
  throw std::logic_error("no other value for " + std::string(key.key));
}

// As typed after --set key=
std::string override_text(const KeyValue& value) {
  if (const auto* s = std::get_if<std::string>(&value)) return *s;
  return format_key_value(value);
}

// Room for every generated value in the cross-key rules (tracer size, frozen types).
const std::vector<std::string> roomy = {"incline.length=10000", "incline.width=10000", "initial.lammps_data=a.data"};

struct TempDir {
  fs::path path = fs::temp_directory_path() / fmt::format("granseg_scene_{}", std::random_device{}());
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

}  // namespace

BOOST_AUTO_TEST_CASE(empty_file_gives_the_defaults) {
  const auto scene = parse("");
  BOOST_TEST(scene.source == "scene.toml");
  for (const auto& key : scene_schema()) BOOST_TEST((key.get(scene) == key.default_value()), key.key);
}

BOOST_AUTO_TEST_CASE(resolved_json_has_every_key_and_resolves_the_stiffness_ratio) {
  const auto json = resolved_scene_json(parse(""));
  std::size_t leaves = 0;
  for (const auto& [table, entries] : json.items()) leaves += entries.size();
  BOOST_TEST(leaves == scene_schema().size());
  BOOST_TEST(json["contact"]["stiffness_ratio"].get<double>() == 2.0 / 7.0);
  BOOST_TEST(json["scene"]["type"] == "incline");
  BOOST_TEST(json["scene"]["size_ratio"].get<double>() == 8.0);
  BOOST_TEST(json["integration"]["steps_per_collision"] == 50);
  BOOST_TEST(resolved_scene_json(parse("[scene]\ndimension = 2"))["contact"]["stiffness_ratio"].get<double>() ==
             1.0 / 3.0);
}

BOOST_AUTO_TEST_CASE(resolved_json_read_back_as_toml_gives_the_same_scene) {
  auto original = roomy;
  for (const auto& key : scene_schema())  // beads.diameter follows from tracers.diameter, set here
    if (key.key != "beads.diameter") original.push_back(std::string(key.key) + "=" + override_text(other_value(key)));
  const auto json = resolved_scene_json(parse("", original));
  std::string toml;
  for (const auto& [table, entries] : json.items()) {
    toml += "[" + table + "]\n";
    for (const auto& [name, value] : entries.items()) toml += name + " = " + value.dump() + "\n";
  }
  BOOST_TEST(resolved_scene_json(parse(toml)) == json);
}

BOOST_AUTO_TEST_CASE(every_key_can_be_set_in_the_file_and_by_override) {
  for (const auto& key : scene_schema()) {
    const KeyValue value = other_value(key);
    auto overrides = roomy;
    overrides.push_back(std::string(key.key) + "=" + override_text(value));
    BOOST_TEST((key.get(parse("", overrides)) == value), "--set " << overrides.back());

    const std::string toml = fmt::format("[{}]\n{} = {}\n", key.table(), key.name(), format_key_value(value));
    std::vector<std::string> others;  // an override of the same key would win over the file
    for (const auto& o : roomy)
      if (!o.starts_with(std::string(key.key) + "=")) others.push_back(o);
    BOOST_TEST((key.get(parse(toml, others)) == value), toml);
  }
}

BOOST_AUTO_TEST_CASE(override_values_parse_per_type) {
  const auto base = std::vector<std::string>{"initial.lammps_data=a.data"};
  auto with = [&](std::string o) {
    auto all = base;
    all.push_back(std::move(o));
    return parse("", all);
  };
  BOOST_TEST((with("initial.frozen_types=1,2").initial.frozen_types == std::vector<int>{1, 2}));
  BOOST_TEST((with("initial.frozen_types=[3, 4]").initial.frozen_types == std::vector<int>{3, 4}));
  BOOST_TEST(with("initial.frozen_types=[]").initial.frozen_types.empty());
  BOOST_TEST(with("collision.second_is_wall=true").collision.second_is_wall);
  BOOST_TEST(with(" contact.restitution = 0.5 ").contact.restitution == 0.5);
  BOOST_TEST(with("incline.beads=1e6").incline.beads == 1000000);
  BOOST_TEST((with("scene.type=\"binary_collision\"").type == SceneType::binary_collision));
  BOOST_TEST((parse("", {"contact.friction=0.3", "contact.friction=0.4"}).contact.friction == 0.4));  // last wins
}

BOOST_AUTO_TEST_CASE(an_integer_is_accepted_for_a_number_and_an_integral_number_for_an_integer) {
  const auto scene = parse("[contact]\nrestitution = 1\n[incline]\nbeads = 2e4\n");
  BOOST_TEST(scene.contact.restitution == 1.0);
  BOOST_TEST(scene.incline.beads == 20000);
}

BOOST_AUTO_TEST_CASE(toml_syntax_error_names_line_and_column) {
  const auto e = expect_input_error([] { parse("[scene]\nslope_deg = = 3\n"); });
  BOOST_TEST(e.file == "scene.toml");
  BOOST_TEST(e.key.empty());
  BOOST_TEST(has(e, "scene.toml: TOML syntax error at line 2, column"));
}

BOOST_AUTO_TEST_CASE(unknown_key_suggests_the_closest) {
  auto e = expect_input_error([] { parse("[contact]\nrestitusion = 0.5\n"); });
  BOOST_TEST(e.key == "contact.restitusion");
  BOOST_TEST(has(e, "scene.toml: key 'contact.restitusion': unknown key (line 2); did you mean "
                    "'contact.restitution'? `granseg keys` lists every key"));

  e = expect_input_error([] { parse("[scene]\nrestitution = 0.5\n"); });  // right name, wrong table
  BOOST_TEST(has(e, "did you mean 'contact.restitution'?"));

  e = expect_input_error([] { parse("slope_deg = 30\n"); });  // outside any table
  BOOST_TEST(e.key == "slope_deg");
  BOOST_TEST(has(e, "did you mean 'scene.slope_deg'?"));

  e = expect_input_error([] { parse("[run]\nzzzzzzzzzz = 1\n"); });
  BOOST_TEST(std::string(e.what()).find("did you mean") == std::string::npos);
}

BOOST_AUTO_TEST_CASE(unknown_table_lists_the_known_ones) {
  auto e = expect_input_error([] { parse("[contcat]\nfriction = 0.5\n"); });
  BOOST_TEST(e.file == "scene.toml");
  BOOST_TEST(has(e, "unknown table [contcat] (line 1); did you mean [contact]?"));
  BOOST_TEST(has(e, "known tables: scene, contact, integration"));

  e = expect_input_error([] { parse("contact = 3\n"); });
  BOOST_TEST(e.key == "contact");
  BOOST_TEST(has(e, "expected a table [contact], got the integer 3"));
}

BOOST_AUTO_TEST_CASE(wrong_type_names_the_expected_type_and_range) {
  auto e = expect_input_error([] { parse("[contact]\nrestitution = \"high\"\n"); });
  BOOST_TEST(e.key == "contact.restitution");
  BOOST_TEST(has(e, "scene.toml: key 'contact.restitution': expected a number in (0, 1], got the string \"high\" "
                    "(line 2)"));

  e = expect_input_error([] { parse("[integration]\nsteps_per_collision = 20.5\n"); });
  BOOST_TEST(has(e, "expected an integer in [10, 100000], got the number 20.5"));

  e = expect_input_error([] { parse("[collision]\nsecond_is_wall = 1\n"); });
  BOOST_TEST(has(e, "expected true or false, got the integer 1"));

  e = expect_input_error([] { parse("[initial]\nlammps_data = \"a\"\nfrozen_types = [1, \"2\"]\n"); });
  BOOST_TEST(e.key == "initial.frozen_types");
  BOOST_TEST(has(e, "expected an array of integers, elements in [1, inf), got an array"));
}

BOOST_AUTO_TEST_CASE(out_of_range_prints_the_allowed_interval) {
  auto e = expect_input_error([] { parse("[contact]\nrestitution = 1.5\n"); });
  BOOST_TEST(has(e, "scene.toml: key 'contact.restitution': 1.5 is out of range; allowed (0, 1] (line 2)"));

  e = expect_input_error([] { parse("[integration]\nsteps_per_collision = 5\n"); });
  BOOST_TEST(has(e, "5 is out of range; allowed [10, 100000]"));
  BOOST_TEST(has(e, "[10, 100000]: below 10 steps per contact, velocity Verlet's error on the restitution "
                    "coefficient exceeds ~1% and the scheme nears its stability limit (line 2)"));

  e = expect_input_error([] { parse("[scene]\nslope_deg = 60\n"); });
  BOOST_TEST(has(e, "allowed [0, 60)"));

  e = expect_input_error([] { parse("[contact]\nstiffness_ratio = -0.5\n"); });
  BOOST_TEST(has(e, "allowed [0, 1] or -1 (2/7 in 3D, 1/3 in 2D)"));
  BOOST_TEST(parse("[contact]\nstiffness_ratio = -1\n").contact.stiffness_ratio == -1.0);

  e = expect_input_error([] { parse("[material]\ndensity = inf\n"); });
  BOOST_TEST(has(e, "allowed (0, inf)"));

  e = expect_input_error([] { parse("[initial]\nlammps_data = \"a\"\nfrozen_types = [1, 0]\n"); });
  BOOST_TEST(has(e, "0 is out of range; allowed elements in [1, inf)"));
}

BOOST_AUTO_TEST_CASE(bad_enum_name_lists_the_allowed_names) {
  const auto e = expect_input_error([] { parse("[contact]\nmodel = \"hertz\"\n"); });
  BOOST_TEST(e.key == "contact.model");
  BOOST_TEST(has(e, "unknown name 'hertz'; allowed: constant_collision_time, constant_stiffness"));
}

BOOST_AUTO_TEST_CASE(override_errors_name_set_and_the_key) {
  auto e = expect_input_error([] { parse("", {"contact.restitution"}); });
  BOOST_TEST(e.file == "--set");
  BOOST_TEST(has(e, "--set: malformed override 'contact.restitution'; expected dotted.key=value"));

  e = expect_input_error([] { parse("", {"=0.5"}); });
  BOOST_TEST(has(e, "malformed override"));

  e = expect_input_error([] { parse("", {"contact.restitusion=0.5"}); });
  BOOST_TEST(e.file == "--set");
  BOOST_TEST(e.key == "contact.restitusion");
  BOOST_TEST(has(e, "did you mean 'contact.restitution'?"));

  e = expect_input_error([] { parse("", {"contact.restitution=abc"}); });
  BOOST_TEST(has(e, "--set: key 'contact.restitution': expected a number in (0, 1], got 'abc'"));

  e = expect_input_error([] { parse("", {"contact.restitution=2"}); });
  BOOST_TEST(has(e, "--set: key 'contact.restitution': 2 is out of range; allowed (0, 1]"));

  e = expect_input_error([] { parse("", {"collision.second_is_wall=yes"}); });
  BOOST_TEST(has(e, "expected true or false, got 'yes'"));

  e = expect_input_error([] { parse("", {"initial.lammps_data=a", "initial.frozen_types=1,,2"}); });
  BOOST_TEST(has(e, "expected an array of integers"));

  e = expect_input_error([] { parse("", {"tracers.release=top"}); });
  BOOST_TEST(has(e, "unknown name 'top'; allowed: surface, bottom, random"));
}

// The pair list pairs a bead with the nearest image of another: one tracer
// must leave its contact with a small bead within half the periodic extent
// (d_t < L - 1.05 d - 2 x 0.1 d skin), several tracers their mutual contact
// (d_t < L/2 - 0.1 d).
BOOST_AUTO_TEST_CASE(tracer_must_fit_the_periodic_extents) {
  auto e = expect_input_error([] { parse("[scene]\nsize_ratio = 19\n[incline]\nlength = 30\nwidth = 20\n"); });
  BOOST_TEST(e.file == "scene.toml");
  BOOST_TEST(e.key == "scene.size_ratio");
  BOOST_TEST(has(e, "incline.width = 20 d"));
  BOOST_TEST(has(e, "allowed (0, 18.75)"));

  e = expect_input_error([] { parse("[incline]\nlength = 9\n"); });  // the default ratio 8 no longer fits
  BOOST_TEST(has(e, "incline.length = 9 d"));
  BOOST_TEST(has(e, "allowed (0, 7.75)"));

  e = expect_input_error([] { parse("[tracers]\ncount = 2\n[scene]\nsize_ratio = 10\n"); });  // 20 d: 9.9 for two
  BOOST_TEST(has(e, "a tracer-tracer contact"));
  BOOST_TEST(has(e, "allowed (0, 9.9)"));

  e = expect_input_error([] { parse("[incline]\nlength = 30\nwidth = 30\n", {"scene.size_ratio=29"}); });
  BOOST_TEST(e.file == "--set");  // blames where the ratio came from

  BOOST_TEST(parse("[scene]\nsize_ratio = 12\n").tracers.size_ratio == 12);  // the paper's largest on 20 d x 20 d
  BOOST_TEST(parse("[scene]\nsize_ratio = 18.7\n").tracers.size_ratio == 18.7);
  BOOST_TEST(parse("[scene]\ndimension = 2\nsize_ratio = 12\n[incline]\nlength = 30\nwidth = 2\n").dimension == 2);
  BOOST_TEST(parse("[scene]\ntype = \"binary_collision\"\nsize_ratio = 50\n").tracers.size_ratio == 50);
  BOOST_TEST(parse("[scene]\nsize_ratio = 50\n[tracers]\ncount = 0\n").tracers.count == 0);  // no tracer, no rule
}

BOOST_AUTO_TEST_CASE(hybrid_drum_needs_three_wide_beads_along_its_axis) {
  const std::string drum = "[scene]\ntype = \"tumbler\"\ndimension = 3\n[tracers]\ncount = 0\n[tumbler]\nfill = \"hybrid\"\n";
  auto e = expect_input_error([&] { parse(drum + "axial_length = 3\n"); });
  BOOST_TEST(e.key == "tumbler.axial_length");
  BOOST_TEST(has(e, "3 d (3 wall rings) is too short"));
  BOOST_TEST(has(e, "allowed [4, 1000]"));
  BOOST_TEST(parse(drum + "axial_length = 4\n").tumbler.axial_length == 4);
  // Wider beads need more rings: 3 x 1.4 d.
  e = expect_input_error([&] { parse(drum + "axial_length = 4\n[beads]\npolydispersity = 0.4\n"); });
  BOOST_TEST(has(e, "allowed [5, 1000]"));
  const std::string dem_drum = "[scene]\ntype = \"tumbler\"\ndimension = 3\n[tracers]\ncount = 0\n[tumbler]\n";
  BOOST_TEST(parse(dem_drum + "axial_length = 3\n").tumbler.axial_length == 3);  // the DEM fill has no such limit
}

BOOST_AUTO_TEST_CASE(tracer_diameter_sets_the_bead_diameter_through_the_size_ratio) {
  const std::string tumbler = "[scene]\ntype = \"tumbler\"\ndimension = 2\nsize_ratio = 4\n[tracers]\ndiameter = 0.003\n";
  BOOST_TEST(parse(tumbler).beads.diameter == 0.00075);
  BOOST_TEST(parse(tumbler, {"scene.size_ratio=16"}).beads.diameter == 0.0001875);
  BOOST_TEST(parse(tumbler, {"beads.diameter=0.00075"}).beads.diameter == 0.00075);  // agrees: accepted
  auto e = expect_input_error([&] { parse(tumbler, {"beads.diameter=0.001"}); });
  BOOST_TEST(e.key == "beads.diameter");
  BOOST_TEST(e.file == "--set");
  BOOST_TEST(has(e, "disagrees with tracers.diameter / scene.size_ratio = 0.003 / 4 = 0.00075 m"));
  e = expect_input_error([&] { parse("[tracers]\ndiameter = 0.9\n", {"scene.size_ratio=0.5"}); });
  BOOST_TEST(e.key == "tracers.diameter");
  BOOST_TEST(has(e, "beads.diameter allowed (0, 1] m"));
  SceneDescription built = parse(tumbler);  // in code, beads.diameter must already agree
  built.source = "built-in";
  check_scene(built);
  built.tracers.size_ratio = 8;
  e = expect_input_error([&] { check_scene(built); });
  BOOST_TEST(e.key == "beads.diameter");
}

BOOST_AUTO_TEST_CASE(sample_interval_must_cover_a_time_step) {
  const auto e = expect_input_error([] { parse("[run]\nsample_interval = 1e-7\n"); });
  BOOST_TEST(e.key == "run.sample_interval");
  BOOST_TEST(has(e, "shorter than the time step 2e-06 s"));
  BOOST_TEST(parse("[run]\nsample_interval = 2e-6\n").run.sample_interval == 2e-6);
}

BOOST_AUTO_TEST_CASE(atom_types_need_a_lammps_data_file) {
  auto e = expect_input_error([] { parse("[initial]\nfrozen_types = [2]\n"); });
  BOOST_TEST(e.key == "initial.frozen_types");
  BOOST_TEST(has(e, "scene.toml: key 'initial.frozen_types': atom types refer to a LAMMPS data file, but "
                    "initial.lammps_data is empty"));
  e = expect_input_error([] { parse("", {"initial.tracer_types=3"}); });
  BOOST_TEST(e.file == "--set");
  BOOST_TEST(e.key == "initial.tracer_types");
}

BOOST_AUTO_TEST_CASE(lammps_data_path_is_relative_to_the_scene_folder) {
  TempDir dir;
  const fs::path scene_path = dir.path / "scenes" / "flow.toml";
  fs::create_directories(scene_path.parent_path());
  std::ofstream(scene_path) << "[initial]\nlammps_data = \"../start/bed.data\"\nfrozen_types = [2]\n";

  auto scene = load_scene(scene_path.string(), {});
  BOOST_TEST(scene.source == scene_path.string());
  BOOST_TEST(scene.initial.lammps_data == (dir.path / "start" / "bed.data").string());
  BOOST_TEST((scene.initial.frozen_types == std::vector<int>{2}));

  scene = load_scene(scene_path.string(), {"initial.lammps_data=here.data"});  // --set: relative to the cwd
  BOOST_TEST(scene.initial.lammps_data == "here.data");

  std::ofstream(scene_path) << "[initial]\nlammps_data = \"/abs/bed.data\"\n";
  BOOST_TEST(load_scene(scene_path.string(), {}).initial.lammps_data == "/abs/bed.data");
}

BOOST_AUTO_TEST_CASE(missing_scene_file_is_an_input_error) {
  const auto e = expect_input_error([] { load_scene("/nonexistent/scene.toml", {}); });
  BOOST_TEST(e.file == "/nonexistent/scene.toml");
  BOOST_TEST(has(e, "cannot open the scene file"));
}

BOOST_AUTO_TEST_CASE(check_scene_applies_the_same_rules_to_a_scene_built_in_code) {
  SceneDescription scene;
  scene.source = "built-in";
  check_scene(scene);
  scene.contact.restitution = 2;
  auto e = expect_input_error([&] { check_scene(scene); });
  BOOST_TEST(has(e, "built-in: key 'contact.restitution': 2 is out of range; allowed (0, 1]"));
  scene.contact.restitution = 0.9;
  scene.incline.length = 9;
  e = expect_input_error([&] { check_scene(scene); });
  BOOST_TEST(e.key == "scene.size_ratio");
}

BOOST_AUTO_TEST_CASE(every_shipped_scene_and_sweep_case_parses) {
  std::size_t scenes = 0, cases = 0;
  for (const auto& entry : fs::recursive_directory_iterator(GRANSEG_EXPERIMENTS_DIR)) {
    if (entry.path().extension() != ".toml") continue;
    const std::string path = entry.path().string();
    const auto folder = entry.path().parent_path().filename();
    if (folder == "sweeps" || folder == "studies") {  // a figure's sweep, or a study of the numerics
      const Sweep sweep = load_sweep(path);
      for (const auto& c : sweep.cases) {
        try {
          load_scene(sweep.scene, c.sets);
        } catch (const InputError& e) {
          BOOST_ERROR(path << ", case " << c.name << ": " << e.what());
        }
        ++cases;
      }
    } else {
      try {
        load_scene(path);
      } catch (const InputError& e) {
        BOOST_ERROR(e.what());
      }
      ++scenes;
    }
  }
  BOOST_TEST(scenes >= 20);
  BOOST_TEST(cases >= 20);
}

BOOST_AUTO_TEST_CASE(markdown_lists_every_key) {
  const std::string md = scene_schema_markdown();
  BOOST_TEST(md.find("| key | type | default | allowed | meaning |") == 0u);
  for (const auto& key : scene_schema()) BOOST_TEST(md.find("| `" + std::string(key.key) + "` |") != std::string::npos);
  BOOST_TEST(md.find("| `integration.steps_per_collision` | integer | `50` | [10, 100000] |") != std::string::npos);
  BOOST_TEST(md.find("2\\|ln e\\|/t_c") != std::string::npos);  // a '|' escaped inside a cell
}

BOOST_AUTO_TEST_CASE(input_error_message_format) {
  BOOST_TEST(std::string(InputError("a.toml", "run.seed", "bad").what()) == "a.toml: key 'run.seed': bad");
  BOOST_TEST(std::string(InputError("a.toml", "", "bad").what()) == "a.toml: bad");
}
