// BuildVaryingPlanes' SIMD body (rasterizer/varying_planes.h), for code compiled per target that
// sets up many triangles (triangle_setup_batch.cpp) to call inline instead of through the dispatch.
// Include it only in sources compiled without floating-point contraction: the planes must be
// PlaneOf's bit for bit.
#if defined(KNURL_RASTERIZER_VARYING_PLANES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef KNURL_RASTERIZER_VARYING_PLANES_INL_H_
#undef KNURL_RASTERIZER_VARYING_PLANES_INL_H_
#else
#define KNURL_RASTERIZER_VARYING_PLANES_INL_H_
#endif

#include <hwy/highway.h>

#include "rasterizer/varying_planes.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Planes k = 0 .. lanes - 1 of c, dx and dy (Plane's order) at out. On AVX-512 eight or four
// planes are two lane permutations of (c, dx) and dy, where Highway's StoreInterleaved3 of these
// vector sizes takes a dozen shuffles and blends (a seventh of setup's samples on bench-sphere's
// adaptive dicing, perf on Zen 5).
template <class DF>
HWY_INLINE void StorePlanes(DF df, hn::Vec<DF> c, hn::Vec<DF> dx, hn::Vec<DF> dy, Plane* HWY_RESTRICT out) {
  static_assert(sizeof(Plane) == 3 * sizeof(float));
  float* HWY_RESTRICT to = reinterpret_cast<float*>(out);
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
  if constexpr (hn::MaxLanes(df) == 8) {
    // Index i < 16: lane i of (c, dx); 16 + i: lane i of dy.
    const __m512 c_dx = _mm512_insertf32x8(_mm512_castps256_ps512(c.raw), dx.raw, 1);
    const __m512 dy_low = _mm512_castps256_ps512(dy.raw);
    const __m512i first = _mm512_setr_epi32(0, 8, 16, 1, 9, 17, 2, 10, 18, 3, 11, 19, 4, 12, 20, 5);
    const __m512i rest = _mm512_setr_epi32(13, 21, 6, 14, 22, 7, 15, 23, 0, 0, 0, 0, 0, 0, 0, 0);
    _mm512_storeu_ps(to, _mm512_permutex2var_ps(c_dx, first, dy_low));
    _mm256_storeu_ps(to + 16, _mm512_castps512_ps256(_mm512_permutex2var_ps(c_dx, rest, dy_low)));
    return;
  } else if constexpr (hn::MaxLanes(df) == 4) {
    // Index i < 8: lane i of (c, dx); 8 + i: lane i of dy.
    const __m256 c_dx = _mm256_insertf128_ps(_mm256_castps128_ps256(c.raw), dx.raw, 1);
    const __m256 dy_low = _mm256_castps128_ps256(dy.raw);
    const __m256i first = _mm256_setr_epi32(0, 4, 8, 1, 5, 9, 2, 6);
    const __m256i rest = _mm256_setr_epi32(10, 3, 7, 11, 0, 0, 0, 0);
    _mm256_storeu_ps(to, _mm256_permutex2var_ps(c_dx, first, dy_low));
    _mm_storeu_ps(to + 8, _mm256_castps256_ps128(_mm256_permutex2var_ps(c_dx, rest, dy_low)));
    return;
  }
#endif
  hn::StoreInterleaved3(c, dx, dy, df, to);
}

// out[k] for k = first, first + lanes, ... while a whole vector of tag D fits below count; returns
// the first k left.
template <class D>
HWY_INLINE int VaryingPlanesOf(D dd, const PlaneFrame& f, const ScreenVertex& v0,
                               const ScreenVertex& v1, const ScreenVertex& v2, int first, int count,
                               Plane* HWY_RESTRICT out) {
  const hn::Rebind<float, D> df;
  using VD = hn::Vec<D>;
  const int n = static_cast<int>(hn::Lanes(dd));
  const VD w0 = hn::Set(dd, v0.inv_w), w1 = hn::Set(dd, v1.inv_w), w2 = hn::Set(dd, v2.inv_w);
  const VD e1x = hn::Set(dd, f.e1x), e1y = hn::Set(dd, f.e1y), e2x = hn::Set(dd, f.e2x),
           e2y = hn::Set(dd, f.e2y);
  const VD inv_area = hn::Set(dd, f.inv_area);
  const VD rx = hn::Set(dd, f.ref_x - f.x0), ry = hn::Set(dd, f.ref_y - f.y0);
  int k = first;
  for (; k + n <= count; k += n) {
    const VD f0 = hn::Mul(hn::PromoteTo(dd, hn::LoadU(df, v0.varyings + k)), w0);
    const VD d1 = hn::Sub(hn::Mul(hn::PromoteTo(dd, hn::LoadU(df, v1.varyings + k)), w1), f0);
    const VD d2 = hn::Sub(hn::Mul(hn::PromoteTo(dd, hn::LoadU(df, v2.varyings + k)), w2), f0);
    const VD dx = hn::Mul(hn::Sub(hn::Mul(d1, e2y), hn::Mul(d2, e1y)), inv_area);
    const VD dy = hn::Mul(hn::Sub(hn::Mul(d2, e1x), hn::Mul(d1, e2x)), inv_area);
    const VD c = hn::Add(hn::Add(f0, hn::Mul(dx, rx)), hn::Mul(dy, ry));
    StorePlanes(df, hn::DemoteTo(df, c), hn::DemoteTo(df, dx), hn::DemoteTo(df, dy), out + k);
  }
  return k;
}

// Eight varyings at a time where vectors hold eight doubles, then four, then one by one: a
// triangle has a dozen or so.
HWY_INLINE void VaryingPlanes(const PlaneFrame& f, const ScreenVertex& v0, const ScreenVertex& v1,
                              const ScreenVertex& v2, int count, Plane* HWY_RESTRICT out) {
  int k = 0;
  if constexpr (hn::MaxLanes(hn::ScalableTag<double>()) >= 8) {
    k = VaryingPlanesOf(hn::CappedTag<double, 8>(), f, v0, v1, v2, k, count, out);
  }
  k = VaryingPlanesOf(hn::CappedTag<double, 4>(), f, v0, v1, v2, k, count, out);
  for (; k < count; ++k) {
    out[k] =
        PlaneOf(f, v0.varyings[k] * v0.inv_w, v1.varyings[k] * v1.inv_w, v2.varyings[k] * v2.inv_w);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#endif  // include guard
