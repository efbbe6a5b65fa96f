// The tile resolve (rasterizer/tile_resolve.h) equals OpenGL's per-pixel UNORM8 conversion of the
// swizzled float tile on every SIMD target (and its sRGB form LinearToSrgb8 pixel by pixel), and a tile of RGBA8 words (ResolveFinishedTile) resolves
// to the same image: whole-width tiles on 64-byte rows (streamed on AVX-512 and AVX2), partial
// tiles, rows off the line alignment and uniform rows, writing no byte outside the tile.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/resolve.h"
#include "rasterizer/tile_resolve.h"
#include "tests/for_each_target.h"

namespace knurl::test {
namespace {

constexpr uint8_t kUntouched = 0xA5;

// Tile colour as the renderer holds it: vector-aligned (the resolve loads whole vectors).
using TileColor = std::vector<float, CacheLineAllocator<float>>;

// Four planes of random values, some outside [0, 1], NaN and infinite.
TileColor RandomTile(uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> value(-0.2f, 1.2f);
  TileColor color(4 * kPixelsPerTile);
  for (float& c : color) c = value(rng);
  color[7] = std::numeric_limits<float>::quiet_NaN();
  color[kPixelsPerTile + 100] = std::numeric_limits<float>::infinity();
  color[2 * kPixelsPerTile + 3000] = -std::numeric_limits<float>::infinity();
  color[3 * kPixelsPerTile + 4095] = 0.5f / 255.0f;  // exactly between two codes: rounds up
  return color;
}

// Every row of the tile one colour, its first pixel's (what a tile holding only a clear is).
TileColor UniformRows(TileColor color) {
  for (int y = 0; y < kTileSize; ++y) {
    for (int x = 1; x < kTileSize; ++x) {
      for (int c = 0; c < 4; ++c) {
        color[c * kPixelsPerTile + SwizzledPixelOffset(x, y)] = color[c * kPixelsPerTile + SwizzledPixelOffset(0, y)];
      }
    }
  }
  return color;
}

// The tile as RGBA8 words (R in the low byte), each channel converted by ToUnorm8.
std::vector<uint32_t, CacheLineAllocator<uint32_t>> Words(const TileColor& color) {
  std::vector<uint32_t, CacheLineAllocator<uint32_t>> words(kPixelsPerTile);
  for (int o = 0; o < kPixelsPerTile; ++o) {
    for (int c = 0; c < 4; ++c) words[o] |= uint32_t{ToUnorm8(color[c * kPixelsPerTile + o])} << (8 * c);
  }
  return words;
}

// The image `image_width` x `rows` with the tile at `rect` resolved as OpenGL would (sRGB: red,
// green and blue by LinearToSrgb8, one pixel at a time), every other byte kUntouched.
std::vector<uint8_t> Expected(const TileColor& color, const TileRect& rect, int image_width, int rows,
                              Encoding8 encoding = Encoding8::kLinear) {
  std::vector<uint8_t> image(static_cast<size_t>(image_width) * rows * 4, kUntouched);
  for (int y = 0; y < rect.height; ++y) {
    for (int x = 0; x < rect.width; ++x) {
      const int o = SwizzledPixelOffset(x, y);
      for (int c = 0; c < 4; ++c) {
        const float v = color[c * kPixelsPerTile + o];
        image[(static_cast<size_t>(rect.y0 + y) * image_width + rect.x0 + x) * 4 + c] =
            encoding == Encoding8::kSrgb && c < 3 ? LinearToSrgb8(v) : ToUnorm8(v);
      }
    }
  }
  return image;
}

TEST_CASE("the tile resolve equals the per-pixel UNORM8 conversion on every target", "[resolve][simd]") {
  const TileColor random = RandomTile(3), uniform = UniformRows(random);
  constexpr int kWidth = 192, kRows = 130;  // 768-byte rows: 64-byte multiples
  struct Case {
    TileRect rect;
    size_t misalign;  // bytes the image starts past a 64-byte line
    bool uniform_rows;
  };
  const Case cases[] = {
      {{64, 0, 64, 64}, 0, false},    // whole tile on lines: streamed on AVX-512 and AVX2
      {{128, 64, 64, 64}, 0, false},  // the same at another tile
      {{0, 128, 64, 2}, 0, false},    // whole width, two rows (the frame's last)
      {{128, 0, 40, 64}, 0, false},   // partial width
      {{64, 0, 64, 64}, 4, false},    // whole tile, rows off the lines
      {{0, 64, 64, 37}, 0, true},     // uniform rows, whole width on lines: streamed as above
      {{64, 64, 64, 64}, 4, true},    // uniform rows off the lines
      {{128, 64, 40, 64}, 0, true},   // uniform rows, partial width
  };
  for (const Case& c : cases) {
    INFO("tile at " << c.rect.x0 << "," << c.rect.y0 << " " << c.rect.width << "x" << c.rect.height << ", misaligned by "
                    << c.misalign << (c.uniform_rows ? ", uniform rows" : ""));
    const TileColor& color = c.uniform_rows ? uniform : random;
    const std::vector<uint8_t> expected = Expected(color, c.rect, kWidth, kRows);
    const auto words = Words(color);
    ForEachTarget([&] {
      for (const bool from_words : {false, true}) {
        INFO((from_words ? "RGBA8 words" : "float planes"));
        Rgba8Image storage(expected.size() + 64, kUntouched);
        uint8_t* image = storage.data() + c.misalign;
        if (from_words) {
          FinishedTile tile;
          tile.rgba8 = words.data();
          tile.untouched = c.uniform_rows;
          ResolveFinishedTile(tile, c.rect, kWidth, Encoding8::kLinear, image);
        } else {
          ResolveTileRgba8(color.data(), c.rect, kWidth, Encoding8::kLinear, image, c.uniform_rows);
        }
        CHECK(std::vector<uint8_t>(image, image + expected.size()) == expected);
        CHECK(storage[expected.size() + c.misalign] == kUntouched);  // nothing written past the image
      }
    });
  }
}

TEST_CASE("the sRGB tile resolve equals LinearToSrgb8 pixel by pixel on every target", "[resolve][simd]") {
  // Every table entry's neighbourhood: values just below, at and above each entry's midpoint.
  TileColor ramp = RandomTile(5);
  for (int o = 0; o < kPixelsPerTile; ++o) {
    const float entry = static_cast<float>(o) / kPixelsPerTile;
    ramp[o] = entry + 0.5f / (1 << kSrgbTableBits);
    ramp[kPixelsPerTile + o] = std::nextafter(ramp[o], 0.0f);
  }
  const TileColor random = RandomTile(6), uniform = UniformRows(random);
  constexpr int kWidth = 192, kRows = 130;
  const TileRect whole{64, 0, 64, 64}, partial{128, 64, 40, 64};
  const TileColor* const colors[] = {&ramp, &random, &uniform};
  for (const TileColor* color : colors) {
    for (const TileRect& rect : {whole, partial}) {
      const bool uniform_rows = color == &uniform;
      const std::vector<uint8_t> expected = Expected(*color, rect, kWidth, kRows, Encoding8::kSrgb);
      ForEachTarget([&] {
        Rgba8Image image(expected.size(), kUntouched);
        ResolveTileRgba8(color->data(), rect, kWidth, Encoding8::kSrgb, image.data(), uniform_rows);
        CHECK(std::vector<uint8_t>(image.begin(), image.end()) == expected);
      });
    }
  }
}

TEST_CASE("a tile of linear RGBA8 words is not resolved as sRGB", "[resolve]") {
  const auto words = Words(RandomTile(4));
  FinishedTile tile;
  tile.rgba8 = words.data();
  Rgba8Image image(64 * 64 * 4);
  CHECK_THROWS_AS(ResolveFinishedTile(tile, {0, 0, 64, 64}, 64, Encoding8::kSrgb, image.data()), std::invalid_argument);
}

}  // namespace
}  // namespace knurl::test
