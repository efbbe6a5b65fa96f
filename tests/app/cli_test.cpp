// End-to-end checks of the knurl program on bad input: one clear line on stderr, a non-zero exit,
// and an existing output file left untouched.
#include <catch2/catch.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/wait.h>

#include "test_support.h"

namespace knurl::test {
namespace {

size_t LineCount(const std::string& text) {
  size_t lines = 0;
  for (char c : text) lines += c == '\n';
  return lines;
}

}  // namespace

TEST_CASE("bad command-line input gives one error line and a non-zero exit", "[cli]") {
  const std::string out = OutputDir() + "/cli_out.png";
  const std::array<std::pair<std::string, std::string>, 13> cases = {{
      {"render --width 0 -o " + out, "--width"},
      {"render --height 20000 -o " + out, "--height"},
      {"render --threads -1 -o " + out, "--threads"},
      {"render --min-layers 0 -o " + out, "--min-layers"},
      {"render --height-scale -1 -o " + out, "--height-scale"},
      {"render --scene no-such-scene -o " + out, "no-such-scene"},
      {"render --technique no-such-technique -o " + out, "no-such-technique"},
      {"render --mesh /no/such/mesh.obj -o " + out, "/no/such/mesh.obj"},
      {"render --albedo /no/such/image.png -o " + out, "/no/such/image.png"},
      {"render -o /no/such/folder/out.png", "/no/such/folder"},
      {"render --camera-eye 1,2 -o " + out, "--camera-eye"},
      {"render --aov nothing -o " + out, "--aov"},
      {"render --no-such-flag", "no-such-flag"},
  }};
  for (const auto& [arguments, mentioned] : cases) {
    const KnurlRun r = RunKnurl(arguments);
    INFO("knurl " << arguments << "\nstderr: " << r.err);
    CHECK(r.exit_code != 0);
    CHECK(LineCount(r.err) == 1);
    CHECK(r.err.find(mentioned) != std::string::npos);
  }
}

TEST_CASE("a failed render leaves an existing output file untouched", "[cli]") {
  const std::string out = OutputDir() + "/cli_keep.png";
  {
    std::ofstream file(out);
    file << "previous contents";
  }
  const KnurlRun r = RunKnurl("render --albedo /no/such/image.png -o " + out);
  REQUIRE(r.exit_code != 0);
  CHECK(ReadText(out) == "previous contents");
}

TEST_CASE("render writes the image it names and list names every technique", "[cli]") {
  const std::string out = OutputDir() + "/cli_render.png";
  std::filesystem::remove(out);
  const KnurlRun r = RunKnurl("render --scene quad --technique pom --width 64 --height 48 -o " + out);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(std::filesystem::file_size(out) > 100);
  const KnurlRun list = RunKnurl("list");
  REQUIRE(list.exit_code == 0);
  const std::string& listing = list.out;
  for (const char* name : {"texture", "normal", "bump", "parallax", "parallax-limited", "steep", "relief", "relief-exact", "pom",
                           "displacement", "bench-wall", "bench-sphere"}) {
    CHECK(listing.find(name) != std::string::npos);
  }
}

TEST_CASE("bad mesh files and lighting spaces give one error line and a non-zero exit", "[cli]") {
  const std::string out = OutputDir() + "/cli_out.png";
  const std::array<std::pair<std::string, std::string>, 5> cases = {{
      {"render --mesh /no/such/mesh.glb -o " + out, "/no/such/mesh.glb"},
      {"render --mesh model.fbx -o " + out, "model.fbx"},
      {"render --lighting-space sideways -o " + out, "--lighting-space"},
      {"render --technique relief-exact --exact-surface smooth -o " + out, "--exact-surface"},
      {"render --technique relief-exact --exact-step-cap 0 -o " + out, "--exact-step-cap"},
  }};
  for (const auto& [arguments, mentioned] : cases) {
    const KnurlRun r = RunKnurl(arguments);
    INFO("knurl " << arguments << "\nstderr: " << r.err);
    CHECK(r.exit_code != 0);
    CHECK(LineCount(r.err) == 1);
    CHECK(r.err.find(mentioned) != std::string::npos);
  }
}

TEST_CASE("render --mesh reads a glTF file with its own textures", "[cli][assets]") {
  const auto assets = AssetsDir();
  if (!assets) {
    WARN("../shared/assets not found: glTF rendering from the command line not checked");
    return;
  }
  const std::string out = OutputDir() + "/cli_gltf.png";
  std::filesystem::remove(out);
  const KnurlRun r = RunKnurl("render --mesh " + *assets + "/NormalTangentMirrorTest/glTF/NormalTangentMirrorTest.gltf" +
                               " --technique normal --lighting-space tangent-per-vertex --camera-eye 0,0,3.4" +
                               " --width 96 --height 64 -o " + out);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(std::filesystem::file_size(out) > 100);
}

}  // namespace knurl::test
