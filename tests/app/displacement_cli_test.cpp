// End-to-end checks of the displacement options of knurl: the micro-triangle cap refuses a draw
// that would explode (one error line, non-zero exit, no output file) before dicing it, and
// --displacement-normals takes its two names and nothing else.
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "test_support.h"

namespace knurl::test {
namespace {

size_t LineCount(const std::string& text) {
  size_t lines = 0;
  for (char c : text) lines += c == '\n';
  return lines;
}

// `count` full-view triangles stacked along z, each with uvs and normals: at dice rate 0.25 px on a
// 128 px image every edge gets the level cap 64, 6144 micro-triangles per patch.
std::string WriteStackedTriangles(int count) {
  const std::string path = OutputDir() + "/stacked_triangles.obj";
  std::ofstream obj(path);
  obj << "vt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n";
  for (int i = 0; i < count; ++i) {
    const double z = -1e-4 * i;
    obj << "v -1 -1 " << z << "\nv 1 -1 " << z << "\nv -1 1 " << z << "\n";
  }
  for (int i = 0; i < count; ++i) {
    const int v = 3 * i + 1;
    obj << "f " << v << "/1/1 " << v + 1 << "/2/1 " << v + 2 << "/3/1\n";
  }
  return path;
}

}  // namespace

TEST_CASE("a displacement draw above the micro-triangle cap fails at once with one error line",
          "[cli][displacement]") {
  const std::string out = OutputDir() + "/cli_cap.png";
  std::filesystem::remove(out);
  // 12000 patches x 6144 = 73.7M micro-triangles, above the default cap of 2^26 = 67.1M.
  const std::string mesh = WriteStackedTriangles(12000);
  const auto start = std::chrono::steady_clock::now();
  const KnurlRun r = RunKnurl("render --mesh " + mesh +
                              " --technique displacement --dice-rate 0.25 --width 128 "
                              "--height 128 --camera-eye 0,0,3 --camera-target 0,0,0 -o " +
                              out);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  INFO("stderr: " << r.err << "(" << seconds << " s)");
  CHECK(r.exit_code != 0);
  CHECK(LineCount(r.err) == 1);
  CHECK(r.err.find("more than 67108864 micro-triangles") != std::string::npos);
  CHECK(r.err.find("--dice-rate") != std::string::npos);
  CHECK(!std::filesystem::exists(out));
  // Refused from the count (measured 1 s; several under AddressSanitizer on a loaded machine), not
  // after dicing 70M micro-triangles, which takes far longer in either build.
#ifdef KNURL_SANITIZE
  constexpr double kLimitSeconds = 30.0;
#else
  constexpr double kLimitSeconds = 6.0;
#endif
  CHECK(seconds < kLimitSeconds);

  const KnurlRun low = RunKnurl(
      "render --scene sphere --technique displacement --max-micro-triangles 1000 --width 64 "
      "--height 48 -o " +
      out);
  INFO("stderr: " << low.err);
  CHECK(low.exit_code != 0);
  CHECK(LineCount(low.err) == 1);
  CHECK(low.err.find("more than 1000 micro-triangles") != std::string::npos);
  CHECK(low.err.find("--max-micro-triangles") != std::string::npos);
  CHECK(!std::filesystem::exists(out));
}

TEST_CASE("the flag --displacement-normals takes surface or normal-map", "[cli][displacement]") {
  const std::string out = OutputDir() + "/cli_normals.png";
  const KnurlRun bad = RunKnurl(
      "render --scene sphere --technique displacement --displacement-normals sideways -o " + out);
  INFO("stderr: " << bad.err);
  CHECK(bad.exit_code != 0);
  CHECK(LineCount(bad.err) == 1);
  CHECK(bad.err.find("--displacement-normals") != std::string::npos);
  CHECK(bad.err.find("surface") != std::string::npos);
  for (const char* name : {"surface", "normal-map"}) {
    std::filesystem::remove(out);
    const KnurlRun r = RunKnurl(
        std::string("render --scene sphere --technique displacement --displacement-normals ") +
        name + " --width 64 --height 48 -o " + out);
    INFO(name << ": " << r.err);
    CHECK(r.exit_code == 0);
    CHECK(std::filesystem::exists(out));
  }
}

}  // namespace knurl::test
