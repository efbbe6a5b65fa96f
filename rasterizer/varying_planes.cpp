#include "rasterizer/varying_planes.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "rasterizer/varying_planes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "rasterizer/varying_planes-inl.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {

void BuildVaryingPlanesImpl(const PlaneFrame& f, const ScreenVertex& v0, const ScreenVertex& v1,
                            const ScreenVertex& v2, int count, Plane* HWY_RESTRICT out) {
  VaryingPlanes(f, v0, v1, v2, count, out);
}

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace knurl {
HWY_EXPORT(BuildVaryingPlanesImpl);

Plane PlaneOf(const PlaneFrame& f, double f0, double f1, double f2) {
  const double d1 = f1 - f0, d2 = f2 - f0;
  const double dx = (d1 * f.e2y - d2 * f.e1y) * f.inv_area;
  const double dy = (d2 * f.e1x - d1 * f.e2x) * f.inv_area;
  const double c = f0 + dx * (f.ref_x - f.x0) + dy * (f.ref_y - f.y0);
  return {static_cast<float>(c), static_cast<float>(dx), static_cast<float>(dy)};
}

void BuildVaryingPlanes(const PlaneFrame& frame, const ScreenVertex& v0, const ScreenVertex& v1,
                        const ScreenVertex& v2, int count, Plane* out) {
  HWY_DYNAMIC_DISPATCH(BuildVaryingPlanesImpl)(frame, v0, v1, v2, count, out);
}

}  // namespace knurl
#endif
