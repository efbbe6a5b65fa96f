// InterpolateCorners (patch_interpolation.h). Compiled with -ffp-contract=off
// (techniques/CMakeLists.txt): the scalar blend multiplies and adds separately, and shared and
// interior points must keep its exact values.
#include "techniques/patch_interpolation.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "techniques/patch_interpolation.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "rasterizer/raster_limits.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void InterpolateCornersImpl(const float* const (&corners)[3], int count, const PatchPoint* points,
                            const uint32_t* indices, size_t n, ClipVertex* out) {
#if HWY_TARGET != HWY_SCALAR
  const hn::ScalableTag<float> df;
  using VF = hn::Vec<decltype(df)>;
  const int lanes = static_cast<int>(hn::Lanes(df));
  constexpr int kMaxParts = (kMaxVaryings + 3) / 4;
  // The corners' varyings, a vector per part of `lanes` varyings, loaded once for the patch.
  VF c0[kMaxParts], c1[kMaxParts], c2[kMaxParts];
  int parts = 0;
  for (int k = 0; k < count; k += lanes, ++parts) {
    const auto valid = hn::FirstN(df, static_cast<size_t>(count - k));
    c0[parts] = hn::MaskedLoad(valid, df, corners[0] + k);
    c1[parts] = hn::MaskedLoad(valid, df, corners[1] + k);
    c2[parts] = hn::MaskedLoad(valid, df, corners[2] + k);
  }
  // Whole-vector stores must stay inside the varyings array; a count that would not is rare
  // enough (over 16 varyings on AVX-512) to take the scalar loop below.
  if (parts * lanes <= kMaxVaryings) {
    for (size_t i = 0; i < n; ++i) {
      const glm::vec3& w = points[indices[i]].barycentric;
      const VF w0 = hn::Set(df, w.x), w1 = hn::Set(df, w.y), w2 = hn::Set(df, w.z);
      float* to = out[indices[i]].varyings.data();
      for (int part = 0; part < parts; ++part) {
        const VF sum = hn::Add(hn::Add(hn::Add(hn::Zero(df), hn::Mul(c0[part], w0)), hn::Mul(c1[part], w1)),
                               hn::Mul(c2[part], w2));
        hn::StoreU(sum, df, to + part * lanes);
      }
    }
    return;
  }
#endif
  for (size_t i = 0; i < n; ++i) {
    const glm::vec3& w = points[indices[i]].barycentric;
    float* to = out[indices[i]].varyings.data();
    for (int k = 0; k < count; ++k) {
      float sum = 0.0f;
      sum += corners[0][k] * w.x;
      sum += corners[1][k] * w.y;
      sum += corners[2][k] * w.z;
      to[k] = sum;
    }
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace knurl {
HWY_EXPORT(InterpolateCornersImpl);
void InterpolateCorners(const float* const (&corners)[3], int count, const PatchPoint* points,
                        const uint32_t* indices, size_t n, ClipVertex* out) {
  HWY_DYNAMIC_DISPATCH(InterpolateCornersImpl)(corners, count, points, indices, n, out);
}
}  // namespace knurl
#endif
