#include "io/checkpoint.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <fcntl.h>
#include <unistd.h>

#include <fmt/format.h>

#include "io/input_error.hpp"
#include "io/scene_file.hpp"
#include "io/scene_schema.hpp"

namespace granseg {
namespace {

constexpr char magic[] = "GRANSEGCKPT";  // written without its terminating NUL
constexpr std::size_t magic_size = sizeof(magic) - 1;
constexpr std::uint32_t byte_order_mark = 0x01020304u;
constexpr char end_marker[] = "GSCKEND\n";
constexpr std::size_t end_marker_size = sizeof(end_marker) - 1;
constexpr std::size_t trailer_size = 3 * sizeof(std::uint64_t) + end_marker_size;

std::string value_text(const nlohmann::json* v) { return v ? v->dump() : std::string("missing"); }

const nlohmann::json* lookup(const nlohmann::json& doc, std::string_view table, std::string_view name) {
  if (!doc.is_object()) return nullptr;
  const auto t = doc.find(std::string(table));
  if (t == doc.end() || !t->is_object()) return nullptr;
  const auto v = t->find(std::string(name));
  return v == t->end() ? nullptr : &*v;
}

bool same_path(const nlohmann::json& a, const nlohmann::json& b) {
  if (!a.is_string() || !b.is_string()) return a == b;
  const std::string pa = a.get<std::string>(), pb = b.get<std::string>();
  if (pa.empty() || pb.empty()) return pa == pb;
  std::error_code ea, eb;
  const auto ca = std::filesystem::weakly_canonical(pa, ea), cb = std::filesystem::weakly_canonical(pb, eb);
  return ea || eb ? pa == pb : ca == cb;
}

void put_u64(ByteBuffer& out, std::uint64_t v) {
  const auto* b = reinterpret_cast<const std::byte*>(&v);
  out.insert(out.end(), b, b + sizeof v);
}

std::uint64_t get_u64(std::span<const std::byte> bytes, std::size_t at) {
  std::uint64_t v;
  std::memcpy(&v, bytes.data() + at, sizeof v);
  return v;
}

void write_all(int fd, const std::byte* data, std::size_t n, const std::string& path) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(fmt::format("cannot write {}: {}", path, std::strerror(errno)));
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
}

}  // namespace

// Of the archive and the driver text, each hashed on its own (no copy).
std::uint64_t combined_checksum(std::span<const std::byte> archive, std::span<const std::byte> driver) {
  const std::uint64_t a = checkpoint_checksum(archive), b = checkpoint_checksum(driver);
  return a ^ (b + 0x9e3779b97f4a7c15ull + (a << 6) + (a >> 2));
}

CheckpointHeader checkpoint_header_for(const SceneDescription& scene) {
  CheckpointHeader h;
  h.dimension = scene.dimension;
  h.normal_model = scene.contact.model == NormalModel::constant_collision_time ? 0 : 1;
  h.friction = scene.contact.friction > 0.0 ? 1 : 0;
  h.scene_type = scene.type == SceneType::incline ? "incline"
                 : scene.type == SceneType::tumbler ? "tumbler"
                                                    : "binary_collision";
  h.scene_json = resolved_scene_json(scene).dump();
  return h;
}

void write_checkpoint_header(ArchiveWriter& ar, const CheckpointHeader& h) {
  ar.raw(magic, magic_size);
  ar(h.version, byte_order_mark, h.dimension, h.normal_model, h.friction, h.scene_type, h.scene_json, h.flow_step,
     h.flow_steps, h.flow_time, static_cast<std::uint32_t>(h.stage));
}

CheckpointHeader read_checkpoint_header(ArchiveReader& ar) {
  char m[magic_size];
  try {
    ar.raw(m, magic_size);
  } catch (const ArchiveError&) {
    throw ArchiveError("not a granseg checkpoint (too short for its magic)");
  }
  if (std::memcmp(m, magic, magic_size) != 0) throw ArchiveError("not a granseg checkpoint (no GRANSEGCKPT magic)");
  CheckpointHeader h;
  std::uint32_t bom = 0;
  ar(h.version, bom);
  if (h.version < oldest_resumable_checkpoint_version || h.version > checkpoint_format_version)
    throw ArchiveError(fmt::format("checkpoint format version {}; this granseg reads versions {} to {}", h.version,
                                   oldest_resumable_checkpoint_version, checkpoint_format_version));
  if (bom != byte_order_mark) throw ArchiveError("checkpoint written on a machine of the other byte order");
  ar(h.dimension, h.normal_model, h.friction, h.scene_type, h.scene_json, h.flow_step, h.flow_steps, h.flow_time);
  if (h.version >= 4) {
    std::uint32_t stage = 0;
    ar(stage);
    if (stage > static_cast<std::uint32_t>(CheckpointStage::settling))
      throw ArchiveError(fmt::format("checkpoint of unknown stage {}", stage));
    h.stage = static_cast<CheckpointStage>(stage);
  }
  return h;
}

bool key_may_change_on_resume(std::string_view dotted_key) {
  return dotted_key == "run.progress_interval" || dotted_key == "run.checkpoint_interval" ||
         dotted_key == "run.threads" || dotted_key == "run.max_overlap" || dotted_key == "integration.skin";
}

std::optional<SceneDifference> first_scene_difference(const nlohmann::json& here, const nlohmann::json& checkpoint) {
  // A key the checkpoint lacks was added to the schema after it was written;
  // a new key's default keeps the behaviour of the code before it, so the
  // checkpoint ran with the default (resolved for this scene's dimension).
  SceneDescription plain;
  if (const nlohmann::json* dim = lookup(here, "scene", "dimension"); dim && dim->is_number_integer())
    plain.dimension = dim->get<int>();
  const nlohmann::json defaults = resolved_scene_json(plain);
  const bool stamped = lookup(checkpoint, "scene", "type") != nullptr;  // a scene at all, not an empty document
  for (const auto& key : scene_schema()) {
    if (key_may_change_on_resume(key.key)) continue;
    const nlohmann::json* a = lookup(here, key.table(), key.name());
    const nlohmann::json* b = lookup(checkpoint, key.table(), key.name());
    if (!b && stamped) b = lookup(defaults, key.table(), key.name());
    const bool same = a && b && (key.type == KeyType::path ? same_path(*a, *b) : *a == *b);
    if (!same) return SceneDifference{std::string(key.key), value_text(a), value_text(b)};
  }
  return std::nullopt;
}

nlohmann::json keys_changed_on_resume(const nlohmann::json& here, const nlohmann::json& checkpoint) {
  nlohmann::json changed = nlohmann::json::object();
  for (const auto& key : scene_schema()) {
    if (!key_may_change_on_resume(key.key) && key.key != "run.duration") continue;
    const nlohmann::json* a = lookup(here, key.table(), key.name());
    const nlohmann::json* b = lookup(checkpoint, key.table(), key.name());
    if (a && b && *a == *b) continue;
    changed[std::string(key.key)] = {{"checkpoint", b ? *b : nlohmann::json(nullptr)},
                                     {"now", a ? *a : nlohmann::json(nullptr)}};
  }
  return changed;
}

void check_checkpoint_scene(const SceneDescription& scene, const CheckpointHeader& header, const std::string& source) {
  nlohmann::json stored;
  try {
    stored = nlohmann::json::parse(header.scene_json);
  } catch (const nlohmann::json::exception&) {
    throw InputError(source, "", "the checkpoint's scene is not valid JSON (the checkpoint is corrupt)");
  }
  // run.duration may grow: nothing before a run's end depends on it, so a
  // longer run is the shorter one continued (a finished run is extended so).
  nlohmann::json here = resolved_scene_json(scene);
  if (const nlohmann::json* d = lookup(stored, "run", "duration")) here["run"]["duration"] = *d;
  if (auto d = first_scene_difference(here, stored))
    throw InputError(source, d->key,
                     fmt::format("is {} here but {} in the checkpoint; a resumed run must have the scene it was "
                                 "started with (same scene file, same --set options)",
                                 d->here, d->checkpoint));
  if (scene.flow_steps() < header.flow_step)
    throw InputError(source, "run.duration",
                     fmt::format("is {} s here, but the checkpoint is at flow t = {:.6g} s (step {}): a resumed run "
                                 "can be extended, not shortened",
                                 scene.run.duration, header.flow_time, header.flow_step));
  const CheckpointHeader mine = checkpoint_header_for(scene);
  if (mine.scene_type != header.scene_type || mine.dimension != header.dimension ||
      mine.normal_model != header.normal_model || mine.friction != header.friction)
    throw InputError(source, "",
                     fmt::format("the checkpoint is of a {} {}D scene (model {}, friction {}), this scene is {} {}D "
                                 "(model {}, friction {})",
                                 header.scene_type, header.dimension, header.normal_model, header.friction,
                                 mine.scene_type, mine.dimension, mine.normal_model, mine.friction));
}

std::uint64_t checkpoint_checksum(std::span<const std::byte> bytes) {
  // Four independent multiply-xorshift lanes over 64-bit words, then the tail
  // bytes and the length; every input bit reaches every output bit.
  constexpr std::uint64_t k = 0x9e3779b97f4a7c15ull;
  std::uint64_t h[4] = {0x243f6a8885a308d3ull, 0x13198a2e03707344ull, 0xa4093822299f31d0ull, 0x082efa98ec4e6c89ull};
  auto mix = [&](std::uint64_t x, std::uint64_t w) {
    x = (x ^ w) * k;
    return x ^ (x >> 31);
  };
  const std::size_t n = bytes.size();
  std::size_t i = 0;
  for (; i + 32 <= n; i += 32)
    for (int l = 0; l < 4; ++l) h[l] = mix(h[l], get_u64(bytes, i + 8 * l));
  std::uint64_t tail = 0;
  for (std::size_t s = 0; i < n; ++i, s = (s + 8) % 64) {
    tail ^= std::uint64_t(std::to_integer<std::uint8_t>(bytes[i])) << s;
    if (s == 56) h[0] = mix(h[0], tail), tail = 0;
  }
  std::uint64_t out = mix(mix(h[0], tail), n);
  for (int l = 1; l < 4; ++l) out = mix(out, h[l]);
  return mix(out, out >> 17);
}

void write_checkpoint_file(const std::string& path, std::span<const std::byte> archive, const nlohmann::json& driver) {
  const std::string driver_text = driver.dump();
  ByteBuffer tail(reinterpret_cast<const std::byte*>(driver_text.data()),
                  reinterpret_cast<const std::byte*>(driver_text.data()) + driver_text.size());
  const std::uint64_t sum = combined_checksum(archive, tail);
  put_u64(tail, archive.size());
  put_u64(tail, driver_text.size());
  put_u64(tail, sum);
  const auto* em = reinterpret_cast<const std::byte*>(end_marker);
  tail.insert(tail.end(), em, em + end_marker_size);

  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(fmt::format("cannot write {}: {}", tmp, std::strerror(errno)));
  try {
    write_all(fd, archive.data(), archive.size(), tmp);
    write_all(fd, tail.data(), tail.size(), tmp);
    if (::fsync(fd) != 0) throw std::runtime_error(fmt::format("cannot sync {}: {}", tmp, std::strerror(errno)));
  } catch (...) {
    ::close(fd);
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  if (::close(fd) != 0) throw std::runtime_error(fmt::format("cannot write {}: {}", tmp, std::strerror(errno)));
  std::filesystem::rename(tmp, path);
  // Make the rename itself durable.
  const std::string folder = std::filesystem::path(path).parent_path().empty()
                                 ? std::string(".")
                                 : std::filesystem::path(path).parent_path().string();
  const int dfd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

CheckpointFile read_checkpoint_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", fmt::format("cannot read the checkpoint: {}", std::strerror(errno)));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::span<const std::byte> bytes(reinterpret_cast<const std::byte*>(text.data()), text.size());
  if (bytes.size() < magic_size || std::memcmp(bytes.data(), magic, magic_size) != 0)
    throw InputError(path, "", "not a granseg checkpoint (it does not begin with GRANSEGCKPT)");
  const auto truncated = [&] {
    return InputError(path, "",
                      fmt::format("the checkpoint is truncated or damaged ({} bytes, no valid end marker): "
                                  "its writing was cut short or the file was altered",
                                  bytes.size()));
  };
  if (bytes.size() < magic_size + trailer_size) throw truncated();
  const std::size_t t = bytes.size() - trailer_size;
  if (std::memcmp(bytes.data() + t + 3 * sizeof(std::uint64_t), end_marker, end_marker_size) != 0) throw truncated();
  const std::uint64_t archive_size = get_u64(bytes, t), driver_size = get_u64(bytes, t + 8), sum = get_u64(bytes, t + 16);
  if (archive_size > t || driver_size != t - archive_size) throw truncated();
  if (combined_checksum(bytes.first(archive_size), bytes.subspan(archive_size, driver_size)) != sum)
    throw InputError(path, "", "the checkpoint is corrupt (checksum mismatch): the file was altered or damaged");
  CheckpointFile out;
  out.archive.assign(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(archive_size));
  try {
    ArchiveReader ar(out.archive);
    out.header = read_checkpoint_header(ar);
    out.driver = nlohmann::json::parse(text.begin() + static_cast<std::ptrdiff_t>(archive_size), text.begin() + static_cast<std::ptrdiff_t>(t));
  } catch (const ArchiveError& e) {
    throw InputError(path, "", e.what());
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, "", fmt::format("the checkpoint is corrupt (driver section: {})", e.what()));
  }
  return out;
}

}  // namespace granseg
