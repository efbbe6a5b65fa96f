// Deferred shading in the tile raster (tile_raster-inl.h) — quads packed across triangles, and
// functors that shade several batches at once — draws the frame that triangles drawn one at a time
// give: pending writes land before the next triangle's early depth test reads a pixel they own.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <hwy/targets.h>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/renderer.h"
#include "rasterizer/triangle_setup.h"
#include "tests/rasterizer/raster_test_util.h"
#include "tests/rasterizer/test_functors.h"

namespace knurl::test {
namespace {

FrameBuffer Render(const std::vector<ClipVertex>& vertices, TileShadeFn shader, int w, int h) {
  TriangleListSource source(vertices, 4);
  return RenderWith(source, shader, w, h);
}

}  // namespace

TEST_CASE("a functor shading batches in groups draws the frame one shading them singly draws",
          "[raster][groups]") {
  const int w = 200, h = 150;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coord(-20.0, 220.0), depth(0.05, 0.95), val(-2.0, 2.0);
  // Overlapping triangles at random depths, near and far in random order: a group written after
  // the next triangle's depth test would let far fragments through. Large ones, then small ones
  // (a pixel or two: their quads are packed into batches carried on to the next triangle and into
  // groups), in pairs of the same corners so that a pair's second meets the first's pending quads,
  // then pairs of a few pixels across (covered strip by strip, ShadeInStrips).
  std::uniform_real_distribution<double> small_x(20.0, 180.0), small_y(20.0, 130.0), corner(-1.5, 1.5);
  std::uniform_real_distribution<double> strip_corner(-14.0, 14.0);
  std::vector<ClipVertex> vertices;
  glm::dvec2 corners[3];
  for (int t = 0; t < 1460; ++t) {
    const float z = static_cast<float>(depth(rng));
    const std::vector<float> varyings = {static_cast<float>(t), static_cast<float>(val(rng)), z, 1.0f};
    if (t >= 60 && t % 2 == 0) {
      const glm::dvec2 centre(small_x(rng), small_y(rng));
      for (glm::dvec2& c : corners) {
        c = centre + (t < 1060 ? glm::dvec2(corner(rng), corner(rng)) : glm::dvec2(strip_corner(rng), strip_corner(rng)));
      }
    }
    for (int k = 0; k < 3; ++k) {
      const glm::dvec2 p = t < 60 ? glm::dvec2(coord(rng), coord(rng) * 0.75) : corners[k];
      vertices.push_back(ScreenVertex(p.x, p.y, w, h, z, 1.0f, varyings));
    }
  }
  // The frame drawn one triangle at a time: each triangle's varyings are constant (its three
  // vertices share them), so a pixel shows the nearest triangle covering it, the first on a tie.
  std::vector<glm::vec4> expected(static_cast<size_t>(w) * h, glm::vec4(-1.0f));
  std::vector<float> nearest(static_cast<size_t>(w) * h, 1.0f);
  for (size_t t = 0; t < vertices.size(); t += 3) {
    alignas(8) std::byte storage[TriangleSetupBytes(4)];
    auto& setup = *reinterpret_cast<TriangleSetup*>(storage);
    if (!SetupTriangle(vertices[t], vertices[t + 1], vertices[t + 2], 4, {w, h}, CullMode::kNone, setup)) continue;
    const float z = vertices[t].varyings[2];
    for (int y = setup.min_y; y <= setup.max_y; ++y) {
      for (int x = setup.min_x; x <= setup.max_x; ++x) {
        bool inside = true;
        for (int e = 0; e < 3 && inside; ++e) inside = EvaluateEdge(setup.edges[e], x, y) >= 0;
        const size_t i = static_cast<size_t>(y) * w + x;
        if (!inside || !(z < nearest[i])) continue;
        nearest[i] = z;
        const float* v = vertices[t].varyings.data();
        expected[i] = glm::vec4(v[0], v[1], v[2], v[3]);
      }
    }
  }
  for (int64_t target : RunnableTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    const FrameBuffer single = Render(vertices, VaryingsShader(), w, h);
    const FrameBuffer grouped = Render(vertices, GroupedVaryingsShader(), w, h);
    int differing = 0, wrong = 0, covered = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const glm::vec4 a = single.ColorAt(x, y), b = grouped.ColorAt(x, y);
        differing += a != b;
        covered += a.a > 0.0f;
        const glm::vec4 e = expected[static_cast<size_t>(y) * w + x];
        if (e.a > 0.0f) wrong += glm::any(glm::greaterThan(glm::abs(a - e), glm::vec4(1e-4f * (1.0f + std::abs(e.x)))));
      }
    }
    INFO("target " << TargetName(target) << ": " << wrong << " pixels unlike the reference, " << differing
                   << " grouped unlike single");
    CHECK(covered > w * h / 2);
    CHECK(wrong == 0);
    CHECK(differing == 0);
  }
  hwy::SetSupportedTargetsForTest(0);
}

}  // namespace knurl::test
