// Compiled with -ffp-contract=off (rasterizer/CMakeLists.txt): the gradient's rows must round the
// same on every target, as the baseline's separate multiply and add do.
#include "rasterizer/tile_clear.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "rasterizer/tile_clear.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/unorm8_words-inl.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void FillPlane(float* HWY_RESTRICT plane, float value) {
  const hn::ScalableTag<float> d;
  const auto v = hn::Set(d, value);
  for (size_t i = 0; i < static_cast<size_t>(kPixelsPerTile); i += hn::Lanes(d)) hn::Store(v, d, plane + i);
}

// The gradient's colour at tile row y. Rows below the frame are cleared too (never resolved): t past
// 1 is harmless.
glm::vec4 ClearRow(const glm::vec4& top, const glm::vec4& bottom, int tile_y0, int y, int frame_height) {
  const float t = (static_cast<float>(tile_y0 + y) + 0.5f) / static_cast<float>(frame_height);
  return top + (bottom - top) * t;
}

void ClearTileBuffersImpl(float* HWY_RESTRICT color, float* HWY_RESTRICT depth, const glm::vec4& top,
                          const glm::vec4& bottom, int tile_y0, int frame_height) {
  FillPlane(depth, 1.0f);
  if (top == bottom) {
    for (int channel = 0; channel < 4; ++channel) FillPlane(color + channel * kPixelsPerTile, top[channel]);
    return;
  }
  for (int y = 0; y < kTileSize; ++y) {
    const glm::vec4 row = ClearRow(top, bottom, tile_y0, y, frame_height);
    for (int x = 0; x < kTileSize; ++x) {
      for (int channel = 0; channel < 4; ++channel) color[channel * kPixelsPerTile + SwizzledPixelOffset(x, y)] = row[channel];
    }
  }
}

// The RGBA8 word of a clear colour, by the conversion the resolve of a float tile uses.
uint32_t ClearWord(const glm::vec4& c) {
  const hn::ScalableTag<float> d;
  return hn::GetLane(Rgba8Words(d, hn::Set(d, c.r), hn::Set(d, c.g), hn::Set(d, c.b), hn::Set(d, c.a)));
}

void ClearTileRgba8Impl(uint32_t* HWY_RESTRICT words, float* HWY_RESTRICT depth, const glm::vec4& top,
                        const glm::vec4& bottom, int tile_y0, int frame_height) {
  FillPlane(depth, 1.0f);
  const hn::ScalableTag<uint32_t> du;
  if (top == bottom) {
    const auto word = hn::Set(du, ClearWord(top));
    for (size_t i = 0; i < static_cast<size_t>(kPixelsPerTile); i += hn::Lanes(du)) hn::Store(word, du, words + i);
    return;
  }
  for (int y = 0; y < kTileSize; ++y) {
    const uint32_t word = ClearWord(ClearRow(top, bottom, tile_y0, y, frame_height));
    for (int x = 0; x < kTileSize; ++x) words[SwizzledPixelOffset(x, y)] = word;
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace knurl {
HWY_EXPORT(ClearTileBuffersImpl);
HWY_EXPORT(ClearTileRgba8Impl);
void ClearTileBuffers(float* color, float* depth, const glm::vec4& top, const glm::vec4& bottom, int tile_y0,
                      int frame_height) {
  HWY_DYNAMIC_DISPATCH(ClearTileBuffersImpl)(color, depth, top, bottom, tile_y0, frame_height);
}
void ClearTileRgba8(uint32_t* words, float* depth, const glm::vec4& top, const glm::vec4& bottom, int tile_y0,
                    int frame_height) {
  HWY_DYNAMIC_DISPATCH(ClearTileRgba8Impl)(words, depth, top, bottom, tile_y0, frame_height);
}
}  // namespace knurl
#endif
