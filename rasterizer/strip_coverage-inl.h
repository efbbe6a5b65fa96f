// Coverage of a small triangle by 2x2 quads, one lane per quad: a strip of N/4 4x4 blocks side by
// side (16x4 pixels on AVX-512) is tested against the three edges in one pass, and its covered
// quads are compressed to the first lanes, so the tile raster builds full batches of them without
// the 16x16 and 4x4 classification and a batch per 4x4 block (tile_raster-inl.h, ShadeInStrips).
#if defined(KNURL_RASTERIZER_STRIP_COVERAGE_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef KNURL_RASTERIZER_STRIP_COVERAGE_INL_H_
#undef KNURL_RASTERIZER_STRIP_COVERAGE_INL_H_
#else
#define KNURL_RASTERIZER_STRIP_COVERAGE_INL_H_
#endif

#include <cstdint>

#include <hwy/highway.h>

#include "rasterizer/fragments-inl.h"
#include "rasterizer/raster_limits.h"
#include "rasterizer/triangle_setup.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {

#if HWY_TARGET != HWY_SCALAR

// Lane l of a strip is quad l % 4 (quad-major, frame_buffer.h's swizzle) of block l / 4: its first
// pixel's offset from the strip's first pixel.
alignas(64) inline constexpr int32_t kStripQuadX[16] = {0, 2, 0, 2, 4, 6, 4, 6, 8, 10, 8, 10, 12, 14, 12, 14};
alignas(64) inline constexpr int32_t kStripQuadY[16] = {0, 0, 2, 2, 0, 0, 2, 2, 0, 0, 2, 2, 0, 0, 2, 2};

// A strip's covered quads, in lanes 0 .. count - 1 (the other lanes' values are unspecified).
struct StripQuads {
  VI x, y;     // the quad's first pixel, relative to the tile
  VI offset;   // its swizzled offset in the tile buffers
  VI pixels;   // bit p: pixel p of the quad (lane order of a quad) is covered
  alignas(64) int32_t offsets[16];  // `offset`, for scalar use
  size_t count;
  // Bit 4 l + p: pixel p of the strip's lane l (not compressed) is covered. Lane l's pixels are the
  // strip's 4 l .. 4 l + 3 in the tile buffers' order, so this is the strip's pixels from
  // `first_pixel` on.
  uint64_t pixel_bits;
  size_t first_pixel;
};

// Bit l of `bits` (l < 16) moved to bit 4 l.
HWY_INLINE uint64_t SpreadToNibbles(uint32_t bits) {
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX2  // with BMI2
  return _pdep_u64(bits, 0x1111111111111111u);
#else
  uint64_t spread = 0;
  for (int l = 0; l < 16; ++l) spread |= uint64_t{(bits >> l) & 1u} << (4 * l);
  return spread;
#endif
}

// Whether triangle t's edges stay exact in int32 over its strips: see kStripEdgeStepLimit.
HWY_INLINE bool StripEdgesFitInt32(const TriangleSetup& t) {
  for (const EdgeFunction& e : t.edges) {
    if (int64_t{e.a < 0 ? -e.a : e.a} + (e.b < 0 ? -e.b : e.b) >= kStripEdgeStepLimit) return false;
  }
  return true;
}

// Covers the strip whose first pixel is block (bx, by) of the tile's, with edge values e0 there
// (each |e0| < 2^30, so with StripEdgesFitInt32 every lane's value fits int32). Pixels from
// (limit_x, limit_y) on, relative to the strip, lie outside the tile.
HWY_INLINE void CoverStrip(const TriangleSetup& t, const int32_t (&e0)[3], int bx, int by, int limit_x, int limit_y,
                           StripQuads& s) {
  const DI di;
  const VI qx = hn::Load(di, kStripQuadX), qy = hn::Load(di, kStripQuadY);
  using MI = hn::Mask<DI>;
  // Pixel p of each quad: at (qx + p % 2, qy + p / 2).
  MI cover[4];
  cover[0] = hn::And(hn::Lt(qx, hn::Set(di, limit_x)), hn::Lt(qy, hn::Set(di, limit_y)));
  cover[1] = hn::And(hn::Lt(qx, hn::Set(di, limit_x - 1)), hn::Lt(qy, hn::Set(di, limit_y)));
  cover[2] = hn::And(hn::Lt(qx, hn::Set(di, limit_x)), hn::Lt(qy, hn::Set(di, limit_y - 1)));
  cover[3] = hn::And(hn::Lt(qx, hn::Set(di, limit_x - 1)), hn::Lt(qy, hn::Set(di, limit_y - 1)));
  for (int i = 0; i < 3; ++i) {
    const int32_t step_x = t.edges[i].a * 256, step_y = t.edges[i].b * 256;
    const VI at_quad = hn::Add(hn::Set(di, e0[i]), hn::Add(hn::Mul(qx, hn::Set(di, step_x)), hn::Mul(qy, hn::Set(di, step_y))));
    const VI minus_one = hn::Set(di, -1);
    cover[0] = hn::And(cover[0], hn::Gt(at_quad, minus_one));
    cover[1] = hn::And(cover[1], hn::Gt(hn::Add(at_quad, hn::Set(di, step_x)), minus_one));
    cover[2] = hn::And(cover[2], hn::Gt(hn::Add(at_quad, hn::Set(di, step_y)), minus_one));
    cover[3] = hn::And(cover[3], hn::Gt(hn::Add(at_quad, hn::Set(di, step_x + step_y)), minus_one));
  }
  const MI any = hn::Or(hn::Or(cover[0], cover[1]), hn::Or(cover[2], cover[3]));
  s.count = hn::CountTrue(di, any);
  if (s.count == 0) return;
  const int first_pixel = (by * kQuadBlocksPerTileSide + bx) * 16;
  s.first_pixel = static_cast<size_t>(first_pixel);
  s.pixel_bits = 0;
  for (int p = 0; p < 4; ++p) s.pixel_bits |= SpreadToNibbles(LaneBitsOf(di, cover[p])) << p;
  const VI pixels = hn::Or(hn::Or(hn::IfThenElseZero(cover[0], hn::Set(di, 1)), hn::IfThenElseZero(cover[1], hn::Set(di, 2))),
                           hn::Or(hn::IfThenElseZero(cover[2], hn::Set(di, 4)), hn::IfThenElseZero(cover[3], hn::Set(di, 8))));
  const VI offset = hn::Add(hn::Set(di, first_pixel), hn::ShiftLeft<2>(hn::Iota(di, 0)));
  s.x = hn::Compress(hn::Add(qx, hn::Set(di, 4 * bx)), any);
  s.y = hn::Compress(hn::Add(qy, hn::Set(di, 4 * by)), any);
  s.pixels = hn::Compress(pixels, any);
  s.offset = hn::Compress(offset, any);
  hn::Store(s.offset, di, s.offsets);
}

#endif  // HWY_TARGET != HWY_SCALAR

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#endif  // include guard
