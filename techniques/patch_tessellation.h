// Patch tessellation pattern of a triangle, as OpenGL's tessellator lays it out for
// `layout(triangles, equal_spacing)`: concentric rings at inner level n, ring k a triangle whose
// sides have n - 2k segments, corners on the medians at barycentric s_k = 2k / (3n); the outer ring's
// three sides have their own segment counts (one per edge, so neighbours agree), stitched to the
// first inner ring. Uniform level 16 gives GL's 384 triangles and 217 vertices per patch.
// Produces barycentric coordinates and triangles (CCW like the patch); no allocation once warmed up.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace knurl {

struct PatchPoint {
  glm::vec3 barycentric;  // weights of corners 0, 1, 2
  int8_t edge = -1;       // outer edge (0: corners 0-1, 1: 1-2, 2: 2-0) the point lies on, or -1
  int8_t corner = -1;     // the corner it is, or -1
  // The point's step along that edge from its first corner, of the edge's segments (its parameter
  // is edge_step / segments): lets the other side count from its end.
  int16_t edge_step = 0;
};

struct PatchTessellation {
  std::vector<PatchPoint> points;
  std::vector<uint32_t> triangles;  // indices into points, three per triangle
};

// `outer[i]` segments on edge i (>= 1), `inner` >= 1 the inner level. Fills `out` (cleared first).
void TessellateTriangle(const std::array<int, 3>& outer, int inner, PatchTessellation& out);

// Quad patch, `layout(quads, equal_spacing)` with all levels n: an n x n grid of cells, two
// triangles each, split along the diagonal GL's tessellator picks (mirrored about the patch's centre
// lines); points carry (u, v, 0) in `barycentric`.
void TessellateQuad(int n, PatchTessellation& out);

}  // namespace knurl
