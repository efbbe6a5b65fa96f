// Tile shaders for the techniques that do not search the height field — 'texture', 'normal',
// 'bump', 'parallax' (Kaneko 2001), 'parallax-limited' (Welsh 2004) and 'displacement' with
// surface normals (DisplacementNormals::kSurface; with the normal map it is 'normal') — each its own
// instantiation of the functor in surface_functor-inl.h, compiled for every SIMD target.
#include "rasterizer/renderer.h"
#include "techniques/technique.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "techniques/surface_shaders.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "rasterizer/visibility_raster-inl.h"
#include "techniques/surface_functor-inl.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {
TileShadeFn GetSurfaceShader(Technique technique) {
#if HWY_TARGET != HWY_SCALAR
  switch (technique) {
    case Technique::kTexture: return &RasterizeTile<SurfaceFunctor<Technique::kTexture>>;
    case Technique::kBump: return &RasterizeTile<SurfaceFunctor<Technique::kBump>>;
    case Technique::kParallax: return &RasterizeTile<SurfaceFunctor<Technique::kParallax>>;
    case Technique::kParallaxLimited: return &RasterizeTile<SurfaceFunctor<Technique::kParallaxLimited>>;
    case Technique::kDisplacement: return &RasterizeTile<SurfaceFunctor<Technique::kDisplacement>>;
    default: return &RasterizeTile<SurfaceFunctor<Technique::kNormal>>;
  }
#else
  (void)technique;
  return nullptr;
#endif
}
// Displaced micro-triangles: visibility first, then each visible pixel shaded once.
TileShadeFn GetMicroTriangleShader(DisplacementNormals normals) {
#if HWY_TARGET != HWY_SCALAR
  using Normal = SurfaceFunctor<Technique::kNormal>;
  using Surface = SurfaceFunctor<Technique::kDisplacement>;
  return normals == DisplacementNormals::kNormalMap
             ? &RasterizeTileVisibleFirst<Normal, SurfaceFunctor<Technique::kNormal, false, true>>
             : &RasterizeTileVisibleFirst<Surface, SurfaceFunctor<Technique::kDisplacement, false, true>>;
#else
  (void)normals;
  return nullptr;
#endif
}
}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace knurl {
HWY_EXPORT(GetSurfaceShader);
HWY_EXPORT(GetMicroTriangleShader);
TileShadeFn NonSearchingShader(Technique technique) { return HWY_DYNAMIC_DISPATCH(GetSurfaceShader)(technique); }
TileShadeFn MicroTriangleShader(DisplacementNormals normals) { return HWY_DYNAMIC_DISPATCH(GetMicroTriangleShader)(normals); }
}  // namespace knurl
#endif
