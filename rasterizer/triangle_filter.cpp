#include "rasterizer/triangle_filter.h"

#include <algorithm>
#include <cstdint>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "rasterizer/triangle_filter.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "rasterizer/word_gather-inl.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Lanes whose edge vectors are shorter than this many sub-pixels (8 pixels) are decided in int32:
// areas and edge values stay below 2^24. Longer triangles are kept for setup to decide.
constexpr int32_t kSmallEdge = 1 << 11;

HWY_INLINE uint64_t LoadLaneBits(const uint8_t* bits) {
  uint64_t lanes = 0;
  for (int i = 0; i < 8; ++i) lanes |= uint64_t{bits[i]} << (8 * i);
  return lanes;
}

// The positions of the vertices `index` (x at 2i, y at 2i + 1).
template <class VI>
HWY_INLINE void GatherPositions(const int32_t* HWY_RESTRICT xy, VI index, VI& x, VI& y) {
  const hn::DFromV<VI> di;
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
  GatherWordHalves<8>(di, xy, index, x, y);  // each vertex's x and y as one 64-bit element
#else
  const VI twice = hn::Add(index, index);
  x = hn::GatherIndex(di, xy, twice), y = hn::GatherIndex(di, xy + 1, twice);
#endif
}

// Triangles t .. t + lanes - 1, whose indices start at `indices` (lanes <= the vector's): those
// kept go to `out` from entry `count` on; returns the new count.
HWY_INLINE size_t FilterVector(const TriangleFilterInput& in, const uint32_t* HWY_RESTRICT indices, size_t t,
                               size_t lanes, TriangleFilterOutput& out, size_t count) {
  const hn::ScalableTag<int32_t> di;
  const hn::RebindToUnsigned<decltype(di)> du;
  using VI = hn::Vec<decltype(di)>;
  using MI = hn::Mask<decltype(di)>;
  const size_t n = hn::Lanes(di);
  const VI zero = hn::Zero(di), one = hn::Set(di, 1), unprojected_x = hn::Set(di, kUnprojectedX);
  const VI last_x = hn::Set(di, in.viewport.width - 1), last_y = hn::Set(di, in.viewport.height - 1);
  const VI half = hn::Set(di, 128), round_up = hn::Set(di, 255), small = hn::Set(di, kSmallEdge);
  {
    hn::Vec<decltype(du)> ia, ib, ic;
    hn::LoadInterleaved3(du, indices, ia, ib, ic);
    const VI a = hn::BitCast(di, ia), b = hn::BitCast(di, ib), c = hn::BitCast(di, ic);
    VI x0, y0, x1, y1, x2, y2;
    GatherPositions(in.xy, a, x0, y0), GatherPositions(in.xy, b, x1, y1), GatherPositions(in.xy, c, x2, y2);
    const MI unprojected = hn::Or(hn::Or(hn::Eq(x0, unprojected_x), hn::Eq(x1, unprojected_x)), hn::Eq(x2, unprojected_x));
    const VI dx1 = hn::Sub(x1, x0), dy1 = hn::Sub(y1, y0), dx2 = hn::Sub(x2, x0), dy2 = hn::Sub(y2, y0);
    const VI longest = hn::Max(hn::Max(hn::Abs(dx1), hn::Abs(dy1)), hn::Max(hn::Abs(dx2), hn::Abs(dy2)));
    const MI large = hn::Gt(longest, hn::Sub(small, one));  // Highway 1.0 has no integer Ge
    const VI area2 = hn::Sub(hn::Mul(dx1, dy2), hn::Mul(dx2, dy1));
    const MI front = hn::Lt(area2, zero);
    MI culled = hn::Eq(area2, zero);
    if (in.cull == CullMode::kBack) culled = hn::Or(culled, hn::Not(front));
    if (in.cull == CullMode::kFront) culled = hn::Or(culled, front);
    // A vector of culled triangles, as a patch on a closed surface's far side gives: none kept.
    if (hn::AllTrue(di, hn::AndNot(hn::Or(unprojected, large), culled))) return count;
    const VI min_x = hn::Max(hn::ShiftRight<8>(hn::Add(hn::Sub(hn::Min(hn::Min(x0, x1), x2), half), round_up)), zero);
    const VI min_y = hn::Max(hn::ShiftRight<8>(hn::Add(hn::Sub(hn::Min(hn::Min(y0, y1), y2), half), round_up)), zero);
    const VI max_x = hn::Min(hn::ShiftRight<8>(hn::Sub(hn::Max(hn::Max(x0, x1), x2), half)), last_x);
    const VI max_y = hn::Min(hn::ShiftRight<8>(hn::Sub(hn::Max(hn::Max(y0, y1), y2), half)), last_y);
    const MI empty = hn::Or(hn::Gt(min_x, max_x), hn::Gt(min_y, max_y));
    // Positive orientation (y down): a front-facing triangle's v1 and v2 trade places.
    const VI p1x = hn::IfThenElse(front, x2, x1), p1y = hn::IfThenElse(front, y2, y1);
    const VI p2x = hn::IfThenElse(front, x1, x2), p2y = hn::IfThenElse(front, y1, y2);
    // The box's first pixel centre, sub-pixel units.
    const VI cx = hn::Add(hn::ShiftLeft<8>(min_x), half), cy = hn::Add(hn::ShiftLeft<8>(min_y), half);
    // EdgeFrom(p, q) at that centre, (py - qy)(cx - px) + (qx - px)(cy - py) less the top-left bias
    // (covered iff >= 0), and its steps to the next centre right and below (a 256, b 256).
    struct EdgeAtCentre {
      VI value, step_x, step_y;
    };
    const auto edge = [&](VI px, VI py, VI qx, VI qy) {
      const VI ea = hn::Sub(py, qy), eb = hn::Sub(qx, px);
      const MI top_left = hn::Or(hn::Gt(ea, zero), hn::And(hn::Eq(ea, zero), hn::Gt(eb, zero)));
      const VI value = hn::Add(hn::Mul(ea, hn::Sub(cx, px)), hn::Mul(eb, hn::Sub(cy, py)));
      return EdgeAtCentre{hn::Sub(value, hn::IfThenZeroElse(top_left, one)), hn::ShiftLeft<8>(ea), hn::ShiftLeft<8>(eb)};
    };
    const EdgeAtCentre edges[3] = {edge(x0, y0, p1x, p1y), edge(p1x, p1y, p2x, p2y), edge(p2x, p2y, x0, y0)};
    const VI minus_one = hn::Set(di, -1);
    const auto covers_centre = [&](bool right, bool below) {
      MI all = hn::FirstN(di, n);
      for (const EdgeAtCentre& e : edges) {
        VI value = e.value;
        if (right) value = hn::Add(value, e.step_x);
        if (below) value = hn::Add(value, e.step_y);
        all = hn::And(all, hn::Gt(value, minus_one));
      }
      return all;
    };
    // A box of up to 2x2 pixels: every centre in it tested, as setup tests it (larger boxes are
    // left to setup; most micro-triangles' boxes hold one centre or two).
    const VI span_x = hn::Sub(max_x, min_x), span_y = hn::Sub(max_y, min_y);
    const MI wide = hn::Gt(span_x, zero), tall = hn::Gt(span_y, zero);
    const MI tested = hn::And(hn::Lt(span_x, hn::Set(di, 2)), hn::Lt(span_y, hn::Set(di, 2)));
    MI covers = covers_centre(false, false);
    covers = hn::Or(covers, hn::And(wide, covers_centre(true, false)));
    covers = hn::Or(covers, hn::And(tall, covers_centre(false, true)));
    covers = hn::Or(covers, hn::And(hn::And(wide, tall), covers_centre(true, true)));
    const MI drawable = hn::AndNot(hn::Or(culled, empty), hn::Or(hn::Not(tested), covers));
    const MI keep = hn::And(hn::FirstN(di, lanes), hn::Or(hn::Or(unprojected, large), drawable));
    // The kept lanes' numbers one bit at a time: about one lane in ten survives on diced patches,
    // and Highway 1.0's AVX2 Compress copied its 1 KB table onto the stack on every call (a quarter
    // of this function's time on Zen 3).
    // Their corners too, so that the binner need not read the triangles again (its loads of them
    // and of their outcodes were half of its loop over the kept ones).
    uint8_t bits[8] = {};
    hn::StoreMaskBits(di, keep, bits);
    constexpr size_t kMaxLanes = hn::MaxLanes(di);
    alignas(64) uint32_t corner[3][kMaxLanes];
    hn::Store(ia, du, corner[0]), hn::Store(ib, du, corner[1]), hn::Store(ic, du, corner[2]);
    for (uint64_t lanes = LoadLaneBits(bits); lanes != 0; lanes &= lanes - 1) {
      const size_t i = static_cast<size_t>(__builtin_ctzll(lanes));
      if (out.kept) out.kept[count] = static_cast<uint32_t>(t + i);
      uint32_t* to = out.corners + 3 * count++;
      to[0] = corner[0][i], to[1] = corner[1][i], to[2] = corner[2][i];
    }
    out.unprojected = out.unprojected || !hn::AllFalse(di, hn::And(keep, unprojected));
  }
  return count;
}

size_t FilterTrianglesImpl(const TriangleFilterInput& in, TriangleFilterOutput& out) {
  const size_t n = hn::Lanes(hn::ScalableTag<int32_t>());
  size_t count = 0, t = 0;
  for (; t + n <= in.triangle_count; t += n) count = FilterVector(in, in.indices + 3 * t, t, n, out, count);
  if (t == in.triangle_count) return count;
  // The last triangles, which fill no whole vector (about half a vector of a patch's hundred or so:
  // kept unfiltered, they were a seventh of what setup saw on bench-sphere's adaptive dicing): the
  // lanes past them repeat the last one and are not kept.
  constexpr size_t kMaxLanes = hn::MaxLanes(hn::ScalableTag<int32_t>());
  uint32_t last[3 * kMaxLanes];
  const size_t lanes = in.triangle_count - t;
  for (size_t i = 0; i < n; ++i) {
    for (int j = 0; j < 3; ++j) last[3 * i + j] = in.indices[3 * (t + std::min(i, lanes - 1)) + j];
  }
  return FilterVector(in, last, t, lanes, out, count);
}

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace knurl {
HWY_EXPORT(FilterTrianglesImpl);

size_t FilterTriangles(const TriangleFilterInput& in, TriangleFilterOutput& out) {
  return HWY_DYNAMIC_DISPATCH(FilterTrianglesImpl)(in, out);
}

}  // namespace knurl
#endif
