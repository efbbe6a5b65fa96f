#include "rasterizer/tile_resolve.h"

#include <algorithm>
#include <cstring>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "rasterizer/tile_resolve.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "rasterizer/frame_buffer.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Linear float -> UNORM8 as OpenGL stores to GL_RGBA8: clamp to [0, 1] (NaN -> 0), round to nearest.
template <class D>
HWY_INLINE hn::Vec<hn::RebindToUnsigned<D>> ToUnorm8(D d, hn::Vec<D> v) {
  const hn::RebindToSigned<D> di;
  const auto clamped = hn::Min(hn::IfThenElseZero(hn::Gt(v, hn::Zero(d)), v), hn::Set(d, 1.0f));
  return hn::BitCast(hn::RebindToUnsigned<D>(), hn::ConvertTo(di, hn::MulAdd(clamped, hn::Set(d, 255.0f), hn::Set(d, 0.5f))));
}

// `uniform_rows`: only the first column of 4x4 blocks is converted, the rows' first pixels repeated.
void ResolveTileLinear(const float* HWY_RESTRICT color, const TileRect& rect, int image_width,
                       uint8_t* HWY_RESTRICT rgba, bool uniform_rows) {
  const hn::CappedTag<float, 16> d;
  const hn::RebindToUnsigned<decltype(d)> du;
  const size_t n = hn::Lanes(d);
  const size_t row_bytes = static_cast<size_t>(image_width) * 4;
  alignas(64) uint32_t packed[16];
  const int converted_width = uniform_rows ? std::min(rect.width, 4) : rect.width;
  for (int by = 0; by < rect.height; by += 4) {
    for (int bx = 0; bx < converted_width; bx += 4) {
      const int offset = SwizzledPixelOffset(bx, by);
      for (size_t i = 0; i < 16; i += n) {
        const auto r = ToUnorm8(d, hn::Load(d, color + offset + i));
        const auto g = ToUnorm8(d, hn::Load(d, color + kPixelsPerTile + offset + i));
        const auto b = ToUnorm8(d, hn::Load(d, color + 2 * kPixelsPerTile + offset + i));
        const auto a = ToUnorm8(d, hn::Load(d, color + 3 * kPixelsPerTile + offset + i));
        const auto word = hn::Or(hn::Or(r, hn::ShiftLeft<8>(g)), hn::Or(hn::ShiftLeft<16>(b), hn::ShiftLeft<24>(a)));
        hn::Store(word, du, packed + i);
      }
      // Quad-major lanes to rows: row y of the block holds lanes of quads (0|1) or (2|3).
      for (int y = 0; y < 4 && by + y < rect.height; ++y) {
        uint8_t* row = rgba + static_cast<size_t>(rect.y0 + by + y) * row_bytes + static_cast<size_t>(rect.x0 + bx) * 4;
        const uint32_t* left = packed + (y / 2) * 8 + (y % 2) * 2;  // quad 0 or 2, its row y % 2
        if (bx + 4 <= converted_width) {
          std::memcpy(row, left, 8);
          std::memcpy(row + 8, left + 4, 8);
        } else {
          for (int x = 0; x < 4 && bx + x < converted_width; ++x) std::memcpy(row + 4 * x, left + (x / 2) * 4 + x % 2, 4);
        }
      }
    }
  }
  if (!uniform_rows) return;
  for (int y = 0; y < rect.height; ++y) {
    uint8_t* row = rgba + static_cast<size_t>(rect.y0 + y) * row_bytes + static_cast<size_t>(rect.x0) * 4;
    for (int x = converted_width; x < rect.width; ++x) std::memcpy(row + 4 * x, row, 4);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace knurl {
HWY_EXPORT(ResolveTileLinear);

void ResolveTileRgba8(const float* tile_color, const TileRect& rect, int image_width, Encoding8 encoding,
                      uint8_t* rgba, bool uniform_rows) {
  if (encoding == Encoding8::kLinear) {
    HWY_DYNAMIC_DISPATCH(ResolveTileLinear)(tile_color, rect, image_width, rgba, uniform_rows);
    return;
  }
  // sRGB goes through the encoding table, per channel (not on the benchmark path).
  const size_t row_bytes = static_cast<size_t>(image_width) * 4;
  for (int y = 0; y < rect.height; ++y) {
    uint8_t* row = rgba + static_cast<size_t>(rect.y0 + y) * row_bytes + static_cast<size_t>(rect.x0) * 4;
    for (int x = 0; x < rect.width; ++x) {
      uint8_t* p = row + 4 * x;
      if (uniform_rows && x > 0) {
        std::memcpy(p, row, 4);
        continue;
      }
      const int o = SwizzledPixelOffset(x, y);
      for (int c = 0; c < 3; ++c) p[c] = LinearToSrgb8(tile_color[c * kPixelsPerTile + o]);
      p[3] = ToUnorm8(tile_color[3 * kPixelsPerTile + o]);
    }
  }
}

}  // namespace knurl
#endif
