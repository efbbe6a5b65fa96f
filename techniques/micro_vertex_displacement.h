// The displacement stage's last step for a diced patch's micro-vertices, in SIMD (Highway dynamic
// dispatch): each vertex moves along its unit interpolated normal by its height's offset, and its
// clip position is taken again from the moved point. The same values, bit for bit, as the scalar
// sums written out in the contract below on every target (the source is compiled without
// floating-point contraction), so a point two patches share moves to the same bits in both.
#pragma once

#include <cstddef>

#include <glm/mat4x4.hpp>

#include "rasterizer/clip_vertex.h"

namespace knurl {

// For each i < count, with p = varyings[position .. position + 2] and the normal after it,
// n = varyings[position + 3 .. position + 5], of vertices[i] and o = heights[i] * scale + bias:
//   len = sqrt((n.x n.x + n.y n.y) + n.z n.z), u = len > 0 ? n / len : 0 (a division per component),
//   p' = p + u o (component-wise), written back to the position varyings, and
//   clip = (m0 p'.x + m1 p'.y) + (m2 p'.z + m3), m_j the columns of view_projection (GLM's
//   mat4 * vec4 with w = 1).
// The other varyings are left alone.
void DisplaceAlongNormals(const float* heights, float scale, float bias, const glm::mat4& view_projection,
                          int position, ClipVertex* vertices, size_t count);

}  // namespace knurl
