// End-to-end checks of `knurl render` with scene files and animation frames: flags override the
// file, frames go to numbered files, and bad frame requests are one error line.
#include <sys/wait.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "scenes/loaders/image_loader.h"
#include "test_support.h"

namespace knurl::test {
namespace {

// A fresh, empty folder under the test output folder.
std::string CleanDir(const std::string& name) {
  const std::string dir = OutputDir() + "/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// A 64x48 POM scene with a turntable, written to `dir`.
std::string SmallSceneFile(const std::string& dir) {
  const std::string path = dir + "/small.json";
  std::ofstream(path) << R"({
    "resolution": [64, 48], "technique": "pom",
    "camera": {"eye": [1.5, 1.0, 2.0], "target": [0, 0, 0]},
    "objects": [{"shape": "cube", "material": {"albedo": {"procedural": "cobblestone", "size": 64},
                                                "height": {"procedural": "cobblestone", "size": 64}}}],
    "animation": {"turntable": {"frame_count": 8}}
  })";
  return path;
}

}  // namespace

TEST_CASE("command-line flags override the scene file", "[cli][scene_file]") {
  const std::string dir = CleanDir("scene-override");
  const std::string scene = SmallSceneFile(dir);
  const KnurlRun from_file = RunKnurl("render --scene " + scene + " -o " + dir + "/file.png");
  INFO(from_file.err);
  REQUIRE(from_file.exit_code == 0);
  CHECK(from_file.out.find("pom") != std::string::npos);
  const Texture as_written = LoadTexture(dir + "/file.png", ColorSpace::kLinear, WrapMode::kClamp);
  CHECK(as_written.Width() == 64);
  CHECK(as_written.Height() == 48);

  const KnurlRun overridden = RunKnurl("render --scene " + scene +
                                  " --width 40 --technique texture -o " + dir + "/flags.png");
  INFO(overridden.err);
  REQUIRE(overridden.exit_code == 0);
  CHECK(overridden.out.find("texture") != std::string::npos);
  CHECK(overridden.out.find("pom") == std::string::npos);
  const Texture flagged = LoadTexture(dir + "/flags.png", ColorSpace::kLinear, WrapMode::kClamp);
  CHECK(flagged.Width() == 40);   // the flag wins
  CHECK(flagged.Height() == 48);  // the file's, untouched
}

TEST_CASE("render --frames writes one zero-padded numbered file per frame", "[cli][frames]") {
  const std::string dir = CleanDir("frames");
  const std::string scene = SmallSceneFile(dir);
  const KnurlRun range = RunKnurl("render --scene " + scene + " --frames 2-3 -o " + dir + "/anim.png");
  INFO(range.err);
  REQUIRE(range.exit_code == 0);
  CHECK(std::filesystem::exists(dir + "/anim.0002.png"));
  CHECK(std::filesystem::exists(dir + "/anim.0003.png"));
  CHECK_FALSE(std::filesystem::exists(dir + "/anim.png"));
  CHECK_FALSE(std::filesystem::exists(dir + "/anim.0001.png"));
  // The turntable moves the eye: consecutive frames differ.
  CHECK(ReadText(dir + "/anim.0002.png") != ReadText(dir + "/anim.0003.png"));
  // Not a terminal: one line per frame on stdout, no progress bar on stderr.
  CHECK(range.out.find("anim.0002.png") != std::string::npos);
  CHECK(range.out.find("anim.0003.png") != std::string::npos);
  CHECK(range.err.empty());

  const KnurlRun single = RunKnurl("render --scene " + scene + " --frame 7 -o " + dir + "/one.####.png");
  INFO(single.err);
  REQUIRE(single.exit_code == 0);
  CHECK(std::filesystem::exists(dir + "/one.0007.png"));

  // A run's later frames keep the first frame's mesh source, with the new view: each is the frame
  // rendered alone, byte for byte.
  const KnurlRun alone = RunKnurl("render --scene " + scene + " --frame 3 -o " + dir + "/alone.####.png");
  INFO(alone.err);
  REQUIRE(alone.exit_code == 0);
  CHECK(ReadText(dir + "/alone.0003.png") == ReadText(dir + "/anim.0003.png"));

  const KnurlRun list =
      RunKnurl("render --scene " + scene + " --frames \"1, 12345\" -o " + dir + "/b.##.png");
  INFO(list.err);
  REQUIRE(list.exit_code == 0);
  CHECK(std::filesystem::exists(dir + "/b.01.png"));
  CHECK(std::filesystem::exists(dir + "/b.12345.png"));  // wider than the padding: written in full

  const KnurlRun builtin =
      RunKnurl("render --scene cube --width 32 --height 24 --frames 0-1 -o " + dir + "/cube.png");
  INFO(builtin.err);
  REQUIRE(builtin.exit_code == 0);
  CHECK(std::filesystem::exists(dir + "/cube.0000.png"));
  CHECK(std::filesystem::exists(dir + "/cube.0001.png"));
}

TEST_CASE("bad frame requests give one error line and write nothing", "[cli][frames]") {
  const std::string dir = CleanDir("frames-bad");
  const std::string scene = SmallSceneFile(dir);
  const std::pair<std::string, std::string> cases[] = {
      {"--scene " + scene + " --frames 3-1", "ends before it starts"},
      {"--scene " + scene + " --frames x", "'x' is not a frame"},
      {"--scene " + scene + " --frames -2", "'-2' is not a frame"},
      {"--scene " + scene + " --frames 1-2 --frame 3", "excludes"},
      {"--scene quad --frame 1", "not animated"},
  };
  for (const auto& [arguments, mentioned] : cases) {
    const KnurlRun r = RunKnurl("render " + arguments + " -o " + dir + "/bad.png");
    INFO("knurl render " << arguments << "\nstderr: " << r.err);
    CHECK(r.exit_code != 0);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(r.err.find(mentioned) != std::string::npos);
  }
  int images = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    images += entry.path().extension() == ".png";
  CHECK(images == 0);
}

TEST_CASE("a scene file error on the command line is one line naming file and key",
          "[cli][scene_file]") {
  const std::string dir = CleanDir("scene-error");
  const std::string path = dir + "/broken.json";
  std::ofstream(path)
      << R"({"camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "fvo": 30}, "objects": []})";
  const KnurlRun r = RunKnurl("render --scene " + path + " -o " + dir + "/x.png");
  INFO(r.err);
  CHECK(r.exit_code == 1);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  CHECK(r.err.find(path) != std::string::npos);
  CHECK(r.err.find("camera.fvo: unknown key") != std::string::npos);
}

TEST_CASE("a scene file's shadows render, and --shadows overrides them", "[cli][scene_file][shadows]") {
  const std::string dir = CleanDir("scene-shadows");
  // A box above a floor, lit from above: its shadow darkens the floor when shadows are on.
  const auto scene = [&](const std::string& name, const std::string& shadows) {
    const std::string path = dir + "/" + name;
    std::ofstream(path) << R"({
      "resolution": [64, 48], "technique": "texture",
      "camera": {"eye": [0, 2.5, 1.5], "target": [0, 0, 0]}, "light": {"direction": [0, 1, 0.1]},
      "objects": [{"shape": {"type": "quad", "size": 3}, "transform": {"rotate": {"axis": [1, 0, 0], "degrees": -90}}},
                  {"shape": {"type": "cube", "size": 0.6}, "transform": {"translate": [0, 0.8, 0]}}],
      "shadows": )" << shadows << "}";
    return path;
  };
  const std::string on = scene("on.json", R"({"map_size": 256, "filter": 0})"), off = scene("off.json", "false");
  const auto render = [&](const std::string& arguments, const std::string& out) {
    const KnurlRun r = RunKnurl("render --scene " + arguments + " -o " + dir + "/" + out);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    return ReadText(dir + "/" + out);
  };
  const std::string shadowed = render(on, "on.png"), plain = render(off, "off.png");
  CHECK(shadowed != plain);
  CHECK(render(on + " --shadows off", "on-off.png") == plain);
  CHECK(render(off + " --shadows on --shadow-map-size 256 --shadow-filter 0", "off-on.png") == shadowed);
}

}  // namespace knurl::test
