// Tile rasterizer, instantiated per fragment functor and per SIMD target: walks the triangles binned
// to one tile, classifies 16x16 then 4x4 blocks against the three edges (trivial reject / accept),
// computes exact per-pixel coverage of partial blocks in SIMD (small triangles: of strips of 4x4
// blocks, one lane per quad, strip_coverage-inl.h), runs the early depth test, calls the functor on
// batches of 2x2 quads and writes depth and colour (or a debug view). Never allocates.
//
// Functor contract (statically bound, inlined):
//   struct F {
//     static constexpr bool kWritesDepth = false;  // true: depth test after the functor, on out.depth
//     explicit F(const void* params);  // or F(const void* params, OutputChannel output): the
//                                       // frame's output, to leave out what only debug views read
//     void operator()(const Fragments& in, FragmentOutput& out) const;
//   };
// Functors read varyings through Fragments::Varying only. Partly covered batches are packed quad by
// quad into full ones (BatchShader::Pack: small triangles cover few quads of a 4x4 block; a packed
// batch takes quads of successive triangles, with their varyings interpolated), shaded once and
// written back per quad. A functor may also shade several batches at once (relief-exact
// interleaves the traversals of two): it declares
//     static constexpr size_t kGroupBatches = G;
//     void ShadeGroup(FragmentBatch* const* batches, size_t count) const;  // count <= G
// and the tile raster collects up to G batches (full or packed), shades them, then writes them.
// What is collected takes a new batch only if they share no pixel (batches of one triangle never
// do; a bit per pixel of the tile records the collected ones); otherwise it is shaded and written
// first, before the new batch's early depth test reads the depth buffer. Either way the frame is
// the one batches shaded in order would give.
#if defined(KNURL_RASTERIZER_TILE_RASTER_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef KNURL_RASTERIZER_TILE_RASTER_INL_H_
#undef KNURL_RASTERIZER_TILE_RASTER_INL_H_
#else
#define KNURL_RASTERIZER_TILE_RASTER_INL_H_
#endif

#include <algorithm>
#include <cstdint>
#include <type_traits>

#include <hwy/highway.h>

#include "rasterizer/fragments-inl.h"
#include "rasterizer/renderer.h"
#include "rasterizer/strip_coverage-inl.h"
#include "rasterizer/triangle_setup.h"
#include "rasterizer/unorm8_words-inl.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {

#if HWY_TARGET != HWY_SCALAR

// Pixel offsets of the 16 lanes of a 4x4 block, quad-major (frame_buffer.h's swizzle).
alignas(64) inline constexpr int32_t kBlockLaneX[16] = {0, 1, 0, 1, 2, 3, 2, 3, 0, 1, 0, 1, 2, 3, 2, 3};
alignas(64) inline constexpr int32_t kBlockLaneY[16] = {0, 0, 1, 1, 0, 0, 1, 1, 2, 2, 3, 3, 2, 2, 3, 3};

// The edges' reach over an SxS pixel block: over the block's pixel centres edge i lies in
// [E0 + lo[i], E0 + hi[i]], E0 its value at the block's first pixel. Worked out once per triangle
// and tile: GCC cannot keep the triangle's edges in registers across the shading's stores.
struct BlockReach {
  int64_t lo[3], hi[3];
};
HWY_INLINE BlockReach ReachOver(const TriangleSetup& t, int size) {
  const int64_t span = int64_t{256} * (size - 1);
  BlockReach r;
  for (int i = 0; i < 3; ++i) {
    const int64_t a = t.edges[i].a, b = t.edges[i].b;
    r.hi[i] = (std::max<int64_t>(a, 0) + std::max<int64_t>(b, 0)) * span;
    r.lo[i] = (std::min<int64_t>(a, 0) + std::min<int64_t>(b, 0)) * span;
  }
  return r;
}

// Whether a block with edge values e0 at its first pixel may hold a covered pixel (no edge has it
// wholly outside); `partial` bit i: edge i crosses it. One branch for the outcome: the sign of the
// three maxima's OR is set iff one of them is negative.
HWY_INLINE bool ClassifyBlock(const int64_t (&e0)[3], const BlockReach& r, uint8_t& partial) {
  partial = static_cast<uint8_t>(int{e0[0] + r.lo[0] < 0} | int{e0[1] + r.lo[1] < 0} << 1 |
                                 int{e0[2] + r.lo[2] < 0} << 2);
  return ((e0[0] + r.hi[0]) | (e0[1] + r.hi[1]) | (e0[2] + r.hi[2])) >= 0;
}

struct BlockEdges {
  int64_t e0[3];      // edge values at the block's first pixel
  uint8_t partial;    // bit i: edge i crosses the block
};

// Edge e's step from a 4x4 block's first pixel to the lanes of batch `batch`, in int32.
HWY_INLINE VI Int32LaneStep(const EdgeFunction& e, size_t batch) {
  const DI di;
  const size_t n = hn::Lanes(di);
  const VI lx = hn::Load(di, kBlockLaneX + batch * n);
  const VI ly = hn::Load(di, kBlockLaneY + batch * n);
  return hn::Add(hn::Mul(lx, hn::Set(di, e.a * 256)), hn::Mul(ly, hn::Set(di, e.b * 256)));
}

// The lanes an edge covers, from its value e0 at the block's first pixel and its lanes' steps.
// Exact in int32 where the edge crosses the block: |E| < 768 (|a| + |b|) < 2^30 there.
HWY_INLINE MF Int32EdgeCovers(int64_t e0, VI step) {
  const DF df;
  const DI di;
  return hn::RebindMask(df, hn::Gt(hn::Add(hn::Set(di, static_cast<int32_t>(e0)), step), hn::Set(di, -1)));
}

// Coverage of the lanes of batch `batch` (lanes batch*N .. batch*N+N-1 of the 4x4 block).
HWY_INLINE MF BatchCoverage(const TriangleSetup& t, const BlockEdges& be, size_t batch) {
  const DF df;
  const size_t n = hn::Lanes(df);
  MF cover = hn::FirstN(df, n);
  for (int i = 0; i < 3; ++i) {
    if (!(be.partial & (1 << i))) continue;
    const EdgeFunction& e = t.edges[i];
    if (t.int32_edges & (1 << i)) {
      cover = hn::And(cover, Int32EdgeCovers(be.e0[i], Int32LaneStep(e, batch)));
    } else {
      uint8_t bits[8] = {};
      for (size_t lane = 0; lane < n; ++lane) {
        const int64_t value = be.e0[i] + int64_t{e.a} * 256 * kBlockLaneX[batch * n + lane] +
                              int64_t{e.b} * 256 * kBlockLaneY[batch * n + lane];
        if (value >= 0) bits[lane / 8] |= static_cast<uint8_t>(1u << (lane % 8));
      }
      cover = hn::And(cover, hn::LoadMaskBits(df, bits));
    }
  }
  return cover;
}

template <class Functor>
constexpr size_t GroupBatchesOf() {
  if constexpr (requires { Functor::kGroupBatches; }) {
    return Functor::kGroupBatches;
  } else {
    return 1;
  }
}

// The job's functor, given the frame's output channel where it takes one.
template <class Functor>
HWY_INLINE Functor FunctorFor(const TileShadeJob& job) {
  if constexpr (std::is_constructible_v<Functor, const void*, OutputChannel>) {
    return Functor(job.params, job.output);
  } else {
    return Functor(job.params);
  }
}

// What a shaded batch writes: the write mask (after the late depth test), depth and colour.
struct BatchWrite {
  MF write;
  VF depth;
  VF channels[4];
  // The channels as the tile's RGBA8 words (TileShadeJob::rgba8).
  HWY_INLINE VU Words() const { return Rgba8Words(DF(), channels[0], channels[1], channels[2], channels[3]); }
};

template <class Functor>
HWY_INLINE BatchWrite ResultOf(const TileShadeJob& job, const Fragments& in, const FragmentOutput& out, VF old_depth) {
  const DF df;
  BatchWrite w;
  w.write = hn::And(in.active, out.keep);
  w.depth = in.depth;
  if constexpr (Functor::kWritesDepth) {
    w.depth = out.depth;
    if (job.state.depth_test) w.write = hn::And(w.write, hn::Lt(w.depth, old_depth));
  }
  switch (job.output) {
    case OutputChannel::kColor:
      w.channels[0] = out.r, w.channels[1] = out.g, w.channels[2] = out.b, w.channels[3] = out.a;
      break;
    case OutputChannel::kDepth:
      w.channels[0] = w.channels[1] = w.channels[2] = w.depth, w.channels[3] = hn::Set(df, 1.0f);
      break;
    case OutputChannel::kNormal:
      w.channels[0] = out.nx, w.channels[1] = out.ny, w.channels[2] = out.nz, w.channels[3] = hn::Set(df, 1.0f);
      break;
    case OutputChannel::kUv:
      w.channels[0] = out.u, w.channels[1] = out.v, w.channels[2] = hn::Zero(df), w.channels[3] = hn::Set(df, 1.0f);
      break;
  }
  return w;
}

// Stores the lanes of v under `mask` to a tile buffer no other thread touches while this tile is
// shaded. AVX-512's masked store is one instruction; AVX2's (vmaskmovps) is microcoded on AMD Zen,
// where the four colour planes' and the depth's masked stores were two fifths of bench-wall T's
// tile raster (perf, Zen 3): below AVX-512 the other lanes are read and stored back unchanged.
template <class D>
HWY_INLINE void StoreToTile(hn::Vec<D> v, hn::Mask<D> mask, D d, hn::TFromD<D>* HWY_RESTRICT p) {
#if HWY_ARCH_X86 && HWY_TARGET > HWY_AVX3
  hn::StoreU(hn::IfThenElse(mask, v, hn::LoadU(d, p)), d, p);
#else
  hn::BlendedStore(v, mask, d, p);
#endif
}

// Depth test and writes of one shaded batch, to the batch's own pixels.
template <class Functor>
HWY_INLINE void WriteBatch(const TileShadeJob& job, const Fragments& in, const FragmentOutput& out, VF old_depth,
                           size_t pixel_offset) {
  const DF df;
  const BatchWrite w = ResultOf<Functor>(job, in, out, old_depth);
  if (hn::AllFalse(df, w.write)) return;
  if (job.state.depth_write) StoreToTile(w.depth, w.write, df, job.depth + pixel_offset);
  if (!job.state.color_write) return;
  if (job.rgba8) {
    StoreToTile(w.Words(), hn::RebindMask(DU(), w.write), DU(), job.rgba8 + pixel_offset);
    return;
  }
  for (int c = 0; c < 4; ++c) {
    float* ptr = job.color + static_cast<size_t>(c) * kPixelsPerTile + pixel_offset;
    StoreToTile(w.channels[c], w.write, df, ptr);
  }
}

// The same for a packed batch whose quad q goes to pixel offset quad_offset[q].
template <class Functor>
HWY_INLINE void WriteQuads(const TileShadeJob& job, const Fragments& in, const FragmentOutput& out, VF old_depth,
                           const size_t* quad_offset, size_t quads) {
  const DF df;
  const BatchWrite w = ResultOf<Functor>(job, in, out, old_depth);
  if (hn::AllFalse(df, w.write)) return;
  const uint32_t write_lanes = LaneBitsOf(df, w.write);
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
  // Each quad's 128 bits straight from the register, under its four bits of the write mask (a
  // masked store of no lane writes nothing), instead of through a store and reloads.
  const __mmask8 quad_mask[4] = {static_cast<__mmask8>(write_lanes & 0xFu), static_cast<__mmask8>((write_lanes >> 4) & 0xFu),
                                 static_cast<__mmask8>((write_lanes >> 8) & 0xFu), static_cast<__mmask8>(write_lanes >> 12)};
  const auto store = [&](auto lanes, auto* base) {  // float or word lanes
    const __m512 v = hn::BitCast(df, lanes).raw;
    _mm_mask_storeu_ps(base + quad_offset[0], quad_mask[0], _mm512_castps512_ps128(v));
    if (quads > 1) _mm_mask_storeu_ps(base + quad_offset[1], quad_mask[1], _mm512_extractf32x4_ps(v, 1));
    if (quads > 2) _mm_mask_storeu_ps(base + quad_offset[2], quad_mask[2], _mm512_extractf32x4_ps(v, 2));
    if (quads > 3) _mm_mask_storeu_ps(base + quad_offset[3], quad_mask[3], _mm512_extractf32x4_ps(v, 3));
  };
#else
  const auto store = [&](auto v, auto* base) {  // float or word lanes
    using T = std::remove_pointer_t<decltype(base)>;
    const hn::Rebind<T, DF> d;
    const hn::CappedTag<T, 4> dq;
    alignas(64) T lanes[hn::MaxLanes(DF())];
    hn::Store(v, d, lanes);
    for (size_t q = 0; q < quads; ++q) {
      const uint8_t quad_bits = static_cast<uint8_t>((write_lanes >> (4 * q)) & 0xFu);
      if (quad_bits == 0) continue;
      StoreToTile(hn::Load(dq, lanes + 4 * q), hn::LoadMaskBits(dq, &quad_bits), dq, base + quad_offset[q]);
    }
  };
#endif
  if (job.state.depth_write) store(w.depth, job.depth);
  if (!job.state.color_write) return;
  if (job.rgba8) {
    store(w.Words(), job.rgba8);
    return;
  }
  for (int c = 0; c < 4; ++c) store(w.channels[c], job.color + static_cast<size_t>(c) * kPixelsPerTile);
}

// Window depth at the lanes (pixel centre minus the triangle's reference point), of any vector
// size: one lane rounds as every lane of a full vector does.
template <class D = DF>
HWY_INLINE hn::Vec<D> DepthAt(const TriangleSetup& t, hn::Vec<D> rel_x, hn::Vec<D> rel_y) {
  const D df;
  const hn::Vec<D> depth = hn::MulAdd(hn::Set(df, t.depth.dy), rel_y, hn::MulAdd(hn::Set(df, t.depth.dx), rel_x, hn::Set(df, t.depth.c)));
  // GL clamps window z to the depth range: the float plane of a hostile sliver (w from 1e-7 to
  // 1e37 across it) can extrapolate far outside [0, 1] at a pixel centre, and such a fragment
  // must neither vanish nor draw over everything.
  return hn::Min(hn::Max(depth, hn::Zero(df)), hn::Set(df, 1.0f));
}

// Clip-space w at the lanes, from the triangle's 1/w plane.
HWY_INLINE VF ClipWAt(const TriangleSetup& t, VF rel_x, VF rel_y) {
  const DF df;
  const VF inv_w = hn::MulAdd(hn::Set(df, t.inv_w.dy), rel_y, hn::MulAdd(hn::Set(df, t.inv_w.dx), rel_x, hn::Set(df, t.inv_w.c)));
  return hn::Div(hn::Set(df, 1.0f), inv_w);
}

// Shades batches as they come: full ones at once, the partly covered quads of triangles packed
// into full batches, and, for functors that take groups, up to kGroupBatches of those at a time
// (see the header).
template <class Functor>
class BatchShader {
 public:
  BatchShader(const Functor& functor, const TileShadeJob& job) : functor_(functor), job_(job) {
    for (size_t i = 0; i < kSlots; ++i) order_[i] = &slots_[i];
  }

  // Called before the batch at `pixel_offset` with coverage `cover` reads the depth buffer: what
  // is collected must be written first if it holds one of its pixels. Such pixels come from
  // overlapping triangles only, so everything is written then.
  HWY_INLINE void BeforeDepthTest(size_t pixel_offset, MF cover) {
    if (marked_ && (CollectedFrom(pixel_offset) & LaneBitsOf(DF(), cover)) != 0) WriteCollected();
  }

  // The same for a strip's covered quads. One test of the strip's pixels against the collected
  // ones: comparing each pending batch's quads with the strip's had cost a twentieth of
  // bench-sphere T's frame (without any test, 0.95x); this test, 0.977x.
  HWY_INLINE void BeforeStripDepthTest(const StripQuads& s) {
    if (marked_ && (CollectedFrom(s.first_pixel) & s.pixel_bits) != 0) WriteCollected();
  }

  // Where the next batch's fragments are built, after BeforeDepthTest: for functors that group, the
  // group's next place itself, so a batch that joins the group is not copied there (perf put a
  // seventh of bench-wall T's tile raster on the copy). A packed batch may have left its varyings
  // there, so they are reset; and packing a part-covered batch may move a packed batch into that
  // place, so such a batch is packed from a copy (Submit).
  HWY_INLINE Fragments& NextFragments() {
    if constexpr (kGroup > 1) {
      Fragments& in = order_[count_]->batch.in;
      in.varyings = nullptr, in.quad_derivatives = nullptr;
      return in;
    } else {
      return next_in_;
    }
  }

  // `varying_count`: how many varyings the batch's triangle has (they are interpolated when its
  // quads are packed).
  HWY_INLINE void Submit(const Fragments& in, VF old_depth, size_t pixel_offset, int varying_count) {
    const uint32_t lanes = LaneBitsOf(DF(), in.active);
    // A full batch needs no packing (batches of a triangle commute), nor does a one-quad batch.
    const uint32_t quads = lanes == kAllLanes ? kAllQuads : QuadsOf(lanes);
    if (kQuads == 1 || quads == kAllQuads) {
      if constexpr (kGroup == 1) {
        ShadeAlone(in, Pending{.old_depth = old_depth, .lanes = lanes, .quads = 0, .quad_offset = {pixel_offset}});
      } else {
        // Field by field: a whole Pending built apart and copied in was read back across its
        // stores (a failed store forwarding, a third of bench-wall T's tile raster).
        Slot& next = *order_[count_];
        Pending& where = next.where;
        where.old_depth = old_depth, where.lanes = lanes, where.quads = 0, where.quad_offset[0] = pixel_offset;
        if (&in != &next.batch.in) next.batch.in = in;
        JoinGroup();
      }
    } else if (kGroup > 1 && &in == &order_[count_]->batch.in) {
      next_in_ = in;
      Pack(next_in_, old_depth, pixel_offset, lanes, quads, varying_count);
    } else {
      Pack(in, old_depth, pixel_offset, lanes, quads, varying_count);
    }
  }

  // The covered quads of a strip of triangle t (ShadeInStrips) go straight into packed batches, in
  // lane order, with the early depth test there; quads of the triangle no pixel of which passes it
  // still take their place in the batch.
  HWY_INLINE void PackStrip(const TriangleSetup& t, const StripQuads& s) {
    if constexpr (kQuads > 1) {
      BeforeStripDepthTest(s);
      const DF df;
      const DI di;
      const VI lane = hn::Iota(di, 0), lane_quad = hn::ShiftRight<2>(lane);
      const VI pixel_x = hn::And(lane, hn::Set(di, 1)), pixel_y = hn::And(hn::ShiftRight<1>(lane), hn::Set(di, 1));
      const VI pixel_bit = hn::Shl(hn::Set(di, 1), hn::And(lane, hn::Set(di, 3)));
      const VF to_rel_x = hn::Set(df, static_cast<float>(job_.tile_x0 - t.min_x));
      const VF to_rel_y = hn::Set(df, static_cast<float>(job_.tile_y0 - t.min_y));
      const VF to_centre_x = hn::Set(df, static_cast<float>(job_.tile_x0) + 0.5f);
      const VF to_centre_y = hn::Set(df, static_cast<float>(job_.tile_y0) + 0.5f);
      const bool early_depth = job_.state.depth_test && !Functor::kWritesDepth;
      for (size_t taken = 0; taken < s.count;) {
        Slot& packed = PackedSlot();
        Fragments& packed_in = packed.batch.in;
        Pending& where = packed.where;
        const size_t first = where.quads;
        const size_t count = std::min(kQuads - first, s.count - taken);
        if (first == 0) {  // a new batch, on the triangle's planes
          packed_in.planes = t.VaryingPlanes(), packed_in.varyings = nullptr, packed_in.quad_derivatives = nullptr;
          packed_in.active = hn::FirstN(df, 0);
          where.lanes = 0;
        }
        // Lanes of quads first .. first + count - 1 take strip quads taken .. taken + count - 1.
        const MF into = hn::RebindMask(df, hn::AndNot(hn::Lt(lane_quad, hn::Set(di, static_cast<int32_t>(first))),
                                                      hn::Lt(lane_quad, hn::Set(di, static_cast<int32_t>(first + count)))));
        const VI source = hn::And(hn::Add(lane_quad, hn::Set(di, static_cast<int32_t>(taken - first))),
                                  hn::Set(di, static_cast<int32_t>(hn::Lanes(di) - 1)));
        const auto from = hn::IndicesFromVec(di, source);
        const VF x = hn::ConvertTo(df, hn::Add(hn::TableLookupLanes(s.x, from), pixel_x));
        const VF y = hn::ConvertTo(df, hn::Add(hn::TableLookupLanes(s.y, from), pixel_y));
        const VI offset = hn::IfThenElseZero(hn::RebindMask(di, into),
                                             hn::Add(hn::TableLookupLanes(s.offset, from), hn::And(lane, hn::Set(di, 3))));
        const MF cover = hn::And(into, hn::RebindMask(df, hn::TestBit(hn::TableLookupLanes(s.pixels, from), pixel_bit)));
        Fragments in;
        in.rel_x = hn::Add(x, to_rel_x), in.rel_y = hn::Add(y, to_rel_y);
        in.depth = DepthAt(t, in.rel_x, in.rel_y);
        const VF old_depth = StripOldDepth(s, taken, first, count, offset);
        in.active = early_depth ? hn::And(cover, hn::Lt(in.depth, old_depth)) : cover;
        in.w = ClipWAt(t, in.rel_x, in.rel_y);
        const auto take = [&](VF packed, VF source_lanes) { return hn::IfThenElse(into, source_lanes, packed); };
        packed_in.x = take(packed_in.x, hn::Add(x, to_centre_x)), packed_in.y = take(packed_in.y, hn::Add(y, to_centre_y));
        packed_in.depth = take(packed_in.depth, in.depth), packed_in.w = take(packed_in.w, in.w);
        packed_in.rel_x = take(packed_in.rel_x, in.rel_x), packed_in.rel_y = take(packed_in.rel_y, in.rel_y);
        where.old_depth = take(where.old_depth, old_depth);
        packed_in.active = hn::Or(packed_in.active, in.active);
        if (packed_in.varyings) {  // the batch holds an earlier triangle's quads
          in.planes = t.VaryingPlanes();
          for (int k = 0; k < t.varying_count; ++k) packed.varyings[k] = take(packed.varyings[k], in.Varying(k));
        }
        where.lanes |= LaneBitsOf(DF(), in.active);
        for (size_t q = 0; q < count; ++q) where.quad_offset[first + q] = static_cast<size_t>(s.offsets[taken + q]);
        where.quads = first + count;
        taken += count;
        if (where.quads == kQuads) ShadePacked();
      }
    }
  }

  // The depth buffer under lanes of quads first .. first + count - 1, which take strip quads taken
  // on (`offset`: each lane's pixel, 0 in the other lanes). On AVX-512 each quad's four depths are
  // one 128-bit load into its lanes: the 16-lane gather had been 9 % of bench-sphere T's tile raster.
  HWY_INLINE VF StripOldDepth(const StripQuads& s, size_t taken, size_t first, size_t count, VI offset) const {
#if HWY_TARGET <= HWY_AVX3
    (void)offset;
    __m512 depth = _mm512_setzero_ps();
    for (size_t q = 0; q < count; ++q) {
      const auto lanes = static_cast<__mmask16>(0xFu << (4 * (first + q)));
      depth = _mm512_mask_broadcast_f32x4(depth, lanes, _mm_loadu_ps(job_.depth + s.offsets[taken + q]));
    }
    return VF{depth};
#else
    (void)s, (void)taken, (void)first, (void)count;
    return hn::GatherIndex(DF(), job_.depth, offset);
#endif
  }

  // After each triangle: a part-filled packed batch still reading the triangle's planes takes its
  // varyings interpolated, to go on with the next triangle's quads instead of being shaded with
  // idle quads. That costs the interpolation of every varying once, less than a shading functor
  // spends on the idle quads (README, tile raster, measures both).
  HWY_INLINE void EndTriangle(const TriangleSetup& t) {
    MarkCollected();
    Slot& packed = PackedSlot();
    Fragments& in = packed.batch.in;
    if (packed.where.quads == 0 || in.varyings) return;
    for (int k = 0; k < t.varying_count; ++k) packed.varyings[k] = in.Varying(k);
    in.planes = nullptr, in.varyings = packed.varyings;
  }

  // Shades and writes what was collected; called at the end of the tile.
  HWY_INLINE void Flush() {
    ShadePacked();
    ShadeGroup();
  }

 private:
  static constexpr size_t kGroup = GroupBatchesOf<Functor>();
  static constexpr size_t kQuads = hn::MaxLanes(DF()) / 4;
  static constexpr uint32_t kAllQuads = (1u << kQuads) - 1;
  static constexpr uint32_t kAllLanes = (uint32_t{1} << (4 * kQuads)) - 1;

  // Where a shaded batch goes: its own pixels from quad_offset[0] on (quads == 0), or, packed,
  // quad q to quad_offset[q] for q < quads.
  struct Pending {
    VF old_depth;
    uint32_t lanes;  // bit i: lane i active
    size_t quads = 0;
    size_t quad_offset[kQuads] = {};  // in the tile even beyond `quads` (MarkPixelsOf)
  };

  // A batch's place: its fragments and the functor's output, where it is written, and the
  // varyings of a packed batch holding several triangles' quads. Places change roles (order_)
  // instead of batches being copied between them.
  struct Slot {
    FragmentBatch batch;
    Pending where;
    VF varyings[kMaxVaryings];
  };

  // Flush for the depth tests' rare shared pixel, out of line: inlined at both tests, the shading
  // and writing made the packing around them slower (bench-sphere T 1.01x).
  HWY_NOINLINE __attribute__((cold)) void WriteCollected() { Flush(); }

  // The collected pixels from tile buffer offset `first` on, bit i for pixel first + i.
  // Without branches on where `first` falls in its word: strips start at any block.
  HWY_INLINE uint64_t CollectedFrom(size_t first) const {
    const size_t word = first / 64;
    const unsigned __int128 pair = static_cast<unsigned __int128>(collected_pixels_[word + 1]) << 64 | collected_pixels_[word];
    return static_cast<uint64_t>(pair >> (first % 64));
  }
  // Sets (or clears) the bits of p's active lanes: of every place of a packed batch, without a loop
  // of 1 to kQuads steps (those beyond p.quads have no lane bits and offsets in the tile).
  template <bool kSet = true>
  HWY_INLINE void MarkPixelsOf(const Pending& p) {
    const auto mark = [&](size_t first, uint64_t lanes) {
      uint64_t& word = collected_pixels_[first / 64];
      word = kSet ? word | lanes << (first % 64) : word & ~(lanes << (first % 64));
    };
    if (p.quads == 0) {
      mark(p.quad_offset[0], p.lanes);
      return;
    }
    for (size_t q = 0; q < kQuads; ++q) mark(p.quad_offset[q], (p.lanes >> (4 * q)) & 0xFu);
  }
  // At the end of a triangle, the pixels of what stays collected, for the next triangles' tests
  // (one triangle's batches never share a pixel, so its own need no bits while it is rasterized).
  HWY_INLINE void MarkCollected() {
    const Pending& packed = PackedSlot().where;
    for (size_t i = 0; i < count_; ++i) MarkPixelsOf(order_[i]->where);
    if (packed.quads != 0) MarkPixelsOf(packed);
    marked_ = marked_ || count_ != 0 || packed.quads != 0;
  }
  // Once the group is written, only the packed batch's quads stay collected: the bits start again
  // from those, not cleared batch by batch.
  HWY_INLINE void AfterGroupWrite() {
    if (!marked_) return;
    // Vector stores: the fill compiled to `rep stos`, whose start-up cost came with every group.
    const hn::ScalableTag<uint64_t> d64;
    for (size_t i = 0; i + hn::Lanes(d64) <= kPixelsPerTile / 64; i += hn::Lanes(d64)) hn::Store(hn::Zero(d64), d64, collected_pixels_ + i);
    const Pending& packed = PackedSlot().where;
    marked_ = packed.quads != 0;
    if (marked_) MarkPixelsOf(packed);
  }

  // Bit q: some lane of quad q (lanes 4q .. 4q + 3) is active.
  static HWY_INLINE uint32_t QuadsOf(uint32_t lanes) {
    uint32_t quads = 0;
    for (size_t q = 0; q < kQuads; ++q) quads |= ((lanes >> (4 * q)) & 0xFu) ? 1u << q : 0u;
    return quads;
  }

  // Without groups: shades and writes at once.
  HWY_INLINE void ShadeAlone(const Fragments& in, const Pending& where) {
    FragmentOutput out;
    out.keep = in.active;
    functor_(in, out);
    Write(in, out, where);
    // Without groups only the packed batch is collected (whole batches are written as they come):
    // clearing its bits clears them all.
    if (where.quads != 0 && marked_) {
      MarkPixelsOf<false>(where);
      marked_ = false;
    }
  }

  // The batch in the group's next place (order_[count_]) joins the group.
  HWY_INLINE void JoinGroup() {
    FragmentBatch& b = order_[count_]->batch;
    b.out.keep = b.in.active;
    if (++count_ == kGroup) ShadeGroup();
  }

  HWY_INLINE void ShadeGroup() {
    if constexpr (kGroup > 1) {
      if (count_ == 0) return;
      FragmentBatch* group[kGroup];
      for (size_t i = 0; i < count_; ++i) group[i] = &order_[i]->batch;
      functor_.ShadeGroup(group, count_);
      for (size_t i = 0; i < count_; ++i) Write(order_[i]->batch.in, order_[i]->batch.out, order_[i]->where);
      count_ = 0;
      AfterGroupWrite();
    }
  }

  HWY_INLINE void Write(const Fragments& in, const FragmentOutput& out, const Pending& where) {
    if (where.quads == 0) {
      WriteBatch<Functor>(job_, in, out, where.old_depth, where.quad_offset[0]);
    } else {
      WriteQuads<Functor>(job_, in, out, where.old_depth, where.quad_offset, where.quads);
    }
  }

  // Small triangles cover few quads of each 4x4 block: their active quads are packed into full
  // batches (quads keep their 2x2 lanes, so derivatives are unchanged) and written back quad by
  // quad. A batch left part-filled by a triangle takes the next triangle's quads too (EndTriangle):
  // from then on its varyings are carried interpolated, and the quads joining it bring theirs.
  // The quads that fit the packed batch's free places move together, one lane permutation per
  // field for all of them (a permutation per quad and field was a third of bench-sphere's tile
  // raster); the rest start the next packed batch.
  HWY_INLINE void Pack(const Fragments& in, VF old_depth, size_t pixel_offset, uint32_t lanes, uint32_t quads,
                       int varying_count) {
    const DF df;
    const DI di;
    const VI lane = hn::Iota(di, 0), lane_quad = hn::ShiftRight<2>(lane);
    VF source_varyings[kMaxVaryings];
    bool source_interpolated = false;
    while (quads != 0) {
      Slot& packed = PackedSlot();
      Fragments& packed_in = packed.batch.in;
      Pending& where = packed.where;
      const size_t first = where.quads;
      if (first == 0) packed_in = in, where.old_depth = old_depth, where.lanes = 0;  // the triangle's planes
      // Lanes of destination quads first .. j - 1 take their source quads' lanes; the others keep
      // their own.
      VI source_lane = lane;
      size_t j = first;
      for (; quads != 0 && j < kQuads; ++j) {
        const size_t q = static_cast<size_t>(__builtin_ctz(quads));
        quads &= quads - 1;
        const auto slot = hn::Eq(lane_quad, hn::Set(di, static_cast<int32_t>(j)));
        source_lane = hn::IfThenElse(slot, hn::Add(lane, hn::Set(di, static_cast<int32_t>(4 * q) - static_cast<int32_t>(4 * j))),
                                     source_lane);
        where.lanes |= ((lanes >> (4 * q)) & 0xFu) << (4 * j);
        where.quad_offset[j] = pixel_offset + 4 * q;
      }
      const auto move = hn::IndicesFromVec(df, source_lane);
      const MF into = hn::RebindMask(df, hn::AndNot(hn::Lt(lane_quad, hn::Set(di, static_cast<int32_t>(first))),
                                                    hn::Lt(lane_quad, hn::Set(di, static_cast<int32_t>(j)))));
      const auto take = [&](VF packed, VF source) { return hn::IfThenElse(into, hn::TableLookupLanes(source, move), packed); };
      packed_in.x = take(packed_in.x, in.x), packed_in.y = take(packed_in.y, in.y);
      packed_in.depth = take(packed_in.depth, in.depth), packed_in.w = take(packed_in.w, in.w);
      packed_in.rel_x = take(packed_in.rel_x, in.rel_x), packed_in.rel_y = take(packed_in.rel_y, in.rel_y);
      where.old_depth = take(where.old_depth, old_depth);
      packed_in.active = hn::MaskFromVec(take(hn::VecFromMask(df, packed_in.active), hn::VecFromMask(df, in.active)));
      if (first == 0) packed_in.active = hn::And(packed_in.active, into);  // quads not filled yet stay off
      if (packed_in.varyings) {  // the batch holds an earlier triangle's quads
        if (!source_interpolated) {
          for (int k = 0; k < varying_count; ++k) source_varyings[k] = in.Varying(k);
          source_interpolated = true;
        }
        for (int k = 0; k < varying_count; ++k) packed.varyings[k] = take(packed.varyings[k], source_varyings[k]);
      }
      where.quads = j;
      if (j == kQuads) ShadePacked();
    }
  }

  // The packed batch is shaded; without groups at once, with them its place joins the group and the
  // group's next place becomes the packed one.
  HWY_INLINE void ShadePacked() {
    Slot& packed = PackedSlot();
    if (kQuads == 1 || packed.where.quads == 0) return;
    if constexpr (kGroup == 1) {
      ShadeAlone(packed.batch.in, packed.where);
      packed.where.quads = 0;
    } else {
      std::swap(order_[count_], order_[kGroup]);
      order_[kGroup]->where.quads = 0;
      JoinGroup();
    }
  }

  const Functor& functor_;
  const TileShadeJob& job_;
  Fragments next_in_;  // see NextFragments
  // With groups, the group's places and the packed batch's; without, the packed batch's alone (whole
  // batches are built in next_in_ and shaded at once).
  static constexpr size_t kSlots = kGroup > 1 ? kGroup + 1 : 1;
  Slot slots_[kSlots];
  HWY_INLINE Slot& PackedSlot() {
    if constexpr (kGroup == 1) {
      return slots_[0];
    } else {
      return *order_[kGroup];
    }
  }
  // order_[0 .. count_ - 1]: the group's batches; order_[count_]: where the next batch is built;
  // order_[kGroup]: the packed batch being filled.
  Slot* order_[kSlots];
  size_t count_ = 0;
  // Bit i of word w: pixel 64 w + i (tile buffer order) may belong to an active lane of the packed
  // batch or of the group, not written yet. Every such pixel that earlier triangles left collected
  // has its bit set (MarkCollected). One word more for a strip that ends past the last.
  alignas(64) uint64_t collected_pixels_[kPixelsPerTile / 64 + 1] = {};
  bool marked_ = false;  // some bit of collected_pixels_ may be set
};

// `cover` clipped to the tile's part of the viewport when `clip`, for the lanes of batch `batch` of
// the 4x4 block at pixel (px, py); false when no lane is left. lane_x, lane_y: their offsets in the
// block.
HWY_INLINE bool ClippedToTile(const TileShadeJob& job, int px, int py, size_t batch, bool clip, MF& cover, VF& lane_x,
                              VF& lane_y) {
  const DF df;
  const DI di;
  const size_t n = hn::Lanes(df);
  lane_x = hn::ConvertTo(df, hn::Load(di, kBlockLaneX + batch * n));
  lane_y = hn::ConvertTo(df, hn::Load(di, kBlockLaneY + batch * n));
  if (clip) {
    cover = hn::And(cover, hn::Lt(lane_x, hn::Set(df, static_cast<float>(job.tile_x0 + job.tile_w - px))));
    cover = hn::And(cover, hn::Lt(lane_y, hn::Set(df, static_cast<float>(job.tile_y0 + job.tile_h - py))));
  }
  return !hn::AllFalse(df, cover);
}

// The covered lanes of batch `batch` of the 4x4 block at pixel (px, py), clipped to the tile's
// part of the viewport when `clip`; false when none is. lane_x, lane_y: the lanes' offsets in the
// block.
HWY_INLINE bool CoveredLanes(const TileShadeJob& job, const TriangleSetup& t, const BlockEdges& be, int px, int py,
                             size_t batch, bool clip, MF& cover, VF& lane_x, VF& lane_y) {
  cover = BatchCoverage(t, be, batch);
  return ClippedToTile(job, px, py, batch, clip, cover, lane_x, lane_y);
}

template <class Functor>
HWY_INLINE void ShadeBlock(BatchShader<Functor>& shader, const TileShadeJob& job, const TriangleSetup& t,
                           int block_x, int block_y, const BlockEdges& be,
                           bool clip_to_viewport) {
  const DF df;
  const size_t n = hn::Lanes(df);
  const int px = job.tile_x0 + block_x * 4;
  const int py = job.tile_y0 + block_y * 4;
  const size_t block_offset = static_cast<size_t>(block_y * kQuadBlocksPerTileSide + block_x) * 16;
  for (size_t batch = 0; batch < 16 / n; ++batch) {
    MF cover;
    VF lane_x, lane_y;
    if (!CoveredLanes(job, t, be, px, py, batch, clip_to_viewport, cover, lane_x, lane_y)) continue;

    const VF rel_x = hn::Add(hn::Set(df, static_cast<float>(px - t.min_x)), lane_x);
    const VF rel_y = hn::Add(hn::Set(df, static_cast<float>(py - t.min_y)), lane_y);
    const VF depth = DepthAt(t, rel_x, rel_y);
    float* depth_ptr = job.depth + block_offset + batch * n;
    shader.BeforeDepthTest(block_offset + batch * n, cover);
    const VF old_depth = hn::Load(df, depth_ptr);
    MF active = cover;
    if (job.state.depth_test && !Functor::kWritesDepth) {
      active = hn::And(active, hn::Lt(depth, old_depth));  // early depth, GL_LESS
      if (hn::AllFalse(df, active)) continue;
    }
    Fragments& in = shader.NextFragments();
    in.rel_x = rel_x, in.rel_y = rel_y;
    in.x = hn::Add(hn::Set(df, static_cast<float>(px) + 0.5f), lane_x);
    in.y = hn::Add(hn::Set(df, static_cast<float>(py) + 0.5f), lane_y);
    in.depth = depth;
    in.w = ClipWAt(t, rel_x, rel_y);
    in.active = active;
    in.planes = t.VaryingPlanes();

    shader.Submit(in, old_depth, block_offset + batch * n, t.varying_count);
  }
}

// The edge values at the first pixel (px, py) of a 4x4 block, all three edges tested per pixel
// (partial); false unless the tests are exact in int32 there (see ShadeInOneBlock).
HWY_INLINE bool Int32BlockEdges(const TriangleSetup& t, int px, int py, BlockEdges& be) {
  constexpr int64_t kLimit = int64_t{1} << 30;
  be.partial = 7;
  for (int e = 0; e < 3; ++e) {
    be.e0[e] = EvaluateEdge(t.edges[e], px, py);
    if (be.e0[e] <= -kLimit || be.e0[e] >= kLimit) return false;
  }
  return true;
}

// A triangle whose pixels in the tile (box x0..x1, y0..y1) lie in one 4x4 block, as most diced
// micro-triangles' do, goes straight to the per-pixel edge tests, without the 16x16 and 4x4
// classification. Those tests are exact in int32 only where every edge's value at the block's first
// pixel is below 2^30 (then |E| < 2^30 + 3 * 256 * 2^20 < 2^31 across the block,
// raster_limits.h): otherwise, or for a larger box, returns false and the caller classifies.
template <class Functor>
HWY_INLINE bool ShadeInOneBlock(BatchShader<Functor>& shader, const TileShadeJob& job, const TriangleSetup& t,
                                int x0, int y0, int x1, int y1) {
  const int bx = (x0 - job.tile_x0) / 4, by = (y0 - job.tile_y0) / 4;
  if (t.int32_edges != 7 || bx != (x1 - job.tile_x0) / 4 || by != (y1 - job.tile_y0) / 4) return false;
  const int px = job.tile_x0 + bx * 4, py = job.tile_y0 + by * 4;
  BlockEdges be;
  if (!Int32BlockEdges(t, px, py, be)) return false;
  const bool clip = px + 3 > job.tile_x0 + job.tile_w - 1 || py + 3 > job.tile_y0 + job.tile_h - 1;
  ShadeBlock(shader, job, t, bx, by, be, clip);
  return true;
}

// A triangle within a kStripTriangleSize box whose pixels in the tile (box x0..x1, y0..y1) span
// several 4x4 blocks, as most of a finely tessellated mesh's do, is covered strip by strip
// (strip_coverage-inl.h) and its quads packed into batches as they come: no classification and no
// batch per 4x4 block, each holding a few quads. False, and nothing done, where the edges are not
// exact in int32 over the strips (then the caller classifies). Up to 32 pixels, not only 16:
// bench-sphere T 0.96x at 1 thread against 16 (and 1.00x from 32 to 64); larger triangles keep
// whole batches for their covered blocks.
constexpr int kStripTriangleSize = 32;
template <class Functor>
HWY_INLINE bool ShadeInStrips(BatchShader<Functor>& shader, const TileShadeJob& job, const TriangleSetup& t,
                              int x0, int y0, int x1, int y1) {
  const DI di;
  const int strip_blocks = static_cast<int>(hn::Lanes(di)) / 4;
  if (strip_blocks < 2 || !StripEdgesFitInt32(t)) return false;
  const int bx_begin = (x0 - job.tile_x0) / 4, bx_end = (x1 - job.tile_x0) / 4;
  const int by_begin = (y0 - job.tile_y0) / 4, by_end = (y1 - job.tile_y0) / 4;
  const int bx_last = bx_begin + (bx_end - bx_begin) / strip_blocks * strip_blocks;  // the last strip's first block
  // The edge values at the first strip's first pixel, and their extremes over all strips' first
  // pixels (at a corner of the box they span).
  int64_t first[3];
  for (int i = 0; i < 3; ++i) {
    const EdgeFunction& e = t.edges[i];
    first[i] = EvaluateEdge(e, job.tile_x0 + 4 * bx_begin, job.tile_y0 + 4 * by_begin);
    const int64_t across = int64_t{e.a} * 256 * 4 * (bx_last - bx_begin), down = int64_t{e.b} * 256 * 4 * (by_end - by_begin);
    const int64_t highest = first[i] + std::max<int64_t>(across, 0) + std::max<int64_t>(down, 0);
    const int64_t lowest = first[i] + std::min<int64_t>(across, 0) + std::min<int64_t>(down, 0);
    if (lowest <= -kStripFirstEdgeLimit || highest >= kStripFirstEdgeLimit) return false;
  }
  StripQuads s;
  for (int by = by_begin; by <= by_end; ++by) {
    int32_t e0[3];
    for (int i = 0; i < 3; ++i) e0[i] = static_cast<int32_t>(first[i] + int64_t{t.edges[i].b} * 256 * 4 * (by - by_begin));
    for (int bx = bx_begin; bx <= bx_last; bx += strip_blocks) {
      CoverStrip(t, e0, bx, by, job.tile_w - 4 * bx, job.tile_h - 4 * by, s);
      if (s.count != 0) shader.PackStrip(t, s);
      for (int i = 0; i < 3; ++i) e0[i] += t.edges[i].a * 256 * 4 * strip_blocks;
    }
  }
  return true;
}

template <class Functor>
void RasterizeTile(const TileShadeJob& job) {
  const Functor functor = FunctorFor<Functor>(job);
  BatchShader<Functor> shader(functor, job);
  const int tile_x1 = job.tile_x0 + job.tile_w - 1;
  const int tile_y1 = job.tile_y0 + job.tile_h - 1;
  for (size_t i = 0; i < job.triangle_count; ++i) {
    const auto& t = *reinterpret_cast<const TriangleSetup*>(job.arena + job.triangles[i]);
    const int x0 = std::max<int>(t.min_x, job.tile_x0), x1 = std::min<int>(t.max_x, tile_x1);
    const int y0 = std::max<int>(t.min_y, job.tile_y0), y1 = std::min<int>(t.max_y, tile_y1);
    if (x0 > x1 || y0 > y1) continue;
    if (ShadeInOneBlock(shader, job, t, x0, y0, x1, y1) ||
        (t.max_x - t.min_x < kStripTriangleSize && t.max_y - t.min_y < kStripTriangleSize &&
         ShadeInStrips(shader, job, t, x0, y0, x1, y1))) {
      shader.EndTriangle(t);
      continue;
    }
    // 16x16 blocks overlapping the bounding box, then their 4x4 blocks, edge values stepped along
    // each row of blocks.
    const BlockReach reach16 = ReachOver(t, kBlockSize), reach4 = ReachOver(t, 4);
    int64_t block_step_x[3];
    for (int e = 0; e < 3; ++e) block_step_x[e] = int64_t{t.edges[e].a} * 256 * 4;
    for (int by16 = (y0 - job.tile_y0) / kBlockSize; by16 <= (y1 - job.tile_y0) / kBlockSize; ++by16) {
      for (int bx16 = (x0 - job.tile_x0) / kBlockSize; bx16 <= (x1 - job.tile_x0) / kBlockSize; ++bx16) {
        const int px16 = job.tile_x0 + bx16 * kBlockSize, py16 = job.tile_y0 + by16 * kBlockSize;
        int64_t e16[3];
        for (int e = 0; e < 3; ++e) e16[e] = EvaluateEdge(t.edges[e], px16, py16);
        uint8_t partial16;
        if (!ClassifyBlock(e16, reach16, partial16)) continue;
        const bool clip16 = px16 + kBlockSize - 1 > tile_x1 || py16 + kBlockSize - 1 > tile_y1;
        const int bx_begin = std::max(bx16 * 4, (x0 - job.tile_x0) / 4);
        const int bx_end = std::min(bx16 * 4 + 3, (x1 - job.tile_x0) / 4);
        const int by_begin = std::max(by16 * 4, (y0 - job.tile_y0) / 4);
        const int by_end = std::min(by16 * 4 + 3, (y1 - job.tile_y0) / 4);
        for (int by = by_begin; by <= by_end; ++by) {
          const int py = job.tile_y0 + by * 4;
          BlockEdges be;
          for (int e = 0; e < 3; ++e) be.e0[e] = EvaluateEdge(t.edges[e], job.tile_x0 + bx_begin * 4, py);
          for (int bx = bx_begin; bx <= bx_end; ++bx) {
            const int px = job.tile_x0 + bx * 4;
            // A 16x16 block no edge crosses holds only whole 4x4 blocks.
            be.partial = 0;
            if (partial16 == 0 || ClassifyBlock(be.e0, reach4, be.partial)) {
              const bool clip = clip16 && (px + 3 > tile_x1 || py + 3 > tile_y1);
              ShadeBlock(shader, job, t, bx, by, be, clip);
            }
            for (int e = 0; e < 3; ++e) be.e0[e] += block_step_x[e];
          }
        }
      }
    }
    shader.EndTriangle(t);
  }
  shader.Flush();
}

#endif  // HWY_TARGET != HWY_SCALAR

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#endif  // include guard
