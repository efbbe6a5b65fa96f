// DisplaceAlongNormals (micro_vertex_displacement.h). Compiled with -ffp-contract=off
// (techniques/CMakeLists.txt): every product and sum is rounded on its own, as the contract says.
#include "techniques/micro_vertex_displacement.h"

#include <cmath>
#include <cstddef>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "techniques/micro_vertex_displacement.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "rasterizer/word_gather-inl.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET != HWY_SCALAR
using DF = hn::ScalableTag<float>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<hn::RebindToSigned<DF>>;

// Floats `first` and first + 1 of the records at base + offsets[j] (one record per lane), and
// their write-back. On AVX-512 both are one 64-bit element per record: two 8-element gathers or
// scatters instead of two of 16 (they cost per element), split or paired by lane permutes.
HWY_INLINE void GatherPair(const float* HWY_RESTRICT base, VI offsets, int32_t first, VF& a, VF& b) {
  const DF df;
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
  GatherWordHalves<4>(df, base + first, offsets, a, b);
#else
  const VI at = hn::Add(offsets, hn::Set(hn::RebindToSigned<DF>(), first));
  a = hn::GatherIndex(df, base, at), b = hn::GatherIndex(df, base + 1, at);
#endif
}
HWY_INLINE void ScatterPair(VF a, VF b, float* HWY_RESTRICT base, VI offsets, int32_t first) {
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
  // (a_j, b_j) for lanes 0..7, then 8..15.
  const __m512i lower_pairs = _mm512_setr_epi32(0, 16, 1, 17, 2, 18, 3, 19, 4, 20, 5, 21, 6, 22, 7, 23);
  const __m512i upper_pairs = _mm512_add_epi32(lower_pairs, _mm512_set1_epi32(8));
  _mm512_i32scatter_epi64(base + first, _mm512_castsi512_si256(offsets.raw),
                          _mm512_castps_si512(_mm512_permutex2var_ps(a.raw, lower_pairs, b.raw)), 4);
  _mm512_i32scatter_epi64(base + first, _mm512_extracti64x4_epi64(offsets.raw, 1),
                          _mm512_castps_si512(_mm512_permutex2var_ps(a.raw, upper_pairs, b.raw)), 4);
#else
  const DF df;
  const VI at = hn::Add(offsets, hn::Set(hn::RebindToSigned<DF>(), first));
  hn::ScatterIndex(a, df, base, at), hn::ScatterIndex(b, df, base + 1, at);
#endif
}
#endif

void DisplaceAlongNormalsImpl(const float* HWY_RESTRICT heights, float scale, float bias,
                              const glm::mat4& view_projection, int position, ClipVertex* vertices, size_t count) {
  const int normal = position + 3;
  size_t i = 0;
#if HWY_TARGET != HWY_SCALAR
  const DF df;
  const hn::RebindToSigned<DF> di;
  const size_t lanes = hn::Lanes(df);
  constexpr int32_t kStride = sizeof(ClipVertex) / sizeof(float);
  static_assert(sizeof(ClipVertex) % sizeof(float) == 0, "ClipVertex is gathered as floats");
  // Lane j reads and writes vertex i + j: its floats at (i + j) * kStride + offset.
  const VI offsets = hn::Mul(hn::Iota(di, 0), hn::Set(di, kStride));
  constexpr int32_t kVaryingsAt = offsetof(ClipVertex, varyings) / sizeof(float);
  constexpr int32_t kClipAt = offsetof(ClipVertex, clip) / sizeof(float);
  const int32_t position_at = kVaryingsAt + position;
  VF m[4][4];
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) m[c][r] = hn::Set(df, view_projection[c][r]);
  }
  const VF zero = hn::Zero(df), vscale = hn::Set(df, scale), vbias = hn::Set(df, bias);
  for (; i + lanes <= count; i += lanes) {
    float* const base = reinterpret_cast<float*>(vertices + i);
    // The position and the normal after it: three pairs of floats.
    VF px, py, pz, nx, ny, nz;
    GatherPair(base, offsets, position_at, px, py);
    GatherPair(base, offsets, position_at + 2, pz, nx);
    GatherPair(base, offsets, position_at + 4, ny, nz);
    const VF len = hn::Sqrt(hn::Add(hn::Add(hn::Mul(nx, nx), hn::Mul(ny, ny)), hn::Mul(nz, nz)));
    const auto has_length = hn::Gt(len, zero);
    const VF o = hn::Add(hn::Mul(hn::LoadU(df, heights + i), vscale), vbias);
    const auto moved = [&](VF p, VF n) { return hn::Add(p, hn::Mul(hn::IfThenElseZero(has_length, hn::Div(n, len)), o)); };
    px = moved(px, nx), py = moved(py, ny), pz = moved(pz, nz);
    VF clip[4];
    for (int r = 0; r < 4; ++r) {
      clip[r] = hn::Add(hn::Add(hn::Mul(m[0][r], px), hn::Mul(m[1][r], py)), hn::Add(hn::Mul(m[2][r], pz), m[3][r]));
    }
    ScatterPair(px, py, base, offsets, position_at);
    hn::ScatterIndex(pz, df, base, hn::Add(offsets, hn::Set(di, position_at + 2)));
    ScatterPair(clip[0], clip[1], base, offsets, kClipAt);
    ScatterPair(clip[2], clip[3], base, offsets, kClipAt + 2);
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
                          int position, ClipVertex* vertices, size_t count) {
  HWY_DYNAMIC_DISPATCH(DisplaceAlongNormalsImpl)(heights, scale, bias, view_projection, position, vertices, count);
}
}  // namespace knurl
#endif
