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
    static_assert(sizeof(Plane) == 3 * sizeof(float));
    hn::StoreInterleaved3(hn::DemoteTo(df, c), hn::DemoteTo(df, dx), hn::DemoteTo(df, dy), df,
                          reinterpret_cast<float*>(out + k));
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
