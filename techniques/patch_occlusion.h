// Occlusion culling of displacement patches in passes. A frame's adaptively diced patches are
// drawn in a few passes over the same tiles, nearest first (DisplacedSurfaceSource::SplitPasses);
// after each pass the depth so far, reduced to the farthest per 4x4 pixel block, lets the next
// skip the patches that lie wholly behind it (DisplacedSurfaceSource::BeginPass). The image is the
// one a single frame gives but for exact depth ties: under GL_LESS a fragment behind the depth
// already written never shows, whatever the surface's shape.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/renderer.h"

namespace knurl {

class DisplacedSurfaceSource;

// The farthest window depth over each kBlock x kBlock pixel block of a frame; 1 (the clear) where
// nothing was drawn.
class OccluderDepth {
 public:
  static constexpr int kBlock = 4;  // the tiles' 4x4 blocks (frame_buffer.h)
  OccluderDepth() = default;
  OccluderDepth(int width, int height);

  int Width() const { return width_; }
  int Height() const { return height_; }
  // Takes the depth of tile `rect` (swizzled, frame_buffer.h): all of it, or the clear's (untouched).
  // Tiles may be added concurrently.
  void AddTile(const TileRect& rect, const FinishedTile& tile);
  // Whether every block holding a pixel whose centre lies within half a pixel of the pixel box
  // [x0, x1] x [y0, y1] (clamped to the frame; the half pixel outweighs the snapping of vertices
  // and the rounding between a bound's projection and the rasterizer's) is nearer than `nearest`
  // by kMargin.
  bool Hides(float x0, float y0, float x1, float y1, float nearest) const;

  // Window depth the blocks must be nearer by: above the rasterizer's rounding of interpolated
  // depth (~1e-7 near 1).
  static constexpr float kMargin = 1.0f / 65536.0f;

 private:
  int width_ = 0, height_ = 0, columns_ = 0, rows_ = 0;
  std::vector<float> farthest_;
};

// Renderer::RenderFrame of `draws`, every one testing and writing depth, with the patches of the
// `displaced` sources among them (settings.occlusion_passes) in their passes: every draw with those
// sources' first pass into tiles kept in `target`, then each later pass of those sources alone onto
// the same tiles (a pass none of them has patches in takes no frame), skipping what the depth so
// far (`depth_so_far`, reused from frame to frame) hides. tile_done and tile_color apply to the
// last pass; the others hand their tiles, in the same colour form, to the depth's reduction.
FrameStats RenderInOcclusionPasses(Renderer& renderer, FrameBuffer& target, const ClearColor& clear,
                                   std::span<const DrawCommand> draws, std::span<DisplacedSurfaceSource* const> displaced,
                                   OutputChannel output, const Renderer::TileDone& tile_done,
                                   Renderer::TileColor tile_color, OccluderDepth& depth_so_far);

}  // namespace knurl
