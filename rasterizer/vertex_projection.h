// Clip outcodes and screen positions of an indexed batch's vertices (a diced patch: hundreds of
// micro-vertices), several at a time in SIMD. Bit for bit what ClipOutcode and ProjectVertex give
// one vertex at a time (the source is compiled without floating-point contraction): the binner
// decides from these which triangles to filter, clip or set up.
#pragma once

#include <cstdint>
#include <span>

#include "rasterizer/clip_vertex.h"
#include "rasterizer/triangle_filter.h"
#include "rasterizer/triangle_setup.h"

namespace knurl {

struct ProjectedVertices {
  uint32_t* outcodes;       // ClipOutcode, or `not_projectable` where ProjectVertex refuses
  ScreenVertex* projected;  // ProjectVertex's result where the outcode is 0
  int32_t* fixed_xy;        // x at 2i, y at 2i + 1: projected x, y where the outcode is 0, else
                            // kUnprojectedX (rasterizer/triangle_filter.h) and 0
};

void ProjectVertices(std::span<const ClipVertex> vertices, const Viewport& viewport, float guard_band,
                     uint32_t not_projectable, const ProjectedVertices& out);

}  // namespace knurl
