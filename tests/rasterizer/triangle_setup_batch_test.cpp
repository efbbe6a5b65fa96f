// Batched triangle setup (rasterizer/triangle_setup_batch.h) writes, on every target, exactly the
// records SetupProjectedTriangle writes one triangle at a time, byte for byte and in order, and
// none for the triangles it rejects.
#include "rasterizer/triangle_setup_batch.h"

#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "tests/for_each_target.h"

namespace knurl::test {
namespace {

struct Mesh {
  std::vector<ScreenVertex> vertices;
  std::vector<std::array<float, kMaxVaryings>> varyings;
  std::vector<uint32_t> corners;
};

// Triangles of every size from sub-pixel to larger than the viewport, some partly or wholly off
// it, some with corners on pixel-centre lines (the top-left rule) or shared with earlier
// triangles, some with repeated or collinear corners (zero area).
Mesh RandomMesh(std::mt19937& rng, size_t triangles, const Viewport& viewport) {
  std::uniform_real_distribution<double> centre_x(-40.0, viewport.width + 40.0),
      centre_y(-40.0, viewport.height + 40.0);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), depth(0.0, 1.0), inv_w(1e-3, 20.0);
  std::uniform_int_distribution<int> coin(0, 19), exponent(-12, 12);
  const double spreads[] = {0.6, 1.5, 3.0, 12.0, 80.0, 1500.0};
  Mesh m;
  m.vertices.reserve(3 * triangles);
  for (size_t t = 0; t < triangles; ++t) {
    const double cx = centre_x(rng), cy = centre_y(rng), spread = spreads[coin(rng) % 6];
    for (int k = 0; k < 3; ++k) {
      const bool on_centre = coin(rng) == 0;
      const double px = on_centre ? std::floor(cx) + 0.5 : cx + spread * unit(rng);
      const double py = on_centre ? std::floor(cy) + 0.5 : cy + spread * unit(rng);
      m.corners.push_back(static_cast<uint32_t>(m.vertices.size()));
      ScreenVertex v{};
      v.x = std::llround(px * kSubpixelOne);
      v.y = std::llround(py * kSubpixelOne);
      v.z = depth(rng);
      v.inv_w = inv_w(rng);
      m.vertices.push_back(v);
      auto& values = m.varyings.emplace_back();
      for (float& value : values) value = static_cast<float>(std::ldexp(unit(rng), exponent(rng)));
    }
    if (coin(rng) ==
        1) {  // collinear: the third corner as far past the second as the second is past the first
      ScreenVertex& v2 = m.vertices.back();
      const ScreenVertex& v0 = m.vertices[m.vertices.size() - 3];
      const ScreenVertex& v1 = m.vertices[m.vertices.size() - 2];
      v2.x = 2 * v1.x - v0.x, v2.y = 2 * v1.y - v0.y;
    }
  }
  for (size_t i = 3; i < m.corners.size(); ++i) {
    if (coin(rng) == 2) m.corners[i] = m.corners[i - 3 + coin(rng) % 3];
  }
  for (size_t i = 0; i < m.vertices.size(); ++i) m.vertices[i].varyings = m.varyings[i].data();
  return m;
}

}  // namespace

TEST_CASE(
    "batched triangle setup writes SetupProjectedTriangle's records byte for byte on every target",
    "[setup][simd]") {
  const Viewport viewport{211, 137};
  std::mt19937 rng(31);
  const size_t triangles = 3001;  // not a whole number of vectors
  const Mesh m = RandomMesh(rng, triangles, viewport);
  for (const CullMode cull : {CullMode::kNone, CullMode::kBack, CullMode::kFront}) {
    for (const int varying_count : {0, 1, 5, 12, kMaxVaryings}) {
      const size_t stride = (TriangleSetupBytes(varying_count) + 7) & ~size_t{7};
      std::vector<std::byte> expected(triangles * stride, std::byte{0xA5});
      size_t accepted = 0;
      for (size_t t = 0; t < triangles; ++t) {
        const uint32_t* c = &m.corners[3 * t];
        auto& record = *reinterpret_cast<TriangleSetup*>(expected.data() + accepted * stride);
        accepted += SetupProjectedTriangle(m.vertices[c[0]], m.vertices[c[1]], m.vertices[c[2]],
                                           varying_count, viewport, cull, record);
      }
      // What a rejected triangle's scalar setup left behind in the next slot is not a record.
      std::fill(expected.begin() + static_cast<std::ptrdiff_t>(accepted * stride), expected.end(),
                std::byte{0xA5});
      INFO("cull " << static_cast<int>(cull) << ", " << varying_count << " varyings: " << accepted
                   << " of " << triangles << " set up");
      REQUIRE(accepted > triangles / 5);
      REQUIRE(accepted < triangles * 4 / 5);
      ForEachTarget([&] {
        std::vector<std::byte> batched(triangles * stride, std::byte{0xA5});
        const size_t written = SetupProjectedTriangles(m.vertices, m.corners, varying_count,
                                                       viewport, cull, batched.data(), stride);
        CHECK(written == accepted);
        size_t differing = 0;
        for (size_t r = 0; r < triangles; ++r) {
          differing +=
              std::memcmp(expected.data() + r * stride, batched.data() + r * stride, stride) != 0;
        }
        CHECK(differing == 0);
      });
    }
  }
}

}  // namespace knurl::test
