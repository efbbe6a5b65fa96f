// Per-target SIMD types of the fragment interface: a batch of 2x2 quads handed to a fragment functor
// (pixel position, depth, perspective-correct varyings on demand, quad derivatives, active mask) and
// what the functor returns. Included inside a HWY_TARGET_INCLUDE translation unit (see
// tile_raster-inl.h). A batch holds N lanes = N/4 quads of one 4x4 block (N = 4, 8 or 16).
#if defined(KNURL_RASTERIZER_FRAGMENTS_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef KNURL_RASTERIZER_FRAGMENTS_INL_H_
#undef KNURL_RASTERIZER_FRAGMENTS_INL_H_
#else
#define KNURL_RASTERIZER_FRAGMENTS_INL_H_
#endif

#include <hwy/highway.h>

#include "rasterizer/triangle_setup.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// HWY_SCALAR (one lane) cannot hold a quad; it is compiled only as Highway's baseline and never
// chosen on x86-64, whose every CPU has SSSE3. Callers provide a stub for it.
#if HWY_TARGET != HWY_SCALAR

using DF = hn::CappedTag<float, 16>;  // 16 lanes = one 4x4 block on AVX-512, 8 on AVX2, 4 on SSE4
using DI = hn::RebindToSigned<DF>;
using DU = hn::RebindToUnsigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;
using VU = hn::Vec<DU>;
using MF = hn::Mask<DF>;

// Screen-space derivatives, coarse per 2x2 quad like GLSL dFdxCoarse (and llvmpipe): the difference
// of the quad's top-right and top-left (ddx), bottom-left and top-left (ddy), for all four lanes.
// Lanes of a quad are (0,0), (1,0), (0,1), (1,1), one quad per 128-bit block, so each is two
// in-block broadcasts and a subtraction (the top-left broadcast shared by both).
HWY_INLINE VF Ddx(VF v) { return hn::Sub(hn::Broadcast<1>(v), hn::Broadcast<0>(v)); }
HWY_INLINE VF Ddy(VF v) { return hn::Sub(hn::Broadcast<2>(v), hn::Broadcast<0>(v)); }

// Bit i: lane i of `mask` (of up to 16 lanes). On AVX-512 the mask register itself, not a store of
// its bytes and their reloads.
template <class D>
HWY_INLINE uint32_t LaneBitsOf(D d, hn::Mask<D> mask) {
  static_assert(hn::MaxLanes(D()) <= 16);
#if HWY_TARGET <= HWY_AVX3
  (void)d;
  return static_cast<uint32_t>(mask.raw);
#else
  uint8_t bits[8] = {};
  hn::StoreMaskBits(d, mask, bits);
  return bits[0] | uint32_t{bits[1]} << 8;
#endif
}

// The fragments of one batch. Varyings are interpolated only when asked for, from the triangle's
// planes; a batch packed from quads of several triangles carries them interpolated instead.
struct Fragments {
  VF x, y;      // pixel centres, screen space (y down)
  VF depth;     // interpolated window depth in [0, 1]
  VF w;         // clip-space w, for perspective-correct interpolation
  VF rel_x, rel_y;  // pixel centre minus the triangle's reference point (with `planes`)
  MF active;    // covered, inside the viewport, passed the early depth test
  const Plane* planes;             // the triangle's, or nullptr when ...
  const VF* varyings = nullptr;    // ... these hold every varying, interpolated
  // Batches of unrelated pixels (visibility_raster-inl.h) bring the quad derivatives of the
  // functor's two kDerivativeVarying: ddx of each, then ddy of each.
  const VF* quad_derivatives = nullptr;

  // Varying k, perspective-correct: (varying/w interpolated linearly in screen space) * w.
  HWY_INLINE VF Varying(int k) const {
    if (varyings) return varyings[k];
    const DF d;
    const Plane& p = planes[k];
    return hn::Mul(hn::MulAdd(hn::Set(d, p.dy), rel_y, hn::MulAdd(hn::Set(d, p.dx), rel_x, hn::Set(d, p.c))), w);
  }
};

// What a functor produces per lane. `keep` starts as the active mask; clearing a lane discards it.
struct FragmentOutput {
  VF r, g, b, a;
  VF nx, ny, nz;  // shading normal, for the `normal` debug view
  VF u, v;        // the texture coordinate finally used (after parallax), for the `uv` view
  VF depth;       // written when the functor declares kWritesDepth
  MF keep;
};

// A batch and its result, for functors that shade several batches at once (tile_raster-inl.h).
struct FragmentBatch {
  Fragments in;
  FragmentOutput out;
};

#endif  // HWY_TARGET != HWY_SCALAR

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#endif  // include guard
