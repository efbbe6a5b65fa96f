#include "rasterizer/resolve.h"

#include "rasterizer/frame_buffer.h"
#include "rasterizer/parallel_loop.h"
#include "rasterizer/tile_resolve.h"

#include <array>
#include <cmath>
#include <cstring>

namespace knurl {
namespace {

// Linear values quantised to 12 bits map to sRGB bytes through a table: exact to the byte for the
// UNORM8 result except within 1/8192 of a rounding boundary.
std::array<int32_t, (1 << kSrgbTableBits) + 1> BuildSrgbTable() {
  std::array<int32_t, (1 << kSrgbTableBits) + 1> table{};
  for (size_t i = 0; i < table.size(); ++i) {
    const double linear = static_cast<double>(i) / (1 << kSrgbTableBits);
    const double srgb = linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
    table[i] = static_cast<int32_t>(std::lround(std::min(1.0, std::max(0.0, srgb)) * 255.0));
  }
  return table;
}

template <class PerPixel>
void ForEachPixel(const FrameBuffer& frame, PerPixel per_pixel) {
  ParallelFor(0, frame.TileCount(), [&](int tile) {
    const int x0 = (tile % frame.TilesX()) * kTileSize;
    const int y0 = (tile / frame.TilesX()) * kTileSize;
    const int x1 = std::min(frame.Width(), x0 + kTileSize);
    const int y1 = std::min(frame.Height(), y0 + kTileSize);
    const float* color = frame.TileColor(tile);
    const float* depth = frame.TileDepth(tile);
    for (int y = y0; y < y1; ++y) {
      for (int x = x0; x < x1; ++x) {
        const int o = SwizzledPixelOffset(x - x0, y - y0);
        const float rgba[4] = {color[o], color[kPixelsPerTile + o], color[2 * kPixelsPerTile + o],
                               color[3 * kPixelsPerTile + o]};
        per_pixel(static_cast<size_t>(y) * frame.Width() + x, rgba, depth[o]);
      }
    }
  });
}

}  // namespace

const int32_t* SrgbTable() {
  static const auto table = BuildSrgbTable();
  return table.data();
}

uint8_t LinearToSrgb8(float linear) {
  const float c = linear > 0.0f ? (linear < 1.0f ? linear : 1.0f) : 0.0f;
  return static_cast<uint8_t>(SrgbTable()[static_cast<size_t>(c * (1 << kSrgbTableBits) + 0.5f)]);
}

std::vector<uint8_t> ResolveRgba8(const FrameBuffer& frame, Encoding8 encoding) {
  std::vector<uint8_t> out(static_cast<size_t>(frame.Width()) * frame.Height() * 4);
  ParallelFor(0, frame.TileCount(), [&](int tile) {
    const TileRect rect = frame.TileRectOf(tile);
    ResolveTileRgba8(frame.TileColor(tile), rect, frame.Width(), encoding, out.data());
  });
  return out;
}

std::vector<float> ResolveRgbaFloat(const FrameBuffer& frame) {
  std::vector<float> out(static_cast<size_t>(frame.Width()) * frame.Height() * 4);
  ForEachPixel(frame, [&](size_t index, const float* rgba, float) {
    for (int c = 0; c < 4; ++c) out[index * 4 + c] = rgba[c];
  });
  return out;
}

std::vector<float> ResolveDepth(const FrameBuffer& frame) {
  std::vector<float> out(static_cast<size_t>(frame.Width()) * frame.Height());
  ForEachPixel(frame, [&](size_t index, const float*, float depth) { out[index] = depth; });
  return out;
}

}  // namespace knurl
