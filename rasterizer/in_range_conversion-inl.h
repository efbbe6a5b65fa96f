// float -> int32 of values known to lie within int32's range, by truncation (TruncateInRange) or
// rounding to nearest (RoundInRange): on x86 the bare conversion instruction. Highway's ConvertTo
// and NearestInt add four instructions per vector to saturate lanes out of range, and the samplers
// convert about a dozen vectors per trilinear sample, the UNORM8 resolve four per 16 pixels. A lane
// out of range gives INT_MIN (x86's "integer indefinite") instead of saturating. Shared by the
// texel gathers and the tile resolve. Included inside a HWY_TARGET_INCLUDE translation unit.
#if defined(KNURL_RASTERIZER_IN_RANGE_CONVERSION_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef KNURL_RASTERIZER_IN_RANGE_CONVERSION_INL_H_
#undef KNURL_RASTERIZER_IN_RANGE_CONVERSION_INL_H_
#else
#define KNURL_RASTERIZER_IN_RANGE_CONVERSION_INL_H_
#endif

#include <cstddef>

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {

// kRound: to nearest by MXCSR's default mode (ties to even, as NearestInt), else by truncation (as
// ConvertTo).
template <bool kRound, class D>
HWY_INLINE hwy::HWY_NAMESPACE::Vec<hwy::HWY_NAMESPACE::RebindToSigned<D>> ConvertInRange(
    D d, hwy::HWY_NAMESPACE::Vec<D> v) {
  namespace hn = hwy::HWY_NAMESPACE;
  [[maybe_unused]] constexpr size_t kBytes = hn::MaxLanes(d) * sizeof(float);
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
  if constexpr (kBytes == 64) return {kRound ? _mm512_cvtps_epi32(v.raw) : _mm512_cvttps_epi32(v.raw)};
#endif
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX2
  if constexpr (kBytes == 32) return {kRound ? _mm256_cvtps_epi32(v.raw) : _mm256_cvttps_epi32(v.raw)};
#endif
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_SSSE3
  if constexpr (kBytes == 16) return {kRound ? _mm_cvtps_epi32(v.raw) : _mm_cvttps_epi32(v.raw)};
#endif
  if constexpr (kRound) {
    return hn::NearestInt(v);
  } else {
    return hn::ConvertTo(hn::RebindToSigned<D>(), v);
  }
}

template <class D>
HWY_INLINE auto TruncateInRange(D d, hwy::HWY_NAMESPACE::Vec<D> v) {
  return ConvertInRange<false>(d, v);
}
template <class D>
HWY_INLINE auto RoundInRange(D d, hwy::HWY_NAMESPACE::Vec<D> v) {
  return ConvertInRange<true>(d, v);
}

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#endif  // include guard
