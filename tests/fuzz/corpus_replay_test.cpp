// Replays every committed fuzz input (tests/fuzz/corpus/<target>/: the seeds, the corpus the
// fuzzers grew, and every input that once found a bug) through the same entry points the libFuzzer
// binaries call, so each CI run re-checks them under gcc and under the sanitizer build.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "tests/fuzz/fuzz_entries.h"

namespace knurl::fuzz {
namespace {

// Replays tests/fuzz/corpus/<target>/*; returns how many inputs were replayed.
size_t Replay(const std::string& target, void (*entry)(std::span<const uint8_t>)) {
  const std::filesystem::path folder = std::filesystem::path(KNURL_FUZZ_CORPUS_DIR) / target;
  std::vector<std::filesystem::path> inputs;
  for (const auto& file : std::filesystem::directory_iterator(folder)) {
    if (file.is_regular_file()) inputs.push_back(file.path());
  }
  std::sort(inputs.begin(), inputs.end());
  for (const auto& input : inputs) {
    std::ifstream in(input, std::ios::binary);
    const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    INFO("input " << input.string());
    CHECK_NOTHROW(entry(bytes));
  }
  return inputs.size();
}

// Fewer committed inputs than this means the corpus folder went missing or was emptied.
constexpr size_t kMinInputs = 5;

}  // namespace

TEST_CASE("fuzz corpus replay: OBJ loader", "[fuzz]") { CHECK(Replay("obj", FuzzObjLoader) >= kMinInputs); }

TEST_CASE("fuzz corpus replay: glTF/GLB loader", "[fuzz]") { CHECK(Replay("gltf", FuzzGltfLoader) >= kMinInputs); }

TEST_CASE("fuzz corpus replay: scene-file parser", "[fuzz]") { CHECK(Replay("scene", FuzzSceneFile) >= kMinInputs); }

TEST_CASE("fuzz corpus replay: clipper and triangle setup", "[fuzz]") {
  CHECK(Replay("triangle", FuzzTriangleSetup) >= kMinInputs);
}

}  // namespace knurl::fuzz
