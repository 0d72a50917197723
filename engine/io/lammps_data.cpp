#include "io/lammps_data.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <type_traits>
#include <unordered_map>

#include <fmt/format.h>

#include "io/atomic_file.hpp"
#include <fmt/ranges.h>

#include "io/input_error.hpp"

namespace granseg {
namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> tokens;
  while (true) {
    const auto start = s.find_first_not_of(" \t\r");
    if (start == std::string_view::npos) return tokens;
    const auto end = s.find_first_of(" \t\r", start);
    tokens.push_back(s.substr(start, end - start));
    if (end == std::string_view::npos) return tokens;
    s = s.substr(end);
  }
}

// The file's lines, read as they are taken with one line of look-ahead (a
// 70,000-bead file held whole would cost more memory than the DEM state);
// errors name the current line. A taken line stays valid until the next take().
class DataLines {
 public:
  explicit DataLines(const std::string& path) : path_(path), in_(path) {
    if (!in_) throw InputError(path, "", fmt::format("cannot open the LAMMPS data file: {}", std::strerror(errno)));
    read_ahead();
  }

  bool done() const { return !has_next_; }
  std::size_t line_number() const { return taken_; }  // of the line last taken, 1-based
  const std::string& take() {
    current_.swap(next_);
    ++taken_;
    read_ahead();
    return current_;
  }

  // Text before any '#' comment; a line that starts a section begins with a letter.
  std::string_view peek_content() const { return content(next_); }
  static std::string_view content(std::string_view line) { return trim(line.substr(0, line.find('#'))); }
  static bool is_section_header(std::string_view content) {
    return !content.empty() && std::isalpha(static_cast<unsigned char>(content.front()));
  }

  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(path_, "", fmt::format("line {}: {}", line_number(), message));
  }
  [[noreturn]] void fail_file(const std::string& message) const { throw InputError(path_, "", message); }

  template <class T>
  T number(std::string_view token, std::string_view what) const {
    T value{};
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (error != std::errc{} || end != token.data() + token.size())
      fail(fmt::format("{} '{}' is not a valid {}", what, token, std::is_integral_v<T> ? "integer" : "number"));
    return value;
  }

 private:
  std::string path_;
  std::ifstream in_;
  std::string current_, next_;
  bool has_next_ = false;
  std::size_t taken_ = 0;

  void read_ahead() {
    has_next_ = static_cast<bool>(std::getline(in_, next_));
    if (!has_next_ && in_.bad())
      throw InputError(path_, "", fmt::format("read error after line {}: {}", taken_, std::strerror(errno)));
  }
};

bool ends_with_words(const std::vector<std::string_view>& tokens, std::size_t values, std::string_view a,
                     std::string_view b = {}) {
  return tokens.size() == values + (b.empty() ? 1 : 2) && tokens[values] == a && (b.empty() || tokens[values + 1] == b);
}

// Header lines until the first section header. Returns the atom count.
std::int64_t read_header(DataLines& lines, LammpsData& data) {
  std::optional<std::int64_t> atoms;
  data.lo = {-0.5, -0.5, -0.5};  // LAMMPS's defaults for box lines left out
  data.hi = {0.5, 0.5, 0.5};
  static constexpr std::array<std::string_view, 3> lo_words = {"xlo", "ylo", "zlo"};
  static constexpr std::array<std::string_view, 3> hi_words = {"xhi", "yhi", "zhi"};
  while (!lines.done() && !DataLines::is_section_header(lines.peek_content())) {
    const auto tokens = split(DataLines::content(lines.take()));
    if (tokens.empty()) continue;
    if (ends_with_words(tokens, 1, "atoms")) {
      atoms = lines.number<std::int64_t>(tokens[0], "atom count");
      if (*atoms < 0) lines.fail("the atom count must not be negative");
      continue;
    }
    if (ends_with_words(tokens, 1, "atom", "types")) {
      data.atom_types = lines.number<int>(tokens[0], "atom type count");
      if (data.atom_types < 1) lines.fail("there must be at least 1 atom type");
      continue;
    }
    if (tokens.size() == 6 && tokens[3] == "xy")
      lines.fail("triclinic boxes (an 'xy xz yz' line) are not supported; the box must be orthogonal");
    bool is_box_line = false;
    for (std::size_t d = 0; d < 3; ++d) {
      if (!ends_with_words(tokens, 2, lo_words[d], hi_words[d])) continue;
      data.lo[d] = lines.number<double>(tokens[0], lo_words[d]);
      data.hi[d] = lines.number<double>(tokens[1], hi_words[d]);
      if (!(data.hi[d] > data.lo[d])) lines.fail(fmt::format("{} must be greater than {}", hi_words[d], lo_words[d]));
      is_box_line = true;
    }
    if (!is_box_line)
      lines.fail(fmt::format("unsupported header line '{}' (atom_style sphere files have atoms, atom types and "
                             "box lines)",
                             fmt::join(tokens, " ")));
  }
  if (!atoms) lines.fail_file("the header has no 'N atoms' line");
  return *atoms;
}

// The data lines of the current section, up to the next section header.
template <class Handle>
std::size_t for_each_data_line(DataLines& lines, Handle handle) {
  std::size_t count = 0;
  while (!lines.done() && !DataLines::is_section_header(lines.peek_content())) {
    const auto tokens = split(DataLines::content(lines.take()));
    if (tokens.empty()) continue;
    handle(tokens);
    ++count;
  }
  return count;
}

}  // namespace

LammpsData read_lammps_data(const std::string& path) {
  DataLines lines(path);
  if (lines.done()) throw InputError(path, "", "the LAMMPS data file is empty");
  LammpsData data;
  data.title = std::string(trim(lines.take()));
  const std::int64_t atom_count = read_header(lines, data);

  std::unordered_map<std::int64_t, std::size_t> index_of_id;
  bool has_atoms = false;
  while (!lines.done()) {
    const std::string& header = lines.take();
    const std::string_view section = DataLines::content(header);
    if (section == "Atoms") {
      const auto hash = header.find('#');
      const std::string_view style = hash == std::string::npos ? "" : trim(std::string_view(header).substr(hash + 1));
      if (!style.empty() && style != "sphere")
        lines.fail(fmt::format("atom style '{}' is not supported; granseg reads atom_style sphere", style));
      has_atoms = true;
      data.atoms.reserve(static_cast<std::size_t>(std::min<std::int64_t>(atom_count, 1 << 24)));
      for_each_data_line(lines, [&](const std::vector<std::string_view>& t) {
        if (t.size() != 7 && t.size() != 10)
          lines.fail(fmt::format("an Atoms line has 7 or 10 values (id type diameter density x y z [ix iy iz]), "
                                 "this one has {}",
                                 t.size()));
        ParticleRecord atom;
        atom.id = lines.number<std::int64_t>(t[0], "atom id");
        atom.type = lines.number<int>(t[1], "atom type");
        atom.diameter = lines.number<double>(t[2], "diameter");
        atom.density = lines.number<double>(t[3], "density");
        for (std::size_t d = 0; d < 3; ++d) atom.x[d] = lines.number<double>(t[4 + d], "coordinate");
        if (t.size() == 10)
          for (std::size_t d = 0; d < 3; ++d) atom.image[d] = lines.number<int>(t[7 + d], "image flag");
        if (atom.type < 1 || atom.type > data.atom_types)
          lines.fail(fmt::format("atom type {} is outside 1..{} (the header's atom types)", atom.type, data.atom_types));
        if (!(atom.diameter > 0) || !(atom.density > 0))
          lines.fail("diameter and density must be positive (point particles are not supported)");
        if (!index_of_id.emplace(atom.id, data.atoms.size()).second)
          lines.fail(fmt::format("atom id {} appears twice", atom.id));
        data.atoms.push_back(atom);
      });
      if (static_cast<std::int64_t>(data.atoms.size()) != atom_count)
        lines.fail(fmt::format("the Atoms section has {} atoms but the header says {}", data.atoms.size(), atom_count));
    } else if (section == "Velocities") {
      if (!has_atoms) lines.fail("the Velocities section must come after the Atoms section");
      std::vector<bool> seen(data.atoms.size(), false);
      for_each_data_line(lines, [&](const std::vector<std::string_view>& t) {
        if (t.size() != 7)
          lines.fail(fmt::format("a Velocities line has 7 values (id vx vy vz wx wy wz), this one has {}", t.size()));
        const auto id = lines.number<std::int64_t>(t[0], "atom id");
        const auto it = index_of_id.find(id);
        if (it == index_of_id.end()) lines.fail(fmt::format("velocity for atom id {}, which is not in Atoms", id));
        if (seen[it->second]) lines.fail(fmt::format("a second velocity for atom id {}", id));
        seen[it->second] = true;
        auto& atom = data.atoms[it->second];
        for (std::size_t d = 0; d < 3; ++d) {
          atom.v[d] = lines.number<double>(t[1 + d], "velocity");
          atom.omega[d] = lines.number<double>(t[4 + d], "angular velocity");
        }
      });
      if (std::find(seen.begin(), seen.end(), false) != seen.end())
        lines.fail("the Velocities section does not list every atom");
      data.has_velocities = true;
    } else {
      for_each_data_line(lines, [](const std::vector<std::string_view>&) {});  // a section granseg does not use
    }
  }
  if (!has_atoms && atom_count > 0)
    lines.fail_file(fmt::format("the header says {} atoms but there is no Atoms section", atom_count));
  return data;
}

void write_lammps_data(const std::string& path, const LammpsData& data) {
  write_atomically(path, [&](std::FILE* out) {
    std::string title = data.title.empty() ? "LAMMPS data file written by granseg" : data.title;
    std::replace(title.begin(), title.end(), '\n', ' ');  // the title is one line
    fmt::print(out, "{}\n\n{} atoms\n{} atom types\n\n", title, data.atoms.size(), data.atom_types);
    static constexpr std::array<std::string_view, 3> axes = {"x", "y", "z"};
    for (std::size_t d = 0; d < 3; ++d)
      fmt::print(out, "{:.17g} {:.17g} {}lo {}hi\n", data.lo[d], data.hi[d], axes[d], axes[d]);
    fmt::print(out, "\nAtoms # sphere\n\n");
    for (const auto& a : data.atoms)
      fmt::print(out, "{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {} {} {}\n", a.id, a.type, a.diameter, a.density,
                 a.x[0], a.x[1], a.x[2], a.image[0], a.image[1], a.image[2]);
    if (data.has_velocities) {
      fmt::print(out, "\nVelocities\n\n");
      for (const auto& a : data.atoms)
        fmt::print(out, "{} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", a.id, a.v[0], a.v[1], a.v[2],
                   a.omega[0], a.omega[1], a.omega[2]);
    }
  });
}

LammpsData tile_periodic(const LammpsData& data, int nx, int ny) {
  if (nx < 1 || ny < 1)
    throw std::invalid_argument("tile counts must be at least 1, got " + std::to_string(nx) + " x " + std::to_string(ny));
  const double lx = data.hi[0] - data.lo[0], ly = data.hi[1] - data.lo[1];
  std::int64_t max_id = 0;
  for (const auto& a : data.atoms) {
    for (int k = 0; k < 2; ++k)
      if (a.x[k] < data.lo[k] || a.x[k] >= data.hi[k])
        throw std::invalid_argument("atom " + std::to_string(a.id) + " lies outside the box along " + "xy"[k] +
                                    ": wrap it first");
    max_id = std::max(max_id, a.id);
  }
  LammpsData out = data;
  out.hi[0] = data.lo[0] + nx * lx;
  out.hi[1] = data.lo[1] + ny * ly;
  out.atoms.clear();
  out.atoms.reserve(data.atoms.size() * std::size_t(nx) * std::size_t(ny));
  for (int b = 0; b < ny; ++b)
    for (int a = 0; a < nx; ++a)
      for (ParticleRecord r : data.atoms) {
        r.x[0] += a * lx;
        r.x[1] += b * ly;
        r.id += std::int64_t(a + b * nx) * max_id;
        r.image = {};
        out.atoms.push_back(r);
      }
  return out;
}

}  // namespace granseg
