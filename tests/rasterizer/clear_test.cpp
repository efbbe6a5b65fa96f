// Renderer::RenderFrame's clear (rasterizer/renderer.h ClearColor): a flat colour, or a vertical
// gradient linear in the row centre from the top row to the bottom row, across tile borders.
#include <catch2/catch.hpp>
#include <atomic>
#include <cmath>
#include <vector>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/renderer.h"
#include "rasterizer/resolve.h"
#include "rasterizer/tile_resolve.h"
#include "tests/rasterizer/raster_test_util.h"
#include "tests/rasterizer/test_functors.h"

namespace knurl {
namespace {

TEST_CASE("a gradient clear is linear in the row from the top colour to the bottom one", "[renderer][clear]") {
  // 150 x 130: partial tiles on the right and at the bottom; two worker threads.
  Renderer renderer(2);
  FrameBuffer frame(150, 130);
  const glm::vec4 top(0.1f, 0.2f, 0.6f, 1.0f), bottom(0.6f, 0.7f, 0.8f, 1.0f);
  renderer.RenderFrame(frame, ClearColor(top, bottom), std::vector<DrawCommand>{});
  float worst = 0.0f;
  for (int y = 0; y < frame.Height(); ++y) {
    const glm::vec4 expected = top + (bottom - top) * ((y + 0.5f) / frame.Height());
    for (int x = 0; x < frame.Width(); ++x) {
      const glm::vec4 c = frame.ColorAt(x, y);
      for (int k = 0; k < 4; ++k) worst = std::max(worst, std::abs(c[k] - expected[k]));
      REQUIRE(frame.DepthAt(x, y) == 1.0f);
    }
  }
  INFO("largest difference from the row's linear colour: " << worst);
  CHECK(worst <= 1e-6f);
  // A flat clear stays one colour everywhere.
  renderer.RenderFrame(frame, glm::vec4(0.3f, 0.4f, 0.5f, 1.0f), std::vector<DrawCommand>{});
  CHECK(frame.ColorAt(0, 0) == glm::vec4(0.3f, 0.4f, 0.5f, 1.0f));
  CHECK(frame.ColorAt(149, 129) == glm::vec4(0.3f, 0.4f, 0.5f, 1.0f));
}

TEST_CASE("frames resolved tile by tile show each frame's own clear, whatever the last frame drew",
          "[renderer][clear]") {
  // The per-thread scratch tiles skip clearing when they still hold the clear: a frame after one
  // with a triangle, another clear colour, or a gradient must not see stale pixels.
  Renderer renderer(2);
  FrameBuffer frame(200, 150);
  // A triangle over the top-left corner (NDC), drawn in white.
  std::vector<ClipVertex> corner(3);
  corner[0].clip = {-1.0f, 1.0f, 0.0f, 1.0f}, corner[1].clip = {-1.0f, -0.2f, 0.0f, 1.0f};
  corner[2].clip = {0.2f, 1.0f, 0.0f, 1.0f};
  test::TriangleListSource triangle(corner, 0);
  test::ConstantColorParams white{glm::vec4(1.0f)};
  std::vector<DrawCommand> draws = {{&triangle, test::ConstantColorShader(), &white, {}}};
  std::vector<glm::vec4> seen(static_cast<size_t>(frame.Width()) * frame.Height());
  const Renderer::TileDone keep = [&](int tile, const FinishedTile& finished) {
    const float* color = finished.color;
    const TileRect r = frame.TileRectOf(tile);
    for (int y = r.y0; y < r.y0 + r.height; ++y) {
      for (int x = r.x0; x < r.x0 + r.width; ++x) {
        const int o = SwizzledPixelOffset(x - r.x0, y - r.y0);
        seen[static_cast<size_t>(y) * frame.Width() + x] = {color[o], color[kPixelsPerTile + o],
                                                             color[2 * kPixelsPerTile + o], color[3 * kPixelsPerTile + o]};
      }
    }
  };
  const glm::vec4 red(1, 0, 0, 1), blue(0, 0, 1, 1);
  auto pixel = [&](int x, int y) { return seen[static_cast<size_t>(y) * frame.Width() + x]; };
  renderer.RenderFrame(frame, red, draws, OutputChannel::kColor, keep);
  CHECK(pixel(2, 2) == glm::vec4(1.0f));
  CHECK(pixel(199, 149) == red);
  renderer.RenderFrame(frame, red, std::vector<DrawCommand>{}, OutputChannel::kColor, keep);
  CHECK(pixel(2, 2) == red);  // the white is gone
  renderer.RenderFrame(frame, blue, std::vector<DrawCommand>{}, OutputChannel::kColor, keep);
  CHECK(pixel(2, 2) == blue);
  CHECK(pixel(199, 149) == blue);
  renderer.RenderFrame(frame, ClearColor(red, blue), std::vector<DrawCommand>{}, OutputChannel::kColor, keep);
  const glm::vec4 row_0 = red + (blue - red) * (0.5f / frame.Height());
  const glm::vec4 row_149 = red + (blue - red) * (149.5f / frame.Height());
  CHECK(glm::length(pixel(5, 0) - row_0) < 1e-6f);
  CHECK(glm::length(pixel(5, 149) - row_149) < 1e-6f);
}

TEST_CASE("tiles no triangle reached are reported untouched and resolve to the same bytes by their rows",
          "[renderer][clear]") {
  // 200 x 150 (partial tiles) with a triangle over the top-left corner; flat and gradient clears,
  // linear and sRGB, float tiles and (linear) RGBA8 tiles, one after the other so a scratch tile
  // holding the clear in one form is not taken for the other: the tile-by-tile resolve, untouched
  // tiles by their first column, must equal the whole-frame resolve of the same frame byte for byte.
  Renderer renderer(2);
  FrameBuffer tiled(200, 150), whole(200, 150);
  std::vector<ClipVertex> corner(3);
  corner[0].clip = {-1.0f, 1.0f, 0.0f, 1.0f}, corner[1].clip = {-1.0f, -0.2f, 0.0f, 1.0f};
  corner[2].clip = {0.2f, 1.0f, 0.0f, 1.0f};
  test::TriangleListSource triangle(corner, 0);
  test::ConstantColorParams white{glm::vec4(0.9f, 0.6f, 0.3f, 1.0f)};
  const std::vector<DrawCommand> draws = {{&triangle, test::ConstantColorShader(), &white, {}}};
  const glm::vec4 red(0.8f, 0.1f, 0.05f, 1.0f), blue(0.02f, 0.3f, 0.9f, 1.0f);
  for (const ClearColor& clear : {ClearColor(red), ClearColor(red, blue)}) {
    for (const Encoding8 encoding : {Encoding8::kLinear, Encoding8::kSrgb}) {
      for (const Renderer::TileColor tile_color : {Renderer::TileColor::kFloatPlanes, Renderer::TileColor::kLinearRgba8}) {
        if (encoding == Encoding8::kSrgb && tile_color == Renderer::TileColor::kLinearRgba8) continue;
        std::vector<uint8_t> pixels(static_cast<size_t>(tiled.Width()) * tiled.Height() * 4);
        std::atomic<int> untouched_tiles = 0, touched_tiles = 0, rgba8_tiles = 0;
        const Renderer::TileDone resolve = [&](int tile, const FinishedTile& finished) {
          ++(finished.untouched ? untouched_tiles : touched_tiles);
          rgba8_tiles += finished.rgba8 != nullptr;
          ResolveFinishedTile(finished, tiled.TileRectOf(tile), tiled.Width(), encoding, pixels.data());
        };
        renderer.RenderFrame(tiled, clear, draws, OutputChannel::kColor, resolve, tile_color);
        renderer.RenderFrame(whole, clear, draws);
        CHECK(pixels == ResolveRgba8(whole, encoding));
        CHECK(rgba8_tiles == (tile_color == Renderer::TileColor::kLinearRgba8 ? tiled.TileCount() : 0));
        // The triangle covers the top-left tiles only; every other tile is reported untouched.
        CHECK(touched_tiles > 0);
        CHECK(untouched_tiles > touched_tiles);
        CHECK(untouched_tiles + touched_tiles == tiled.TileCount());
      }
    }
  }
}

}  // namespace
}  // namespace knurl
