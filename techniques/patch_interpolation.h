// A diced patch's interior points get their varyings from the patch's three corners in SIMD,
// several varyings per vector: varying k of point i is ((0 + c0[k] w0) + c1[k] w1) + c2[k] w2, w the
// point's barycentric weights, the sum the displacement stage's scalar blend makes, bit for bit
// (the source is compiled without floating-point contraction).
#pragma once

#include <cstddef>
#include <cstdint>

#include "rasterizer/clip_vertex.h"
#include "techniques/patch_tessellation.h"

namespace knurl {

// For each i < n: out[indices[i]].varyings[0, count) from corners[0..2] (count floats each) and
// points[indices[i]].barycentric. count <= kMaxVaryings; the varyings past count up to the next
// whole vector may be overwritten.
void InterpolateCorners(const float* const (&corners)[3], int count, const PatchPoint* points,
                        const uint32_t* indices, size_t n, ClipVertex* out);

}  // namespace knurl
