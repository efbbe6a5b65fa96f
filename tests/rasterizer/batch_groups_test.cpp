// Functors that shade several batches at once (tile_raster-inl.h) get the same frame as ones that
// shade them one at a time: the deferred writes of a group land before the next triangle's early
// depth test.
#include <catch2/catch.hpp>

#include <random>

#include <hwy/targets.h>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/renderer.h"
#include "tests/rasterizer/raster_test_util.h"
#include "tests/rasterizer/test_functors.h"

namespace knurl::test {
namespace {

FrameBuffer Render(const std::vector<ClipVertex>& vertices, TileShadeFn shader, int w, int h) {
  TriangleListSource source(vertices, 4);
  FrameBuffer frame(w, h);
  DrawCommand draw{&source, shader, nullptr, {}};
  draw.state.cull = CullMode::kNone;
  Renderer renderer(2);
  renderer.RenderFrame(frame, glm::vec4(-1.0f), {&draw, 1});
  return frame;
}

}  // namespace

TEST_CASE("a functor shading batches in groups draws the frame one shading them singly draws",
          "[raster][groups]") {
  const int w = 200, h = 150;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> coord(-20.0, 220.0), depth(0.05, 0.95), val(-2.0, 2.0);
  // Overlapping triangles at random depths, near and far in random order: a group written after
  // the next triangle's depth test would let far fragments through. Large ones, then small ones
  // (a few pixels: their quads are packed into batches that join groups) piled on a few blocks.
  std::uniform_real_distribution<double> near_centre(40.0, 60.0), corner(-4.0, 4.0);
  std::vector<ClipVertex> vertices;
  for (int t = 0; t < 260; ++t) {
    const float z = static_cast<float>(depth(rng));
    const std::vector<float> varyings = {static_cast<float>(t), static_cast<float>(val(rng)), z, 1.0f};
    const double cx = near_centre(rng), cy = near_centre(rng);
    for (int k = 0; k < 3; ++k) {
      const glm::dvec2 p = t < 60 ? glm::dvec2(coord(rng), coord(rng) * 0.75) : glm::dvec2(cx + corner(rng), cy + corner(rng));
      vertices.push_back(ScreenVertex(p.x, p.y, w, h, z, 1.0f, varyings));
    }
  }
  for (int64_t target : RunnableTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    const FrameBuffer single = Render(vertices, VaryingsShader(), w, h);
    const FrameBuffer grouped = Render(vertices, GroupedVaryingsShader(), w, h);
    int differing = 0, covered = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const glm::vec4 a = single.ColorAt(x, y), b = grouped.ColorAt(x, y);
        differing += a != b;
        covered += a.a > 0.0f;
      }
    }
    INFO("target " << TargetName(target));
    CHECK(covered > w * h / 2);
    CHECK(differing == 0);
  }
  hwy::SetSupportedTargetsForTest(0);
}

}  // namespace knurl::test
