// The `shadows` key of scene files: on/off, map size and filter arrive in the Scene, and bad values
// are errors naming the file and the key (the command line's override:
// tests/app/scene_file_cli_test.cpp).
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "scenes/scene_file.h"

namespace knurl {
namespace {

using Catch::Matchers::Contains;

std::string WriteScene(const std::string& name, const std::string& shadows) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("knurl-shadows-test-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path)
      << R"({"camera": {"eye": [0, 0, 3], "target": [0, 0, 0]}, "objects": [{"shape": "quad"}])"
      << (shadows.empty() ? "" : ", \"shadows\": " + shadows) << "}";
  return path;
}

std::string ErrorOf(const std::string& name, const std::string& shadows) {
  try {
    LoadSceneFile(WriteScene(name, shadows));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  FAIL("the scene loaded without an error");
  return {};
}

}  // namespace

TEST_CASE("scene files turn shadows on with their map size and filter", "[scene_file][shadows]") {
  const Scene off = LoadSceneFile(WriteScene("none.json", ""));
  CHECK_FALSE(off.shadows.enabled);
  CHECK(off.shadows.map_size == 1024);
  CHECK(off.shadows.filter == 1);
  CHECK(LoadSceneFile(WriteScene("true.json", "true")).shadows.enabled);
  CHECK_FALSE(LoadSceneFile(WriteScene("false.json", "false")).shadows.enabled);
  const Scene on = LoadSceneFile(WriteScene("object.json", R"({"map_size": 2048, "filter": 3})"));
  CHECK(on.shadows.enabled);  // an object without "enabled" means on
  CHECK(on.shadows.map_size == 2048);
  CHECK(on.shadows.filter == 3);
  CHECK_FALSE(LoadSceneFile(WriteScene("disabled.json", R"({"enabled": false, "map_size": 512})"))
                  .shadows.enabled);
}

TEST_CASE("bad shadows values name the file and the key", "[scene_file][shadows]") {
  CHECK_THAT(ErrorOf("type.json", "\"on\""),
             Contains("type.json") && Contains("shadows: expected true, false or an object") &&
                 Contains("got \"on\""));
  CHECK_THAT(ErrorOf("size.json", R"({"map_size": 10})"),
             Contains("size.json") &&
                 Contains("shadows.map_size: expected an integer from 64 to 8192") &&
                 Contains("got 10"));
  CHECK_THAT(
      ErrorOf("filter.json", R"({"filter": 1.5})"),
      Contains("filter.json") && Contains("shadows.filter: expected an integer from 0 to 4"));
  CHECK_THAT(ErrorOf("key.json", R"({"size": 512})"),
             Contains("key.json") && Contains("shadows.size: unknown key") && Contains("map_size"));
  CHECK_THAT(ErrorOf("enabled.json", R"({"enabled": 1})"),
             Contains("enabled.json") && Contains("shadows.enabled: expected true or false"));
}

}  // namespace knurl
