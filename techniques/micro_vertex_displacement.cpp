// DisplaceAlongNormals (micro_vertex_displacement.h). Compiled with -ffp-contract=off
// (techniques/CMakeLists.txt): every product and sum is rounded on its own, as the contract says.
#include "techniques/micro_vertex_displacement.h"

#include <cmath>
#include <cstddef>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "techniques/micro_vertex_displacement.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

void DisplaceAlongNormalsImpl(const float* HWY_RESTRICT heights, float scale, float bias,
                              const glm::mat4& view_projection, int position, int normal, ClipVertex* vertices,
                              size_t count) {
  size_t i = 0;
#if HWY_TARGET != HWY_SCALAR
  const hn::ScalableTag<float> df;
  const hn::RebindToSigned<decltype(df)> di;
  using VF = hn::Vec<decltype(df)>;
  const size_t lanes = hn::Lanes(df);
  constexpr int32_t kStride = sizeof(ClipVertex) / sizeof(float);
  static_assert(sizeof(ClipVertex) % sizeof(float) == 0, "ClipVertex is gathered as floats");
  // Lane j reads and writes vertex i + j: its floats at (i + j) * kStride + offset.
  const auto offsets = hn::Mul(hn::Iota(di, 0), hn::Set(di, kStride));
  const int32_t position_at = static_cast<int32_t>(offsetof(ClipVertex, varyings) / sizeof(float)) + position;
  const int32_t normal_at = static_cast<int32_t>(offsetof(ClipVertex, varyings) / sizeof(float)) + normal;
  VF m[4][4];
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) m[c][r] = hn::Set(df, view_projection[c][r]);
  }
  const VF zero = hn::Zero(df), vscale = hn::Set(df, scale), vbias = hn::Set(df, bias);
  for (; i + lanes <= count; i += lanes) {
    float* const base = reinterpret_cast<float*>(vertices + i);
    const auto at = [&](int32_t first) { return hn::Add(offsets, hn::Set(di, first)); };
    const VF nx = hn::GatherIndex(df, base, at(normal_at)), ny = hn::GatherIndex(df, base, at(normal_at + 1));
    const VF nz = hn::GatherIndex(df, base, at(normal_at + 2));
    const VF len = hn::Sqrt(hn::Add(hn::Add(hn::Mul(nx, nx), hn::Mul(ny, ny)), hn::Mul(nz, nz)));
    const auto has_length = hn::Gt(len, zero);
    const VF o = hn::Add(hn::Mul(hn::LoadU(df, heights + i), vscale), vbias);
    const auto moved = [&](VF n, int32_t first) {
      const VF p = hn::GatherIndex(df, base, at(first));
      return hn::Add(p, hn::Mul(hn::IfThenElseZero(has_length, hn::Div(n, len)), o));
    };
    const VF px = moved(nx, position_at), py = moved(ny, position_at + 1), pz = moved(nz, position_at + 2);
    hn::ScatterIndex(px, df, base, at(position_at));
    hn::ScatterIndex(py, df, base, at(position_at + 1));
    hn::ScatterIndex(pz, df, base, at(position_at + 2));
    for (int r = 0; r < 4; ++r) {
      const VF clip = hn::Add(hn::Add(hn::Mul(m[0][r], px), hn::Mul(m[1][r], py)), hn::Add(hn::Mul(m[2][r], pz), m[3][r]));
      hn::ScatterIndex(clip, df, base, at(static_cast<int32_t>(offsetof(ClipVertex, clip) / sizeof(float)) + r));
    }
  }
#endif
  // The last vertices, one at a time: the same operations on scalars.
  for (; i < count; ++i) {
    ClipVertex& v = vertices[i];
    float* const p = v.varyings.data() + position;
    const float* const n = v.varyings.data() + normal;
    const float nx2 = n[0] * n[0], ny2 = n[1] * n[1], nz2 = n[2] * n[2];
    const float len = std::sqrt((nx2 + ny2) + nz2);
    const float hs = heights[i] * scale;
    const float o = hs + bias;
    for (int k = 0; k < 3; ++k) {
      const float step = (len > 0.0f ? n[k] / len : 0.0f) * o;
      p[k] = p[k] + step;
    }
    for (int r = 0; r < 4; ++r) {
      const float x = view_projection[0][r] * p[0], y = view_projection[1][r] * p[1];
      const float z = view_projection[2][r] * p[2];
      v.clip[r] = (x + y) + (z + view_projection[3][r]);
    }
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace knurl {
HWY_EXPORT(DisplaceAlongNormalsImpl);
void DisplaceAlongNormals(const float* heights, float scale, float bias, const glm::mat4& view_projection,
                          int position, int normal, ClipVertex* vertices, size_t count) {
  HWY_DYNAMIC_DISPATCH(DisplaceAlongNormalsImpl)(heights, scale, bias, view_projection, position, normal, vertices,
                                                 count);
}
}  // namespace knurl
#endif
