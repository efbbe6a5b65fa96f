// SIMD cube-map sampling for fragment functors: a direction per lane to (face, s, t) by OpenGL's
// table 8.19 (the scalar CubeFaceCoord in cube_map.h is the reference), then bilinear filtering on
// that face alone (clamp to edge, no filtering across seams), trilinear between mips with a LOD
// from the quad derivatives of the direction.
#if defined(KNURL_TECHNIQUES_CUBE_MAP_SAMPLER_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef KNURL_TECHNIQUES_CUBE_MAP_SAMPLER_INL_H_
#undef KNURL_TECHNIQUES_CUBE_MAP_SAMPLER_INL_H_
#else
#define KNURL_TECHNIQUES_CUBE_MAP_SAMPLER_INL_H_
#endif

#include <hwy/highway.h>

#include "rasterizer/fragments-inl.h"
#include "techniques/cube_map.h"
#include "techniques/texture_sampler-inl.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {

#if HWY_TARGET != HWY_SCALAR

struct CubeLanes {
  VI face;  // CubeFace per lane
  VF s, t;  // in [0, 1] on that face
};

// GL 4.6 table 8.19 per lane; ties go to x, then y, and a zero (or NaN) direction to the centre of
// +X, exactly as CubeFaceCoord.
HWY_INLINE CubeLanes CubeFaceLanes(VF x, VF y, VF z) {
  const DF df;
  const DI di;
  const VF zero = hn::Zero(df);
  const VF ax = hn::Abs(x), ay = hn::Abs(y), az = hn::Abs(z);
  const MF x_major = hn::And(hn::Ge(ax, ay), hn::Ge(ax, az));
  const MF y_major = hn::AndNot(x_major, hn::Ge(ay, az));
  const MF x_pos = hn::Ge(x, zero), y_pos = hn::Ge(y, zero), z_pos = hn::Ge(z, zero);
  // z major: (+-x, -y); y major: (x, +-z); x major: (-+z, -y).
  VF sc = hn::IfThenElse(z_pos, x, hn::Neg(x));
  VF tc = hn::Neg(y);
  VF ma = az;
  VI face = hn::IfThenElse(hn::RebindMask(di, z_pos), hn::Set(di, kCubePositiveZ),
                           hn::Set(di, kCubeNegativeZ));
  sc = hn::IfThenElse(y_major, x, sc);
  tc = hn::IfThenElse(y_major, hn::IfThenElse(y_pos, z, hn::Neg(z)), tc);
  ma = hn::IfThenElse(y_major, ay, ma);
  face = hn::IfThenElse(hn::RebindMask(di, y_major),
                        hn::IfThenElse(hn::RebindMask(di, y_pos), hn::Set(di, kCubePositiveY),
                                       hn::Set(di, kCubeNegativeY)),
                        face);
  sc = hn::IfThenElse(x_major, hn::IfThenElse(x_pos, hn::Neg(z), z), sc);
  ma = hn::IfThenElse(x_major, ax, ma);
  face = hn::IfThenElse(hn::RebindMask(di, x_major),
                        hn::IfThenElse(hn::RebindMask(di, x_pos), hn::Set(di, kCubePositiveX),
                                       hn::Set(di, kCubeNegativeX)),
                        face);
  const MF valid = hn::Gt(ma, zero);  // false for zero and NaN
  const VF half = hn::Set(df, 0.5f);
  const VF inv = hn::Div(half, hn::IfThenElse(valid, ma, hn::Set(df, 1.0f)));
  CubeLanes c;
  c.face = hn::IfThenElse(hn::RebindMask(di, valid), face, hn::Set(di, kCubePositiveX));
  // s = (sc / ma + 1) / 2, clamped against rounding just past the face's edge.
  const VF one = hn::Set(df, 1.0f);
  c.s = hn::Min(hn::Max(hn::IfThenElse(valid, hn::MulAdd(sc, inv, half), half), zero), one);
  c.t = hn::Min(hn::Max(hn::IfThenElse(valid, hn::MulAdd(tc, inv, half), half), zero), one);
  return c;
}

// GL_LINEAR on one face at per-lane `level`, clamp to edge.
HWY_INLINE Rgba SampleCubeBilinear(const CubeMapView& c, const CubeLanes& at, VI level) {
  const DF df;
  const DI di;
  const VF size = hn::GatherIndex(df, c.level_sizef, level);
  const VI offset = hn::GatherIndex(di, c.level_offset, hn::Add(hn::ShiftLeft<4>(at.face), level));
  static_assert(kMaxMipLevels == 16, "level_offset is indexed face * 16 + level");
  const VF x = hn::Sub(hn::Mul(at.s, size), hn::Set(df, 0.5f));
  const VF y = hn::Sub(hn::Mul(at.t, size), hn::Set(df, 0.5f));
  const VF x0 = hn::Floor(x), y0 = hn::Floor(y);
  const VF fx = hn::Sub(x, x0), fy = hn::Sub(y, y0);
  const VF one = hn::Set(df, 1.0f);
  const VI xa = hn::ConvertTo(di, WrapTexel(x0, size, WrapMode::kClamp));
  const VI xb = hn::ConvertTo(di, WrapTexel(hn::Add(x0, one), size, WrapMode::kClamp));
  const VI ya = hn::ConvertTo(di, WrapTexel(y0, size, WrapMode::kClamp));
  const VI yb = hn::ConvertTo(di, WrapTexel(hn::Add(y0, one), size, WrapMode::kClamp));
  const VI width = hn::ConvertTo(di, size);
  const VI row_a = hn::Add(offset, hn::Mul(ya, width)), row_b = hn::Add(offset, hn::Mul(yb, width));
  const auto fetch = [&](VI index) { return FetchTexelBytes(c.texels, c.color_space, index); };
  const Rgba top = LerpRgba(fetch(hn::Add(row_a, xa)), fetch(hn::Add(row_a, xb)), fx);
  const Rgba bottom = LerpRgba(fetch(hn::Add(row_b, xa)), fetch(hn::Add(row_b, xb)), fx);
  return FromBytes(LerpRgba(top, bottom, fy));
}

// LOD of a unit direction per lane: near a face's centre s moves by half the angle (s = (sc/ma +
// 1) / 2), so the footprint is size0 / 2 times the longer of the direction's two quad derivatives.
// Towards the face corners s moves slower (by up to 1/3 more), so this errs on the blurry side; it
// is the same on both sides of a seam, unlike derivatives of s and t.
HWY_INLINE VF CubeLod(const CubeMapView& c, VF x, VF y, VF z) {
  const DF df;
  const VF dxx = Ddx(x), dxy = Ddx(y), dxz = Ddx(z);
  const VF dyx = Ddy(x), dyy = Ddy(y), dyz = Ddy(z);
  const VF len2 = hn::Max(hn::MulAdd(dxx, dxx, hn::MulAdd(dxy, dxy, hn::Mul(dxz, dxz))),
                          hn::MulAdd(dyx, dyx, hn::MulAdd(dyy, dyy, hn::Mul(dyz, dyz))));
  const float half_size = 0.5f * c.level_sizef[0];
  const VF rho2 = hn::Mul(len2, hn::Set(df, half_size * half_size));
  return hn::Mul(hn::Set(df, 0.5f), Log2OfPositive(hn::Max(rho2, hn::Set(df, 1e-20f))));
}

// GL_LINEAR_MIPMAP_LINEAR with the per-face bilinear above.
HWY_INLINE Rgba SampleCubeTrilinear(const CubeMapView& c, VF x, VF y, VF z, VF lod) {
  const DF df;
  const DI di;
  const CubeLanes at = CubeFaceLanes(x, y, z);
  lod = hn::Min(hn::Max(lod, hn::Zero(df)),
                hn::Set(df, static_cast<float>(c.level_count - 1)));  // NaN -> 0
  const VF base = hn::Floor(lod);
  const VI level0 = hn::ConvertTo(di, base);
  const VI level1 = hn::Min(hn::Add(level0, hn::Set(di, 1)), hn::Set(di, c.level_count - 1));
  return LerpRgba(SampleCubeBilinear(c, at, level0), SampleCubeBilinear(c, at, level1),
                  hn::Sub(lod, base));
}

#endif  // HWY_TARGET != HWY_SCALAR

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#endif  // include guard
