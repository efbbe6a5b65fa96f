// Renderer::TileContinuity: a frame split at a depth barrier (the first part keeps its tiles in the
// frame buffer, the second loads them) is the single frame, byte for byte, in either colour form,
// in one wave or many; storage tiles are cleared only where a triangle reaches them, so the tiles
// neither part reaches are handed over as untouched clears. In the ThreadSanitizer binary too.
#include <catch2/catch.hpp>

#include <atomic>
#include <random>
#include <stdexcept>
#include <vector>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/renderer.h"
#include "rasterizer/resolve.h"
#include "rasterizer/tile_resolve.h"
#include "tests/rasterizer/raster_test_util.h"
#include "tests/rasterizer/test_functors.h"

namespace knurl::test {
namespace {

constexpr int kWidth = 200, kHeight = 150;  // tiles of 64: 4 x 3, the last column and row partial

// `count` triangles of random depths and colours with corners in [x0, x1] x [y0, y1] (pixels).
std::vector<ClipVertex> RandomTriangles(int count, double x0, double x1, double y0, double y1, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(x0, x1), y(y0, y1);
  std::uniform_real_distribution<float> unit(0.05f, 0.95f);
  std::vector<ClipVertex> vertices;
  for (int t = 0; t < count; ++t) {
    const float depth = unit(rng);
    const std::vector<float> colour = {unit(rng), unit(rng), unit(rng), 1.0f};
    for (int k = 0; k < 3; ++k) vertices.push_back(ScreenVertex(x(rng), y(rng), kWidth, kHeight, depth, 1.0f, colour));
  }
  return vertices;
}

DrawCommand DrawOf(GeometrySource& source) {
  DrawCommand draw{&source, VaryingsShader(), nullptr, {}};
  draw.state.cull = CullMode::kNone;
  return draw;
}

TEST_CASE("a frame split at a depth barrier is the single frame byte for byte", "[renderer][continuity]") {
  // Part A in the top-left tiles; part B over A and the rows below it. Neither reaches the two
  // right-hand columns of tiles (x >= 128).
  const std::vector<ClipVertex> a = RandomTriangles(300, -20, 110, -20, 60, 3);
  const std::vector<ClipVertex> b = RandomTriangles(300, -20, 110, -20, 160, 4);
  const ClearColor clear(glm::vec4(0.8f, 0.1f, 0.05f, 1.0f), glm::vec4(0.02f, 0.3f, 0.9f, 1.0f));
  Renderer renderer(2);
  for (const size_t per_chunk : {size_t{1000}, size_t{1}}) {  // one wave; waves of 128 chunks
    TriangleListSource part_a(a, 4, per_chunk), part_b(b, 4, per_chunk);
    const DrawCommand draw_a = DrawOf(part_a), draw_b = DrawOf(part_b);
    FrameBuffer whole(kWidth, kHeight);
    const std::vector<DrawCommand> both = {draw_a, draw_b};
    renderer.RenderFrame(whole, clear, both);
    for (const Encoding8 encoding : {Encoding8::kLinear, Encoding8::kSrgb}) {
      for (const Renderer::TileColor tile_color : {Renderer::TileColor::kFloatPlanes, Renderer::TileColor::kLinearRgba8}) {
        if (encoding == Encoding8::kSrgb && tile_color == Renderer::TileColor::kLinearRgba8) continue;
        INFO("triangles per chunk " << per_chunk << ", RGBA8 tiles " << (tile_color == Renderer::TileColor::kLinearRgba8)
                                    << ", sRGB " << (encoding == Encoding8::kSrgb));
        FrameBuffer split(kWidth, kHeight);
        std::atomic<int> first_part_tiles = 0;
        const Renderer::TileDone count = [&](int, const FinishedTile&) { ++first_part_tiles; };
        renderer.RenderFrame(split, clear, {&draw_a, 1}, OutputChannel::kColor, count, tile_color, {.keep = true});
        CHECK(first_part_tiles == split.TileCount());
        std::vector<uint8_t> pixels(static_cast<size_t>(kWidth) * kHeight * 4);
        std::atomic<int> untouched = 0, untouched_reached = 0;
        const Renderer::TileDone resolve = [&](int tile, const FinishedTile& finished) {
          const bool reached = split.TileRectOf(tile).x0 < 128;
          untouched += finished.untouched;
          untouched_reached += finished.untouched && reached;
          ResolveFinishedTile(finished, split.TileRectOf(tile), kWidth, encoding, pixels.data());
        };
        renderer.RenderFrame(split, clear, {&draw_b, 1}, OutputChannel::kColor, resolve, tile_color, {.load = true});
        CHECK(pixels == ResolveRgba8(whole, encoding));
        CHECK(untouched == 6);  // the two right-hand columns of three rows
        CHECK(untouched_reached == 0);
      }
    }
    // Without tile_done the last part leaves every tile in the frame buffer, the unreached ones cleared.
    FrameBuffer split(kWidth, kHeight);
    renderer.RenderFrame(split, clear, {&draw_a, 1}, OutputChannel::kColor, [](int, const FinishedTile&) {},
                         Renderer::TileColor::kFloatPlanes, {.keep = true});
    renderer.RenderFrame(split, clear, {&draw_b, 1}, OutputChannel::kColor, {}, Renderer::TileColor::kFloatPlanes,
                         {.load = true});
    CHECK(ResolveRgba8(split, Encoding8::kLinear) == ResolveRgba8(whole, Encoding8::kLinear));
    CHECK(ResolveDepth(split) == ResolveDepth(whole));
  }
}

TEST_CASE("only tiles a frame kept, in the same colour form, may be loaded", "[renderer][continuity]") {
  Renderer renderer(2);
  FrameBuffer frame(kWidth, kHeight), other(kWidth, kHeight);
  const std::vector<DrawCommand> none;
  const Renderer::TileDone ignore = [](int, const FinishedTile&) {};
  const auto load = [&](FrameBuffer& target, Renderer::TileColor form) {
    renderer.RenderFrame(target, glm::vec4(0.0f), none, OutputChannel::kColor, ignore, form, {.load = true});
  };
  CHECK_THROWS_AS(load(frame, Renderer::TileColor::kFloatPlanes), std::logic_error);  // nothing kept yet
  renderer.RenderFrame(frame, glm::vec4(0.0f), none, OutputChannel::kColor, ignore, Renderer::TileColor::kFloatPlanes,
                       {.keep = true});
  CHECK_THROWS_AS(load(other, Renderer::TileColor::kFloatPlanes), std::logic_error);   // another frame buffer
  CHECK_THROWS_AS(load(frame, Renderer::TileColor::kLinearRgba8), std::logic_error);  // another colour form
  renderer.RenderFrame(frame, glm::vec4(0.0f), none, OutputChannel::kColor, ignore, Renderer::TileColor::kFloatPlanes,
                       {.keep = true});
  CHECK_NOTHROW(load(frame, Renderer::TileColor::kFloatPlanes));
  CHECK_THROWS_AS(load(frame, Renderer::TileColor::kFloatPlanes), std::logic_error);  // that frame kept nothing
}

}  // namespace
}  // namespace knurl::test
