// Micro-triangles rasterized visibility first, each visible pixel then shaded once with its own
// triangle's planes (visibility_raster-inl.h), draw the frame quad shading draws, bit for bit:
// the same owner per pixel (the first of the nearest), varyings and quad derivatives.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <random>

#include <hwy/targets.h>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/renderer.h"
#include "tests/rasterizer/raster_test_util.h"
#include "tests/rasterizer/test_functors.h"

namespace knurl::test {
namespace {

FrameBuffer Render(const std::vector<ClipVertex>& vertices, TileShadeFn shader, int w, int h) {
  TriangleListSource source(vertices, kDerivativeTestVaryings, 700);
  return RenderWith(source, shader, w, h);
}

// `count` triangles at random places, depths and clip w (so varyings are perspective-correct and
// their derivatives vary), each of the corners `shape(rng, centre)` gives; every other one has the
// corners of the one before, at the same depth or another, so pixels are owned by the first of
// equals and by nearer triangles drawn later.
template <class Shape>
std::vector<ClipVertex> RandomTriangles(int count, int w, int h, unsigned seed, const Shape& shape) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> px(-4.0, w + 4.0), py(-4.0, h + 4.0);
  std::uniform_real_distribution<float> depth(0.1f, 0.9f), clip_w(0.5f, 4.0f), value(-3.0f, 3.0f);
  std::vector<ClipVertex> vertices;
  for (int t = 0; t < count; ++t) {
    const float z = depth(rng);
    const glm::dvec2 centre(px(rng), py(rng));
    const std::array<glm::dvec2, 3> corners = shape(rng, centre);
    for (int k = 0; k < 3; ++k) {
      ClipVertex v;
      if (t % 2 == 1) {
        v = vertices[vertices.size() - 3];  // the same corner of the triangle before
        if (t % 4 == 3) v.clip.z = (2.0f * z - 1.0f) * v.clip.w;
      } else {
        v = ScreenVertex(corners[k].x, corners[k].y, w, h, z, clip_w(rng));
      }
      for (int k = 0; k < kDerivativeTestVaryings; ++k) v.varyings[k] = value(rng);
      vertices.push_back(v);
    }
  }
  return vertices;
}

// Triangles about `size` pixels across: corners `size` pixels apart each way, jittered by up to a
// quarter of it, a box of at least size / 2 each way (beyond 256 pixels once size is 40).
std::vector<ClipVertex> Triangles(int count, double size, int w, int h, unsigned seed) {
  return RandomTriangles(count, w, h, seed, [size](std::mt19937& rng, glm::dvec2 centre) {
    std::uniform_real_distribution<double> jitter(-0.25 * size, 0.25 * size);
    std::array<glm::dvec2, 3> corners;
    for (int k = 0; k < 3; ++k) {
      const glm::dvec2 corner = glm::dvec2(k == 1 ? size : -size, k == 2 ? size : -size) * 0.5;
      corners[k] = centre + corner + glm::dvec2(jitter(rng), jitter(rng));
    }
    return corners;
  });
}

// Slivers `length` pixels long and about a pixel wide at random angles, as displacement stretches
// micro-triangles on a silhouette: boxes of up to length x length pixels, most wider than setup's
// centre tests, so the first pass walks their blocks.
std::vector<ClipVertex> Slivers(int count, double length, int w, int h, unsigned seed) {
  return RandomTriangles(count, w, h, seed, [length](std::mt19937& rng, glm::dvec2 centre) {
    const double a = std::uniform_real_distribution<double>(0.0, 6.2831853)(rng);
    const glm::dvec2 along = glm::dvec2(std::cos(a), std::sin(a)) * (length * 0.5), across(-std::sin(a) * 0.5, std::cos(a) * 0.5);
    return std::array<glm::dvec2, 3>{centre - along, centre + along, centre + across * 1.4};
  });
}

}  // namespace

TEST_CASE("micro-triangles shaded visibility first give the frame quad shading gives", "[raster][visibility]") {
  const int w = 203, h = 141;  // partial tiles on the right and bottom
  // Pixel-sized triangles and 14-pixel slivers (the two-pass path), and larger triangles, which go
  // to quad shading.
  const auto size = GENERATE(1.5, 14.0, 40.0);
  const bool micro = size < 20.0, slivers = size == 14.0;
  const std::vector<ClipVertex> vertices = slivers ? Slivers(40000, size, w, h, 11) : Triangles(micro ? 80000 : 1500, size, w, h, 7);
  for (int64_t target : RunnableTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    const FrameBuffer quads = Render(vertices, QuadShadedDerivativesShader(), w, h);
    const size_t pixel_batches = VisibleFirstPixelBatches();
    const FrameBuffer visible = Render(vertices, VisibleFirstDerivativesShader(), w, h);
    // Micro-triangles take the two passes, larger ones quad shading.
    CHECK((VisibleFirstPixelBatches() > pixel_batches) == micro);
    int differing = 0, covered = 0, sloped = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const glm::vec4 a = quads.ColorAt(x, y), b = visible.ColorAt(x, y);
        differing += a != b || quads.DepthAt(x, y) != visible.DepthAt(x, y);
        covered += a != glm::vec4(-1.0f);
        sloped += a.g != 0.0f && a.b != 0.0f;
      }
    }
    INFO("target " << TargetName(target) << ", " << (slivers ? "slivers" : "triangles") << " of " << size << " px: " << differing
                   << " pixels differ");
    CHECK(covered > w * h / 2);
    CHECK(sloped > covered / 2);
    CHECK(differing == 0);
  }
  hwy::SetSupportedTargetsForTest(0);
}

}  // namespace knurl::test
