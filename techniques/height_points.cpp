// Bilinear heights at micro-vertex points (height_points.h). Compiled with -ffp-contract=off
// (techniques/CMakeLists.txt): a fused multiply-add would round differently from the separate
// multiply and add of the scalar reference, and the SIMD path must give its exact values.
#include "techniques/height_points.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "techniques/height_points.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "techniques/texel_gather-inl.h"

#if HWY_ONCE
namespace knurl {
namespace {

float TexelHeight(const TextureLevel& level, WrapMode wrap, int x, int y) {
  auto wrap_index = [wrap](int i, int n) {
    switch (wrap) {
      case WrapMode::kRepeat: return ((i % n) + n) % n;
      case WrapMode::kMirror: {
        const int m = ((i % (2 * n)) + 2 * n) % (2 * n);
        return m < n ? m : 2 * n - 1 - m;
      }
      case WrapMode::kClamp: break;
    }
    return std::clamp(i, 0, n - 1);
  };
  const uint32_t texel = level.texels[static_cast<size_t>(wrap_index(y, level.height)) * level.width +
                                      wrap_index(x, level.width)];
  return static_cast<float>(texel & 0xFFu) * (1.0f / 255.0f);
}

}  // namespace

float BilinearHeight(const TextureLevel& level, WrapMode wrap, glm::vec2 uv) {
  if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) return 0.0f;
  const float x = uv.x * level.width - 0.5f, y = uv.y * level.height - 0.5f;
  const float fx0 = std::floor(x), fy0 = std::floor(y);
  const float fx = x - fx0, fy = y - fy0;
  const auto blend = [&](float h00, float h10, float h01, float h11) {
    return (h00 * (1 - fx) + h10 * fx) * (1 - fy) + (h01 * (1 - fx) + h11 * fx) * fy;
  };
  // Coordinates can lie far outside the texture, even beyond what converts to an integer (u W
  // may overflow to infinity): the texel index is wrapped, or clamped, in float first. Past 2^24
  // texels a float has no fraction left, so the wrap is exact and the blend then reads one texel.
  if (RepeatsPowerOfTwo(level, wrap)) {  // every bench texture: masks, no division
    const auto wrapped = [](float f, int size) {
      const float w = f - std::floor(f / size) * size;  // exact for a power-of-two size
      return std::isfinite(w) ? static_cast<int64_t>(w) : int64_t{0};
    };
    const int64_t x0 = wrapped(fx0, level.width), y0 = wrapped(fy0, level.height);
    const int64_t mask_x = level.width - 1, mask_y = level.height - 1;
    const auto at = [&](int64_t tx, int64_t ty) {
      const uint32_t texel = level.texels[static_cast<size_t>(ty & mask_y) * level.width + static_cast<size_t>(tx & mask_x)];
      return static_cast<float>(texel & 0xFFu) * (1.0f / 255.0f);
    };
    return blend(at(x0, y0), at(x0 + 1, y0), at(x0, y0 + 1), at(x0 + 1, y0 + 1));
  }
  const auto clamped = [](float f) { return std::isfinite(f) ? static_cast<int>(std::clamp(f, -0x1p30f, 0x1p30f)) : 0; };
  const int ix = clamped(fx0), iy = clamped(fy0);
  return blend(TexelHeight(level, wrap, ix, iy), TexelHeight(level, wrap, ix + 1, iy), TexelHeight(level, wrap, ix, iy + 1),
               TexelHeight(level, wrap, ix + 1, iy + 1));
}

}  // namespace knurl
#endif  // HWY_ONCE

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {

#if HWY_TARGET != HWY_SCALAR
// One texel index along an axis, wrapped into [0, size) as the scalar path's int64 & (size - 1):
// floor, then the floor's remainder by the power-of-two size, exact in float for every finite
// value (a float past 2^24 size is a multiple of size and wraps to 0, as its integer does).
template <class V>
V WrappedFloor(V floor, V size, V inv_size) {
  return hn::Sub(floor, hn::Mul(hn::Floor(hn::Mul(floor, inv_size)), size));
}

void BilinearHeightsRepeat(const TextureLevel& level, const uint32_t* footprint, const float* u, const float* v,
                           size_t count, float* out) {
  const DF df;
  const DI di;
  const size_t lanes = hn::Lanes(df);
  const VF w = hn::Set(df, static_cast<float>(level.width)), h = hn::Set(df, static_cast<float>(level.height));
  const VF inv_w = hn::Set(df, 1.0f / level.width), inv_h = hn::Set(df, 1.0f / level.height);
  const VI mask_x = hn::Set(di, level.width - 1), mask_y = hn::Set(di, level.height - 1);
  const VI row = hn::Set(di, level.width), one_i = hn::Set(di, 1), byte = hn::Set(di, 0xFF);
  const VF one = hn::Set(df, 1.0f), half = hn::Set(df, 0.5f), to_unit = hn::Set(df, 1.0f / 255.0f);
  const VF infinity = hn::Set(df, INFINITY);
  const uint32_t* texels = level.texels.data();
  const auto batch = [&](VF pu, VF pv) {
    const auto finite = hn::And(hn::Lt(hn::Abs(pu), infinity), hn::Lt(hn::Abs(pv), infinity));
    pu = hn::IfThenElseZero(finite, pu), pv = hn::IfThenElseZero(finite, pv);  // safe indices
    const VF x = hn::Sub(hn::Mul(pu, w), half), y = hn::Sub(hn::Mul(pv, h), half);
    const VF fx0 = hn::Floor(x), fy0 = hn::Floor(y);
    const VF fx = hn::Sub(x, fx0), fy = hn::Sub(y, fy0);
    // The masks only matter where u W overflowed to infinity (the result is NaN then, as the
    // reference's): they keep the fetches inside the level.
    const VI x0 = hn::And(TruncateInRange(WrappedFloor(fx0, w, inv_w)), mask_x);
    const VI y0 = hn::And(TruncateInRange(WrappedFloor(fy0, h, inv_h)), mask_y);
    const VI x1 = hn::And(hn::Add(x0, one_i), mask_x);
    const VI r0 = hn::Mul(y0, row), r1 = hn::Mul(hn::And(hn::Add(y0, one_i), mask_y), row);
    const auto height = [&](VU texel) {
      return hn::Mul(hn::ConvertTo(df, hn::And(hn::BitCast(di, texel), byte)), to_unit);
    };
    VF h00, h10, h01, h11;
    if (footprint) {  // bytes 0..3: (x0, y0), (x1, y0), (x0, y1), (x1, y1); repeat wraps as the masks do
      const VU word = GatherTexels(footprint, hn::Add(r0, x0));
      h00 = height(word), h10 = height(hn::ShiftRight<8>(word));
      h01 = height(hn::ShiftRight<16>(word)), h11 = height(hn::ShiftRight<24>(word));
    } else if (hn::AllTrue(di, hn::Eq(x1, hn::Add(x0, one_i)))) {  // no lane on the last column
      const TexelRow top = GatherTexelRow(texels, hn::Add(r0, x0)), bottom = GatherTexelRow(texels, hn::Add(r1, x0));
      h00 = height(top.left), h10 = height(top.right), h01 = height(bottom.left), h11 = height(bottom.right);
    } else {
      const auto at = [&](VI index) { return height(GatherTexels(texels, index)); };
      h00 = at(hn::Add(r0, x0)), h10 = at(hn::Add(r0, x1)), h01 = at(hn::Add(r1, x0)), h11 = at(hn::Add(r1, x1));
    }
    const VF gx = hn::Sub(one, fx), gy = hn::Sub(one, fy);
    const VF top = hn::Add(hn::Mul(h00, gx), hn::Mul(h10, fx)), bottom = hn::Add(hn::Mul(h01, gx), hn::Mul(h11, fx));
    return hn::IfThenElseZero(finite, hn::Add(hn::Mul(top, gy), hn::Mul(bottom, fy)));
  };
  size_t i = 0;
  for (; i + lanes <= count; i += lanes) hn::StoreU(batch(hn::LoadU(df, u + i), hn::LoadU(df, v + i)), df, out + i);
  if (i == count) return;
  // The tail through the same lanes: a padded copy (extra lanes read texel (0, 0) and are dropped).
  HWY_ALIGN float tail_u[hn::MaxLanes(df)] = {}, tail_v[hn::MaxLanes(df)] = {}, tail_out[hn::MaxLanes(df)];
  std::copy(u + i, u + count, tail_u);
  std::copy(v + i, v + count, tail_v);
  hn::Store(batch(hn::Load(df, tail_u), hn::Load(df, tail_v)), df, tail_out);
  std::copy(tail_out, tail_out + (count - i), out + i);
}
#endif

void BilinearHeightsImpl(const TextureLevel& level, WrapMode wrap, const float* u, const float* v, size_t count,
                         float* out, const uint32_t* footprint) {
#if HWY_TARGET != HWY_SCALAR
  if (RepeatsPowerOfTwo(level, wrap)) {
    BilinearHeightsRepeat(level, footprint, u, v, count, out);
    return;
  }
#else
  (void)footprint;
#endif
  for (size_t i = 0; i < count; ++i) out[i] = BilinearHeight(level, wrap, glm::vec2(u[i], v[i]));
}

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace knurl {
HWY_EXPORT(BilinearHeightsImpl);
void BilinearHeights(const TextureLevel& level, WrapMode wrap, const float* u, const float* v, size_t count,
                     float* out, const uint32_t* footprint) {
  HWY_DYNAMIC_DISPATCH(BilinearHeightsImpl)(level, wrap, u, v, count, out, footprint);
}

namespace {

// The two mips a LOD blends and the weight of the second.
struct MipBlend {
  int l0, l1;
  float t;
};
MipBlend MipBlendOf(const Texture& texture, float lod) {
  const int last = static_cast<int>(texture.levels.size()) - 1;
  const float l = std::clamp(std::isfinite(lod) ? lod : 0.0f, 0.0f, static_cast<float>(last));
  const int l0 = static_cast<int>(l);
  return {l0, std::min(l0 + 1, last), l - l0};
}

// Per thread: HeightsAt's second mip, HeightsInGroups' points sorted by group.
struct HeightScratch {
  std::vector<float> next_level;
  std::vector<size_t> begin, next;
  std::vector<uint32_t> order;
  std::vector<float> u, v, height;
};
thread_local HeightScratch tls_scratch;

}  // namespace

float HeightAt(const HeightMap& map, glm::vec2 uv, float lod) {
  const MipBlend mip = MipBlendOf(map.texture, lod);
  float h = BilinearHeight(map.texture.levels[mip.l0], map.texture.wrap, uv);
  if (mip.t > 0.0f) h += (BilinearHeight(map.texture.levels[mip.l1], map.texture.wrap, uv) - h) * mip.t;
  return map.convention == HeightConvention::kDepth ? 1.0f - h : h;
}

namespace {
// Level k of map.footprint, if it has one of level k's size.
const uint32_t* FootprintOf(const HeightMap& map, int k) {
  const TextureView* f = map.footprint;
  const TextureLevel& level = map.texture.levels[k];
  if (!f || !f->texels || k >= f->level_count || f->level_width[k] != level.width || f->level_height[k] != level.height) {
    return nullptr;
  }
  return f->texels + f->level_offset[k];
}
}  // namespace

void HeightsAt(const HeightMap& map, const float* u, const float* v, size_t count, float lod, float* out) {
  const MipBlend mip = MipBlendOf(map.texture, lod);
  BilinearHeights(map.texture.levels[mip.l0], map.texture.wrap, u, v, count, out, FootprintOf(map, mip.l0));
  if (mip.t > 0.0f) {
    std::vector<float>& next = tls_scratch.next_level;
    next.resize(count);
    BilinearHeights(map.texture.levels[mip.l1], map.texture.wrap, u, v, count, next.data(), FootprintOf(map, mip.l1));
    for (size_t i = 0; i < count; ++i) out[i] += (next[i] - out[i]) * mip.t;
  }
  if (map.convention == HeightConvention::kDepth) {
    for (size_t i = 0; i < count; ++i) out[i] = 1.0f - out[i];
  }
}

void HeightsInGroups(const HeightMap& map, const float* u, const float* v, const uint8_t* group, size_t count,
                     std::span<const float> group_lod, float* out) {
  // A counting sort of the points by group, then one HeightsAt per group on its points' copies.
  HeightScratch& s = tls_scratch;
  std::vector<size_t>& begin = s.begin;
  begin.assign(group_lod.size() + 1, 0);
  for (size_t i = 0; i < count; ++i) ++begin[group[i] + 1];
  for (size_t g = 0; g < group_lod.size(); ++g) begin[g + 1] += begin[g];
  s.order.resize(count), s.u.resize(count), s.v.resize(count), s.height.resize(count);
  std::vector<size_t>& next = s.next;
  next.assign(begin.begin(), begin.end() - 1);
  for (size_t i = 0; i < count; ++i) {
    const size_t k = next[group[i]]++;
    s.order[k] = static_cast<uint32_t>(i), s.u[k] = u[i], s.v[k] = v[i];
  }
  for (size_t g = 0; g < group_lod.size(); ++g) {
    const size_t first = begin[g], n = begin[g + 1] - first;
    if (n > 0) HeightsAt(map, s.u.data() + first, s.v.data() + first, n, group_lod[g], s.height.data() + first);
  }
  for (size_t k = 0; k < count; ++k) out[s.order[k]] = s.height[k];
}

}  // namespace knurl
#endif
