// The SIMD triangle filter of indexed batches drops exactly the small triangles a scalar reading of
// setup's rules drops, and never one that setup keeps.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <random>
#include <vector>

#include "rasterizer/triangle_filter.h"
#include "rasterizer/triangle_setup.h"
#include "tests/for_each_target.h"

namespace knurl::test {
namespace {

// Setup's cheap rejections, one triangle at a time: zero area, culled, no pixel centre in the box,
// or a box of up to 2x2 pixels none of whose centres the triangle covers.
bool MayCoverAPixel(const ScreenVertex& v0, const ScreenVertex& v1, const ScreenVertex& v2, const Viewport& viewport,
                    CullMode cull) {
  const int64_t area2 = DoubleArea(v0, v1, v2);
  const bool front = area2 < 0;
  if (area2 == 0 || (cull == CullMode::kBack && !front) || (cull == CullMode::kFront && front)) return false;
  const PixelBox box = PixelBoxOf(v0, v1, v2, viewport);
  if (box.min_x > box.max_x || box.min_y > box.max_y) return false;
  if (box.max_x - box.min_x > 1 || box.max_y - box.min_y > 1) return true;
  const ScreenVertex& p1 = front ? v2 : v1;
  const ScreenVertex& p2 = front ? v1 : v2;
  for (int64_t y = box.min_y; y <= box.max_y; ++y) {
    for (int64_t x = box.min_x; x <= box.max_x; ++x) {
      const int px = static_cast<int>(x), py = static_cast<int>(y);
      if (EvaluateEdge(EdgeFrom(v0, p1), px, py) >= 0 && EvaluateEdge(EdgeFrom(p1, p2), px, py) >= 0 &&
          EvaluateEdge(EdgeFrom(p2, v0), px, py) >= 0) {
        return true;
      }
    }
  }
  return false;
}

struct Batch {
  std::vector<ScreenVertex> vertices;
  std::vector<int32_t> xy;  // x, y per vertex
  std::vector<uint32_t> outcodes, indices;
};

// Triangles around random points with corners up to `spread` pixels away, on a grid of snapped
// positions shared by neighbours (as a diced patch shares them); some vertices get outcodes.
Batch RandomBatch(std::mt19937& rng, size_t triangles, double spread, const Viewport& viewport) {
  std::uniform_real_distribution<double> centre_x(-4.0, viewport.width + 4.0), centre_y(-4.0, viewport.height + 4.0);
  std::uniform_real_distribution<double> offset(-spread, spread);
  std::uniform_int_distribution<int> coin(0, 19);
  Batch b;
  for (size_t t = 0; t < triangles; ++t) {
    const double cx = centre_x(rng), cy = centre_y(rng);
    for (int k = 0; k < 3; ++k) {
      // Some corners on pixel-centre lines, for the top-left rule.
      const bool on_centre = coin(rng) == 0;
      const double px = on_centre ? std::floor(cx) + 0.5 : cx + offset(rng);
      const double py = on_centre ? std::floor(cy) + 0.5 : cy + offset(rng);
      ScreenVertex v{};
      v.x = static_cast<int64_t>(std::llround(px * kSubpixelOne));
      v.y = static_cast<int64_t>(std::llround(py * kSubpixelOne));
      b.indices.push_back(static_cast<uint32_t>(b.vertices.size()));
      b.vertices.push_back(v);
      b.outcodes.push_back(coin(rng) == 1 ? 4u : 0u);
      b.xy.push_back(b.outcodes.back() != 0 ? kUnprojectedX : static_cast<int32_t>(v.x));
      b.xy.push_back(b.outcodes.back() != 0 ? 0 : static_cast<int32_t>(v.y));
    }
  }
  // Reuse earlier vertices now and then, as a mesh does (also degenerate, repeated indices).
  for (size_t i = 3; i < b.indices.size(); ++i) {
    if (coin(rng) == 2) b.indices[i] = b.indices[i - 3 + coin(rng) % 3];
  }
  return b;
}

// The kept triangles' numbers; checks that the corners written with them are theirs, and whether
// any has an outcode.
std::vector<uint32_t> Filter(const Batch& b, const Viewport& viewport, CullMode cull) {
  std::vector<uint32_t> kept(b.indices.size() / 3), corners(b.indices.size());
  TriangleFilterOutput out{kept.data(), corners.data()};
  const size_t count = FilterTriangles({b.xy.data(), b.indices.data(), kept.size(), viewport, cull}, out);
  kept.resize(count);
  size_t wrong_corners = 0;
  bool unprojected = false;
  for (size_t k = 0; k < count; ++k) {
    for (int j = 0; j < 3; ++j) {
      const uint32_t index = b.indices[3 * kept[k] + j];
      wrong_corners += corners[3 * k + j] != index;
      unprojected = unprojected || b.outcodes[index] != 0;
    }
  }
  CHECK(wrong_corners == 0);
  CHECK(out.unprojected == unprojected);
  return kept;
}

}  // namespace

TEST_CASE("the triangle filter drops exactly the micro-triangles setup's rules drop", "[raster][simd]") {
  const Viewport viewport{97, 61};
  std::mt19937 rng(21);
  const size_t triangles = 4003;  // not a whole number of vectors: the last ones are decided too
  const Batch b = RandomBatch(rng, triangles, 1.5, viewport);
  for (const CullMode cull : {CullMode::kNone, CullMode::kBack, CullMode::kFront}) {
    ForEachTarget([&] {
      const std::vector<uint32_t> kept = Filter(b, viewport, cull);
      std::vector<bool> in_kept(triangles, false);
      for (const uint32_t t : kept) in_kept[t] = true;
      size_t wrong = 0, dropped = 0, setup_kept_but_filtered = 0;
      for (size_t t = 0; t < triangles; ++t) {
        const uint32_t* i = &b.indices[3 * t];
        const ScreenVertex &v0 = b.vertices[i[0]], &v1 = b.vertices[i[1]], &v2 = b.vertices[i[2]];
        const bool clipped = (b.outcodes[i[0]] | b.outcodes[i[1]] | b.outcodes[i[2]]) != 0;
        // Edges of 8 pixels or more (from reused vertices) are left to setup.
        const int64_t longest = std::max({std::abs(v1.x - v0.x), std::abs(v1.y - v0.y), std::abs(v2.x - v0.x),
                                          std::abs(v2.y - v0.y)});
        const bool expected = clipped || longest >= 8 * kSubpixelOne || MayCoverAPixel(v0, v1, v2, viewport, cull);
        wrong += in_kept[t] != expected;
        dropped += !in_kept[t];
        alignas(8) std::byte storage[TriangleSetupBytes(0)];
        auto& setup = *reinterpret_cast<TriangleSetup*>(storage);
        const float no_varyings[1] = {};
        ScreenVertex s[3] = {v0, v1, v2};
        for (ScreenVertex& v : s) v.varyings = no_varyings;
        if (!clipped && SetupProjectedTriangle(s[0], s[1], s[2], 0, viewport, cull, setup) && !in_kept[t]) {
          ++setup_kept_but_filtered;
        }
      }
      INFO("cull " << static_cast<int>(cull) << ": " << dropped << " of " << triangles << " dropped, " << wrong
                   << " decided unlike the scalar rules, " << setup_kept_but_filtered << " kept by setup but dropped");
      CHECK(wrong == 0);
      CHECK(setup_kept_but_filtered == 0);
      CHECK(dropped > triangles / 3);  // the batch is mostly sub-pixel: the filter must do work
    });
  }
}

TEST_CASE("the triangle filter keeps every triangle setup keeps, small or large", "[raster][simd]") {
  const Viewport viewport{300, 200};
  std::mt19937 rng(22);
  const Batch b = RandomBatch(rng, 2000, 40.0, viewport);  // edges up to ~110 pixels
  ForEachTarget([&] {
    const std::vector<uint32_t> kept = Filter(b, viewport, CullMode::kBack);
    std::vector<bool> in_kept(b.indices.size() / 3, false);
    for (const uint32_t t : kept) in_kept[t] = true;
    size_t missing = 0, setup_kept = 0;
    for (size_t t = 0; t < in_kept.size(); ++t) {
      const uint32_t* i = &b.indices[3 * t];
      if ((b.outcodes[i[0]] | b.outcodes[i[1]] | b.outcodes[i[2]]) != 0) {
        missing += !in_kept[t];  // the caller clips these
        continue;
      }
      const float no_varyings[1] = {};
      ScreenVertex s[3] = {b.vertices[i[0]], b.vertices[i[1]], b.vertices[i[2]]};
      for (ScreenVertex& v : s) v.varyings = no_varyings;
      alignas(8) std::byte storage[TriangleSetupBytes(0)];
      auto& setup = *reinterpret_cast<TriangleSetup*>(storage);
      if (SetupProjectedTriangle(s[0], s[1], s[2], 0, viewport, CullMode::kBack, setup)) {
        ++setup_kept;
        missing += !in_kept[t];
      }
    }
    INFO(setup_kept << " kept by setup, " << missing << " of those (or of the clipped) dropped by the filter");
    CHECK(setup_kept > 500);
    CHECK(missing == 0);
  });
}

TEST_CASE("the triangle filter decides a batch's last triangles, and batches shorter than a vector, alike", "[raster][simd]") {
  const Viewport viewport{97, 61};
  std::mt19937 rng(23);
  const Batch b = RandomBatch(rng, 40, 1.5, viewport);
  ForEachTarget([&] {
    const std::vector<uint32_t> all = Filter(b, viewport, CullMode::kBack);
    for (size_t count = 1; count <= 40; ++count) {
      Batch first = b;
      first.indices.resize(3 * count);
      std::vector<uint32_t> expected;
      for (const uint32_t t : all) {
        if (t < count) expected.push_back(t);
      }
      INFO("the first " << count << " triangles");
      CHECK(Filter(first, viewport, CullMode::kBack) == expected);
    }
    CHECK(all.size() < 30);  // mostly sub-pixel and half culled: the last ones are not all kept
  });
}

}  // namespace knurl::test
