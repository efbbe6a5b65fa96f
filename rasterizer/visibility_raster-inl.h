// Tile rasterizer for micro-triangles (a displaced surface diced to about a pixel), instantiated
// per fragment functor and per SIMD target like tile_raster-inl.h, in two passes over one tile's
// triangles of a chunk:
//   1. visibility: coverage and the depth test as RasterizeTile runs them, in the same order,
//      writing each passing fragment's depth and its triangle's number (the pixel's owner);
//   2. shading: every pixel some triangle owns, once, in batches of unrelated pixels, each lane
//      with its own triangle's planes (gathered), and its quad's uv derivatives evaluated from
//      those planes at the quad's other pixels (Fragments::quad_derivatives).
// Under quad shading a micro-triangle's quad keeps three helper lanes idle for its one pixel, and a
// pixel that a nearer micro-triangle covers later is shaded again: bench-sphere D shaded 4.1
// active lanes per batch and each visible pixel 1.7 times. The frame is the one RasterizeTile
// gives, bit for bit: the owner is the fragment GL_LESS keeps (the first of the nearest), and
// each lane's varyings, derivatives and depth are the same operations on the same values.
//
// Two functors shade the same way: Functor, RasterizeTile's, and PixelFunctor, which reads
// Fragments::quad_derivatives instead of differentiating across its quads' lanes. Beyond
// RasterizeTile's contract, Functor has
//   static constexpr int kDerivativeVarying = k;  // varyings k, k + 1 (a uv) are all it differentiates
//   bool ShadesPixelsAlone() const;  // false: it needs its quad's lanes (or discards, or writes depth)
// Functors that need their quads, draws without depth test and write, and tiles whose triangles
// are mostly not small (SmallTriangles) go to RasterizeTile.
#if defined(KNURL_RASTERIZER_VISIBILITY_RASTER_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef KNURL_RASTERIZER_VISIBILITY_RASTER_INL_H_
#undef KNURL_RASTERIZER_VISIBILITY_RASTER_INL_H_
#else
#define KNURL_RASTERIZER_VISIBILITY_RASTER_INL_H_
#endif

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include <hwy/highway.h>

#include "rasterizer/binner.h"
#include "rasterizer/fragments-inl.h"
#include "rasterizer/frame_buffer.h"
#include "rasterizer/tile_raster-inl.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {

#if HWY_TARGET != HWY_SCALAR

// A tile's triangles take the two passes when at least half of them have boxes of at most this
// many pixels: larger ones fill their quads, and the gathers of the second pass cost more than the
// idle lanes they save (bench-wall D's micro-triangles, boxes of ~300 pixels: 1.04x the frame with
// a limit of 1024). Adaptive dicing's silhouette micro-triangles, stretched by the displacement to
// boxes of 37 to 256 pixels while covering a few, are a sixth of bench-sphere's at 1 px and sent
// their tiles to quad shading at a limit of 16: 0.94x that frame at 64, 0.925x at 256. A mean would
// let the few long slivers of a silhouette send a whole tile of micro-triangles back to quad
// shading. Both passes draw the same frame, so a sample of the triangles decides: reading every
// one was a tenth of the pass's time on bench-sphere D (its first touch of each triangle).
constexpr int kVisibilityBoxPixels = 256;
constexpr size_t kSampledTriangles = 16;

// Pass 1 reads the triangles' records in bin order, most of them for the first time since setup
// wrote them (a frame's records are tens of megabytes): each whole record (pass 2 reads the rest
// of an owner's) is prefetched 16 triangles ahead. On bench-sphere adaptive 1 px (1 thread) its
// first two lines 0.984x the frame, all four 0.95x; 32 ahead was slower than 16. The same in
// RasterizeTile's loop gained nothing (bench-sphere and bench-wall texture, normal, wall D 0.99-1.01x).
constexpr size_t kPrefetchedAhead = 16;

constexpr int kBlocksPerTile = kQuadBlocksPerTileSide * kQuadBlocksPerTileSide;
constexpr int32_t kNoOwner = -1;

HWY_INLINE bool SmallTriangles(const TileShadeJob& job) {
  const size_t sampled = std::min(job.triangle_count, kSampledTriangles);
  size_t small = 0;
  for (size_t k = 0; k < sampled; ++k) {
    const size_t i = k * job.triangle_count / sampled;
    const auto& t = *reinterpret_cast<const TriangleSetup*>(job.arena + job.triangles[i]);
    small += (t.max_x - t.min_x + 1) * (t.max_y - t.min_y + 1) <= kVisibilityBoxPixels;
  }
  return 2 * small >= sampled;
}

// Pass 1's per-tile state: the owner of every pixel (kNoOwner: none), valid in the blocks marked
// touched.
struct Owners {
  alignas(64) uint32_t of_pixel[kPixelsPerTile];
  uint64_t touched[kBlocksPerTile / 64] = {};
};

// Each edge's step from a block's first pixel to its lanes, a triangle's for all its blocks where
// its edges are exact in int32 (BatchCoverage works them out again for every block: two vector
// multiplies per edge).
struct LaneSteps {
  bool int32;
  VI step[16 / hn::MaxLanes(DI()) > 0 ? 16 / hn::MaxLanes(DI()) : 1][3];
};
HWY_INLINE LaneSteps LaneStepsOf(const TriangleSetup& t) {
  const size_t n = hn::Lanes(DI());
  LaneSteps s;
  s.int32 = t.int32_edges == 7;
  if (!s.int32) return s;
  for (size_t batch = 0; batch < 16 / n; ++batch) {
    for (int i = 0; i < 3; ++i) s.step[batch][i] = Int32LaneStep(t.edges[i], batch);
  }
  return s;
}

// Pass 1 for triangle `index`'s lanes of one 4x4 block.
HWY_INLINE void MarkVisible(const TileShadeJob& job, const TriangleSetup& t, uint32_t index, int block_x, int block_y,
                            const BlockEdges& be, bool clip, const LaneSteps& steps, Owners& owners) {
  const DF df;
  const DI di;
  const size_t n = hn::Lanes(df);
  const int px = job.tile_x0 + block_x * 4, py = job.tile_y0 + block_y * 4;
  const int block = block_y * kQuadBlocksPerTileSide + block_x;
  const size_t block_offset = static_cast<size_t>(block) * 16;
  for (size_t batch = 0; batch < 16 / n; ++batch) {
    MF cover = hn::FirstN(df, n);
    if (steps.int32) {  // BatchCoverage's int32 tests on the kept steps
      // Without a branch per edge on whether it crosses the block, which goes either way from one
      // block of a sliver to the next: an edge that does not cross is tested on 0 (its value there
      // need not fit int32) and its lanes all kept.
      for (int i = 0; i < 3; ++i) {
        const int32_t crosses = -static_cast<int32_t>((be.partial >> i) & 1);  // all ones or 0
        const MF test = Int32EdgeCovers(static_cast<int32_t>(be.e0[i]) & crosses, steps.step[batch][i]);
        cover = hn::And(cover, hn::Or(test, hn::FirstN(df, n & ~static_cast<size_t>(static_cast<uint32_t>(crosses)))));
      }
    } else {
      cover = BatchCoverage(t, be, batch);
    }
    // No branch on whether any lane is left, covered or nearer: a sliver's blocks go either way,
    // and the masked stores of a batch with none cost less than the branch's misses.
    VF lane_x, lane_y;
    ClippedToTile(job, px, py, batch, clip, cover, lane_x, lane_y);
    const VF rel_x = hn::Add(hn::Set(df, static_cast<float>(px - t.min_x)), lane_x);
    const VF rel_y = hn::Add(hn::Set(df, static_cast<float>(py - t.min_y)), lane_y);
    const VF depth = DepthAt(t, rel_x, rel_y);
    float* depth_ptr = job.depth + block_offset + batch * n;
    const MF active = hn::And(cover, hn::Lt(depth, hn::Load(df, depth_ptr)));  // GL_LESS
    uint64_t& word = owners.touched[block / 64];
    const uint64_t bit = uint64_t{1} << (block % 64);
    if (!(word & bit) && !hn::AllFalse(df, active)) {  // first owner in the block: mostly not
      word |= bit;
      for (size_t i = 0; i < 16; i += n) hn::Store(hn::Set(di, kNoOwner), di, reinterpret_cast<int32_t*>(owners.of_pixel + block_offset + i));
    }
    StoreToTile(depth, active, df, depth_ptr);
    const VF owner = hn::BitCast(df, hn::Set(di, static_cast<int32_t>(index)));
    StoreToTile(owner, active, df, reinterpret_cast<float*>(owners.of_pixel + block_offset + batch * n));
  }
}

// Pass 1 for a triangle whose box setup tested centre by centre (TriangleSetup::covered_centres):
// pixel by pixel, without the edge functions. Most of adaptive dicing's micro-triangles at 1 px
// have such boxes, and their block tests (edges at up to four blocks, a vector of coverage each)
// were a third of this pass on bench-sphere: boxes of up to four pixels so marked took 0.966x the
// frame at 2 threads, and up to 4 x 4 (setup then also drops those that cover no centre) 0.982x
// again. The depths are DepthAt's at the same relative coordinates, one lane at a time (a
// vector of the box's 16, stored and read back, cost more for the one or two centres most cover),
// so the frame is the same bit for bit. A block is marked touched even where the depth test
// fails: pass 2 then finds no owner in it.
HWY_INLINE void MarkCoveredCentres(const TileShadeJob& job, const TriangleSetup& t, uint32_t index, Owners& owners) {
  const hn::CappedTag<float, 1> d1;
  const int tile_x1 = job.tile_x0 + job.tile_w - 1, tile_y1 = job.tile_y0 + job.tile_h - 1;
  for (uint32_t bits = t.covered_centres; bits != 0; bits &= bits - 1) {
    const int k = __builtin_ctz(bits);
    const int x = t.min_x + (k & 3), y = t.min_y + (k >> 2);
    if (x < job.tile_x0 || x > tile_x1 || y < job.tile_y0 || y > tile_y1) continue;  // a box across tiles
    const size_t offset = static_cast<size_t>(SwizzledPixelOffset(x - job.tile_x0, y - job.tile_y0));
    const size_t block = offset / 16;
    uint64_t& word = owners.touched[block / 64];
    const uint64_t bit = uint64_t{1} << (block % 64);
    if (!(word & bit)) {
      word |= bit;
      std::fill_n(owners.of_pixel + block * 16, 16, static_cast<uint32_t>(kNoOwner));
    }
    // Without a branch on the depth test, which goes either way from one micro-triangle to the next.
    const float depth = hn::GetLane(DepthAt<decltype(d1)>(t, hn::Set(d1, static_cast<float>(k & 3)), hn::Set(d1, static_cast<float>(k >> 2))));
    const float old_depth = job.depth[offset];
    const bool nearer = depth < old_depth;  // GL_LESS
    job.depth[offset] = nearer ? depth : old_depth;
    owners.of_pixel[offset] = nearer ? index : owners.of_pixel[offset];
  }
}

// Calls visit(block_x, block_y, edges, clip) for every 4x4 block of the tile that triangle t may
// cover, in order. Pass 1's triangles mostly span one to four blocks: up to 2x2 blocks go straight
// to the per-pixel tests (RasterizeTile's 16x16 and 4x4 classification was a fifth of the pass
// on bench-sphere D), larger boxes classify each 4x4 block.
template <class Visit>
HWY_INLINE void ForEachBlockOfBox(const TileShadeJob& job, const TriangleSetup& t, const Visit& visit) {
  const int tile_x1 = job.tile_x0 + job.tile_w - 1, tile_y1 = job.tile_y0 + job.tile_h - 1;
  const int x0 = std::max<int>(t.min_x, job.tile_x0), x1 = std::min<int>(t.max_x, tile_x1);
  const int y0 = std::max<int>(t.min_y, job.tile_y0), y1 = std::min<int>(t.max_y, tile_y1);
  if (x0 > x1 || y0 > y1) return;
  const int bx0 = (x0 - job.tile_x0) / 4, by0 = (y0 - job.tile_y0) / 4;
  const int bx1 = (x1 - job.tile_x0) / 4, by1 = (y1 - job.tile_y0) / 4;
  const auto clip = [&](int bx, int by) {
    return job.tile_x0 + bx * 4 + 3 > tile_x1 || job.tile_y0 + by * 4 + 3 > tile_y1;
  };
  if (t.int32_edges == 7 && bx1 - bx0 <= 1 && by1 - by0 <= 1) {
    BlockEdges be[2][2];
    bool exact = true;
    for (int by = by0; by <= by1; ++by) {
      for (int bx = bx0; bx <= bx1; ++bx) {
        exact = exact && Int32BlockEdges(t, job.tile_x0 + bx * 4, job.tile_y0 + by * 4, be[by - by0][bx - bx0]);
      }
    }
    if (exact) {
      for (int by = by0; by <= by1; ++by) {
        for (int bx = bx0; bx <= bx1; ++bx) visit(bx, by, be[by - by0][bx - bx0], clip(bx, by));
      }
      return;
    }
  }
  const BlockReach reach = ReachOver(t, 4);
  for (int by = by0; by <= by1; ++by) {
    BlockEdges be;
    for (int e = 0; e < 3; ++e) be.e0[e] = EvaluateEdge(t.edges[e], job.tile_x0 + bx0 * 4, job.tile_y0 + by * 4);
    for (int bx = bx0; bx <= bx1; ++bx) {
      if (ClassifyBlock(be.e0, reach, be.partial)) visit(bx, by, be, clip(bx, by));
      for (int e = 0; e < 3; ++e) be.e0[e] += int64_t{t.edges[e].a} * 256 * 4;
    }
  }
}

// The plane at byte `offset` of each lane's TriangleSetup (1/w or a varying's).
struct LanePlane {
  VF c, dx, dy;
};
HWY_INLINE LanePlane GatherPlane(const std::byte* arena, VI triangle_offset, size_t offset) {
  const DF df;
  const DI di;
  const float* base = reinterpret_cast<const float*>(arena);
  const VI at = hn::Add(triangle_offset, hn::Set(di, static_cast<int32_t>(offset)));
  return {hn::GatherOffset(df, base, at), hn::GatherOffset(df, base, hn::Add(at, hn::Set(di, 4))),
          hn::GatherOffset(df, base, hn::Add(at, hn::Set(di, 8)))};
}
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
// What pass 2 reads of each lane's triangle record (min_x, min_y through the last varying plane) is
// one run of floats; on AVX-512 each lane loads its run 16 floats at a time and a 16x16 transpose
// gives a vector per float, instead of a 16-element gather per float (41 of them for 12 varyings).
constexpr size_t kRunStart = offsetof(TriangleSetup, min_x);
constexpr size_t kRunMinXy = 0;  // min_x, min_y: int16 halves of one word
constexpr size_t kRunInvW = (offsetof(TriangleSetup, inv_w) - kRunStart) / sizeof(float);
constexpr size_t kRunPlanes = (sizeof(TriangleSetup) - kRunStart) / sizeof(float);
static_assert(offsetof(TriangleSetup, min_y) == kRunStart + 2 && kRunStart % sizeof(float) == 0);
constexpr size_t kRunFloats = (kRunPlanes + 3 * kMaxVaryings + 15) / 16 * 16;  // whole blocks
static_assert(kArenaReadPadding >= 16 * sizeof(float), "a block's load may pass the last record's end");

// out[k] = lane k of each row: 64 in-lane and cross-lane shuffles.
HWY_INLINE void Transpose16(const __m512 (&rows)[16], __m512* out) {
  __m512 a[16], b[16];
  for (int m = 0; m < 8; ++m) {  // a[2m], a[2m + 1]: rows 2m, 2m + 1 interleaved (elements 4q..4q+1, 4q+2..4q+3)
    a[2 * m] = _mm512_unpacklo_ps(rows[2 * m], rows[2 * m + 1]);
    a[2 * m + 1] = _mm512_unpackhi_ps(rows[2 * m], rows[2 * m + 1]);
  }
  for (int p = 0; p < 4; ++p) {  // b[4p + e], part q: element 4q + e of rows 4p .. 4p + 3
    const __m512d lo = _mm512_castps_pd(a[4 * p]), lo2 = _mm512_castps_pd(a[4 * p + 2]);
    const __m512d hi = _mm512_castps_pd(a[4 * p + 1]), hi2 = _mm512_castps_pd(a[4 * p + 3]);
    b[4 * p] = _mm512_castpd_ps(_mm512_unpacklo_pd(lo, lo2));
    b[4 * p + 1] = _mm512_castpd_ps(_mm512_unpackhi_pd(lo, lo2));
    b[4 * p + 2] = _mm512_castpd_ps(_mm512_unpacklo_pd(hi, hi2));
    b[4 * p + 3] = _mm512_castpd_ps(_mm512_unpackhi_pd(hi, hi2));
  }
  for (int e = 0; e < 4; ++e) {  // element 4q + e: part q of b[e], b[4 + e], b[8 + e], b[12 + e]
    const __m512 c_lo = _mm512_shuffle_f32x4(b[e], b[4 + e], _MM_SHUFFLE(1, 0, 1, 0));
    const __m512 c_hi = _mm512_shuffle_f32x4(b[e], b[4 + e], _MM_SHUFFLE(3, 2, 3, 2));
    const __m512 d_lo = _mm512_shuffle_f32x4(b[8 + e], b[12 + e], _MM_SHUFFLE(1, 0, 1, 0));
    const __m512 d_hi = _mm512_shuffle_f32x4(b[8 + e], b[12 + e], _MM_SHUFFLE(3, 2, 3, 2));
    out[e] = _mm512_shuffle_f32x4(c_lo, d_lo, _MM_SHUFFLE(2, 0, 2, 0));
    out[4 + e] = _mm512_shuffle_f32x4(c_lo, d_lo, _MM_SHUFFLE(3, 1, 3, 1));
    out[8 + e] = _mm512_shuffle_f32x4(c_hi, d_hi, _MM_SHUFFLE(2, 0, 2, 0));
    out[12 + e] = _mm512_shuffle_f32x4(c_hi, d_hi, _MM_SHUFFLE(3, 1, 3, 1));
  }
}

// run[k] = float k of each lane's run, for k < kRunPlanes + 3 * varying_count.
HWY_INLINE void LoadRuns(const std::byte* arena, VI triangle_offset, int varying_count, VF* run) {
  alignas(64) int32_t at[16];
  hn::Store(triangle_offset, DI(), at);
  const size_t blocks = (kRunPlanes + 3 * static_cast<size_t>(varying_count) + 15) / 16;
  for (size_t block = 0; block < blocks; ++block) {
    __m512 rows[16];
    for (int i = 0; i < 16; ++i) {
      rows[i] = _mm512_loadu_ps(reinterpret_cast<const float*>(arena + at[i] + kRunStart) + 16 * block);
    }
    __m512 columns[16];
    Transpose16(rows, columns);
    for (int k = 0; k < 16; ++k) run[16 * block + k] = VF{columns[k]};
  }
}
#endif

// The same operations as Fragments::Varying and RasterizeTile's 1/w, lane by lane.
HWY_INLINE VF PlaneAt(const LanePlane& p, VF rel_x, VF rel_y) { return hn::MulAdd(p.dy, rel_y, hn::MulAdd(p.dx, rel_x, p.c)); }
HWY_INLINE VF WAt(const LanePlane& inv_w, VF rel_x, VF rel_y) { return hn::Div(hn::Set(DF(), 1.0f), PlaneAt(inv_w, rel_x, rel_y)); }

// Pass 2 for the n pixels at tile offsets `pixels` with owners `owners` (a short batch repeats its
// first pixel: the repeats compute and store the same values).
template <class Functor>
HWY_INLINE void ShadeOwnedPixels(const Functor& functor, const TileShadeJob& job, const int32_t* pixels,
                                 const int32_t* owners, int varying_count) {
  const DF df;
  const DI di;
  const VI pixel = hn::Load(di, pixels);
  const VI triangle = hn::GatherIndex(di, reinterpret_cast<const int32_t*>(job.triangles), hn::Load(di, owners));
  // Pixel offset = block * 16 + lane (frame_buffer.h); lane bits are x0, y0, x1, y1 (kBlockLaneX/Y).
  static_assert(kQuadBlocksPerTileSide == 16);
  const VI block = hn::ShiftRight<4>(pixel), lane = hn::And(pixel, hn::Set(di, 15));
  const VI one = hn::Set(di, 1), two = hn::Set(di, 2);
  const VI x = hn::Add(hn::Set(di, job.tile_x0),
                       hn::Add(hn::ShiftLeft<2>(hn::And(block, hn::Set(di, 15))),
                               hn::Or(hn::And(lane, one), hn::And(hn::ShiftRight<1>(lane), two))));
  const VI y = hn::Add(hn::Set(di, job.tile_y0),
                       hn::Add(hn::ShiftLeft<2>(hn::ShiftRight<4>(block)),
                               hn::Or(hn::And(hn::ShiftRight<1>(lane), one), hn::And(hn::ShiftRight<2>(lane), two))));
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
  VF run[kRunFloats];
  LoadRuns(job.arena, triangle, varying_count, run);
  const auto plane = [&](size_t first) { return LanePlane{run[first], run[first + 1], run[first + 2]}; };
  const VI min_xy = hn::BitCast(di, run[kRunMinXy]);
  const LanePlane inv_w = plane(kRunInvW);
  const auto varying_plane = [&](int k) { return plane(kRunPlanes + 3 * static_cast<size_t>(k)); };
#else
  const VI min_xy = hn::GatherOffset(di, reinterpret_cast<const int32_t*>(job.arena),
                                     hn::Add(triangle, hn::Set(di, static_cast<int32_t>(offsetof(TriangleSetup, min_x)))));
  static_assert(offsetof(TriangleSetup, min_y) == offsetof(TriangleSetup, min_x) + 2);
  const LanePlane inv_w = GatherPlane(job.arena, triangle, offsetof(TriangleSetup, inv_w));
  const auto varying_plane = [&](int k) {
    return GatherPlane(job.arena, triangle, sizeof(TriangleSetup) + sizeof(Plane) * static_cast<size_t>(k));
  };
#endif
  const VI min_x = hn::ShiftRight<16>(hn::ShiftLeft<16>(min_xy)), min_y = hn::ShiftRight<16>(min_xy);
  const auto rel = [&](VI at, VI from) { return hn::ConvertTo(df, hn::Sub(at, from)); };

  Fragments in;
  in.rel_x = rel(x, min_x), in.rel_y = rel(y, min_y);
  in.x = hn::Add(hn::ConvertTo(df, x), hn::Set(df, 0.5f));
  in.y = hn::Add(hn::ConvertTo(df, y), hn::Set(df, 0.5f));
  in.depth = hn::GatherIndex(df, job.depth, pixel);  // the owner's, written by pass 1
  in.w = WAt(inv_w, in.rel_x, in.rel_y);
  in.active = hn::FirstN(df, hn::Lanes(df));
  in.planes = nullptr;
  VF varyings[kMaxVaryings];
  LanePlane differentiated[2];
  for (int k = 0; k < varying_count; ++k) {
    const LanePlane p = varying_plane(k);
    varyings[k] = hn::Mul(PlaneAt(p, in.rel_x, in.rel_y), in.w);
    if (k == Functor::kDerivativeVarying || k == Functor::kDerivativeVarying + 1) {
      differentiated[k - Functor::kDerivativeVarying] = p;
    }
  }
  in.varyings = varyings;

  // The quad's top-left, top-right and bottom-left pixels, where Ddx and Ddy read the quad.
  const VI left = hn::AndNot(one, x), top = hn::AndNot(one, y);
  const VF left_x = rel(left, min_x), right_x = rel(hn::Add(left, one), min_x);
  const VF top_y = rel(top, min_y), bottom_y = rel(hn::Add(top, one), min_y);
  const VF w_tl = WAt(inv_w, left_x, top_y), w_tr = WAt(inv_w, right_x, top_y), w_bl = WAt(inv_w, left_x, bottom_y);
  VF derivatives[4];
  for (int j = 0; j < 2; ++j) {
    const LanePlane& p = differentiated[j];
    VF tl = hn::Mul(PlaneAt(p, left_x, top_y), w_tl);
    VF tr = hn::Mul(PlaneAt(p, right_x, top_y), w_tr);
    VF bl = hn::Mul(PlaneAt(p, left_x, bottom_y), w_bl);
    // Opaque to the optimiser: fused into the subtractions (FMA contraction), the products would
    // round once less than the quad's lane values that RasterizeTile's Ddx and Ddy subtract.
    asm("" : "+v"(tl.raw), "+v"(tr.raw), "+v"(bl.raw));
    derivatives[j] = hn::Sub(tr, tl);
    derivatives[2 + j] = hn::Sub(bl, tl);
  }
  in.quad_derivatives = derivatives;

  FragmentOutput out;
  out.keep = in.active;
  functor(in, out);
  const BatchWrite w = ResultOf<Functor>(job, in, out, in.depth);
  if (!job.state.color_write) return;
  if (job.rgba8) {
    hn::ScatterIndex(w.Words(), DU(), job.rgba8, pixel);
    return;
  }
  for (int c = 0; c < 4; ++c) hn::ScatterIndex(w.channels[c], df, job.color + static_cast<size_t>(c) * kPixelsPerTile, pixel);
}

template <class Functor, class PixelFunctor>
void RasterizeTileVisibleFirst(const TileShadeJob& job) {
  if (job.triangle_count == 0 || !job.state.depth_test || !job.state.depth_write || Functor::kWritesDepth ||
      !FunctorFor<Functor>(job).ShadesPixelsAlone() || !SmallTriangles(job) ||
      reinterpret_cast<const TriangleSetup*>(job.arena + job.triangles[0])->varying_count < Functor::kDerivativeVarying + 2) {
    RasterizeTile<Functor>(job);
    return;
  }
  const PixelFunctor functor = FunctorFor<PixelFunctor>(job);
  Owners owners;
  const int varying_count = reinterpret_cast<const TriangleSetup*>(job.arena + job.triangles[0])->varying_count;
  const size_t record_bytes = TriangleSetupBytes(varying_count);
  for (size_t i = 0; i < job.triangle_count; ++i) {
    const auto& t = *reinterpret_cast<const TriangleSetup*>(job.arena + job.triangles[i]);
    if (i + kPrefetchedAhead < job.triangle_count) {
      const std::byte* ahead = job.arena + job.triangles[i + kPrefetchedAhead];
      for (size_t line = 0; line < record_bytes; line += 64) __builtin_prefetch(ahead + line);
    }
    if (t.covered_centres != 0) {
      MarkCoveredCentres(job, t, static_cast<uint32_t>(i), owners);
      continue;
    }
    const LaneSteps steps = LaneStepsOf(t);
    ForEachBlockOfBox(job, t, [&](int bx, int by, const BlockEdges& be, bool clip) __attribute__((always_inline)) {
      MarkVisible(job, t, static_cast<uint32_t>(i), bx, by, be, clip, steps, owners);
    });
  }

  const DI di;
  const size_t n = hn::Lanes(di);
  // Owned pixels queue up here until a batch is full; CompressStore may write a whole vector.
  alignas(64) int32_t pixels[2 * hn::MaxLanes(di)], owner_of[2 * hn::MaxLanes(di)];
  size_t queued = 0;
  for (int word = 0; word < kBlocksPerTile / 64; ++word) {
    for (uint64_t bits = owners.touched[word]; bits != 0; bits &= bits - 1) {
      const int block = word * 64 + __builtin_ctzll(bits);
      for (size_t i = 0; i < 16; i += n) {
        const size_t offset = static_cast<size_t>(block) * 16 + i;
        const VI owner = hn::Load(di, reinterpret_cast<const int32_t*>(owners.of_pixel + offset));
        const auto owned = hn::Ne(owner, hn::Set(di, kNoOwner));
        hn::CompressStore(owner, owned, di, owner_of + queued);
        queued += hn::CompressStore(hn::Add(hn::Iota(di, 0), hn::Set(di, static_cast<int32_t>(offset))), owned, di,
                                    pixels + queued);
        if (queued < n) continue;
        ShadeOwnedPixels(functor, job, pixels, owner_of, varying_count);
        queued -= n;
        // The rest moves down a whole vector at a time (a loop over it ran 0 to n - 1 times).
        hn::Store(hn::Load(di, pixels + n), di, pixels);
        hn::Store(hn::Load(di, owner_of + n), di, owner_of);
      }
    }
  }
  if (queued == 0) return;
  for (size_t q = queued; q < n; ++q) pixels[q] = pixels[0], owner_of[q] = owner_of[0];
  ShadeOwnedPixels(functor, job, pixels, owner_of, varying_count);
}

#endif  // HWY_TARGET != HWY_SCALAR

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#endif  // include guard
