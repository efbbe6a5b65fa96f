// Tile shaders for 'relief-exact' (the max-mip traversal of height_field_traversal-inl.h), with and
// without writing the depth of the found intersection, compiled for every SIMD target.
#include "rasterizer/renderer.h"
#include "techniques/technique.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "techniques/relief_exact_mapping.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "techniques/surface_functor-inl.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {
TileShadeFn GetReliefExactShader(bool writes_depth) {
#if HWY_TARGET != HWY_SCALAR
  return writes_depth ? &RasterizeTile<SurfaceFunctor<Technique::kReliefExact, true>>
                      : &RasterizeTile<SurfaceFunctor<Technique::kReliefExact>>;
#else
  (void)writes_depth;
  return nullptr;
#endif
}
}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace knurl {
HWY_EXPORT(GetReliefExactShader);
TileShadeFn ReliefExactShader(bool writes_depth) { return HWY_DYNAMIC_DISPATCH(GetReliefExactShader)(writes_depth); }
}  // namespace knurl
#endif
