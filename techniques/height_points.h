// Bilinear heights (the R channel of an RGBA8 level, in [0, 1]) at arbitrary points, for the
// displacement stage's micro-vertices: one point at a time (the reference), and many points on
// one level at once with SIMD gathers (Highway dynamic dispatch), bit for bit the same values.
// The source file is compiled without floating-point contraction so the two stay equal on every
// target.
#pragma once

#include <cstddef>

#include <glm/vec2.hpp>

#include "techniques/texture.h"

namespace knurl {

// Repeat wrap on power-of-two sizes (every bench texture): texel indices wrap by masks, and
// BilinearHeights runs in SIMD; other levels go one point at a time.
inline bool RepeatsPowerOfTwo(const TextureLevel& level, WrapMode wrap) {
  return wrap == WrapMode::kRepeat && (level.width & (level.width - 1)) == 0 &&
         (level.height & (level.height - 1)) == 0;
}

// Bilinear between the four texel centres around uv, wrapped by `wrap`; 0 at a non-finite uv.
float BilinearHeight(const TextureLevel& level, WrapMode wrap, glm::vec2 uv);

// out[i] = BilinearHeight(level, wrap, (u[i], v[i])) for i < count.
void BilinearHeights(const TextureLevel& level, WrapMode wrap, const float* u, const float* v, size_t count,
                     float* out);

}  // namespace knurl
