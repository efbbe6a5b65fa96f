// The binner's SIMD vertex projection (rasterizer/vertex_projection.h) gives exactly what
// ClipOutcode and ProjectVertex give one vertex at a time, on every target: outcodes, snapped
// positions, depth, 1/w, for ordinary vertices and for those outside the planes, behind the eye, at
// w = 0, with tiny w, NaN or infinite coordinates.
#include <catch2/catch.hpp>

#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "rasterizer/clipper.h"
#include "rasterizer/vertex_projection.h"
#include "tests/for_each_target.h"

namespace knurl::test {
namespace {

constexpr uint32_t kNotProjectable = 0x80;

std::vector<ClipVertex> TestVertices() {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> unit(-1.2f, 1.2f), depth(0.05f, 400.0f);
  std::vector<ClipVertex> vertices;
  const auto add = [&](float x, float y, float z, float w) {
    ClipVertex v{};
    v.clip = glm::vec4(x, y, z, w);
    vertices.push_back(v);
  };
  for (int i = 0; i < 1500; ++i) {  // mostly on screen, some beyond near, far and the sides
    const float w = depth(rng);
    add(unit(rng) * w, unit(rng) * w, unit(rng) * w, w);
  }
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  for (const float w : {0.0f, -1.0f, 1e-30f, 1e-19f, 5.4e-20f, 3.0e38f, inf, nan}) add(0.0f, 0.0f, 0.0f, w);
  for (const float bad : {inf, -inf, nan}) add(bad, 0, 0, 1), add(0, bad, 0, 1), add(0, 0, bad, 1);
  for (const float x : {60.0f, 67.0f, 68.27f, 68.3f, -68.27f, 1e6f}) add(x, 0.5f, 0.1f, 1.0f), add(0.5f, x, 0.1f, 1.0f);
  add(0.0f, 0.0f, 0.0f, 1.0f), add(1.0f, 1.0f, 1.0f, 1.0f), add(-1.0f, -1.0f, -1.0f, 1.0f);  // 1,545: no whole batch
  return vertices;
}

TEST_CASE("SIMD vertex projection equals ClipOutcode and ProjectVertex on every target", "[raster][simd]") {
  const std::vector<ClipVertex> vertices = TestVertices();
  const size_t n = vertices.size();
  for (const Viewport viewport : {Viewport{1920, 1080}, Viewport{7, 3}}) {
    const float guard_band = GuardBandNdc(viewport.width, viewport.height);
    std::vector<uint32_t> codes(n);
    std::vector<ScreenVertex> projected(n);
    int drawn = 0, outside = 0, refused = 0;
    for (size_t i = 0; i < n; ++i) {
      codes[i] = ClipOutcode(vertices[i], guard_band);
      if (codes[i] == 0 && !ProjectVertex(vertices[i], viewport, projected[i])) codes[i] = kNotProjectable;
      drawn += codes[i] == 0, outside += codes[i] != 0 && codes[i] != kNotProjectable, refused += codes[i] == kNotProjectable;
    }
    INFO(viewport.width << "x" << viewport.height << ": " << drawn << " drawn, " << outside << " outside, " << refused
                        << " not projectable");
    CHECK(drawn > 500);
    CHECK(outside > 100);
    CHECK(refused > 0);
    ForEachTarget([&] {
      std::vector<uint32_t> got_codes(n, 99);
      std::vector<ScreenVertex> got(n);
      std::vector<int32_t> xy(2 * n, 99);
      ProjectVertices(vertices, viewport, guard_band, kNotProjectable, {got_codes.data(), got.data(), xy.data()});
      int differing = 0;
      for (size_t i = 0; i < n; ++i) {
        const int32_t fx = xy[2 * i], fy = xy[2 * i + 1];
        bool same = got_codes[i] == codes[i];
        if (codes[i] == 0) {
          same = same && got[i].x == projected[i].x && got[i].y == projected[i].y &&
                 std::memcmp(&got[i].z, &projected[i].z, sizeof(double)) == 0 &&
                 std::memcmp(&got[i].inv_w, &projected[i].inv_w, sizeof(double)) == 0 &&
                 got[i].varyings == vertices[i].varyings.data() && fx == projected[i].x && fy == projected[i].y;
        } else {
          same = same && fx == kUnprojectedX && fy == 0;
        }
        differing += !same;
      }
      CHECK(differing == 0);
    });
  }
}

}  // namespace
}  // namespace knurl::test
