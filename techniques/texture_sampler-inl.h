// SIMD texture sampling for fragment functors: per-lane LOD from quad derivatives, bilinear and
// trilinear filtering of RGBA8 mip chains with repeat / clamp / mirror wrap, and a one-gather
// bilinear height fetch from the packed 2x2-footprint layout and two-channel sampling of the RG8
// layout (texture_view.h). Matches the scalar reference in texture_sampler_reference.h (tests
// compare them). Inactive lanes are sampled too (their coordinates are sanitised, never used to
// index out of bounds).
#if defined(KNURL_TECHNIQUES_TEXTURE_SAMPLER_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef KNURL_TECHNIQUES_TEXTURE_SAMPLER_INL_H_
#undef KNURL_TECHNIQUES_TEXTURE_SAMPLER_INL_H_
#else
#define KNURL_TECHNIQUES_TEXTURE_SAMPLER_INL_H_
#endif

#include <hwy/highway.h>

#include "rasterizer/fragments-inl.h"
#include "techniques/texel_gather-inl.h"
#include "techniques/texture_view.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {

#if HWY_TARGET != HWY_SCALAR

struct Rgba {
  VF r, g, b, a;
};

// log2 x for normal or infinite x > 0, within 4e-7 of it and exact on powers of two: the exponent,
// plus t P(t) of the mantissa m = 1 + t reduced to [sqrt(1/2), sqrt(2)) (P: degree 6, least squares
// weighted by |t|). Every texture sample waits on its LOD, and Highway's Log2 takes a division
// and twice the instructions (TextureLod, mostly that Log2, was a tenth of bench-sphere normal's
// functor samples, perf on Zen 5).
HWY_INLINE VF Log2OfPositive(VF x) {
  const DF df;
  const DI di;
  const VI bits = hn::BitCast(di, x);
  // Bits less those of sqrt(1/2): mantissas from sqrt(2) up carry into the next exponent.
  const VI exponent = hn::ShiftRight<23>(hn::Sub(bits, hn::Set(di, 0x3F3504F3)));
  const VF t = hn::Sub(hn::BitCast(df, hn::Sub(bits, hn::ShiftLeft<23>(exponent))), hn::Set(df, 1.0f));
  VF p = hn::Set(df, 0.165215402841568f);
  p = hn::MulAdd(p, t, hn::Set(df, -0.27091529965400696f));
  p = hn::MulAdd(p, t, hn::Set(df, 0.2982420325279236f));
  p = hn::MulAdd(p, t, hn::Set(df, -0.3592050075531006f));
  p = hn::MulAdd(p, t, hn::Set(df, 0.48040422797203064f));
  p = hn::MulAdd(p, t, hn::Set(df, -0.7213683724403381f));
  p = hn::MulAdd(p, t, hn::Set(df, 1.442700982093811f));
  return hn::MulAdd(t, p, hn::ConvertTo(df, exponent));
}

// GL's scale factor rho for textureGrad: the longer of the two footprint axes, in level-0 texels;
// returns lambda = log2(rho), unclamped.
HWY_INLINE VF TextureLod(const TextureView& t, VF dudx, VF dvdx, VF dudy, VF dvdy) {
  const DF df;
  const VF w = hn::Set(df, t.level_widthf[0]), h = hn::Set(df, t.level_heightf[0]);
  const VF ax = hn::Mul(dudx, w), ay = hn::Mul(dvdx, h), bx = hn::Mul(dudy, w), by = hn::Mul(dvdy, h);
  const VF rho2 = hn::Max(hn::MulAdd(ax, ax, hn::Mul(ay, ay)), hn::MulAdd(bx, bx, hn::Mul(by, by)));
  // 0.5 log2(rho^2) = log2(rho); the tiny floor keeps log2 finite on constant coordinates (a NaN
  // gives some finite lambda, which SelectMips clamps).
  return hn::Mul(hn::Set(df, 0.5f), Log2OfPositive(hn::Max(rho2, hn::Set(df, 1e-20f))));
}

// Integer texel index i (as float) wrapped into [0, size) by the texture's wrap mode.
HWY_INLINE VF WrapTexel(VF i, VF size, WrapMode wrap) {
  const DF df;
  const VF zero = hn::Zero(df);
  const VF last = hn::Sub(size, hn::Set(df, 1.0f));
  switch (wrap) {
    case WrapMode::kRepeat: {
      VF m = hn::Sub(i, hn::Mul(hn::Floor(hn::Div(i, size)), size));
      // One correction step for rounding of i / size on huge or non-power-of-two coordinates.
      m = hn::IfThenElse(hn::Lt(m, zero), hn::Add(m, size), m);
      m = hn::IfThenElse(hn::Ge(m, size), hn::Sub(m, size), m);
      return hn::Min(hn::Max(m, zero), last);
    }
    case WrapMode::kMirror: {
      const VF period = hn::Add(size, size);
      VF m = hn::Sub(i, hn::Mul(hn::Floor(hn::Div(i, period)), period));
      m = hn::Min(hn::Max(m, zero), hn::Sub(period, hn::Set(df, 1.0f)));
      m = hn::IfThenElse(hn::Ge(m, size), hn::Sub(hn::Sub(period, hn::Set(df, 1.0f)), m), m);
      return hn::Min(hn::Max(m, zero), last);
    }
    case WrapMode::kClamp:
    default:
      return hn::Min(hn::Max(i, zero), last);
  }
}

// Sizes and offsets of the mip level each lane samples; mask_x, mask_y (width - 1, height - 1) wrap
// power-of-two repeat levels by AND. They are worked out here, once per level lookup: a search
// looks its levels up once and samples them many times, and in its loops GCC recomputed them at
// every sample.
struct LevelLanes {
  VF width, height;
  VI row_width, offset;
  VI mask_x, mask_y;
};
// Where a vector holds a whole per-level table (AVX-512: 16 lanes, kMaxMipLevels entries), each
// lane picks its level's entry by a permute; elsewhere by gathers. Packed batches mix triangles on
// different levels: bench-sphere T 0.989x and N 0.982x the frame with the permutes (2 threads).
HWY_INLINE LevelLanes GatherLevels(const TextureView& t, VI level) {
  const DF df;
  const DI di;
  VF w, h;
  VI offset;
  if constexpr (hn::MaxLanes(df) >= kMaxMipLevels) {
    const auto entry = hn::IndicesFromVec(df, level);
    w = hn::TableLookupLanes(hn::Load(df, t.level_widthf), entry);
    h = hn::TableLookupLanes(hn::Load(df, t.level_heightf), entry);
    offset = hn::TableLookupLanes(hn::Load(di, t.level_offset), hn::IndicesFromVec(di, level));
  } else {
    w = hn::GatherIndex(df, t.level_widthf, level), h = hn::GatherIndex(df, t.level_heightf, level);
    offset = hn::GatherIndex(di, t.level_offset, level);
  }
  const VI row_width = TruncateInRange(w), one = hn::Set(di, 1);
  return {w, h, row_width, offset, hn::Sub(row_width, one), hn::Sub(TruncateInRange(h), one)};
}
// Every lane on level k (the usual case: the LOD changes slowly across a 4x4 block): broadcasts
// instead of three gathers.
HWY_INLINE LevelLanes BroadcastLevel(const TextureView& t, int k) {
  const DF df;
  const DI di;
  return {hn::Set(df, t.level_widthf[k]), hn::Set(df, t.level_heightf[k]), hn::Set(di, t.level_width[k]),
          hn::Set(di, t.level_offset[k]), hn::Set(di, t.level_width[k] - 1), hn::Set(di, t.level_height[k] - 1)};
}
HWY_INLINE LevelLanes LevelsOf(const TextureView& t, VI level) {
  const DI di;
  const int32_t first = hn::GetLane(level);
  return hn::AllTrue(di, hn::Eq(level, hn::Set(di, first))) ? BroadcastLevel(t, first) : GatherLevels(t, level);
}

// The four texel indices and weights of a bilinear footprint at (u, v) on the lanes' levels.
struct BilinearFootprint {
  VI i00, i10, i01, i11;  // absolute indices into TextureView::texels
  VF fx, fy;              // weights of the +x and +y texels
};

// kPowerOfTwoRepeat: the caller has checked t.power_of_two_repeat for a loop of samples, so the
// check per sample compiles away (GCC does not take it out of the search loops by itself).
// kBoundedCoords: the caller guarantees finite coordinates of at most a few million (the depth
// sampler's callers bound theirs once, surface_functor-inl.h), so they are not bounded again here.
template <bool kPowerOfTwoRepeat = false, bool kBoundedCoords = false>
HWY_INLINE BilinearFootprint Footprint(const TextureView& t, const LevelLanes& l, VF u, VF v, bool need_all) {
  const DF df;
  const DI di;
  if constexpr (!kBoundedCoords) u = BoundedCoordinate(u), v = BoundedCoordinate(v);
  const VF x = hn::Sub(hn::Mul(u, l.width), hn::Set(df, 0.5f));
  const VF y = hn::Sub(hn::Mul(v, l.height), hn::Set(df, 0.5f));
  const VF x0 = hn::Floor(x), y0 = hn::Floor(y);
  BilinearFootprint f;
  f.fx = hn::Sub(x, x0);
  f.fy = hn::Sub(y, y0);
  VI xa, ya, xb = hn::Zero(di), yb = hn::Zero(di);
  if (kPowerOfTwoRepeat || t.power_of_two_repeat) {
    // i mod 2^n = i AND (2^n - 1) for every int32 i, negative ones included. Indices beyond
    // int32 (|u| near the 1e6 limit on big levels) still AND into the level.
    const VI one = hn::Set(di, 1);
    const VI ix = TruncateInRange(x0), iy = TruncateInRange(y0);
    xa = hn::And(ix, l.mask_x), ya = hn::And(iy, l.mask_y);
    xb = hn::And(hn::Add(ix, one), l.mask_x), yb = hn::And(hn::Add(iy, one), l.mask_y);
  } else {
    const VF one = hn::Set(df, 1.0f);
    xa = TruncateInRange(WrapTexel(x0, l.width, t.wrap));
    ya = TruncateInRange(WrapTexel(y0, l.height, t.wrap));
    if (need_all) {
      xb = TruncateInRange(WrapTexel(hn::Add(x0, one), l.width, t.wrap));
      yb = TruncateInRange(WrapTexel(hn::Add(y0, one), l.height, t.wrap));
    }
  }
  const VI row_a = hn::Add(l.offset, hn::Mul(ya, l.row_width));
  f.i00 = hn::Add(row_a, xa);
  if (need_all) {
    const VI row_b = hn::Add(l.offset, hn::Mul(yb, l.row_width));
    f.i10 = hn::Add(row_a, xb);
    f.i01 = hn::Add(row_b, xa);
    f.i11 = hn::Add(row_b, xb);
  }
  return f;
}
HWY_INLINE BilinearFootprint Footprint(const TextureView& t, VI level, VF u, VF v, bool need_all) {
  return Footprint(t, LevelsOf(t, level), u, v, need_all);
}

// The four channels of the RGBA8 texels at `index` in byte units (0..255): sRGB colour channels
// decoded to linear (x 255) first, per texel before filtering, so filtering stays linear in both
// cases and one multiply by 1/255 after it (FromBytes) replaces one per texel and channel.
HWY_INLINE Rgba FetchTexelBytes(const uint32_t* texels, ColorSpace space, VI index) {
  const DF df;
  const DI di;
  const DU du;
  const VU texel = GatherTexels(texels, index);
  const VU byte = hn::Set(du, 0xFFu);
  const auto to_float = [&](VU bits) { return hn::ConvertTo(df, hn::BitCast(di, bits)); };
  Rgba c{to_float(hn::And(texel, byte)), to_float(hn::And(hn::ShiftRight<8>(texel), byte)),
         to_float(hn::And(hn::ShiftRight<16>(texel), byte)), to_float(hn::ShiftRight<24>(texel))};
  if (space == ColorSpace::kSrgb) {
    // sRGB -> linear as the cubic fit c (0.305306011 c^2 + 0.682171111 c + 0.012522878) (error below
    // 0.3 % of full scale), in x = 255 c: its coefficients scaled by powers of 255.
    const auto decode = [&](VF x) {
      return hn::Mul(x, hn::MulAdd(x, hn::MulAdd(x, hn::Set(df, 0.305306011f / 65025.0f), hn::Set(df, 0.682171111f / 255.0f)),
                                   hn::Set(df, 0.012522878f)));
    };
    c.r = decode(c.r), c.g = decode(c.g), c.b = decode(c.b);
  }
  return c;
}

HWY_INLINE Rgba FromBytes(const Rgba& bytes) {
  const VF inv = hn::Set(DF(), 1.0f / 255.0f);
  return {hn::Mul(bytes.r, inv), hn::Mul(bytes.g, inv), hn::Mul(bytes.b, inv), hn::Mul(bytes.a, inv)};
}

HWY_INLINE VF Lerp(VF a, VF b, VF t) { return hn::MulAdd(hn::Sub(b, a), t, a); }

HWY_INLINE Rgba LerpRgba(const Rgba& a, const Rgba& b, VF t) {
  return {Lerp(a.r, b.r, t), Lerp(a.g, b.g, t), Lerp(a.b, b.b, t), Lerp(a.a, b.a, t)};
}

// Linear RGBA8 is filtered in 16-bit fixed point, two channels per 32-bit lane, as GPUs filter
// UNORM8: each channel as a byte value with 7 fraction bits (x 128, at most 32640: fits int16),
// weights with 15 bits, one rounding multiply-high per lerp. Each lerp is off by at most one unit
// of 1/128 of a byte (half from the weight's rounding, half from the product's), so a trilinear
// sample is within 3 / (128 * 255) = 9.2e-5 of the float filter (tests check the bound), and it
// takes about half the instructions of filtering the four channels apart in float.
struct FixedRgba {
  VI rb, ga;  // int16 pairs: (r, b) and (g, a), x 128
};

HWY_INLINE FixedRgba FixedFromTexels(VU texel) {
  const DU du;
  const DI di;
  const VU mask = hn::Set(du, 0x7F807F80u);  // bits 7..14 and 23..30
  return {hn::BitCast(di, hn::And(hn::ShiftLeft<7>(texel), mask)), hn::BitCast(di, hn::And(hn::ShiftRight<1>(texel), mask))};
}

HWY_INLINE FixedRgba FetchTexelsFixed(const uint32_t* texels, VI index) {
  return FixedFromTexels(GatherTexels(texels, index));
}

// The weight t in [0, 1) as a Q15 int16 in both halves of each 32-bit lane.
HWY_INLINE VI FixedWeight(VF t) {
  const DF df;
  const DI di;
  const VI w = hn::Min(RoundInRange(hn::Mul(t, hn::Set(df, 32768.0f))), hn::Set(di, 32767));
  return hn::Or(w, hn::ShiftLeft<16>(w));
}

HWY_INLINE VI LerpFixed(VI a, VI b, VI w) {
  const hn::Repartition<int16_t, DI> d16;
  const auto a16 = hn::BitCast(d16, a);
  return hn::BitCast(DI(), hn::Add(a16, hn::MulFixedPoint15(hn::Sub(hn::BitCast(d16, b), a16), hn::BitCast(d16, w))));
}

HWY_INLINE FixedRgba LerpFixedRgba(const FixedRgba& a, const FixedRgba& b, VI w) {
  return {LerpFixed(a.rb, b.rb, w), LerpFixed(a.ga, b.ga, w)};
}

// A footprint row's two texels (left at the index, right at the next one), as FixedRgba or
// FixedRgbaPair.
template <class Fixed>
struct FixedRow {
  Fixed left, right;
};

HWY_INLINE FixedRow<FixedRgba> FetchRowFixed(const uint32_t* texels, VI index) {
  const TexelRow row = GatherTexelRow(texels, index);
  return {FixedFromTexels(row.left), FixedFromTexels(row.right)};
}

// The bilinear footprint's four fetches (`fetch(index)`: a FixedRgba, or a FixedRgbaPair of a
// paired texture) blended by its fixed-point weights. Where every lane's +x texel follows its own
// in memory (everywhere but a wrapped or clamped last column, and mirror's odd periods; then the
// bottom row's are adjacent too), `fetch_row` fetches each row's two texels at once.
template <class Fetch, class FetchRow>
HWY_INLINE auto BilinearFixed(const TextureView& t, VI level, VF u, VF v, const Fetch& fetch,
                              const FetchRow& fetch_row) {
  const DI di;
  const BilinearFootprint f = Footprint(t, level, u, v, true);
  const VI wx = FixedWeight(f.fx), wy = FixedWeight(f.fy);
  if (hn::AllTrue(di, hn::Eq(f.i10, hn::Add(f.i00, hn::Set(di, 1))))) {
    const auto top = fetch_row(f.i00), bottom = fetch_row(f.i01);
    return LerpFixedRgba(LerpFixedRgba(top.left, top.right, wx), LerpFixedRgba(bottom.left, bottom.right, wx), wy);
  }
  const auto top = LerpFixedRgba(fetch(f.i00), fetch(f.i10), wx);
  const auto bottom = LerpFixedRgba(fetch(f.i01), fetch(f.i11), wx);
  return LerpFixedRgba(top, bottom, wy);
}

HWY_INLINE FixedRgba SampleBilinearFixed(const TextureView& t, VI level, VF u, VF v) {
  return BilinearFixed(
      t, level, u, v, [&](VI index) { return FetchTexelsFixed(t.texels, index); },
      [&](VI index) { return FetchRowFixed(t.texels, index); });
}

HWY_INLINE Rgba FromFixed(const FixedRgba& c) {
  const DF df;
  const DI di;
  const VI low = hn::Set(di, 0xFFFF);
  const VF inv = hn::Set(df, 1.0f / (128.0f * 255.0f));
  const auto channel = [&](VI bits) { return hn::Mul(hn::ConvertTo(df, bits), inv); };
  return {channel(hn::And(c.rb, low)), channel(hn::And(c.ga, low)), channel(hn::ShiftRight<16>(c.rb)),
          channel(hn::ShiftRight<16>(c.ga))};
}

// Both texels of a paired texture (PackedTexture's two-texture layout) at `index`: one 64-bit
// element per lane, so two gathers of half the lanes fetch what two full-width 32-bit gathers
// would (a gather costs per element).
struct FixedRgbaPair {
  FixedRgba first, second;
};

HWY_INLINE FixedRgbaPair FetchPairsFixed(const uint32_t* pairs, VI index) {
  const TexelPairs p = GatherTexelPairs(reinterpret_cast<const uint64_t*>(pairs), index);
  return {FixedFromTexels(p.first), FixedFromTexels(p.second)};
}

HWY_INLINE FixedRow<FixedRgbaPair> FetchPairRowFixed(const uint32_t* pairs, VI index) {
  const TexelPairRow row = GatherTexelPairRow(reinterpret_cast<const uint64_t*>(pairs), index);
  return {{FixedFromTexels(row.first_left), FixedFromTexels(row.second_left)},
          {FixedFromTexels(row.first_right), FixedFromTexels(row.second_right)}};
}

HWY_INLINE FixedRgbaPair LerpFixedRgba(const FixedRgbaPair& a, const FixedRgbaPair& b, VI w) {
  return {LerpFixedRgba(a.first, b.first, w), LerpFixedRgba(a.second, b.second, w)};
}

HWY_INLINE FixedRgbaPair SampleBilinearPairFixed(const TextureView& t, VI level, VF u, VF v) {
  return BilinearFixed(
      t, level, u, v, [&](VI index) { return FetchPairsFixed(t.texels, index); },
      [&](VI index) { return FetchPairRowFixed(t.texels, index); });
}

HWY_INLINE Rgba SampleBilinear(const TextureView& t, VI level, VF u, VF v) {
  if (t.color_space == ColorSpace::kLinear) return FromFixed(SampleBilinearFixed(t, level, u, v));
  const BilinearFootprint f = Footprint(t, level, u, v, true);
  const auto fetch = [&](VI index) { return FetchTexelBytes(t.texels, t.color_space, index); };
  const Rgba top = LerpRgba(fetch(f.i00), fetch(f.i10), f.fx);
  const Rgba bottom = LerpRgba(fetch(f.i01), fetch(f.i11), f.fx);
  return FromBytes(LerpRgba(top, bottom, f.fy));
}

// The two mip levels and blend weight for lambda (GL_LINEAR_MIPMAP_LINEAR; lambda <= 0 is
// magnification, which is level 0 with weight 0 on level 1).
struct MipPair {
  VI level0, level1;
  VF blend;
};

HWY_INLINE MipPair SelectMips(const TextureView& t, VF lod) {
  const DF df;
  const DI di;
  const float max_level = static_cast<float>(t.level_count - 1);
  lod = hn::Min(hn::Max(lod, hn::Zero(df)), hn::Set(df, max_level));  // NaN -> 0 via Max
  const VF base = hn::Floor(lod);
  MipPair m;
  m.level0 = TruncateInRange(base);
  m.level1 = hn::Min(hn::Add(m.level0, hn::Set(di, 1)), hn::Set(di, t.level_count - 1));
  m.blend = hn::Sub(lod, base);
  return m;
}

HWY_INLINE Rgba SampleTrilinear(const TextureView& t, VF u, VF v, VF lod) {
  const MipPair m = SelectMips(t, lod);
  // Magnification (or the last level) on every lane: the second level has weight 0, and
  // Lerp(a, b, 0) is a exactly, so skipping it changes nothing.
  const bool one_level = hn::AllTrue(DF(), hn::Eq(m.blend, hn::Zero(DF())));
  if (t.color_space == ColorSpace::kLinear) {
    const FixedRgba near = SampleBilinearFixed(t, m.level0, u, v);
    if (one_level) return FromFixed(near);
    return FromFixed(LerpFixedRgba(near, SampleBilinearFixed(t, m.level1, u, v), FixedWeight(m.blend)));
  }
  const Rgba near = SampleBilinear(t, m.level0, u, v);
  if (one_level) return near;
  return LerpRgba(near, SampleBilinear(t, m.level1, u, v), m.blend);
}

// Bilinear RGBA8 from a kRgba8VerticalPairs view (PackedTexture): each lane's footprint is the
// texel pairs at its top-left texel and the one right of it, one 128-bit load (GatherTexelPairRow)
// where the kRgba8 view takes two 64-bit gather elements per row. The pair's lower texel is the
// footprint's bottom row only where that row is the top row + 1 wrapped, which the repeat wrap
// of a power-of-two view guarantees (Footprint's AND; PackedTexture::CanPairVertically). A
// lane whose +x texel wraps to column 0 takes both columns' pairs apart.
HWY_INLINE FixedRgba SampleBilinearVerticalPairsFixed(const TextureView& t, VI level, VF u, VF v) {
  const DI di;
  const BilinearFootprint f = Footprint<true>(t, LevelsOf(t, level), u, v, true);
  const VI wx = FixedWeight(f.fx), wy = FixedWeight(f.fy);
  const uint64_t* pairs = reinterpret_cast<const uint64_t*>(t.texels);
  FixedRgba top, bottom;
  if (hn::AllTrue(di, hn::Eq(f.i10, hn::Add(f.i00, hn::Set(di, 1))))) {
    const TexelPairRow footprint = GatherTexelPairRow(pairs, f.i00);
    top = LerpFixedRgba(FixedFromTexels(footprint.first_left), FixedFromTexels(footprint.first_right), wx);
    bottom = LerpFixedRgba(FixedFromTexels(footprint.second_left), FixedFromTexels(footprint.second_right), wx);
  } else {
    const TexelPairs left = GatherTexelPairs(pairs, f.i00), right = GatherTexelPairs(pairs, f.i10);
    top = LerpFixedRgba(FixedFromTexels(left.first), FixedFromTexels(right.first), wx);
    bottom = LerpFixedRgba(FixedFromTexels(left.second), FixedFromTexels(right.second), wx);
  }
  return LerpFixedRgba(top, bottom, wy);
}

// SampleTrilinear of the texture a kRgba8VerticalPairs view holds, with the same footprint,
// weights and fixed-point filter: the same results.
HWY_INLINE Rgba SampleTrilinearVerticalPairs(const TextureView& t, VF u, VF v, VF lod) {
  const MipPair m = SelectMips(t, lod);
  const FixedRgba near = SampleBilinearVerticalPairsFixed(t, m.level0, u, v);
  if (hn::AllTrue(DF(), hn::Eq(m.blend, hn::Zero(DF())))) return FromFixed(near);  // as in SampleTrilinear
  return FromFixed(LerpFixedRgba(near, SampleBilinearVerticalPairsFixed(t, m.level1, u, v), FixedWeight(m.blend)));
}

// SampleTrilinear of both textures of a paired view (PackedTexture's two-texture constructor) at
// the same coordinate: the same footprint, weights and fixed-point filter as SampleTrilinear on
// each, so the results are identical to two SampleTrilinear calls, with half the gather elements.
struct RgbaPair {
  Rgba first, second;
};

HWY_INLINE RgbaPair SampleTrilinearPair(const TextureView& t, VF u, VF v, VF lod) {
  const MipPair m = SelectMips(t, lod);
  FixedRgbaPair c = SampleBilinearPairFixed(t, m.level0, u, v);
  if (!hn::AllTrue(DF(), hn::Eq(m.blend, hn::Zero(DF())))) {  // as in SampleTrilinear
    c = LerpFixedRgba(c, SampleBilinearPairFixed(t, m.level1, u, v), FixedWeight(m.blend));
  }
  return {FromFixed(c.first), FromFixed(c.second)};
}

// EXT_texture_filter_anisotropic as texture_sampler_reference.h's SampleAnisotropic states it:
// N = min(ceil(Pmax / Pmin), max_aniso) trilinear samples along the derivative with the longer
// footprint, at LOD log2(Pmax / N), averaged. N varies per lane; the loop runs to the largest N of
// the batch and masks out the samples a lane does not take.
HWY_INLINE Rgba SampleAnisotropic(const TextureView& t, VF u, VF v, VF dudx, VF dvdx, VF dudy, VF dvdy,
                                  int max_aniso) {
  const DF df;
  const VF w = hn::Set(df, t.level_widthf[0]), h = hn::Set(df, t.level_heightf[0]);
  const VF ax = hn::Mul(dudx, w), ay = hn::Mul(dvdx, h), bx = hn::Mul(dudy, w), by = hn::Mul(dvdy, h);
  const VF px = hn::Sqrt(hn::MulAdd(ax, ax, hn::Mul(ay, ay)));
  const VF py = hn::Sqrt(hn::MulAdd(bx, bx, hn::Mul(by, by)));
  const MF x_major = hn::Ge(px, py);
  const VF p_max = hn::Max(px, py), p_min = hn::Min(px, py);
  const VF major_u = hn::IfThenElse(x_major, dudx, dudy), major_v = hn::IfThenElse(x_major, dvdx, dvdy);
  const VF cap = hn::Set(df, static_cast<float>(max_aniso)), zero = hn::Zero(df), one = hn::Set(df, 1.0f);
  // Pmin = 0 < Pmax (a line footprint) takes max_aniso samples; both 0 (or NaN) takes one.
  VF n = hn::IfThenElse(hn::Gt(p_min, zero), hn::Min(hn::Ceil(hn::Div(p_max, hn::Max(p_min, hn::Set(df, 1e-30f)))), cap),
                        hn::IfThenElse(hn::Gt(p_max, zero), cap, one));
  n = hn::Min(hn::Max(n, one), cap);  // NaN -> 1
  const VF lod = Log2OfPositive(hn::Max(hn::Div(p_max, n), hn::Set(df, 1e-20f)));
  const MipPair mips = SelectMips(t, lod);
  const VF inv_n1 = hn::Div(one, hn::Add(n, one));
  const int samples = static_cast<int>(hn::GetLane(hn::MaxOfLanes(df, n)));
  Rgba sum{zero, zero, zero, zero};
  for (int i = 1; i <= samples; ++i) {
    const VF fi = hn::Set(df, static_cast<float>(i));
    const MF taken = hn::Le(fi, n);
    const VF offset = hn::MulSub(fi, inv_n1, hn::Set(df, 0.5f));  // i / (N + 1) - 1/2
    const VF su = hn::MulAdd(major_u, offset, u), sv = hn::MulAdd(major_v, offset, v);
    const Rgba c = LerpRgba(SampleBilinear(t, mips.level0, su, sv), SampleBilinear(t, mips.level1, su, sv), mips.blend);
    sum.r = hn::Add(sum.r, hn::IfThenElseZero(taken, c.r));
    sum.g = hn::Add(sum.g, hn::IfThenElseZero(taken, c.g));
    sum.b = hn::Add(sum.b, hn::IfThenElseZero(taken, c.b));
    sum.a = hn::Add(sum.a, hn::IfThenElseZero(taken, c.a));
  }
  const VF inv_n = hn::Div(one, n);
  return {hn::Mul(sum.r, inv_n), hn::Mul(sum.g, inv_n), hn::Mul(sum.b, inv_n), hn::Mul(sum.a, inv_n)};
}

// Byte kShift / 8 of each lane's 32-bit texel, in 0..255 (byte 0 needs no shift, byte 3 no mask).
template <int kShift>
HWY_INLINE VF TexelByte(VU texel) {
  const DU du;
  VU bits = texel;
  if constexpr (kShift > 0) bits = hn::ShiftRight<kShift>(bits);
  if constexpr (kShift < 24) bits = hn::And(bits, hn::Set(du, 0xFFu));
  return hn::ConvertTo(DF(), hn::BitCast(DI(), bits));
}

// Heights are filtered in byte units (0..255) and scaled to [0, 1] once per sample, not per texel.
constexpr float kPerByte = 1.0f / 255.0f;

// Bilinear height (the R channel) of a kHeightFootprint texture, in byte units: one gather per
// level on repeat. The packed neighbours are those of wrap(x0), wrap(wrap(x0) + 1), which equals
// wrap(x0 + 1) only for repeat: clamp needs texel 0 twice at x0 = -1 and mirror walks backwards in
// odd periods, so those gather the four wrapped texels' own R. For the template flags see Footprint.
template <bool kPowerOfTwoRepeat, bool kBoundedCoords>
HWY_INLINE VF HeightBytesBilinear(const TextureView& t, const LevelLanes& level, VF u, VF v) {
  if (!kPowerOfTwoRepeat && t.wrap != WrapMode::kRepeat) {
    const BilinearFootprint f = Footprint<false, kBoundedCoords>(t, level, u, v, true);
    const auto red = [&](VI index) { return TexelByte<0>(GatherTexels(t.texels, index)); };
    const VF top = Lerp(red(f.i00), red(f.i10), f.fx);
    const VF bottom = Lerp(red(f.i01), red(f.i11), f.fx);
    return Lerp(top, bottom, f.fy);
  }
  const BilinearFootprint f = Footprint<kPowerOfTwoRepeat, kBoundedCoords>(t, level, u, v, false);
  const VU texel = GatherTexels(t.texels, f.i00);
  const VF top = Lerp(TexelByte<0>(texel), TexelByte<8>(texel), f.fx);
  const VF bottom = Lerp(TexelByte<16>(texel), TexelByte<24>(texel), f.fx);
  return Lerp(top, bottom, f.fy);
}
template <bool kPowerOfTwoRepeat = false>
HWY_INLINE VF SampleHeightBilinear(const TextureView& t, const LevelLanes& level, VF u, VF v) {
  return hn::Mul(HeightBytesBilinear<kPowerOfTwoRepeat, false>(t, level, u, v), hn::Set(DF(), kPerByte));
}
HWY_INLINE VF SampleHeightBilinear(const TextureView& t, VI level, VF u, VF v) {
  return SampleHeightBilinear(t, LevelsOf(t, level), u, v);
}

// A MipPair's levels looked up once, for the searches, which sample one pair of levels many times.
struct HeightMips {
  LevelLanes level0, level1;
  VF blend;
  bool one_level;  // every lane's blend is 0: level1 is neither looked up nor sampled
};
HWY_INLINE HeightMips HeightMipsOf(const TextureView& t, const MipPair& m) {
  HeightMips h;
  h.level0 = LevelsOf(t, m.level0);
  h.blend = m.blend;
  h.one_level = hn::AllTrue(DF(), hn::Eq(m.blend, hn::Zero(DF())));  // as in SampleTrilinear
  h.level1 = h.one_level ? h.level0 : LevelsOf(t, m.level1);
  return h;
}

template <bool kPowerOfTwoRepeat = false, bool kBoundedCoords = false>
HWY_INLINE VF HeightBytesTrilinear(const TextureView& t, const HeightMips& m, VF u, VF v) {
  const VF near = HeightBytesBilinear<kPowerOfTwoRepeat, kBoundedCoords>(t, m.level0, u, v);
  if (m.one_level) return near;
  return Lerp(near, HeightBytesBilinear<kPowerOfTwoRepeat, kBoundedCoords>(t, m.level1, u, v), m.blend);
}
HWY_INLINE VF SampleHeightTrilinear(const TextureView& t, const MipPair& m, VF u, VF v) {
  return hn::Mul(HeightBytesTrilinear(t, HeightMipsOf(t, m), u, v), hn::Set(DF(), kPerByte));
}

// Two channels of an RG8 texture (the normal map of --normal-format rg), in [0, 1].
struct Rg {
  VF r, g;
};

// RG8 texels at `index` in the low 16 bits of each lane, the texel at index + 1 in the high 16:
// Highway gathers 32-bit lanes only, so a gather at byte offset 2 index reads two neighbours (the
// buffer is padded, the last texel's neighbour is a spare one). Offsets are from the 4-byte-aligned
// start of the buffer, so no misaligned pointer is formed.
HWY_INLINE VU GatherRgPair(const TextureView& t, VI index) {
  return hn::GatherOffset(DU(), reinterpret_cast<const uint32_t*>(t.rg8), hn::ShiftLeft<1>(index));
}

HWY_INLINE Rg UnpackRg(VU texel) {
  const DF df;
  const DI di;
  const DU du;
  const VU byte = hn::Set(du, 0xFFu);
  const VF inv = hn::Set(df, 1.0f / 255.0f);
  return {hn::Mul(hn::ConvertTo(df, hn::BitCast(di, hn::And(texel, byte))), inv),
          hn::Mul(hn::ConvertTo(df, hn::BitCast(di, hn::And(hn::ShiftRight<8>(texel), byte))), inv)};
}

HWY_INLINE Rg LerpRg(const Rg& a, const Rg& b, VF t) { return {Lerp(a.r, b.r, t), Lerp(a.g, b.g, t)}; }

// Bilinear R and G on per-lane `level`: two gathers fetch both rows' pairs where the +x texel
// follows the footprint's own in memory (everywhere but the wrapped last column); only when some
// lane wraps are the +x texels gathered on their own.
HWY_INLINE Rg SampleRgBilinear(const TextureView& t, VI level, VF u, VF v) {
  const DI di;
  const DU du;
  const BilinearFootprint f = Footprint(t, level, u, v, true);
  const VU top = GatherRgPair(t, f.i00);
  const VU bottom = GatherRgPair(t, f.i01);
  VU top_right = hn::ShiftRight<16>(top);
  VU bottom_right = hn::ShiftRight<16>(bottom);
  const auto adjacent = hn::Eq(f.i10, hn::Add(f.i00, hn::Set(di, 1)));  // then i11 = i01 + 1 too
  if (!hn::AllTrue(di, adjacent)) {
    const auto keep = hn::RebindMask(du, adjacent);
    top_right = hn::IfThenElse(keep, top_right, GatherRgPair(t, f.i10));
    bottom_right = hn::IfThenElse(keep, bottom_right, GatherRgPair(t, f.i11));
  }
  const Rg upper = LerpRg(UnpackRg(top), UnpackRg(top_right), f.fx);
  const Rg lower = LerpRg(UnpackRg(bottom), UnpackRg(bottom_right), f.fx);
  return LerpRg(upper, lower, f.fy);
}

HWY_INLINE Rg SampleRgTrilinear(const TextureView& t, VF u, VF v, VF lod) {
  const MipPair m = SelectMips(t, lod);
  const Rg near = SampleRgBilinear(t, m.level0, u, v);
  if (hn::AllTrue(DF(), hn::Eq(m.blend, hn::Zero(DF())))) return near;  // as in SampleTrilinear
  return LerpRg(near, SampleRgBilinear(t, m.level1, u, v), m.blend);
}

#endif  // HWY_TARGET != HWY_SCALAR

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#endif  // include guard
