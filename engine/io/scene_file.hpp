// Reading a scene: a TOML file plus "dotted.key=value" overrides from --set,
// checked key by key against the scene schema (io/scene_schema.hpp) and then
// across keys. Every problem is an InputError naming the file (or "--set"),
// the key and what would be accepted.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "scene/description.hpp"

namespace granseg {

// Reads the file, then applies the overrides in order (a later one wins).
// A relative initial.lammps_data in the file is taken relative to the file's
// folder; one given by --set is relative to the working directory.
SceneDescription load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

// As load_scene, from text; source_name is used in messages and as the file
// whose folder relative paths start from.
SceneDescription parse_scene(std::string_view toml_text, const std::string& source_name,
                             const std::vector<std::string>& overrides = {});

// The checks parse_scene makes, for a scene built in code: every key in its
// range, then the cross-key rules. Blames scene.source.
void check_scene(const SceneDescription& scene);

// Every schema key with the value the engine will use ("-1 = default" keys
// resolved where the scene alone decides them), nested by table.
nlohmann::json resolved_scene_json(const SceneDescription& scene);

// A resolved scene (as resolved_scene_json gives it, e.g. summary.json's
// "scene") written back as scene-file text after `header` (comment lines):
// parse_scene reads it back to the same scene.
std::string scene_file_text(const nlohmann::json& resolved, const std::string& header);

}  // namespace granseg
