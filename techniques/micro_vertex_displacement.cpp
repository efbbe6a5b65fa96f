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

#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
// The 4x4 transpose inside each 128-bit part of a, b, c, d (its own inverse).
HWY_INLINE void TransposeParts4x4(__m512& a, __m512& b, __m512& c, __m512& d) {
  const __m512 ab_low = _mm512_unpacklo_ps(a, b), ab_high = _mm512_unpackhi_ps(a, b);
  const __m512 cd_low = _mm512_unpacklo_ps(c, d), cd_high = _mm512_unpackhi_ps(c, d);
  a = _mm512_shuffle_ps(ab_low, cd_low, _MM_SHUFFLE(1, 0, 1, 0));
  b = _mm512_shuffle_ps(ab_low, cd_low, _MM_SHUFFLE(3, 2, 3, 2));
  c = _mm512_shuffle_ps(ab_high, cd_high, _MM_SHUFFLE(1, 0, 1, 0));
  d = _mm512_shuffle_ps(ab_high, cd_high, _MM_SHUFFLE(3, 2, 3, 2));
}

// Rows j = 0..7, each the eight floats of lane j then those of lane j + 8, to the eight 16-lane
// vectors of float k (and back: the same steps in reverse order invert it). Between the 4x4
// transposes, parts (0, 2) of x and y hold floats k of rows 0-3 and 4-7, parts (1, 3) floats
// k + 4: two permutes regroup them.
HWY_INLINE void RegroupParts(__m512 (&v)[8]) {
  const __m512i low = _mm512_setr_epi32(0, 1, 2, 3, 16, 17, 18, 19, 8, 9, 10, 11, 24, 25, 26, 27);
  const __m512i high = _mm512_setr_epi32(4, 5, 6, 7, 20, 21, 22, 23, 12, 13, 14, 15, 28, 29, 30, 31);
  for (int k = 0; k < 4; ++k) {
    const __m512 x = v[k], y = v[4 + k];
    v[k] = _mm512_permutex2var_ps(x, low, y);
    v[4 + k] = _mm512_permutex2var_ps(x, high, y);
  }
}

// Sixteen vertices at `first` (kStride floats apart), floats from `at` on: loaded a vertex at a
// time and transposed, so value[k] lane j is float at + k of vertex j; and the inverse store.
// Six gathers and seven scatters per sixteen vertices (a gather or scatter costs per element,
// a scatter dearly) were most of this function's time (perf on Zen 5, bench-sphere adaptive).
template <int32_t kStride>
HWY_INLINE void LoadTransposed(const float* HWY_RESTRICT first, int32_t at, __m512 (&value)[8]) {
  __m512 rows[8];
  for (int j = 0; j < 8; ++j) {
    rows[j] = _mm512_insertf32x8(_mm512_castps256_ps512(_mm256_loadu_ps(first + j * kStride + at)),
                                 _mm256_loadu_ps(first + (j + 8) * kStride + at), 1);
  }
  TransposeParts4x4(rows[0], rows[1], rows[2], rows[3]);
  TransposeParts4x4(rows[4], rows[5], rows[6], rows[7]);
  RegroupParts(rows);
  for (int k = 0; k < 8; ++k) value[k] = rows[k];
}
template <int32_t kStride>
HWY_INLINE void StoreTransposed(__m512 (&value)[8], float* HWY_RESTRICT first, int32_t at) {
  RegroupParts(value);
  TransposeParts4x4(value[0], value[1], value[2], value[3]);
  TransposeParts4x4(value[4], value[5], value[6], value[7]);
  for (int j = 0; j < 8; ++j) {
    _mm256_storeu_ps(first + j * kStride + at, _mm512_castps512_ps256(value[j]));
    _mm256_storeu_ps(first + (j + 8) * kStride + at, _mm512_extractf32x8_ps(value[j], 1));
  }
}
#endif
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
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
    // Where the position follows the clip coordinates, a vertex's clip, position and normal are
    // floats kClipAt .. kClipAt + 9: loaded and stored eight at a time, transposed.
    const bool transposed = position_at == kClipAt + 4 && hn::MaxLanes(df) == 16;
    __m512 fields[8];
    if (transposed) {
      LoadTransposed<kStride>(base, position_at, fields);
      px = VF{fields[0]}, py = VF{fields[1]}, pz = VF{fields[2]}, nx = VF{fields[3]}, ny = VF{fields[4]}, nz = VF{fields[5]};
    } else
#endif
    {
      GatherPair(base, offsets, position_at, px, py);
      GatherPair(base, offsets, position_at + 2, pz, nx);
      GatherPair(base, offsets, position_at + 4, ny, nz);
    }
    const VF len = hn::Sqrt(hn::Add(hn::Add(hn::Mul(nx, nx), hn::Mul(ny, ny)), hn::Mul(nz, nz)));
    const auto has_length = hn::Gt(len, zero);
    const VF o = hn::Add(hn::Mul(hn::LoadU(df, heights + i), vscale), vbias);
    const auto moved = [&](VF p, VF n) { return hn::Add(p, hn::Mul(hn::IfThenElseZero(has_length, hn::Div(n, len)), o)); };
    px = moved(px, nx), py = moved(py, ny), pz = moved(pz, nz);
    VF clip[4];
    for (int r = 0; r < 4; ++r) {
      clip[r] = hn::Add(hn::Add(hn::Mul(m[0][r], px), hn::Mul(m[1][r], py)), hn::Add(hn::Mul(m[2][r], pz), m[3][r]));
    }
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
    if (transposed) {  // clip, the moved position, and the normal's x as it was
      __m512 out[8] = {clip[0].raw, clip[1].raw, clip[2].raw, clip[3].raw, px.raw, py.raw, pz.raw, nx.raw};
      StoreTransposed<kStride>(out, base, kClipAt);
      continue;
    }
#endif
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
