#include "io/vtp_writer.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <type_traits>

#include <fmt/format.h>

#include "io/atomic_file.hpp"
#include "io/markup.hpp"

namespace granseg {
namespace {

std::size_t value_count(const VtpArray& array) {
  return std::visit(
      [](const auto& values) -> std::size_t {
        using Element = typename std::decay_t<decltype(values)>::value_type;
        if constexpr (std::is_same_v<Element, std::array<double, 3>>) return 3 * values.size();
        else return values.size();
      },
      array.values);
}

// Positions reach here as a flat x0 y0 z0 x1 ... view.
void write_polydata(const std::string& path, std::span<const double> xyz, const std::vector<VtpArray>& point_data) {
  if (xyz.size() % 3 != 0) throw std::invalid_argument("write_vtp: positions hold 3 values per point");
  const std::size_t n = xyz.size() / 3;
  for (const auto& array : point_data) {
    const bool shape_ok = (array.components == 1 || array.components == 3) &&
                          (array.components == 3 || !std::holds_alternative<std::span<const std::array<double, 3>>>(array.values));
    if (!shape_ok || value_count(array) != n * array.components)
      throw std::invalid_argument(fmt::format("write_vtp: array '{}' holds {} values, {} points need {}", array.name,
                                              value_count(array), n, n * array.components));
  }

  write_atomically(path, [&](std::FILE* out) {
    fmt::print(out,
               "<?xml version=\"1.0\"?>\n"
               "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
               "  <PolyData>\n"
               "    <Piece NumberOfPoints=\"{0}\" NumberOfVerts=\"{0}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
               "NumberOfPolys=\"0\">\n"
               "      <PointData>\n",
               n);
    for (const auto& array : point_data) {
      const bool is_int = std::holds_alternative<std::span<const std::int32_t>>(array.values);
      fmt::print(out, "        <DataArray type=\"{}\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"ascii\">\n",
                 is_int ? "Int32" : "Float64", markup_escape(array.name), array.components);
      std::visit(
          [&](const auto& values) {
            using Element = typename std::decay_t<decltype(values)>::value_type;
            for (std::size_t i = 0; i < values.size(); ++i) {
              if constexpr (std::is_same_v<Element, std::array<double, 3>>)
                fmt::print(out, "{} {} {}\n", values[i][0], values[i][1], values[i][2]);
              else
                fmt::print(out, "{}{}", values[i], (i + 1) % array.components == 0 ? '\n' : ' ');
            }
          },
          array.values);
      fmt::print(out, "        </DataArray>\n");
    }
    fmt::print(out,
               "      </PointData>\n"
               "      <Points>\n"
               "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for (std::size_t i = 0; i < n; ++i) fmt::print(out, "{} {} {}\n", xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]);
    fmt::print(out,
               "        </DataArray>\n"
               "      </Points>\n"
               "      <Verts>\n"
               "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    for (std::size_t i = 0; i < n; ++i) fmt::print(out, "{}\n", i);
    fmt::print(out,
               "        </DataArray>\n"
               "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    for (std::size_t i = 0; i < n; ++i) fmt::print(out, "{}\n", i + 1);
    fmt::print(out,
               "        </DataArray>\n"
               "      </Verts>\n"
               "    </Piece>\n"
               "  </PolyData>\n"
               "</VTKFile>\n");
  });
}

}  // namespace

VtpArray scalar_array(std::string name, std::span<const double> values) { return {std::move(name), 1, values}; }
VtpArray vector_array(std::string name, std::span<const std::array<double, 3>> values) {
  return {std::move(name), 3, values};
}
VtpArray vector_array(std::string name, std::span<const double> xyz) {
  if (xyz.size() % 3 != 0) throw std::invalid_argument("vector_array: '" + name + "' needs 3 values per point");
  return {std::move(name), 3, xyz};
}
VtpArray int_array(std::string name, std::span<const std::int32_t> values) { return {std::move(name), 1, values}; }

void write_vtp(const std::string& path, std::span<const std::array<double, 3>> positions,
               const std::vector<VtpArray>& point_data) {
  std::vector<double> xyz;
  xyz.reserve(3 * positions.size());
  for (const auto& p : positions) xyz.insert(xyz.end(), p.begin(), p.end());
  write_polydata(path, xyz, point_data);
}

void write_vtp(const std::string& path, std::span<const double> positions_xyz, const std::vector<VtpArray>& point_data) {
  write_polydata(path, positions_xyz, point_data);
}

PvdCollection::PvdCollection(std::string pvd_path) : pvd_path_(std::move(pvd_path)) {}

void PvdCollection::add(double time, const std::string& file) { entries_.emplace_back(time, file); }

void PvdCollection::write() const {
  write_atomically(pvd_path_, [&](std::FILE* out) {
    fmt::print(out,
               "<?xml version=\"1.0\"?>\n"
               "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
               "  <Collection>\n");
    for (const auto& [time, file] : entries_)
      fmt::print(out, "    <DataSet timestep=\"{}\" part=\"0\" file=\"{}\"/>\n", time, markup_escape(file));
    fmt::print(out,
               "  </Collection>\n"
               "</VTKFile>\n");
  });
}

}  // namespace granseg
