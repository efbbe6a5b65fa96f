// Submission order across waves: a frame of many chunks is binned and shaded in waves, the next
// wave binned while the tiles drain the current one; the image must be the one-wave image.
// In the ThreadSanitizer binary too (tools/sanitize.sh), which checks the binning beside shading.
#include <catch2/catch.hpp>

#include <random>

#include "tests/rasterizer/raster_test_util.h"
#include "tests/rasterizer/test_functors.h"

namespace knurl::test {

TEST_CASE("the last triangle drawn wins across many waves at any thread count", "[determinism]") {
  // Depth test off: every pixel keeps the colour of the last triangle covering it, so the image
  // shows whether the tiles replayed the waves (binned one beside the other's shading) in order.
  const int w = 160, h = 120;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> coord(-20.0, 180.0);
  std::vector<ClipVertex> triangles;
  const int count = 600;  // a chunk each: 5 waves or more at 8 threads (128 chunks a wave)
  for (int t = 0; t < count; ++t) {
    const float id = static_cast<float>(t + 1) / count;
    for (int k = 0; k < 3; ++k) triangles.push_back(ScreenVertex(coord(rng), coord(rng), w, h, 0.5f, 1.0f, {id, 0, 0, 1}));
  }
  auto render = [&](size_t per_chunk, int threads, FrameStats& stats) {
    TriangleListSource source(triangles, 4, per_chunk);
    FrameBuffer frame(w, h);
    DrawCommand draw{&source, VaryingsShader(), nullptr, {}};
    draw.state.cull = CullMode::kNone;
    draw.state.depth_test = false;
    Renderer renderer(threads);
    stats = renderer.RenderFrame(frame, glm::vec4(0.0f), {&draw, 1});
    return frame;
  };
  FrameStats one_chunk_stats;
  const FrameBuffer one_chunk = render(triangles.size(), 1, one_chunk_stats);
  CHECK(one_chunk_stats.waves == 1);
  for (int threads : {1, 2, 8}) {
    FrameStats stats;
    const FrameBuffer frame = render(1, threads, stats);  // a chunk per triangle
    int differing = 0, covered = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        differing += frame.ColorAt(x, y) != one_chunk.ColorAt(x, y);
        covered += frame.ColorAt(x, y).r > 0.0f;
      }
    }
    INFO(threads << " threads, " << stats.waves << " waves");
    CHECK(stats.waves > 3);
    CHECK(stats.set_up_triangles == one_chunk_stats.set_up_triangles);
    CHECK(covered > w * h / 2);
    CHECK(differing == 0);
  }
}

}  // namespace knurl::test
