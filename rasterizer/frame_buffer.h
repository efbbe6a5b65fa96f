// Frame buffer: linear float colour (RGBA) and 32-bit float depth for one frame, stored tile by tile
// in the order the tile rasterizer touches them: per 64x64 tile, 4x4 blocks of 2x2 quads, so one SIMD
// batch of quads is one contiguous load/store. resolve.h turns it into linear images.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <hwy/aligned_allocator.h>
#include <glm/glm.hpp>

#include "rasterizer/raster_limits.h"
#include "rasterizer/tile_resolve.h"

namespace knurl {

// Offset of pixel (x, y) of a tile (0 <= x, y < 64) inside the tile's swizzled arrays: block-major
// (16x16 blocks of 4x4 pixels, row by row), then quad-major inside the block (quads (0,0), (2,0),
// (0,2), (2,2)), then (0,0), (1,0), (0,1), (1,1) inside the quad.
constexpr int SwizzledPixelOffset(int x, int y) {
  const int block = (y / 4) * kQuadBlocksPerTileSide + (x / 4);
  const int quad = ((y / 2) % 2) * 2 + ((x / 2) % 2);
  const int in_quad = (y % 2) * 2 + (x % 2);
  return block * 16 + quad * 4 + in_quad;
}

class FrameBuffer {
 public:
  // Width and height must be in [1, kMaxViewportSize] (checked: throws std::invalid_argument).
  FrameBuffer(int width, int height);

  int Width() const { return width_; }
  int Height() const { return height_; }
  int TilesX() const { return tiles_x_; }
  int TilesY() const { return tiles_y_; }
  int TileCount() const { return tiles_x_ * tiles_y_; }

  // Four planes (R, G, B, A) of kPixelsPerTile floats each.
  float* TileColor(int tile) { return color_.get() + static_cast<size_t>(tile) * 4 * kPixelsPerTile; }
  const float* TileColor(int tile) const {
    return color_.get() + static_cast<size_t>(tile) * 4 * kPixelsPerTile;
  }
  float* TileDepth(int tile) { return depth_.get() + static_cast<size_t>(tile) * kPixelsPerTile; }
  const float* TileDepth(int tile) const {
    return depth_.get() + static_cast<size_t>(tile) * kPixelsPerTile;
  }

  TileRect TileRectOf(int tile) const {
    const int x0 = (tile % tiles_x_) * kTileSize, y0 = (tile / tiles_x_) * kTileSize;
    return {x0, y0, std::min(kTileSize, width_ - x0), std::min(kTileSize, height_ - y0)};
  }

  // Full-frame storage is allocated on first use: a frame resolved tile by tile straight into an
  // 8-bit image (Renderer::RenderFrame with tile_done) in scratch tiles never needs it.
  void EnsureStorage();
  bool HasStorage() const { return color_ != nullptr; }
  // The colour as linear RGBA8 words instead (Renderer::TileColor::kLinearRgba8, same swizzle), for
  // frames resolved tile by tile that keep their tiles here: a quarter of the float planes' bytes.
  void EnsureRgba8Storage();
  bool HasRgba8Storage() const { return rgba8_ != nullptr; }
  uint32_t* TileRgba8(int tile) { return rgba8_.get() + static_cast<size_t>(tile) * kPixelsPerTile; }

  void ClearTile(int tile, const glm::vec4& color, float depth);

  // Scalar access for tests and resolve.
  glm::vec4 ColorAt(int x, int y) const;
  float DepthAt(int x, int y) const;

 private:
  size_t TileOf(int x, int y) const { return static_cast<size_t>(y / kTileSize) * tiles_x_ + x / kTileSize; }
  int width_, height_, tiles_x_, tiles_y_;
  hwy::AlignedFreeUniquePtr<float[]> color_;  // vector-aligned: batches are aligned loads
  hwy::AlignedFreeUniquePtr<float[]> depth_;
  hwy::AlignedFreeUniquePtr<uint32_t[]> rgba8_;
  void EnsureDepth();
};

}  // namespace knurl
