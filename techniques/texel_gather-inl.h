// Texel gathers for the samplers: one 32-bit texel per lane, or one 64-bit texel pair per lane of
// a half vector. AVX-512 and SSE4 use Highway's gathers. On AVX2 the lanes are loaded one by one
// and assembled: AMD Zen's vpgatherdd ymm is microcoded (39 micro-ops, 28 cycles of latency on Zen
// 3, against 8 loads and 8 inserts here), and a trilinear sample's eight gathers alone overflow
// the core's reorder buffer, so no two samples' fetches overlap. Results are the same bits either
// way; the sampler tests run on every target.
#if defined(KNURL_TECHNIQUES_TEXEL_GATHER_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef KNURL_TECHNIQUES_TEXEL_GATHER_INL_H_
#undef KNURL_TECHNIQUES_TEXEL_GATHER_INL_H_
#else
#define KNURL_TECHNIQUES_TEXEL_GATHER_INL_H_
#endif

#include <cstdint>

#include <hwy/highway.h>

#include "rasterizer/fragments-inl.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {

#if HWY_TARGET != HWY_SCALAR

// base[index[i]] in lane i.
HWY_INLINE VU GatherTexels(const uint32_t* HWY_RESTRICT base, VI index) {
#if HWY_TARGET == HWY_AVX2
  alignas(32) int32_t at[8];
  hn::Store(index, DI(), at);
  const auto load = [&](int i) { return static_cast<int>(base[at[i]]); };
  __m128i lower = _mm_cvtsi32_si128(load(0));
  __m128i upper = _mm_cvtsi32_si128(load(4));
  lower = _mm_insert_epi32(lower, load(1), 1), upper = _mm_insert_epi32(upper, load(5), 1);
  lower = _mm_insert_epi32(lower, load(2), 2), upper = _mm_insert_epi32(upper, load(6), 2);
  lower = _mm_insert_epi32(lower, load(3), 3), upper = _mm_insert_epi32(upper, load(7), 3);
  return VU{_mm256_inserti128_si256(_mm256_castsi128_si256(lower), upper, 1)};
#else
  return hn::GatherIndex(DU(), base, index);
#endif
}

// The 64-bit words base[index[i]]: lanes 0 .. N/2-1 of `index` into `lower`, the others into
// `upper`, each word's low half in the even 32-bit lane.
struct TexelPairs {
  VU lower, upper;
};
HWY_INLINE TexelPairs GatherTexelPairs(const uint64_t* HWY_RESTRICT base, VI index) {
  const DU du;
#if HWY_TARGET == HWY_AVX2
  alignas(32) int32_t at[8];
  hn::Store(index, DI(), at);
  const auto load = [&](int i) { return static_cast<long long>(base[at[i]]); };
  const auto four = [&](int first) {
    const __m128i a = _mm_insert_epi64(_mm_cvtsi64_si128(load(first)), load(first + 1), 1);
    const __m128i b = _mm_insert_epi64(_mm_cvtsi64_si128(load(first + 2)), load(first + 3), 1);
    return VU{_mm256_inserti128_si256(_mm256_castsi128_si256(a), b, 1)};
  };
  return {four(0), four(4)};
#else
  const hn::Half<DI> dh;
  const hn::RepartitionToWide<DU> du64;
  const hn::RebindToSigned<decltype(du64)> di64;
  return {hn::BitCast(du, hn::GatherIndex(du64, base, hn::PromoteTo(di64, hn::LowerHalf(dh, index)))),
          hn::BitCast(du, hn::GatherIndex(du64, base, hn::PromoteTo(di64, hn::UpperHalf(dh, index))))};
#endif
}

#endif  // HWY_TARGET != HWY_SCALAR

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#endif  // include guard
