// Occlusion culling of displacement patches by the surface they displace. Where the base mesh
// bounds a convex solid K and every displacement points out of K, the diced micro-mesh never
// enters K's interior, so it still winds once around every interior point: a pixel's ray that
// enters K crosses a front-facing micro-triangle before it. A patch whose micro-triangles all lie
// behind the base's depth wherever they could cover a pixel is therefore hidden (the proof in
// full: DisplacedSurfaceSource::HiddenByBase). The base's depth is a depth-only pass over its
// triangles (bench-sphere: 16 k of them, against the million micro-triangles they dice into),
// reduced to the farthest depth per 4x4 pixel block.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/renderer.h"
#include "techniques/surface_geometry.h"

namespace knurl {

// Whether `triangles` (three indices each) over `vertices` may cull their own displaced patches:
// one closed, connected surface of genus 0 whose every edge is convex (the opposite corner of each
// neighbour on or behind a triangle's plane), the triangles wound counter-clockwise seen from
// outside, every corner normal pointing out of its triangle, and vertices at one position sharing
// one normal. Such a surface bounds a convex solid, and displacement along its normals leaves no
// crack where it repeats vertices (a UV sphere's seam and poles, welded here by position). Heights
// must agree across such seams too, as they do for a tiling texture whose uvs differ by whole
// periods there; where they do not, the displaced mesh has a crack with or without the cull, and
// what shows through it may change. O(n log n).
bool IsConvexDisplacementBase(const SurfaceVertices& vertices, std::span<const uint32_t> triangles);

// The farthest window depth over each kBlock x kBlock pixel block of a frame; 1 (the clear) where
// nothing was drawn.
class OccluderDepth {
 public:
  static constexpr int kBlock = 4;  // the tiles' 4x4 blocks (frame_buffer.h)
  OccluderDepth() = default;
  OccluderDepth(int width, int height);

  int Width() const { return width_; }
  int Height() const { return height_; }
  // Takes the depth of tile `rect` (swizzled, frame_buffer.h). Tiles may be added concurrently.
  void AddTile(const TileRect& rect, const float* depth);
  // Whether every block holding a pixel whose centre lies in the pixel box [x0, x1] x [y0, y1], or
  // a neighbour of one (clamped to the frame), is nearer than `nearest` by kMargin. The neighbours
  // keep the test off the base's silhouette, where a pixel's ray may only graze the solid: there
  // the pixel next to it on the outside is uncovered, its block's depth 1.
  bool Hides(float x0, float y0, float x1, float y1, float nearest) const;

  // Window depth the base must be nearer by: above the rasterizer's rounding of interpolated depth
  // (~1e-7 near 1).
  static constexpr float kMargin = 1.0f / 65536.0f;

 private:
  int width_ = 0, height_ = 0, columns_ = 0, rows_ = 0;
  std::vector<float> farthest_;
};

// Renders the depth of `triangles` over `positions`, a base IsConvexDisplacementBase accepts (back
// faces culled), into the tiles of `scratch` (the frame's size) and reduces it to an OccluderDepth.
OccluderDepth RenderOccluderDepth(Renderer& renderer, FrameBuffer& scratch, std::span<const glm::vec3> positions,
                                  std::span<const uint32_t> triangles, const glm::mat4& view_projection);

}  // namespace knurl
