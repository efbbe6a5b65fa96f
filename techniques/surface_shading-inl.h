// Shared per-pixel math of the surface functors: 3-vectors in SIMD, the tangent frame rebuilt from
// interpolated varyings (bench-spec 4.1: N normalised, T re-orthogonalised, B = w cross(N, T)),
// normal-map decoding and Blinn-Phong shading.
#if defined(KNURL_TECHNIQUES_SURFACE_SHADING_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef KNURL_TECHNIQUES_SURFACE_SHADING_INL_H_
#undef KNURL_TECHNIQUES_SURFACE_SHADING_INL_H_
#else
#define KNURL_TECHNIQUES_SURFACE_SHADING_INL_H_
#endif

#include <hwy/highway.h>

#include "rasterizer/fragments-inl.h"
#include "techniques/punctual_light.h"
#include "techniques/surface_params.h"
#include "techniques/texture_sampler-inl.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {

#if HWY_TARGET != HWY_SCALAR

struct Vec3 {
  VF x, y, z;
};

HWY_INLINE Vec3 Splat(const glm::vec3& v) {
  const DF df;
  return {hn::Set(df, v.x), hn::Set(df, v.y), hn::Set(df, v.z)};
}
HWY_INLINE VF Dot(const Vec3& a, const Vec3& b) {
  return hn::MulAdd(a.x, b.x, hn::MulAdd(a.y, b.y, hn::Mul(a.z, b.z)));
}
HWY_INLINE Vec3 Add(const Vec3& a, const Vec3& b) {
  return {hn::Add(a.x, b.x), hn::Add(a.y, b.y), hn::Add(a.z, b.z)};
}
HWY_INLINE Vec3 Sub(const Vec3& a, const Vec3& b) {
  return {hn::Sub(a.x, b.x), hn::Sub(a.y, b.y), hn::Sub(a.z, b.z)};
}
HWY_INLINE Vec3 Scale(const Vec3& a, VF s) { return {hn::Mul(a.x, s), hn::Mul(a.y, s), hn::Mul(a.z, s)}; }
HWY_INLINE Vec3 Cross(const Vec3& a, const Vec3& b) {
  return {hn::Sub(hn::Mul(a.y, b.z), hn::Mul(a.z, b.y)), hn::Sub(hn::Mul(a.z, b.x), hn::Mul(a.x, b.z)),
          hn::Sub(hn::Mul(a.x, b.y), hn::Mul(a.y, b.x))};
}
// Unit vector; a zero vector stays zero (no NaN).
HWY_INLINE Vec3 Normalize(const Vec3& a) {
  const DF df;
  const VF len2 = Dot(a, a);
  const VF inv = hn::IfThenElseZero(hn::Gt(len2, hn::Set(df, 1e-30f)), hn::ApproximateReciprocalSqrt(len2));
  // One Newton step: ApproximateReciprocalSqrt alone is only 12-bit accurate on some targets.
  const VF refined = hn::Mul(inv, hn::NegMulAdd(hn::Mul(hn::Mul(len2, inv), inv), hn::Set(df, 0.5f), hn::Set(df, 1.5f)));
  return Scale(a, refined);
}
HWY_INLINE Vec3 VaryingVec3(const Fragments& in, int first) {
  return {in.Varying(first), in.Varying(first + 1), in.Varying(first + 2)};
}

// The per-pixel tangent frame of bench-spec 4.1 and MikkTSpace: N = normalize(n),
// T = normalize(t - N (N.t)), B = w cross(N, T).
struct TangentFrame {
  Vec3 t, b, n;
};

HWY_INLINE TangentFrame FrameFromVaryings(const Fragments& in) {
  const DF df;
  TangentFrame f;
  f.n = Normalize(VaryingVec3(in, kVaryingNormal));
  const Vec3 t = VaryingVec3(in, kVaryingTangent);
  f.t = Normalize(Sub(t, Scale(f.n, Dot(f.n, t))));
  // Interpolated handedness is +-1 on a consistent triangle; its sign decides.
  const VF w = hn::CopySignToAbs(hn::Set(df, 1.0f), in.Varying(kVaryingTangent + 3));
  f.b = Scale(Cross(f.n, f.t), w);
  return f;
}

HWY_INLINE Vec3 ToTangent(const TangentFrame& f, const Vec3& v) { return {Dot(v, f.t), Dot(v, f.b), Dot(v, f.n)}; }
HWY_INLINE Vec3 FromTangent(const TangentFrame& f, const Vec3& v) {
  return Add(Add(Scale(f.t, v.x), Scale(f.b, v.y)), Scale(f.n, v.z));
}

// glTF's normalTexture.scale: the decoded normal's x and y times s, before normalising.
HWY_INLINE void ScaleNormalXy(const SurfaceParams& p, Vec3& n) {
  if (p.normal_scale == 1.0f) return;
  const VF s = hn::Set(DF(), p.normal_scale);
  n.x = hn::Mul(n.x, s), n.y = hn::Mul(n.y, s);
}

// Normal-map texel (in [0,1]) to a unit vector: n = normalize(c * 2 - 1), honouring the green
// convention.
HWY_INLINE Vec3 DecodeNormal(const SurfaceParams& p, const Rgba& c) {
  const DF df;
  const VF two = hn::Set(df, 2.0f), one = hn::Set(df, 1.0f);
  Vec3 n{hn::MulSub(c.r, two, one), hn::MulSub(c.g, two, one), hn::MulSub(c.b, two, one)};
  if (p.normal_green_down) n.y = hn::Neg(n.y);
  ScaleNormalXy(p, n);
  return Normalize(n);
}

// A two-channel tangent-space normal (BC5 style): x, y = c * 2 - 1 and z = sqrt(max(0, 1 - x^2 -
// y^2)), valid because a tangent-space normal never points below the surface. Texels off the unit
// disc (x^2 + y^2 > 1, e.g. R = G = 255) get z = 0 and are normalised onto the disc's rim: never
// NaN, never below the surface.
HWY_INLINE Vec3 DecodeNormalRg(const SurfaceParams& p, const Rg& c) {
  const DF df;
  const VF two = hn::Set(df, 2.0f), one = hn::Set(df, 1.0f);
  Vec3 n{hn::MulSub(c.r, two, one), hn::MulSub(c.g, two, one), hn::Zero(df)};
  if (p.normal_green_down) n.y = hn::Neg(n.y);
  n.z = hn::Sqrt(hn::Max(hn::Zero(df), hn::NegMulAdd(n.x, n.x, hn::NegMulAdd(n.y, n.y, one))));
  ScaleNormalXy(p, n);
  return Normalize(n);
}

// The light at each lane's world point: the unit direction towards it and the falloff on its
// direct terms, the formulas of punctual_light.h (its scalar reference) in SIMD.
struct LightSample {
  Vec3 l;
  VF falloff;
};
HWY_INLINE LightSample SampleLight(const Lighting& light, const Vec3& position) {
  const DF df;
  if (light.type == LightType::kDirectional) return {Splat(light.direction), hn::Set(df, 1.0f)};
  const Vec3 to = Sub(Splat(light.position), position);
  const VF d2 = hn::Max(Dot(to, to), hn::Set(df, kMinLightDistance * kMinLightDistance));
  const VF inv_d = hn::Div(hn::Set(df, 1.0f), hn::Sqrt(d2));
  LightSample s{Scale(to, inv_d), hn::Div(hn::Set(df, light.intensity), d2)};
  if (light.range > 0.0f) {
    const VF ratio2 = hn::Mul(d2, hn::Set(df, 1.0f / (light.range * light.range)));
    const VF window = hn::Max(hn::NegMulAdd(ratio2, ratio2, hn::Set(df, 1.0f)), hn::Zero(df));
    s.falloff = hn::Mul(s.falloff, hn::Mul(window, window));
  }
  if (light.type == LightType::kSpot) {
    const SpotCone cone = SpotConeOf(light);
    const VF cd = hn::Neg(Dot(s.l, Splat(light.spot_axis)));
    const VF t = hn::Min(hn::Max(hn::MulAdd(cd, hn::Set(df, cone.scale), hn::Set(df, cone.offset)), hn::Zero(df)),
                         hn::Set(df, 1.0f));
    s.falloff = hn::Mul(s.falloff, hn::Mul(t, t));
  }
  return s;
}

// x^k for k a power of two by repeated squaring (k = 32: five multiplies).
HWY_INLINE VF PowPowerOfTwo(VF x, float k) {
  for (float e = 1.0f; e < k; e *= 2.0f) x = hn::Mul(x, x);
  return x;
}

// Blinn-Phong of bench-spec section 1: albedo (ambient + max(n.l, 0)) * light + specular
// (n.l > 0 ? pow(max(n.h, 0), shininess) : 0). `shadow` in [0, 1] scales the direct terms.
HWY_INLINE Rgba BlinnPhong(const Lighting& light, const Rgba& albedo, const Vec3& n, const Vec3& l,
                           const Vec3& v, VF shadow) {
  const DF df;
  const VF n_dot_l = Dot(n, l);
  const VF diffuse = hn::Mul(hn::Max(n_dot_l, hn::Zero(df)), shadow);
  const Vec3 h = Normalize(Add(l, v));
  const VF n_dot_h = hn::Max(Dot(n, h), hn::Zero(df));
  const VF spec = hn::IfThenElseZero(hn::Gt(n_dot_l, hn::Zero(df)),
                                     hn::Mul(hn::Mul(PowPowerOfTwo(n_dot_h, light.shininess), hn::Set(df, light.specular)), shadow));
  const VF ambient = hn::Set(df, light.ambient);
  const VF lit = hn::Add(ambient, diffuse);
  return {hn::MulAdd(albedo.r, hn::Mul(lit, hn::Set(df, light.color.r)), hn::Mul(spec, hn::Set(df, light.color.r))),
          hn::MulAdd(albedo.g, hn::Mul(lit, hn::Set(df, light.color.g)), hn::Mul(spec, hn::Set(df, light.color.g))),
          hn::MulAdd(albedo.b, hn::Mul(lit, hn::Set(df, light.color.b)), hn::Mul(spec, hn::Set(df, light.color.b))),
          hn::Set(df, 1.0f)};
}

// Derivatives of the unperturbed UV and the LOD they give on `t`.
struct UvFootprint {
  VF u, v;
  VF dudx, dvdx, dudy, dvdy;
  // The LOD on textures whose level 0 is lod_width x lod_height texels: a material's maps mostly
  // share one size, so it is computed once per batch rather than once per map.
  float lod_width = 0.0f, lod_height = 0.0f;
  VF lod;
};
// kGivenDerivatives: the batch's lanes are unrelated pixels, whose uv derivatives the rasterizer
// gives (Fragments::quad_derivatives, visibility_raster-inl.h). kUv: where the draw's layout has
// the uv (surface_params.h).
template <bool kGivenDerivatives = false, int kUv = kVaryingUv>
HWY_INLINE UvFootprint UvWithDerivatives(const Fragments& in, const TextureView& sized_like) {
  UvFootprint f;
  f.u = in.Varying(kUv);
  f.v = in.Varying(kUv + 1);
  if constexpr (kGivenDerivatives) {
    const VF* d = in.quad_derivatives;
    f.dudx = d[0], f.dvdx = d[1], f.dudy = d[2], f.dvdy = d[3];
  } else {
    f.dudx = Ddx(f.u), f.dvdx = Ddx(f.v), f.dudy = Ddy(f.u), f.dvdy = Ddy(f.v);
  }
  f.lod_width = sized_like.level_widthf[0], f.lod_height = sized_like.level_heightf[0];
  f.lod = TextureLod(sized_like, f.dudx, f.dvdx, f.dudy, f.dvdy);
  return f;
}
HWY_INLINE VF LodOf(const TextureView& t, const UvFootprint& f) {
  if (t.level_widthf[0] == f.lod_width && t.level_heightf[0] == f.lod_height) return f.lod;
  return TextureLod(t, f.dudx, f.dvdx, f.dudy, f.dvdy);
}
// A surface texture at (u, v) with the footprint of the unperturbed uv (textureGrad): trilinear, or
// anisotropic with up to `max_anisotropy` samples.
HWY_INLINE Rgba SampleSurfaceTexture(const TextureView& t, VF u, VF v, const UvFootprint& f, int max_anisotropy) {
  if (max_anisotropy <= 1) return SampleTrilinear(t, u, v, LodOf(t, f));
  return SampleAnisotropic(t, u, v, f.dudx, f.dvdx, f.dudy, f.dvdy, max_anisotropy);
}

// Shadow-map visibility in [0, 1] of world point p: percentage-closer filtering over
// (2r + 1)^2 texels around the point's texel, with a bias growing with the slope to the light
// (tan of the angle, capped) so lit surfaces do not shadow themselves. Outside the map: lit.
HWY_INLINE VF ShadowMapVisibility(const ShadowMapView& s, const Vec3& p, VF n_dot_l) {
  const DF df;
  const DI di;
  const glm::mat4& m = s.light_view_projection;
  auto row = [&](int r) {
    return hn::MulAdd(hn::Set(df, m[0][r]), p.x, hn::MulAdd(hn::Set(df, m[1][r]), p.y,
                      hn::MulAdd(hn::Set(df, m[2][r]), p.z, hn::Set(df, m[3][r]))));
  };
  const VF size = hn::Set(df, static_cast<float>(s.size));
  const VF half = hn::Set(df, 0.5f);
  const VF cos_l = hn::Max(hn::Abs(n_dot_l), hn::Set(df, 0.05f));
  const VF tan_l = hn::Min(hn::Div(hn::Sqrt(hn::Max(hn::NegMulAdd(cos_l, cos_l, hn::Set(df, 1.0f)), hn::Zero(df))), cos_l),
                           hn::Set(df, 10.0f));
  const VF bias = hn::MulAdd(tan_l, hn::Set(df, s.slope_bias), hn::Set(df, s.constant_bias));
  VF light_x = row(0), light_y = row(1), biased;  // the light's NDC x, y once divided
  VF in_front = hn::Set(df, 1.0f);  // orthographic maps have no "behind the light"
  if (s.perspective) {
    // w is the distance along the light's axis; the bias moves the point towards the light by a
    // fraction of it, and GL's perspective depth of the moved point is what the map stores:
    // window z = (f + n) / (2 (f - n)) + 1/2 - f n / ((f - n) w).
    const VF w = row(3);
    in_front = hn::IfThenElseZero(hn::Gt(w, hn::Set(df, s.near_plane)), in_front);
    const VF inv_w = hn::Div(hn::Set(df, 1.0f), hn::Max(w, hn::Set(df, s.near_plane)));
    light_x = hn::Mul(light_x, inv_w), light_y = hn::Mul(light_y, inv_w);
    const float n = s.near_plane, f = s.far_plane;
    const VF moved_w = hn::Max(hn::NegMulAdd(w, bias, w), hn::Set(df, n));
    biased = hn::MulAdd(hn::Div(hn::Set(df, 1.0f), moved_w), hn::Set(df, -f * n / (f - n)),
                        hn::Set(df, 0.5f * (f + n) / (f - n) + 0.5f));
  } else {
    biased = hn::Sub(hn::MulAdd(row(2), half, half), bias);  // orthographic: w = 1
  }
  const VF tx = hn::Mul(hn::MulAdd(light_x, half, half), size);
  const VF ty = hn::Mul(hn::NegMulAdd(light_y, half, half), size);  // row 0 = top
  const VF inside = hn::IfThenElseZero(
      hn::And(hn::And(hn::Ge(tx, hn::Zero(df)), hn::Lt(tx, size)), hn::And(hn::Ge(ty, hn::Zero(df)), hn::Lt(ty, size))),
      in_front);
  const VI last = hn::Set(di, s.size - 1);
  const VI ix = hn::ConvertTo(di, hn::Floor(hn::Min(hn::Max(tx, hn::Zero(df)), size)));
  const VI iy = hn::ConvertTo(di, hn::Floor(hn::Min(hn::Max(ty, hn::Zero(df)), size)));
  VF lit = hn::Zero(df);
  for (int dy = -s.pcf_radius; dy <= s.pcf_radius; ++dy) {
    const VI y = hn::Min(hn::Max(hn::Add(iy, hn::Set(di, dy)), hn::Zero(di)), last);
    for (int dx = -s.pcf_radius; dx <= s.pcf_radius; ++dx) {
      const VI x = hn::Min(hn::Max(hn::Add(ix, hn::Set(di, dx)), hn::Zero(di)), last);
      const VF stored = hn::GatherIndex(df, s.depth, hn::Add(hn::Mul(y, hn::Set(di, s.size)), x));
      lit = hn::Add(lit, hn::IfThenElseZero(hn::Le(biased, stored), hn::Set(df, 1.0f)));
    }
  }
  const float taps = static_cast<float>((2 * s.pcf_radius + 1) * (2 * s.pcf_radius + 1));
  const VF visibility = hn::Mul(lit, hn::Set(df, 1.0f / taps));
  // Outside the map: lit (inside == 0 -> 1).
  return hn::MulAdd(inside, hn::Sub(visibility, hn::Set(df, 1.0f)), hn::Set(df, 1.0f));
}

#endif  // HWY_TARGET != HWY_SCALAR

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#endif  // include guard
