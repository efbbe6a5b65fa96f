// The tile clear (rasterizer/tile_clear.h) sets every pixel's depth to 1 and its colour to the
// clear, flat or a vertical gradient, as float planes or as RGBA8 words, on every SIMD target.
#include <catch2/catch.hpp>

#include <vector>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/resolve.h"
#include "rasterizer/tile_clear.h"
#include "rasterizer/tile_resolve.h"
#include "tests/for_each_target.h"

namespace knurl::test {
namespace {

using TileBuffer = std::vector<float, CacheLineAllocator<float>>;

TEST_CASE("a tile clear sets every pixel's depth and colour on every target", "[renderer][clear][simd]") {
  const glm::vec4 top(0.1f, 0.2f, 0.3f, 1.0f), bottom(0.9f, 0.5f, 0.0f, 0.25f);
  constexpr int kTileY0 = 64, kFrameHeight = 300;
  ForEachTarget([&] {
    for (const bool gradient : {false, true}) {
      TileBuffer color(4 * kPixelsPerTile, -7.0f), depth(kPixelsPerTile, -7.0f), word_depth(kPixelsPerTile, -7.0f);
      std::vector<uint32_t, CacheLineAllocator<uint32_t>> words(kPixelsPerTile, 0xDEADBEEFu);
      ClearTileBuffers(color.data(), depth.data(), top, gradient ? bottom : top, kTileY0, kFrameHeight);
      ClearTileRgba8(words.data(), word_depth.data(), top, gradient ? bottom : top, kTileY0, kFrameHeight);
      int wrong = 0, wrong_words = 0;
      for (int y = 0; y < kTileSize; ++y) {
        const float t = (static_cast<float>(kTileY0 + y) + 0.5f) / kFrameHeight;
        // The product in its own statement: a compiler may not fuse it into the add (the sanitizer
        // build targets FMA), as the clear itself does not.
        const glm::vec4 step = (bottom - top) * t;
        const glm::vec4 expected = gradient ? top + step : top;
        for (int x = 0; x < kTileSize; ++x) {
          const int o = SwizzledPixelOffset(x, y);
          wrong += depth[o] != 1.0f;
          for (int c = 0; c < 4; ++c) wrong += color[c * kPixelsPerTile + o] != expected[c];
          uint32_t word = 0;
          for (int c = 0; c < 4; ++c) word |= uint32_t{ToUnorm8(expected[c])} << (8 * c);
          wrong_words += word_depth[o] != 1.0f || words[o] != word;
        }
      }
      INFO((gradient ? "gradient" : "flat"));
      CHECK(wrong == 0);
      CHECK(wrong_words == 0);
    }
  });
}

}  // namespace
}  // namespace knurl::test
