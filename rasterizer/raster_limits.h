// Numeric limits of the rasterizer, with the reasons they hold. Everything that depends on the
// fixed-point format is derived here and checked with static_assert, never left to wrap silently.
#pragma once

#include <cstdint>

namespace knurl {

// 8 sub-pixel bits, as llvmpipe and D3D: snapping error below 1/512 pixel.
constexpr int kSubpixelBits = 8;
constexpr int64_t kSubpixelOne = int64_t{1} << kSubpixelBits;

// Largest framebuffer side. Checked before anything is allocated.
constexpr int kMaxViewportSize = 16384;

// Guard band: after clipping, every vertex lies within +-kGuardBandPixels of the viewport origin,
// so fixed-point coordinates fit in 24 bits (plus sign) and x/y clipping is rarely needed.
constexpr int64_t kGuardBandPixels = int64_t{1} << 15;
constexpr int64_t kMaxFixedCoordinate = kGuardBandPixels << kSubpixelBits;  // 2^23

// Edge function E(x, y) = a x + b y + c with |a|, |b| <= 2 * 2^23 and |c| <= 2 * 2^23 * 2^23 * 2:
// the sum stays below 2^50, well inside int64.
static_assert(kMaxFixedCoordinate <= (int64_t{1} << 23), "edge functions need < 2^50 in int64");
static_assert(kGuardBandPixels >= 2 * kMaxViewportSize, "guard band must cover the viewport");

// Tiles are 64x64 pixels (llvmpipe's size), split into 16x16 blocks, then 4x4 blocks of 2x2 quads.
constexpr int kTileSize = 64;
constexpr int kBlockSize = 16;
constexpr int kQuadBlockSize = 4;
constexpr int kPixelsPerTile = kTileSize * kTileSize;
constexpr int kQuadBlocksPerTileSide = kTileSize / kQuadBlockSize;  // 16

// Inside a partly covered 4x4 block an edge's value varies by at most 3 * 256 * (|a| + |b|) from the
// block's first pixel, so its per-pixel values fit in int32 when |a| + |b| < 2^20 (triangles below
// 4096 pixels on a side); larger triangles take the int64 scalar path for those blocks.
constexpr int64_t kInt32EdgeStepLimit = int64_t{1} << 20;

// Across a strip of four 4x4 blocks (16x4 pixels, strip_coverage-inl.h) an edge's value varies by at
// most 256 (15 |a| + 3 |b|) < 2^12 (|a| + |b|) from the strip's first pixel: below 2^29 when
// |a| + |b| < 2^17, so with |E| < 2^30 at the first pixel every value fits int32.
constexpr int64_t kStripEdgeStepLimit = int64_t{1} << 17;
constexpr int64_t kStripFirstEdgeLimit = int64_t{1} << 30;
static_assert((kStripEdgeStepLimit << 12) + kStripFirstEdgeLimit < (int64_t{1} << 31));

// Largest 1/w accepted (w >= 2^-64). Plane coefficients of 1/w and varying/w (varyings up to the
// loaders' 1e7 ~ 2^24) are differences over edges >= 1/256 pixel divided by areas >= 2^-16
// pixel^2, so they stay below about 2^64 * 2^24 * 2^16 * 2^16 = 2^120, inside float's 2^128; a
// denormal w would make 1/w itself overflow float. Real projections keep w >= the near distance.
constexpr double kMaxInverseW = 0x1p64;  // ProjectVertex and its SIMD twin (vertex_projection.cpp)

// Varyings per vertex (floats). Techniques use up to 16: position, normal, tangent, uv, light.
constexpr int kMaxVaryings = 20;

}  // namespace knurl
