// Linear float colour -> RGBA8 words (R in the low byte), as OpenGL stores to GL_RGBA8: clamp to
// [0, 1] (NaN -> 0), scale by 255, round to nearest. One definition for the tile resolve of float
// planes, the RGBA8 tiles' writes and their clear, so a tile quantised when it is written holds the
// bytes the resolve of the float tile would give on the same target. Included inside a
// HWY_TARGET_INCLUDE translation unit.
#if defined(KNURL_RASTERIZER_UNORM8_WORDS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef KNURL_RASTERIZER_UNORM8_WORDS_INL_H_
#undef KNURL_RASTERIZER_UNORM8_WORDS_INL_H_
#else
#define KNURL_RASTERIZER_UNORM8_WORDS_INL_H_
#endif

#include <hwy/highway.h>

#include "rasterizer/in_range_conversion-inl.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {

// v clamped to [0, 1], NaN -> 0 (also the sRGB resolve's table index, tile_resolve.cpp).
template <class D>
HWY_INLINE hwy::HWY_NAMESPACE::Vec<D> ClampToUnit(D d, hwy::HWY_NAMESPACE::Vec<D> v) {
  namespace hn = hwy::HWY_NAMESPACE;
  return hn::Min(hn::IfThenElseZero(hn::Gt(v, hn::Zero(d)), v), hn::Set(d, 1.0f));
}

template <class D>
HWY_INLINE hwy::HWY_NAMESPACE::Vec<hwy::HWY_NAMESPACE::RebindToUnsigned<D>> ToUnorm8(D d, hwy::HWY_NAMESPACE::Vec<D> v) {
  namespace hn = hwy::HWY_NAMESPACE;
  const auto clamped = ClampToUnit(d, v);
  return hn::BitCast(hn::RebindToUnsigned<D>(), TruncateInRange(d, hn::MulAdd(clamped, hn::Set(d, 255.0f), hn::Set(d, 0.5f))));
}

template <class D>
HWY_INLINE hwy::HWY_NAMESPACE::Vec<hwy::HWY_NAMESPACE::RebindToUnsigned<D>> Rgba8Words(
    D d, hwy::HWY_NAMESPACE::Vec<D> r, hwy::HWY_NAMESPACE::Vec<D> g, hwy::HWY_NAMESPACE::Vec<D> b,
    hwy::HWY_NAMESPACE::Vec<D> a) {
  namespace hn = hwy::HWY_NAMESPACE;
  return hn::Or(hn::Or(ToUnorm8(d, r), hn::ShiftLeft<8>(ToUnorm8(d, g))),
                hn::Or(hn::ShiftLeft<16>(ToUnorm8(d, b)), hn::ShiftLeft<24>(ToUnorm8(d, a))));
}

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#endif  // include guard
