// Checkpoints: the header of a scene's state archive, the check that a resumed
// run has the scene it was started with, and checkpoint files on disk.
//
// A scene's archive (core/archive.hpp) begins with this header:
//   "GRANSEGCKPT"          11 bytes, the magic
//   u32 format version     checkpoint_format_version
//   u32 byte-order mark    0x01020304 as written by this machine
//   i32 dimension, i32 normal model (0 constant_collision_time,
//   1 constant_stiffness), i32 friction (0 or 1)
//   string scene type      "incline"
//   string resolved scene  the JSON of resolved_scene_json(), compact
//   u64 flow step, u64 flow steps planned, f64 flow time
//   u32 stage              0 flow, 1 settling (from version 4; before, flow)
// then the scene's own sections (scene/flow_scene.hpp: the scene's, e.g.
// "Incline", "DemSystem", "end"), each a tagged run of values, arrays
// length-prefixed. A settling checkpoint has flow step 0 and the settling's
// clock as its time.
//
// A checkpoint file is that archive, then the driver's JSON (the command
// line keeps the snapshot list there), then a 32-byte trailer:
//   u64 archive length, u64 driver length, u64 checksum (combined_checksum
//   of the archive and the driver text), "GSCKEND\n"
// It is written to PATH.tmp, fsync'ed, renamed over PATH and the folder
// fsync'ed, so a kill at any moment leaves the previous checkpoint whole.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "core/archive.hpp"
#include "scene/description.hpp"
#include "scene/run_output.hpp"

namespace granseg {

// 2: energy audit; 3: the flow's largest contact overlap (a version 2
// checkpoint still resumes, its overlap tracked from the resume on);
// 4: the stage, so that settling is checkpointed too.
inline constexpr std::uint32_t checkpoint_format_version = 4;
inline constexpr std::uint32_t oldest_resumable_checkpoint_version = 2;

struct CheckpointHeader {
  std::uint32_t version = checkpoint_format_version;
  std::int32_t dimension = 0;
  std::int32_t normal_model = 0;  // 0 constant_collision_time, 1 constant_stiffness
  std::int32_t friction = 0;
  std::string scene_type;          // "incline"
  std::string scene_json;          // resolved scene, compact JSON
  std::uint64_t flow_step = 0;     // flow steps done when it was written
  std::uint64_t flow_steps = 0;    // flow steps planned
  double flow_time = 0;            // simulated flow time [s]; while settling, the settling's clock
  CheckpointStage stage = CheckpointStage::flow;
};

// The header for a scene about to be saved (version, flags and scene JSON
// filled in; steps and time left to the caller).
CheckpointHeader checkpoint_header_for(const SceneDescription& scene);

void write_checkpoint_header(ArchiveWriter& ar, const CheckpointHeader& header);
// Throws ArchiveError when the bytes are not a granseg checkpoint, are of
// a format version this granseg cannot read or of the other byte order, or
// are truncated.
CheckpointHeader read_checkpoint_header(ArchiveReader& ar);

// Keys that may change between a run and its resumption: they do not touch
// the results (run.progress_interval, run.checkpoint_interval; run.max_overlap,
// which only decides whether the run stops), or only at round-off
// (run.threads: a long run can move to more cores; integration.skin: the
// pairs listed, not the contacts; from then on it differs at round-off from
// one that kept its thread count and skin).
bool key_may_change_on_resume(std::string_view dotted_key);

struct SceneDifference {
  std::string key;         // dotted key, the first in schema order
  std::string here;        // its value in the scene given now (JSON)
  std::string checkpoint;  // its value in the checkpoint (JSON; "missing" if absent)
};
// The first schema key whose resolved value differs (paths compared after
// making them canonical), ignoring key_may_change_on_resume keys. A key
// missing from the checkpoint (added to the schema since) counts as its
// default there.
std::optional<SceneDifference> first_scene_difference(const nlohmann::json& here, const nlohmann::json& checkpoint);

// The keys that a resume changed (those that may: key_may_change_on_resume,
// and run.duration), as {"dotted.key": {"checkpoint": value, "now": value}}.
nlohmann::json keys_changed_on_resume(const nlohmann::json& here, const nlohmann::json& checkpoint);

// Throws InputError(source, key, ...) when the scene is not the checkpoint's
// (the first differing key), or its type, dimension or model flags differ.
// run.duration alone may differ, as long as it does not end the run before
// the checkpoint's flow step: a run is extended by resuming it with a longer
// one (bitwise the run that had the longer duration from the start).
void check_checkpoint_scene(const SceneDescription& scene, const CheckpointHeader& header, const std::string& source);

// Files. write_checkpoint_file throws std::runtime_error on I/O failure;
// read_checkpoint_file throws InputError(path, "", why) for a file that is
// missing, truncated, corrupt (checksum), not a checkpoint or of another
// format version.
void write_checkpoint_file(const std::string& path, std::span<const std::byte> archive, const nlohmann::json& driver);

struct CheckpointFile {
  ByteBuffer archive;
  nlohmann::json driver;
  CheckpointHeader header;
};
CheckpointFile read_checkpoint_file(const std::string& path);

// The checksum of the trailer (a word-wise multiply-xor hash; detects
// corruption, not tampering).
std::uint64_t checkpoint_checksum(std::span<const std::byte> bytes);
std::uint64_t combined_checksum(std::span<const std::byte> archive, std::span<const std::byte> driver);

}  // namespace granseg
