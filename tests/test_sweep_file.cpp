// Sweep files (io/sweep_file.hpp): the cases are the combinations of the
// [vary] values in order, with the [set] overrides first; bad files are
// refused naming the file and the key.
#define BOOST_TEST_MODULE sweep_file
#include <boost/test/unit_test.hpp>

#include <filesystem>
#include <fstream>

#include "io/input_error.hpp"
#include "io/sweep_file.hpp"

using namespace granseg;
namespace fs = std::filesystem;

namespace {

const fs::path dir = fs::temp_directory_path() / "granseg_test_sweep_file";

std::string write(const std::string& name, const std::string& text) {
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return (dir / name).string();
}

std::string refusal(const std::string& text) {
  const std::string path = write("bad.toml", text);
  try {
    load_sweep(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

BOOST_AUTO_TEST_CASE(cases_are_the_combinations_in_order) {
  write("scene.toml", "[scene]\ntype = \"incline\"\n");
  const Sweep sw = load_sweep(write("sweep.toml", R"(scene = "scene.toml"
[set]
"run.duration" = 2.5
[vary]
"scene.size_ratio" = [2, 8]
"tracers.release" = ["surface", "bottom"]
)"));
  BOOST_TEST(sw.scene == (dir / "scene.toml").string());
  BOOST_REQUIRE(sw.cases.size() == 4u);
  BOOST_TEST(sw.cases[0].name == "size_ratio-2_release-surface");
  BOOST_TEST(sw.cases[1].name == "size_ratio-2_release-bottom");
  BOOST_TEST(sw.cases[3].name == "size_ratio-8_release-bottom");
  const std::vector<std::string> expected = {"run.duration=2.5", "scene.size_ratio=8", "tracers.release=bottom"};
  BOOST_TEST(sw.cases[3].sets == expected, boost::test_tools::per_element());
}

BOOST_AUTO_TEST_CASE(groups_add_their_own_set_and_vary_to_the_shared_ones) {
  // The paper's 2D incline: 160 d long for the small ratios, 300 d from d_t/d = 8.
  write("scene.toml", "[scene]\ntype = \"incline\"\n");
  const Sweep sw = load_sweep(write("groups.toml", R"(scene = "scene.toml"
[set]
"run.duration" = 2.5
[[group]]
[group.vary]
"scene.size_ratio" = [2, 4]
[[group]]
[group.set]
"incline.length" = 300
[group.vary]
"scene.size_ratio" = [8]
)"));
  BOOST_REQUIRE(sw.cases.size() == 3u);
  BOOST_TEST(sw.cases[0].name == "size_ratio-2");
  BOOST_TEST(sw.cases[1].name == "size_ratio-4");
  BOOST_TEST(sw.cases[2].name == "size_ratio-8");
  const std::vector<std::string> first = {"run.duration=2.5", "scene.size_ratio=2"};
  BOOST_TEST(sw.cases[0].sets == first, boost::test_tools::per_element());
  const std::vector<std::string> last = {"run.duration=2.5", "incline.length=300", "scene.size_ratio=8"};
  BOOST_TEST(sw.cases[2].sets == last, boost::test_tools::per_element());
}

BOOST_AUTO_TEST_CASE(no_vary_is_one_case) {
  write("scene.toml", "[scene]\ntype = \"incline\"\n");
  const Sweep sw = load_sweep(write("one.toml", "scene = \"scene.toml\"\n[set]\n\"run.seed\" = 3\n"));
  BOOST_REQUIRE(sw.cases.size() == 1u);
  BOOST_TEST(sw.cases[0].name == "case");
  BOOST_TEST(sw.cases[0].sets.at(0) == "run.seed=3");
}

BOOST_AUTO_TEST_CASE(bad_sweep_files_are_refused_naming_the_key) {
  write("scene.toml", "[scene]\ntype = \"incline\"\n");
  auto mentions = [](const std::string& msg, const std::string& word) {
    BOOST_TEST_MESSAGE(msg);
    return msg.find(word) != std::string::npos;
  };
  BOOST_TEST(mentions(refusal("[vary]\n\"a.b\" = [1]\n"), "scene"));
  BOOST_TEST(mentions(refusal("scene = \"missing.toml\"\n"), "no scene file"));
  BOOST_TEST(mentions(refusal("scene = \"scene.toml\"\ncases = 3\n"), "cases"));
  BOOST_TEST(mentions(refusal("scene = \"scene.toml\"\n[vary]\n\"run.seed\" = []\n"), "vary.run.seed"));
  BOOST_TEST(mentions(refusal("scene = \"scene.toml\"\n[vary]\n\"run.seed\" = [{a = 1}]\n"), "vary.run.seed"));
  BOOST_TEST(mentions(refusal("scene = \"scene.toml\"\n[set]\n\"run.seed\" = 1\n[vary]\n\"run.seed\" = [1, 2]\n"),
                      "also set ([set]"));
  const std::string groups = "scene = \"scene.toml\"\n[[group]]\n[group.vary]\n\"run.seed\" = [1]\n";
  BOOST_TEST(mentions(refusal(groups + "[[group]]\n[group.vary]\n\"run.seed\" = [1]\n"), "share the folder"));
  BOOST_TEST(mentions(refusal(groups + "[[group]]\nstride = 2\n"), "group[2].stride"));
  BOOST_TEST(mentions(refusal("scene = \"scene.toml\"\n[set]\n\"run.seed\" = 1\n[[group]]\n[group.set]\n\"run.seed\" = 2\n"),
                      "group[1].set.run.seed"));
  BOOST_TEST(mentions(refusal("scene = \"scene.toml\"\n[vary]\n\"run.seed\" = [1, \"1\"]\n"), "share the folder"));
}
