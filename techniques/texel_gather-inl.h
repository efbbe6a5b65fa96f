// Texel gathers for the samplers (one 32-bit texel per lane, one 64-bit texel pair per lane of a
// half vector, or a footprint row's two adjacent texels), and the coordinate bound and
// float-to-index conversions before them. AVX-512 and SSE4 use gathers (on AVX-512 a footprint
// row's texel pairs as 64-bit elements), except for a paired texture's footprint row, four texels
// per lane, which AVX-512 loads lane by lane as AVX2 does. On AVX2 the lanes are loaded one by one and assembled:
// AMD Zen's vpgatherdd ymm is microcoded (39 micro-ops, 28 cycles of latency on Zen 3, against 8
// loads and 8 inserts here), and a trilinear sample's eight gathers alone overflow the core's
// reorder buffer, so no two samples' fetches overlap. Results are the same bits either way; the
// sampler tests run on every target.
#if defined(KNURL_TECHNIQUES_TEXEL_GATHER_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef KNURL_TECHNIQUES_TEXEL_GATHER_INL_H_
#undef KNURL_TECHNIQUES_TEXEL_GATHER_INL_H_
#else
#define KNURL_TECHNIQUES_TEXEL_GATHER_INL_H_
#endif

#include <cstdint>

#include <hwy/highway.h>

#include "rasterizer/fragments-inl.h"
#include "rasterizer/in_range_conversion-inl.h"
#include "rasterizer/word_gather-inl.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {

#if HWY_TARGET != HWY_SCALAR

#if HWY_TARGET == HWY_AVX2 || (HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3)
// The lanes of `index` in memory, for lane-by-lane loads. The empty asm says the array may have
// changed, so the compiler reloads each index with one load instead of extracting the lanes from
// the register (GCC's choice otherwise: vpextrd, two micro-ops on Zen, and then it spills them).
HWY_INLINE void StoreLaneIndices(VI index, int32_t (&at)[hn::MaxLanes(DI())]) {
  hn::Store(index, DI(), at);
  asm("" : "+m"(at));
}
#endif

// A texture coordinate that is NaN, infinite or beyond +-1e6 becomes 0, so it samples texel 0
// instead of indexing with garbage.
HWY_INLINE VF BoundedCoordinate(VF u) {
  const DF df;
  return hn::IfThenElseZero(hn::Lt(hn::Abs(u), hn::Set(df, 1e6f)), u);
}

// float -> int32 of the lanes' values (rasterizer/in_range_conversion-inl.h: the bare instruction on
// x86). Lanes out of range (floored coordinates near the 1e6 limit on levels over 2048 texels wide)
// give INT_MIN there instead of saturating; a repeat wrap's AND still puts either in the level.
HWY_INLINE VI TruncateInRange(VF x) { return TruncateInRange(DF(), x); }
HWY_INLINE VI RoundInRange(VF x) { return RoundInRange(DF(), x); }

// base[index[i]] in lane i.
HWY_INLINE VU GatherTexels(const uint32_t* HWY_RESTRICT base, VI index) {
#if HWY_TARGET == HWY_AVX2
  alignas(32) int32_t at[8];
  StoreLaneIndices(index, at);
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

// The two texels of the 64-bit words base[index[i]] of a paired texture: `first` the words' low
// halves, `second` their high halves. The words are fetched into two half-index vectors (lanes
// 0 .. N/2-1, then the others), each word's low half in an even 32-bit lane, and split apart.
struct TexelPairs {
  VU first, second;
};
// The 32-bit halves of two vectors of 64-bit words (lanes 0 .. N/2-1, then the others).
HWY_INLINE TexelPairs SplitWords(VU lower, VU upper) {
  const DU du;
  return {hn::ConcatEven(du, upper, lower), hn::ConcatOdd(du, upper, lower)};
}
HWY_INLINE TexelPairs GatherTexelPairs(const uint64_t* HWY_RESTRICT base, VI index) {
#if HWY_TARGET == HWY_AVX2
  alignas(32) int32_t at[8];
  StoreLaneIndices(index, at);
  const auto load = [&](int i) { return static_cast<long long>(base[at[i]]); };
  const auto four = [&](int first) {
    const __m128i a = _mm_insert_epi64(_mm_cvtsi64_si128(load(first)), load(first + 1), 1);
    const __m128i b = _mm_insert_epi64(_mm_cvtsi64_si128(load(first + 2)), load(first + 3), 1);
    return VU{_mm256_inserti128_si256(_mm256_castsi128_si256(a), b, 1)};
  };
  return SplitWords(four(0), four(4));
#elif HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
  TexelPairs p;
  GatherWordHalves<8>(DU(), base, index, p.first, p.second);
  return p;
#else
  const DU du;
  const hn::Half<DI> dh;
  const hn::RepartitionToWide<DU> du64;
  const hn::RebindToSigned<decltype(du64)> di64;
  return SplitWords(hn::BitCast(du, hn::GatherIndex(du64, base, hn::PromoteTo(di64, hn::LowerHalf(dh, index)))),
                    hn::BitCast(du, hn::GatherIndex(du64, base, hn::PromoteTo(di64, hn::UpperHalf(dh, index)))));
#endif
}

// A bilinear footprint's row where each lane's +x texel follows its own in memory: left =
// base[index[i]], right = base[index[i] + 1]. On AVX2 one 64-bit load per lane fetches both (16
// loads of the two rows' 32 texels become 8 per row, and no 32-bit inserts).
struct TexelRow {
  VU left, right;
};
HWY_INLINE TexelRow GatherTexelRow(const uint32_t* HWY_RESTRICT base, VI index) {
#if HWY_TARGET == HWY_AVX2
  alignas(32) int32_t at[8];
  StoreLaneIndices(index, at);
  const auto two_lanes = [&](int a, int b) {  // (left, right) of lane a, then of lane b
    return _mm_unpacklo_epi64(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(base + at[a])),
                              _mm_loadl_epi64(reinterpret_cast<const __m128i*>(base + at[b])));
  };
  // Lanes 0 1 | 4 5 and 2 3 | 6 7, so one in-lane shuffle each puts lefts and rights in order.
  const __m256 a = _mm256_castsi256_ps(_mm256_inserti128_si256(_mm256_castsi128_si256(two_lanes(0, 1)), two_lanes(4, 5), 1));
  const __m256 b = _mm256_castsi256_ps(_mm256_inserti128_si256(_mm256_castsi128_si256(two_lanes(2, 3)), two_lanes(6, 7), 1));
  return {VU{_mm256_castps_si256(_mm256_shuffle_ps(a, b, _MM_SHUFFLE(2, 0, 2, 0)))},
          VU{_mm256_castps_si256(_mm256_shuffle_ps(a, b, _MM_SHUFFLE(3, 1, 3, 1)))}};
#elif HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
  // 64-bit words at 4-byte scale (each lane's texel and the next): half the elements of two
  // 16-element 32-bit gathers.
  TexelRow row;
  GatherWordHalves<4>(DU(), base, index, row.left, row.right);
  return row;
#else
  return {GatherTexels(base, index), GatherTexels(base + 1, index)};
#endif
}

// GatherTexelRow of a paired texture (two 32-bit texels per 64-bit word): the first and second
// textures' left and right texels. On AVX2 and AVX-512 one 128-bit load per lane and a 4x4
// transpose: on AVX-512 that is 16 loads where the gathers took 32 elements, and bench-wall N's
// frame took 0.86x the time of the gathers' (Zen 5, 1 thread; 0.94x on bench-sphere N, 0.90x on
// bench-wall D). Gathering 64-bit words lane by lane instead (GatherWordHalves) was 1.01-1.03x:
// the loads win by fetching twice the bytes per element, not by being loads.
struct TexelPairRow {
  VU first_left, second_left, first_right, second_right;
};
HWY_INLINE TexelPairRow GatherTexelPairRow(const uint64_t* HWY_RESTRICT base, VI index) {
#if HWY_TARGET == HWY_AVX2
  alignas(32) int32_t at[8];
  StoreLaneIndices(index, at);
  const auto two_lanes = [&](int a, int b) {  // lane a's four texels in the lower half, lane b's in the upper
    const __m128i lower = _mm_loadu_si128(reinterpret_cast<const __m128i*>(base + at[a]));
    return _mm256_inserti128_si256(_mm256_castsi128_si256(lower),
                                   _mm_loadu_si128(reinterpret_cast<const __m128i*>(base + at[b])), 1);
  };
  const __m256i y0 = two_lanes(0, 4), y1 = two_lanes(1, 5), y2 = two_lanes(2, 6), y3 = two_lanes(3, 7);
  const __m256i lefts01 = _mm256_unpacklo_epi32(y0, y1), lefts23 = _mm256_unpacklo_epi32(y2, y3);
  const __m256i rights01 = _mm256_unpackhi_epi32(y0, y1), rights23 = _mm256_unpackhi_epi32(y2, y3);
  return {VU{_mm256_unpacklo_epi64(lefts01, lefts23)}, VU{_mm256_unpackhi_epi64(lefts01, lefts23)},
          VU{_mm256_unpacklo_epi64(rights01, rights23)}, VU{_mm256_unpackhi_epi64(rights01, rights23)}};
#elif HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
  alignas(64) int32_t at[16];
  StoreLaneIndices(index, at);
  const auto load = [&](int i) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(base + at[i])); };
  // y_j holds lanes j, j + 4, j + 8, j + 12 in its four 128-bit parts: the in-part transpose puts
  // lanes 4k .. 4k + 3 in part k.
  const auto four = [&](int j) {
    __m512i y = _mm512_castsi128_si512(load(j));
    y = _mm512_inserti32x4(y, load(j + 4), 1);
    y = _mm512_inserti32x4(y, load(j + 8), 2);
    return _mm512_inserti32x4(y, load(j + 12), 3);
  };
  const __m512i y0 = four(0), y1 = four(1), y2 = four(2), y3 = four(3);
  const __m512i lefts01 = _mm512_unpacklo_epi32(y0, y1), lefts23 = _mm512_unpacklo_epi32(y2, y3);
  const __m512i rights01 = _mm512_unpackhi_epi32(y0, y1), rights23 = _mm512_unpackhi_epi32(y2, y3);
  return {VU{_mm512_unpacklo_epi64(lefts01, lefts23)}, VU{_mm512_unpackhi_epi64(lefts01, lefts23)},
          VU{_mm512_unpacklo_epi64(rights01, rights23)}, VU{_mm512_unpackhi_epi64(rights01, rights23)}};
#else
  // The right texels' words are the next ones: the same indices from base + 1, no add.
  const TexelPairs left = GatherTexelPairs(base, index);
  const TexelPairs right = GatherTexelPairs(base + 1, index);
  return {left.first, left.second, right.first, right.second};
#endif
}

#endif  // HWY_TARGET != HWY_SCALAR

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#endif  // include guard
