// Triangle setup of an indexed batch's triangles several at a time: SetupProjectedTriangle's rules
// and arithmetic, record for record and bit for bit, on one triangle per 64-bit SIMD lane (8 on
// AVX-512). On diced micro-triangles, setup one triangle at a time was an eighth of the adaptively
// diced frame, most of it waiting on its division and its branches (perf, bench-sphere).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "rasterizer/triangle_setup.h"

namespace knurl {

// Sets up the triangles whose vertex numbers into `vertices` are corners[3k], [3k + 1], [3k + 2],
// in order, writing the record of each one SetupProjectedTriangle accepts at records + n *
// record_stride (n = 0, 1, ...; each with room for TriangleSetupBytes(varying_count)) exactly as it
// writes it, and returns how many it wrote.
size_t SetupProjectedTriangles(std::span<const ScreenVertex> vertices,
                               std::span<const uint32_t> corners, int varying_count,
                               const Viewport& viewport, CullMode cull, std::byte* records,
                               size_t record_stride);

}  // namespace knurl
