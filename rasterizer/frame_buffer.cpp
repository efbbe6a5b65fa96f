#include "rasterizer/frame_buffer.h"

#include <algorithm>
#include <new>
#include <stdexcept>
#include <string>

namespace knurl {

FrameBuffer::FrameBuffer(int width, int height) : width_(width), height_(height) {
  if (width < 1 || height < 1 || width > kMaxViewportSize || height > kMaxViewportSize) {
    throw std::invalid_argument("resolution " + std::to_string(width) + "x" +
                                std::to_string(height) + " is outside 1.." +
                                std::to_string(kMaxViewportSize) + " per side");
  }
  tiles_x_ = (width + kTileSize - 1) / kTileSize;
  tiles_y_ = (height + kTileSize - 1) / kTileSize;
}

void FrameBuffer::EnsureDepth() {
  if (depth_) return;
  depth_ = hwy::AllocateAligned<float>(static_cast<size_t>(TileCount()) * kPixelsPerTile);
  if (!depth_) throw std::bad_alloc();
  std::fill_n(depth_.get(), static_cast<size_t>(TileCount()) * kPixelsPerTile, 1.0f);
}

void FrameBuffer::EnsureStorage() {
  if (HasStorage()) return;
  EnsureDepth();
  color_ = hwy::AllocateAligned<float>(static_cast<size_t>(TileCount()) * 4 * kPixelsPerTile);
  if (!color_) throw std::bad_alloc();
  for (int tile = 0; tile < TileCount(); ++tile) ClearTile(tile, glm::vec4(0.0f), 1.0f);
}

void FrameBuffer::EnsureRgba8Storage() {
  if (HasRgba8Storage()) return;
  EnsureDepth();
  rgba8_ = hwy::AllocateAligned<uint32_t>(static_cast<size_t>(TileCount()) * kPixelsPerTile);
  if (!rgba8_) throw std::bad_alloc();
  std::fill_n(rgba8_.get(), static_cast<size_t>(TileCount()) * kPixelsPerTile, 0u);
}

void FrameBuffer::ClearTile(int tile, const glm::vec4& color, float depth) {
  float* c = TileColor(tile);
  for (int channel = 0; channel < 4; ++channel) {
    std::fill_n(c + channel * kPixelsPerTile, kPixelsPerTile, color[channel]);
  }
  std::fill_n(TileDepth(tile), kPixelsPerTile, depth);
}

glm::vec4 FrameBuffer::ColorAt(int x, int y) const {
  const float* c = TileColor(static_cast<int>(TileOf(x, y)));
  const int offset = SwizzledPixelOffset(x % kTileSize, y % kTileSize);
  return {c[offset], c[kPixelsPerTile + offset], c[2 * kPixelsPerTile + offset],
          c[3 * kPixelsPerTile + offset]};
}

float FrameBuffer::DepthAt(int x, int y) const {
  return TileDepth(static_cast<int>(TileOf(x, y)))[SwizzledPixelOffset(x % kTileSize, y % kTileSize)];
}

}  // namespace knurl
