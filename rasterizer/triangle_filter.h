// The first look at an indexed batch of projected triangles (a diced patch: hundreds of
// micro-triangles, most smaller than a pixel), 16 at a time in SIMD: drops those that triangle
// setup would reject for their own sake — zero area, culled, no pixel centre in the box, or a box
// of up to 2x2 pixels none of whose centres they cover — without its branches, so setup sees only the few that may
// draw. It keeps, for setup to decide, triangles with an edge of 8 pixels or more (it decides in
// int32).
#pragma once

#include <cstddef>
#include <cstdint>

#include "rasterizer/triangle_setup.h"

namespace knurl {

// Marks, in TriangleFilterInput::xy's x, a vertex with a clip outcode (outside a clip plane, or not
// projectable): one compare instead of a third gather per vertex (gathers are most of the filter's
// time on AVX2). Projected positions are inside the guard band, far from it.
constexpr int32_t kUnprojectedX = INT32_MIN;

struct TriangleFilterInput {
  // Per vertex, x at 2i and y at 2i + 1 (one 64-bit gather element): snapped sub-pixel position
  // (ScreenVertex x, y), or kUnprojectedX (and 0) where the vertex has an outcode.
  const int32_t* xy;
  const uint32_t* indices;  // three per triangle
  size_t triangle_count;
  Viewport viewport;
  CullMode cull;
};

struct TriangleFilterOutput {
  uint32_t* kept;     // the kept triangles' numbers, in order (room for triangle_count), or null
  uint32_t* corners;  // and their three indices each (room for 3 * triangle_count)
  bool unprojected = false;  // set: some kept triangle has a kUnprojectedX vertex
};

// Writes the triangles to keep, in order, to `out` and returns how many: every triangle with a
// kUnprojectedX vertex (the caller clips or rejects it), and of the others all but those setup
// would reject for the reasons above (and the exceptions above kept).
size_t FilterTriangles(const TriangleFilterInput& in, TriangleFilterOutput& out);

}  // namespace knurl
