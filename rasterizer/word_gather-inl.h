// AVX-512's gather of 64-bit words with 32-bit indices, split into the words' 32-bit halves: one
// element per lane fetches two adjacent 32-bit values (a vertex's x and y, a texel and its right
// neighbour, the two texels of a paired texture), so two 8-element gathers do the work of two
// 16-element ones, and a gather costs per element. Shared by the triangle filter, the micro-vertex
// displacement and the texel gathers. Included inside a HWY_TARGET_INCLUDE translation unit.
#if defined(KNURL_RASTERIZER_WORD_GATHER_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef KNURL_RASTERIZER_WORD_GATHER_INL_H_
#undef KNURL_RASTERIZER_WORD_GATHER_INL_H_
#else
#define KNURL_RASTERIZER_WORD_GATHER_INL_H_
#endif

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {

#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
// For the 16 lanes i of `index`, the 64-bit word at base + kScale * index[i] bytes: its low half in
// lane i of `low`, its high half in lane i of `high` (d: 16 lanes of a 32-bit type). The 32-bit
// index halves go to the gathers as they are (Highway's 64-bit GatherIndex would widen each half
// first, a cross-lane shuffle per half).
template <int kScale, class D>
HWY_INLINE void GatherWordHalves(D d, const void* HWY_RESTRICT base, hwy::HWY_NAMESPACE::Vec<hwy::HWY_NAMESPACE::RebindToSigned<D>> index,
                                 hwy::HWY_NAMESPACE::Vec<D>& low, hwy::HWY_NAMESPACE::Vec<D>& high) {
  namespace hn = hwy::HWY_NAMESPACE;
  const hn::RebindToUnsigned<D> du;
  // Split in D's own domain (float lanes by float permutes), as the data is used next.
  const hn::Vec<D> lower = hn::BitCast(
      d, hn::Vec<decltype(du)>{_mm512_i32gather_epi64(_mm512_castsi512_si256(index.raw), base, kScale)});
  const hn::Vec<D> upper = hn::BitCast(
      d, hn::Vec<decltype(du)>{_mm512_i32gather_epi64(_mm512_extracti64x4_epi64(index.raw, 1), base, kScale)});
  low = hn::ConcatEven(d, upper, lower), high = hn::ConcatOdd(d, upper, lower);
}
#endif

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#endif  // include guard
