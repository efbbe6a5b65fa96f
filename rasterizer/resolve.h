// Resolve: the tile-swizzled float frame buffer into a linear image, row 0 = top of the screen.
// 8-bit output is UNORM (round to nearest, as OpenGL stores to GL_RGBA8) of either the linear value
// or its sRGB encoding; float output keeps the values as they are (EXR, debug views).
#pragma once

#include <cstdint>
#include <vector>


namespace knurl {

class FrameBuffer;

enum class Encoding8 { kLinear, kSrgb };

// RGBA, 4 bytes per pixel.
std::vector<uint8_t> ResolveRgba8(const FrameBuffer& frame, Encoding8 encoding);
// RGBA, 4 floats per pixel.
std::vector<float> ResolveRgbaFloat(const FrameBuffer& frame);
// One float per pixel.
std::vector<float> ResolveDepth(const FrameBuffer& frame);

// OpenGL's float -> UNORM8 conversion: clamp to [0, 1], scale by 255, round to nearest.
inline uint8_t ToUnorm8(float v) {
  const float c = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;  // NaN -> 0
  return static_cast<uint8_t>(c * 255.0f + 0.5f);
}
// OpenGL's sRGB encoding to UNORM8, through a table: entry i of SrgbTable() encodes linear
// i / 2^kSrgbTableBits, and LinearToSrgb8(v) is entry (clamp(v, 0, 1) * 2^kSrgbTableBits + 0.5)
// truncated, NaN as 0 (the tile resolve's SIMD form looks up the same entries).
constexpr int kSrgbTableBits = 12;
const int32_t* SrgbTable();  // 2^kSrgbTableBits + 1 bytes, one per 32-bit entry (what gathers read)
uint8_t LinearToSrgb8(float linear);

}  // namespace knurl
