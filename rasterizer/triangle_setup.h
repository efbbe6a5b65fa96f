// Triangle setup: turns a clipped clip-space triangle into what the tile rasterizer consumes —
// fixed-point edge functions with the top-left rule folded in, a pixel bounding box, and float plane
// equations for depth, 1/w and varying/w (perspective-correct interpolation). Rejects zero-area,
// back-facing (when culled), off-screen and non-finite triangles, and small ones that cover no
// pixel centre. Never allocates.
#pragma once

#include <algorithm>
#include <cstdint>

#include "rasterizer/clip_vertex.h"

namespace knurl {

enum class CullMode : uint8_t { kNone, kBack, kFront };

struct Viewport {
  int width = 0;
  int height = 0;
};

// E(X, Y) = a X + b Y + c at sub-pixel coordinates X = 256 x + 128 (pixel centres). The pixel is
// covered iff E >= 0 for all three edges; c already holds the top-left bias (-1 off top/left edges).
struct EdgeFunction {
  int32_t a;
  int32_t b;
  int64_t c;
};

// f(x, y) = c + dx (x - ref_x) + dy (y - ref_y), x and y at pixel centres in pixels.
struct Plane {
  float c;
  float dx;
  float dy;
};

// Boxes of up to this many pixels each way are tested centre by centre in setup
// (TriangleSetup::covered_centres).
constexpr int kCentreTestSide = 4;

// Fixed-size part of a set-up triangle; `varying_count` Planes of varying/w follow it in memory.
struct TriangleSetup {
  EdgeFunction edges[3];
  int16_t min_x, min_y, max_x, max_y;  // inclusive pixel bounding box, inside the viewport
  float ref_x, ref_y;                  // centre of pixel (min_x, min_y)
  Plane depth;                         // window depth in [0, 1] (glDepthRange 0..1)
  Plane inv_w;                         // 1 / w_clip
  uint8_t int32_edges;                 // bit i: edge i's per-block values fit int32
  uint8_t front_facing;
  uint16_t varying_count;
  // Boxes of up to kCentreTestSide pixels each way, which setup tests centre by centre: bit 4 dy + dx
  // set iff the centre of pixel (min_x + dx, min_y + dy) is covered. 0 for larger boxes.
  uint16_t covered_centres;

  const Plane* VaryingPlanes() const { return reinterpret_cast<const Plane*>(this + 1); }
  Plane* VaryingPlanes() { return reinterpret_cast<Plane*>(this + 1); }
};
static_assert(sizeof(TriangleSetup) % alignof(Plane) == 0);
static_assert(kCentreTestSide * kCentreTestSide <= 16, "covered_centres has a bit per centre");

constexpr size_t TriangleSetupBytes(int varying_count) {
  return sizeof(TriangleSetup) + sizeof(Plane) * static_cast<size_t>(varying_count);
}

// A vertex after the viewport transform: snapped fixed-point position, window depth, 1/w.
struct ScreenVertex {
  int64_t x, y;  // kSubpixelBits fraction bits, y down
  double z;      // window depth
  double inv_w;
  const float* varyings;
};

// Edge value at the centre of pixel (x, y), exactly.
inline int64_t EvaluateEdge(const EdgeFunction& e, int x, int y) {
  return int64_t{e.a} * (int64_t{x} * 256 + 128) + int64_t{e.b} * (int64_t{y} * 256 + 128) + e.c;
}

// Inclusive range of pixels whose centres 256 x + 128 lie in the snapped bounding box, clamped to
// the viewport (empty: min > max). Arithmetic shifts round down, so (n + 255) >> 8 rounds up.
struct PixelBox {
  int64_t min_x, min_y, max_x, max_y;
};
inline PixelBox PixelBoxOf(const ScreenVertex& v0, const ScreenVertex& v1, const ScreenVertex& v2,
                           const Viewport& viewport) {
  static_assert(kSubpixelBits == 8);
  const int64_t min_fx = std::min({v0.x, v1.x, v2.x}), max_fx = std::max({v0.x, v1.x, v2.x});
  const int64_t min_fy = std::min({v0.y, v1.y, v2.y}), max_fy = std::max({v0.y, v1.y, v2.y});
  return {std::max<int64_t>((min_fx - 128 + 255) >> 8, 0), std::max<int64_t>((min_fy - 128 + 255) >> 8, 0),
          std::min<int64_t>((max_fx - 128) >> 8, viewport.width - 1),
          std::min<int64_t>((max_fy - 128) >> 8, viewport.height - 1)};
}

// Twice the signed area in sub-pixel units, y down: negative for counter-clockwise in OpenGL
// window coordinates (front-facing by default).
inline int64_t DoubleArea(const ScreenVertex& v0, const ScreenVertex& v1, const ScreenVertex& v2) {
  return (v1.x - v0.x) * (v2.y - v0.y) - (v2.x - v0.x) * (v1.y - v0.y);
}

// The edge function of p -> q, an edge of a triangle with positive area (y down), with the top-left
// bias: E >= 0 inside. D3D/OpenGL top-left rule for this orientation: a left edge
// goes up (a > 0), a top edge is horizontal and goes right (a == 0, b > 0).
inline EdgeFunction EdgeFrom(const ScreenVertex& p, const ScreenVertex& q) {
  const int64_t a = p.y - q.y, b = q.x - p.x;
  const bool top_left = a > 0 || (a == 0 && b > 0);
  return {static_cast<int32_t>(a), static_cast<int32_t>(b), -(a * p.x + b * p.y) - (top_left ? 0 : 1)};
}

// Viewport transform and snapping; false for w <= 0, w < 2^-64 (1/w would overflow the float
// planes), non-finite values or positions outside the guard band (the clipper keeps those away).
bool ProjectVertex(const ClipVertex& v, const Viewport& viewport, ScreenVertex& out);

// Setup from projected vertices (shared vertices are projected once).
bool SetupProjectedTriangle(const ScreenVertex& v0, const ScreenVertex& v1, const ScreenVertex& v2,
                            int varying_count, const Viewport& viewport, CullMode cull, TriangleSetup& out);

// Sets up triangle (v0, v1, v2), all with w > 0 (the clipper guarantees it). Returns false when the
// triangle produces no pixel. `out` must have room for TriangleSetupBytes(varying_count).
bool SetupTriangle(const ClipVertex& v0, const ClipVertex& v1, const ClipVertex& v2,
                   int varying_count, const Viewport& viewport, CullMode cull, TriangleSetup& out);


}  // namespace knurl
