#define BOOST_TEST_MODULE vtp_writer
#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <fmt/format.h>

#include "io/vtp_writer.hpp"

using namespace granseg;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path = fs::temp_directory_path() / fmt::format("granseg_vtp_{}", std::random_device{}());
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The opening tag and the whitespace-separated values of the DataArray whose
// opening tag contains `marker`.
struct DataArrayText {
  std::string tag;
  std::vector<std::string> values;
};

DataArrayText data_array(const std::string& xml, const std::string& marker) {
  const auto at = xml.find(marker);
  BOOST_REQUIRE_MESSAGE(at != std::string::npos, "no DataArray with " << marker);
  const auto tag_start = xml.rfind("<DataArray", at);
  const auto tag_end = xml.find('>', at);
  const auto close = xml.find("</DataArray>", tag_end);
  DataArrayText out{xml.substr(tag_start, tag_end - tag_start + 1), {}};
  std::istringstream values(xml.substr(tag_end + 1, close - tag_end - 1));
  for (std::string v; values >> v;) out.values.push_back(v);
  return out;
}

}  // namespace

BOOST_AUTO_TEST_CASE(snapshot_has_points_verts_and_named_arrays) {
  TempDir dir;
  const std::vector<std::array<double, 3>> x = {{0, 0, 0}, {1, 2, 3}, {0.1, -0.5, 1e-9}};
  const std::vector<double> radius = {0.003, 0.003, 0.024};
  const std::vector<std::array<double, 3>> velocity = {{1, 0, 0}, {0, 1, 0}, {0, 0, -1.5}};
  const std::vector<double> omega = {0, 0, 1, 0, 0, 2, 0, 0, 3};  // flat
  const std::vector<std::int32_t> type = {1, 1, 2};
  const std::vector<std::int32_t> id = {10, 11, 12};
  const auto path = dir.path / "snap.vtp";
  write_vtp(path.string(), x,
            {scalar_array("radius", radius), vector_array("velocity", velocity), vector_array("omega", omega),
             int_array("type", type), int_array("id", id)});
  BOOST_TEST(!fs::exists(path.string() + ".tmp"));

  const std::string xml = read_text(path);
  BOOST_TEST(xml.starts_with("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\""));
  BOOST_TEST(xml.find("<Piece NumberOfPoints=\"3\" NumberOfVerts=\"3\"") != std::string::npos);
  BOOST_TEST(xml.ends_with("</VTKFile>\n"));

  auto a = data_array(xml, "Name=\"radius\"");
  BOOST_TEST(a.tag.find("type=\"Float64\"") != std::string::npos);
  BOOST_TEST(a.tag.find("NumberOfComponents=\"1\"") != std::string::npos);
  BOOST_TEST((a.values == std::vector<std::string>{"0.003", "0.003", "0.024"}));

  for (const std::string name : {"velocity", "omega"}) {
    a = data_array(xml, "Name=\"" + name + "\"");
    BOOST_TEST(a.tag.find("NumberOfComponents=\"3\"") != std::string::npos);
    BOOST_TEST(a.values.size() == 9u);
  }
  BOOST_TEST(data_array(xml, "Name=\"velocity\"").values[8] == "-1.5");
  BOOST_TEST(data_array(xml, "Name=\"omega\"").values[8] == "3");

  a = data_array(xml, "Name=\"type\"");
  BOOST_TEST(a.tag.find("type=\"Int32\"") != std::string::npos);
  BOOST_TEST((a.values == std::vector<std::string>{"1", "1", "2"}));
  BOOST_TEST(data_array(xml, "Name=\"id\"").values[2] == "12");

  const auto points_at = xml.find("<Points>");
  BOOST_REQUIRE(points_at != std::string::npos);
  a = data_array(xml.substr(points_at), "NumberOfComponents=\"3\"");
  BOOST_TEST(a.values.size() == 9u);
  BOOST_TEST(std::stod(a.values[8]) == 1e-9);  // positions round-trip

  BOOST_TEST((data_array(xml, "Name=\"connectivity\"").values == std::vector<std::string>{"0", "1", "2"}));
  BOOST_TEST((data_array(xml, "Name=\"offsets\"").values == std::vector<std::string>{"1", "2", "3"}));
}

BOOST_AUTO_TEST_CASE(flat_positions_and_no_arrays) {
  TempDir dir;
  const std::vector<double> xyz = {1, 2, 3, 4, 5, 6};
  const auto path = (dir.path / "flat.vtp").string();
  write_vtp(path, std::span<const double>(xyz), {});
  const std::string xml = read_text(path);
  BOOST_TEST(xml.find("NumberOfPoints=\"2\"") != std::string::npos);
  BOOST_TEST(xml.find("<PointData>\n      </PointData>") != std::string::npos);
}

BOOST_AUTO_TEST_CASE(arrays_must_match_the_point_count) {
  TempDir dir;
  const std::vector<std::array<double, 3>> x = {{0, 0, 0}, {1, 1, 1}};
  const std::vector<double> radius = {0.1};
  const std::vector<double> uneven = {1, 2, 3, 4};
  const auto path = (dir.path / "bad.vtp").string();
  BOOST_CHECK_THROW(write_vtp(path, x, {scalar_array("radius", radius)}), std::invalid_argument);
  BOOST_CHECK_THROW(vector_array("velocity", std::span<const double>(uneven)), std::invalid_argument);
  BOOST_CHECK_THROW(write_vtp(path, std::span<const double>(uneven), {}), std::invalid_argument);
  BOOST_TEST(!fs::exists(path));
}

BOOST_AUTO_TEST_CASE(pvd_lists_the_series) {
  TempDir dir;
  const std::vector<std::array<double, 3>> x = {{0, 0, 0}};
  fs::create_directories(dir.path / "snapshots");
  PvdCollection series((dir.path / "series.pvd").string());
  for (int i = 0; i < 3; ++i) {
    const auto name = fmt::format("snapshots/snap_{:04d}.vtp", i);
    write_vtp((dir.path / name).string(), x, {});
    series.add(0.25 * i, name);
    series.write();
  }
  BOOST_TEST(series.entries().size() == 3u);
  BOOST_TEST(!fs::exists(dir.path / "series.pvd.tmp"));
  const std::string xml = read_text(dir.path / "series.pvd");
  BOOST_TEST(xml.find("<VTKFile type=\"Collection\"") != std::string::npos);
  BOOST_TEST(xml.find("<DataSet timestep=\"0\" part=\"0\" file=\"snapshots/snap_0000.vtp\"/>") != std::string::npos);
  BOOST_TEST(xml.find("<DataSet timestep=\"0.5\" part=\"0\" file=\"snapshots/snap_0002.vtp\"/>") != std::string::npos);
  BOOST_TEST(xml.ends_with("</Collection>\n</VTKFile>\n"));
}
