// SIMD ClipOutcode + ProjectVertex (vertex_projection.h): the clip planes' distances in float, as
// glm::dot sums them, and the projection in double, lanes of doubles wide. Compiled with
// -ffp-contract=off (rasterizer/CMakeLists.txt): the scalar functions multiply and add separately.
#include "rasterizer/vertex_projection.h"

#include <cmath>
#include <cstddef>
#include <limits>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "rasterizer/vertex_projection.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "rasterizer/clipper.h"
#include "rasterizer/raster_limits.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

namespace {

// The reference, one vertex (also the tail of a batch).
void ProjectOne(const ClipVertex& v, const Viewport& viewport, float guard_band, uint32_t not_projectable,
                const ProjectedVertices& out, size_t i) {
  uint32_t code = ClipOutcode(v, guard_band);
  if (code == 0 && !ProjectVertex(v, viewport, out.projected[i])) code = not_projectable;
  out.outcodes[i] = code;
  // Projected positions are inside the guard band (|x| < 2^23), so they fit int32.
  out.fixed_xy[2 * i] = code == 0 ? static_cast<int32_t>(out.projected[i].x) : kUnprojectedX;
  out.fixed_xy[2 * i + 1] = code == 0 ? static_cast<int32_t>(out.projected[i].y) : 0;
}

}  // namespace

void ProjectVerticesImpl(std::span<const ClipVertex> vertices, const Viewport& viewport, float guard_band,
                         uint32_t not_projectable, const ProjectedVertices& out) {
  size_t i = 0;
#if HWY_TARGET != HWY_SCALAR
  const hn::ScalableTag<double> dd;
  const hn::Rebind<float, decltype(dd)> df;
  const hn::Rebind<int32_t, decltype(dd)> di;
  using VF = hn::Vec<decltype(df)>;
  using VD = hn::Vec<decltype(dd)>;
  using VI = hn::Vec<decltype(di)>;
  constexpr size_t kMaxLanes = hn::MaxLanes(dd);
  const size_t lanes = hn::Lanes(dd);
  constexpr int32_t kStride = sizeof(ClipVertex) / sizeof(float);
  static_assert(sizeof(ClipVertex) % sizeof(float) == 0, "ClipVertex is gathered as floats");
#if HWY_TARGET == HWY_AVX2
  static_assert(kMaxLanes == 4, "AVX2 projects four vertices at a time");
#elif HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
  static_assert(kMaxLanes == 8, "AVX-512 projects eight vertices at a time");
#else
  const VI gather = hn::Mul(hn::Iota(di, 0), hn::Set(di, kStride));
#endif
  const VF zero_f = hn::Zero(df), one_f = hn::Set(df, 1.0f), g = hn::Set(df, guard_band);
  const VF largest = hn::Set(df, std::numeric_limits<float>::max());
  const VD half = hn::Set(dd, 0.5), one = hn::Set(dd, 1.0), zero = hn::Zero(dd);
  const VD width = hn::Set(dd, static_cast<double>(viewport.width)), height = hn::Set(dd, static_cast<double>(viewport.height));
  const VD subpixel = hn::Set(dd, static_cast<double>(kSubpixelOne));
  const VD limit = hn::Set(dd, static_cast<double>(kMaxFixedCoordinate));
  const VD max_inverse_w = hn::Set(dd, kMaxInverseW);
  const VD finite_d = hn::Set(dd, std::numeric_limits<double>::max());
  // A double condition as a float mask of the same lanes (masks of different lane sizes do not
  // convert directly in this Highway).
  const auto as_float_mask = [&](hn::Mask<decltype(dd)> m) {
    return hn::Gt(hn::DemoteTo(df, hn::IfThenElseZero(m, one)), zero_f);
  };
  for (; i + lanes <= vertices.size(); i += lanes) {
    const float* clip = &vertices[i].clip.x;
#if HWY_TARGET == HWY_AVX2
    // Four vertices' (x, y, z, w) in four loads and a transpose: AVX2's gathers are microcoded on
    // AMD Zen (techniques/texel_gather-inl.h), and these four took a fifth of the projection there.
    __m128 r0 = _mm_loadu_ps(clip), r1 = _mm_loadu_ps(clip + kStride);
    __m128 r2 = _mm_loadu_ps(clip + 2 * kStride), r3 = _mm_loadu_ps(clip + 3 * kStride);
    _MM_TRANSPOSE4_PS(r0, r1, r2, r3);
    const VF x{r0}, y{r1}, z{r2}, w{r3};
#elif HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
    // Eight vertices (eight float lanes beside eight doubles): vertex k's (x, y, z, w) in the lower
    // half of row k and vertex k + 4's in its upper half, transposed half by half — eight loads,
    // four inserts and eight shuffles instead of four 8-element gathers (bench-sphere D 0.98x).
    const auto row = [&](int k) {
      return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(clip + k * kStride)),
                                  _mm_loadu_ps(clip + (k + 4) * kStride), 1);
    };
    const __m256 r0 = row(0), r1 = row(1), r2 = row(2), r3 = row(3);
    const __m256 t0 = _mm256_unpacklo_ps(r0, r1), t1 = _mm256_unpackhi_ps(r0, r1);
    const __m256 t2 = _mm256_unpacklo_ps(r2, r3), t3 = _mm256_unpackhi_ps(r2, r3);
    const VF x{_mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(1, 0, 1, 0))}, y{_mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(3, 2, 3, 2))};
    const VF z{_mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(1, 0, 1, 0))}, w{_mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(3, 2, 3, 2))};
#else
    const VF x = hn::GatherIndex(df, clip, gather), y = hn::GatherIndex(df, clip + 1, gather);
    const VF z = hn::GatherIndex(df, clip + 2, gather), w = hn::GatherIndex(df, clip + 3, gather);
#endif
    // ClipOutcode: the planes of clipper.cpp, distance (px x + py y) + (pz z + pw w).
    VI code = hn::Zero(di);
    const auto plane = [&](int bit, float px, float py, float pz, VF pw) {
      const VF d = hn::Add(hn::Add(hn::Mul(hn::Set(df, px), x), hn::Mul(hn::Set(df, py), y)),
                           hn::Add(hn::Mul(hn::Set(df, pz), z), hn::Mul(pw, w)));
      const auto inside = hn::And(hn::Ge(d, zero_f), hn::Le(d, largest));
      code = hn::Or(code, hn::IfThenZeroElse(hn::RebindMask(di, inside), hn::Set(di, 1 << bit)));
    };
    plane(0, 0, 0, 1, one_f), plane(1, 0, 0, -1, one_f), plane(2, 1, 0, 0, g), plane(3, -1, 0, 0, g);
    plane(4, 0, 1, 0, g), plane(5, 0, -1, 0, g);
    // ProjectVertex.
    const auto w_usable = hn::And(hn::Gt(w, zero_f), hn::Le(w, largest));
    const VD inv_w = hn::Div(one, hn::PromoteTo(dd, w));
    const VD ndc_x = hn::Mul(hn::PromoteTo(dd, x), inv_w), ndc_y = hn::Mul(hn::PromoteTo(dd, y), inv_w);
    const VD ndc_z = hn::Mul(hn::PromoteTo(dd, z), inv_w);
    const VD sx = hn::Mul(hn::Mul(hn::Add(hn::Mul(ndc_x, half), half), width), subpixel);
    const VD sy = hn::Mul(hn::Mul(hn::Sub(half, hn::Mul(ndc_y, half)), height), subpixel);
    const auto fits = hn::And(hn::And(hn::Le(inv_w, max_inverse_w), hn::Le(hn::Abs(ndc_z), finite_d)),
                              hn::And(hn::Lt(hn::Abs(sx), limit), hn::Lt(hn::Abs(sy), limit)));
    const auto projectable = hn::And(w_usable, as_float_mask(fits));
    // Round to nearest sub-pixel: truncation after a signed half.
    const VD rx = hn::Add(sx, hn::IfThenElse(hn::Ge(sx, zero), half, hn::Neg(half)));
    const VD ry = hn::Add(sy, hn::IfThenElse(hn::Ge(sy, zero), half, hn::Neg(half)));
    const auto fails = hn::AndNot(hn::RebindMask(di, projectable), hn::Eq(code, hn::Zero(di)));
    code = hn::IfThenElse(fails, hn::Set(di, static_cast<int32_t>(not_projectable)), code);
    const auto drawn = hn::Eq(code, hn::Zero(di));
    HWY_ALIGN int32_t codes[kMaxLanes], fx[kMaxLanes], fy[kMaxLanes];
    HWY_ALIGN double depth[kMaxLanes], inverse_w[kMaxLanes];
    hn::Store(code, di, codes);
    hn::Store(hn::IfThenElse(drawn, hn::DemoteTo(di, rx), hn::Set(di, kUnprojectedX)), di, fx);
    hn::Store(hn::IfThenElseZero(drawn, hn::DemoteTo(di, ry)), di, fy);
    hn::Store(hn::Add(hn::Mul(ndc_z, half), half), dd, depth);
    hn::Store(inv_w, dd, inverse_w);
    for (size_t k = 0; k < lanes; ++k) {
      out.outcodes[i + k] = static_cast<uint32_t>(codes[k]);
      out.fixed_xy[2 * (i + k)] = fx[k], out.fixed_xy[2 * (i + k) + 1] = fy[k];
      if (codes[k] == 0) out.projected[i + k] = {fx[k], fy[k], depth[k], inverse_w[k], vertices[i + k].varyings.data()};
    }
  }
#endif
  for (; i < vertices.size(); ++i) ProjectOne(vertices[i], viewport, guard_band, not_projectable, out, i);
}

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace knurl {
HWY_EXPORT(ProjectVerticesImpl);
void ProjectVertices(std::span<const ClipVertex> vertices, const Viewport& viewport, float guard_band,
                     uint32_t not_projectable, const ProjectedVertices& out) {
  HWY_DYNAMIC_DISPATCH(ProjectVerticesImpl)(vertices, viewport, guard_band, not_projectable, out);
}
}  // namespace knurl
#endif
