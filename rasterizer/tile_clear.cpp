// Compiled with -ffp-contract=off (rasterizer/CMakeLists.txt): the gradient's rows must round the
// same on every target, as the baseline's separate multiply and add do.
#include "rasterizer/tile_clear.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "rasterizer/tile_clear.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "rasterizer/frame_buffer.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void FillPlane(float* HWY_RESTRICT plane, float value) {
  const hn::ScalableTag<float> d;
  const auto v = hn::Set(d, value);
  for (size_t i = 0; i < static_cast<size_t>(kPixelsPerTile); i += hn::Lanes(d)) hn::Store(v, d, plane + i);
}

void ClearTileBuffersImpl(float* HWY_RESTRICT color, float* HWY_RESTRICT depth, const glm::vec4& top,
                          const glm::vec4& bottom, int tile_y0, int frame_height) {
  FillPlane(depth, 1.0f);
  if (top == bottom) {
    for (int channel = 0; channel < 4; ++channel) FillPlane(color + channel * kPixelsPerTile, top[channel]);
    return;
  }
  for (int y = 0; y < kTileSize; ++y) {
    // Rows below the frame are cleared too (never resolved): t past 1 is harmless.
    const float t = (static_cast<float>(tile_y0 + y) + 0.5f) / static_cast<float>(frame_height);
    const glm::vec4 row = top + (bottom - top) * t;
    for (int x = 0; x < kTileSize; ++x) {
      for (int channel = 0; channel < 4; ++channel) color[channel * kPixelsPerTile + SwizzledPixelOffset(x, y)] = row[channel];
    }
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace knurl {
HWY_EXPORT(ClearTileBuffersImpl);
void ClearTileBuffers(float* color, float* depth, const glm::vec4& top, const glm::vec4& bottom, int tile_y0,
                      int frame_height) {
  HWY_DYNAMIC_DISPATCH(ClearTileBuffersImpl)(color, depth, top, bottom, tile_y0, frame_height);
}
}  // namespace knurl
#endif
