// Fuzz entry points: one function per fuzzed input path (OBJ loader, glTF/GLB loader, scene-file
// parser, clipper + triangle setup + tile rasterizer). Each takes arbitrary bytes and returns
// normally when knurl handled them as its contracts say: either accepted, with the result
// satisfying the documented invariants, or refused with the documented one-line error. Any other
// outcome (a crash, a sanitizer report, an unexpected exception, a broken invariant, which is
// thrown as FuzzFinding) is a bug. The same functions back the libFuzzer binaries (fuzz_main.cpp,
// clang only) and the corpus replay test that CTest runs in every build.
#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

namespace knurl::fuzz {

// A broken contract found by an entry point (the message says which).
struct FuzzFinding : std::logic_error {
  using std::logic_error::logic_error;
};

void FuzzObjLoader(std::span<const uint8_t> data);
void FuzzGltfLoader(std::span<const uint8_t> data);
void FuzzSceneFile(std::span<const uint8_t> data);
void FuzzTriangleSetup(std::span<const uint8_t> data);

// Checks that `message` is one line starting with `prefix` (a loader's "obj 'path': " form).
void ExpectErrorLine(const std::string& message, const std::string& prefix);

// Writes `data` to `file_name` in a folder private to this process (removed at exit) and returns
// the file's path. Loaders read paths, so fuzz inputs go through a file.
std::string WriteInputFile(std::span<const uint8_t> data, const std::string& file_name);

}  // namespace knurl::fuzz
