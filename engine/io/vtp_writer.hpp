// ParaView snapshots: VTK XML PolyData (.vtp), one vertex per bead, with
// named per-point arrays, and the .pvd collection that makes a time series.
// The writer views the caller's arrays (no copies); they must outlive the call.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace granseg {

struct VtpArray {
  std::string name;
  int components = 1;  // 1 (scalar) or 3 (vector)
  // Float64 values (components per point, flat), Float64 3-vectors, or Int32 scalars.
  std::variant<std::span<const double>, std::span<const std::array<double, 3>>, std::span<const std::int32_t>> values;
};

VtpArray scalar_array(std::string name, std::span<const double> values);                 // e.g. "radius"
VtpArray vector_array(std::string name, std::span<const std::array<double, 3>> values);  // e.g. "velocity"
VtpArray vector_array(std::string name, std::span<const double> xyz);                    // flat x0 y0 z0 x1 ...
VtpArray int_array(std::string name, std::span<const std::int32_t> values);              // e.g. "type", "id"

// Writes ASCII PolyData with Points, Verts and the arrays as PointData.
// Every array must have one entry per point (std::invalid_argument if not).
// Writes path.tmp, then renames it over path; std::runtime_error on I/O failure.
void write_vtp(const std::string& path, std::span<const std::array<double, 3>> positions,
               const std::vector<VtpArray>& point_data);
void write_vtp(const std::string& path, std::span<const double> positions_xyz, const std::vector<VtpArray>& point_data);

// The .pvd file listing (time, .vtp) pairs, so ParaView opens the series as one.
class PvdCollection {
 public:
  explicit PvdCollection(std::string pvd_path);

  // `file` as the .pvd will name it: relative to the .pvd's folder (so the
  // results folder can be moved or renamed) or absolute.
  void add(double time, const std::string& file);
  // Rewrites the whole .pvd (atomically). Call it after each add so the
  // series stays readable if the run stops early.
  void write() const;

  const std::vector<std::pair<double, std::string>>& entries() const { return entries_; }

 private:
  std::string pvd_path_;
  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace granseg
