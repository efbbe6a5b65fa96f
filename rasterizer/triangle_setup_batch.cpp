#include "rasterizer/triangle_setup_batch.h"

#include <algorithm>
#include <cstddef>

#include "rasterizer/varying_planes.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "rasterizer/triangle_setup_batch.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "rasterizer/varying_planes-inl.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
// x, y, z and inv_w (the first 32 bytes) of the eight ScreenVertex at vertices[index[i]], lane i:
// eight 256-bit loads and a transpose. Gathering them took four 8-element gathers per corner, a
// tenth of setup's samples on bench-sphere's adaptive dicing (perf on Zen 5).
HWY_INLINE void LoadCornerFields8(const ScreenVertex* HWY_RESTRICT vertices, const uint32_t* index, __m512i& x,
                                  __m512i& y, __m512d& z, __m512d& inv_w) {
  const auto fields = [&](int i) { return _mm256_loadu_pd(reinterpret_cast<const double*>(vertices + index[i])); };
  const auto two = [&](int a, int b) { return _mm512_insertf64x4(_mm512_castpd256_pd512(fields(a)), fields(b), 1); };
  // Vertices 0 | 2, 1 | 3, 4 | 6 and 5 | 7, so the unpacks give pairs (0 1)(2 3) and (4 5)(6 7)
  // in their 128-bit parts 0 and 2 (x) or 1 and 3 (z), which the part shuffles put in order.
  const __m512d v02 = two(0, 2), v13 = two(1, 3), v46 = two(4, 6), v57 = two(5, 7);
  const __m512d xz_low = _mm512_unpacklo_pd(v02, v13), yw_low = _mm512_unpackhi_pd(v02, v13);
  const __m512d xz_high = _mm512_unpacklo_pd(v46, v57), yw_high = _mm512_unpackhi_pd(v46, v57);
  x = _mm512_castpd_si512(_mm512_shuffle_f64x2(xz_low, xz_high, 0x88));  // parts 0, 2 of each
  y = _mm512_castpd_si512(_mm512_shuffle_f64x2(yw_low, yw_high, 0x88));
  z = _mm512_shuffle_f64x2(xz_low, xz_high, 0xDD);  // parts 1, 3 of each
  inv_w = _mm512_shuffle_f64x2(yw_low, yw_high, 0xDD);
}
#endif

// The integer arithmetic of setup is done in double, exactly: snapped positions are below 2^23
// sub-pixels (kMaxFixedCoordinate), so edge vectors are below 2^24, and areas, edge constants and
// edge values at pixel centres below 2^50 < 2^53. The planes' arithmetic is PlaneOf's, operation
// for operation (the file is compiled without floating-point contraction).
size_t SetupProjectedTrianglesImpl(std::span<const ScreenVertex> vertices,
                                   std::span<const uint32_t> corners, int varying_count,
                                   const Viewport& viewport, CullMode cull,
                                   std::byte* HWY_RESTRICT records, size_t record_stride) {
  const hn::ScalableTag<double> dd;
  const hn::RebindToSigned<decltype(dd)> di;
  using VD = hn::Vec<decltype(dd)>;
  using VI = hn::Vec<decltype(di)>;
  const hn::Rebind<uint32_t, decltype(dd)> du32;
  using VU32 = hn::Vec<decltype(du32)>;
  const hn::RebindToUnsigned<decltype(dd)> du64;
  using MD = hn::Mask<decltype(dd)>;
  constexpr size_t kMaxLanes = hn::MaxLanes(dd);
  static_assert(kMaxLanes <= 8, "the kept and front-facing lanes' bits fit one byte");
  const size_t n = hn::Lanes(dd);
  const VD zero = hn::Zero(dd), one = hn::Set(dd, 1.0), half = hn::Set(dd, 0.5);
  const VD subpixel = hn::Set(dd, 256.0), per_subpixel = hn::Set(dd, 1.0 / 256.0);
  const VD last_x = hn::Set(dd, viewport.width - 1.0), last_y = hn::Set(dd, viewport.height - 1.0);
  const VD step_limit = hn::Set(dd, static_cast<double>(kInt32EdgeStepLimit));

  struct Corner {
    VD x, y, z, inv_w;
  };
  struct Edge {
    VD a, b, c;
  };
  // What the record writer reads per lane, converted to the record's types in SIMD (exactly: the
  // integers are whole and in range, and DemoteTo rounds to float as static_cast does).
  const hn::Rebind<int32_t, decltype(dd)> di32;
  const hn::Rebind<float, decltype(dd)> df32;
  struct LaneValues {
    alignas(64) int32_t a[3][kMaxLanes], b[3][kMaxLanes];
    alignas(64) int64_t c[3][kMaxLanes];
    alignas(64) int32_t min_x[kMaxLanes], min_y[kMaxLanes], max_x[kMaxLanes], max_y[kMaxLanes];
    alignas(64) int32_t int32_edges[kMaxLanes], covered_centres[kMaxLanes];
    alignas(64) float ref_x[kMaxLanes], ref_y[kMaxLanes],
        plane[6][kMaxLanes];  // depth c, dx, dy, then 1/w's
    alignas(64) double x0[kMaxLanes], y0[kMaxLanes], e1x[kMaxLanes], e1y[kMaxLanes], e2x[kMaxLanes],
        e2y[kMaxLanes];
    alignas(64) double inv_area[kMaxLanes];
  } out;
  const auto store_int32 = [&](VD v, int32_t* to) { hn::Store(hn::DemoteTo(di32, v), di32, to); };
  const auto store_float = [&](VD v, float* to) { hn::Store(hn::DemoteTo(df32, v), df32, to); };

  const size_t count = corners.size() / 3;
  size_t written = 0;
  for (size_t t = 0; t < count; t += n) {
    const size_t lanes = std::min(n, count - t);
    // The lanes' corners, deinterleaved; lanes past the last triangle repeat it (and are not kept).
    alignas(64) uint32_t corner[3][kMaxLanes];
    VU32 corner_of[3];
    if (lanes == n) {
      hn::LoadInterleaved3(du32, corners.data() + 3 * t, corner_of[0], corner_of[1], corner_of[2]);
    } else {
      uint32_t last[3 * kMaxLanes];
      for (size_t i = 0; i < n; ++i) {
        for (int j = 0; j < 3; ++j) last[3 * i + j] = corners[3 * (t + std::min(i, lanes - 1)) + j];
      }
      hn::LoadInterleaved3(du32, last, corner_of[0], corner_of[1], corner_of[2]);
    }
    // Each corner's fields straight from its ScreenVertex: staged through scalar stores, the
    // vector loads waited on them (no store forwarding from eight stores to one load), a quarter
    // of setup on bench-sphere's micro-triangles (perf, the loop and the loads).
    static_assert(sizeof(ScreenVertex) == 5 * sizeof(int64_t) && offsetof(ScreenVertex, y) == 8 &&
                  offsetof(ScreenVertex, z) == 16 && offsetof(ScreenVertex, inv_w) == 24);
    Corner v[3];
    for (int j = 0; j < 3; ++j) {
      hn::Store(corner_of[j], du32, corner[j]);
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3
      if constexpr (kMaxLanes == 8) {
        __m512i x, y;
        __m512d z, inv_w;
        LoadCornerFields8(vertices.data(), corner[j], x, y, z, inv_w);
        v[j] = {hn::ConvertTo(dd, VI{x}), hn::ConvertTo(dd, VI{y}), VD{z}, VD{inv_w}};
        continue;
      }
#endif
      const int64_t* fields = reinterpret_cast<const int64_t*>(vertices.data());
      const double* fields_f = reinterpret_cast<const double*>(vertices.data());
      const VI at = hn::Mul(hn::BitCast(di, hn::PromoteTo(du64, corner_of[j])), hn::Set(di, 5));
      v[j] = {hn::ConvertTo(dd, hn::GatherIndex(di, fields, at)),
              hn::ConvertTo(dd, hn::GatherIndex(di, fields + 1, at)), hn::GatherIndex(dd, fields_f + 2, at),
              hn::GatherIndex(dd, fields_f + 3, at)};
    }
    // DoubleArea, the cull, and the front-facing triangle's v1 and v2 traded for positive area.
    const VD area2 = hn::Sub(hn::Mul(hn::Sub(v[1].x, v[0].x), hn::Sub(v[2].y, v[0].y)),
                             hn::Mul(hn::Sub(v[2].x, v[0].x), hn::Sub(v[1].y, v[0].y)));
    const MD front = hn::Lt(area2, zero);
    MD keep = hn::And(hn::FirstN(dd, lanes), hn::Ne(area2, zero));
    if (cull == CullMode::kBack) keep = hn::And(keep, front);
    if (cull == CullMode::kFront) keep = hn::AndNot(front, keep);
    const Corner second = v[1];
    v[1] = {hn::IfThenElse(front, v[2].x, v[1].x), hn::IfThenElse(front, v[2].y, v[1].y),
            hn::IfThenElse(front, v[2].z, v[1].z), hn::IfThenElse(front, v[2].inv_w, v[1].inv_w)};
    v[2] = {hn::IfThenElse(front, second.x, v[2].x), hn::IfThenElse(front, second.y, v[2].y),
            hn::IfThenElse(front, second.z, v[2].z),
            hn::IfThenElse(front, second.inv_w, v[2].inv_w)};

    // PixelBoxOf: floor((min - 128 + 255) / 256) and floor((max - 128) / 256), clamped.
    const auto first_pixel = [&](VD a, VD b, VD c) {
      return hn::Max(
          hn::Floor(hn::Mul(hn::Add(hn::Min(hn::Min(a, b), c), hn::Set(dd, 127.0)), per_subpixel)),
          zero);
    };
    const auto last_pixel = [&](VD a, VD b, VD c, VD last) {
      return hn::Min(
          hn::Floor(hn::Mul(hn::Sub(hn::Max(hn::Max(a, b), c), hn::Set(dd, 128.0)), per_subpixel)),
          last);
    };
    const VD min_x = first_pixel(v[0].x, v[1].x, v[2].x),
             min_y = first_pixel(v[0].y, v[1].y, v[2].y);
    const VD max_x = last_pixel(v[0].x, v[1].x, v[2].x, last_x);
    const VD max_y = last_pixel(v[0].y, v[1].y, v[2].y, last_y);
    keep = hn::And(keep, hn::And(hn::Le(min_x, max_x), hn::Le(min_y, max_y)));

    // EdgeFrom(v[i], v[i + 1]) and the int32 flag of each.
    Edge e[3];
    VD int32_edges = zero;
    for (int i = 0; i < 3; ++i) {
      const Corner& p = v[i];
      const Corner& q = v[(i + 1) % 3];
      const VD a = hn::Sub(p.y, q.y), b = hn::Sub(q.x, p.x);
      const MD top_left = hn::Or(hn::Gt(a, zero), hn::And(hn::Eq(a, zero), hn::Gt(b, zero)));
      e[i] = {a, b,
              hn::Sub(hn::Neg(hn::Add(hn::Mul(a, p.x), hn::Mul(b, p.y))),
                      hn::IfThenZeroElse(top_left, one))};
      const MD fits = hn::Lt(hn::Add(hn::Abs(a), hn::Abs(b)), step_limit);
      int32_edges =
          hn::Add(int32_edges, hn::IfThenElseZero(fits, hn::Set(dd, static_cast<double>(1 << i))));
    }

    // CoveredCentres on boxes of up to 4 x 4 pixels. Each edge's value at the box's first centre,
    // then a step of 256 a per pixel right and 256 b per pixel down: integers below 2^53, so the
    // steps add up exactly, to the products' values. A centre is covered iff the least of its
    // three values is not negative.
    const VD span_x = hn::Sub(max_x, min_x), span_y = hn::Sub(max_y, min_y);
    const VD last_step = hn::Set(dd, kCentreTestSide - 1.0);
    const MD small = hn::And(hn::Le(span_x, last_step), hn::Le(span_y, last_step));
    const MD tested = hn::And(keep, small);
    VD covered_centres = zero;  // the bits' sum
    if (!hn::AllFalse(dd, tested)) {
      const VD centre_x = hn::Add(hn::Mul(min_x, subpixel), hn::Set(dd, 128.0));
      const VD centre_y = hn::Add(hn::Mul(min_y, subpixel), hn::Set(dd, 128.0));
      VD row_start[3], step_x[3], step_y[3];
      for (int i = 0; i < 3; ++i) {
        row_start[i] =
            hn::Add(hn::Add(hn::Mul(e[i].a, centre_x), hn::Mul(e[i].b, centre_y)), e[i].c);
        step_x[i] = hn::Mul(e[i].a, subpixel), step_y[i] = hn::Mul(e[i].b, subpixel);
      }
      // Lanes whose box reaches column d (row d): fewer for each d, so a loop stops at the first
      // column (row) no box reaches.
      MD reaches_column[kCentreTestSide];
      for (int d = 0; d < kCentreTestSide; ++d) reaches_column[d] = hn::Le(hn::Set(dd, d), span_x);
      for (int dy = 0; dy < kCentreTestSide; ++dy) {
        const MD in_row = hn::And(tested, hn::Le(hn::Set(dd, dy), span_y));
        if (hn::AllFalse(dd, in_row)) break;
        VD value[3] = {row_start[0], row_start[1], row_start[2]};
        for (int dx = 0; dx < kCentreTestSide; ++dx) {
          const MD in_box = hn::And(in_row, reaches_column[dx]);
          if (hn::AllFalse(dd, in_box)) break;
          const MD inside = hn::And(in_box, hn::Ge(hn::Min(hn::Min(value[0], value[1]), value[2]), zero));
          covered_centres = hn::IfThenElse(
              inside, hn::Add(covered_centres, hn::Set(dd, static_cast<double>(1 << (4 * dy + dx)))), covered_centres);
          for (int i = 0; i < 3; ++i) value[i] = hn::Add(value[i], step_x[i]);
        }
        for (int i = 0; i < 3; ++i) row_start[i] = hn::Add(row_start[i], step_y[i]);
      }
      keep = hn::AndNot(hn::AndNot(hn::Gt(covered_centres, zero), small), keep);
    }
    if (hn::AllFalse(dd, keep)) continue;

    // The PlaneFrame and the depth and 1/w planes (PlaneOf).
    const VD x0 = hn::Mul(v[0].x, per_subpixel), y0 = hn::Mul(v[0].y, per_subpixel);
    const VD e1x = hn::Mul(hn::Sub(v[1].x, v[0].x), per_subpixel),
             e1y = hn::Mul(hn::Sub(v[1].y, v[0].y), per_subpixel);
    const VD e2x = hn::Mul(hn::Sub(v[2].x, v[0].x), per_subpixel),
             e2y = hn::Mul(hn::Sub(v[2].y, v[0].y), per_subpixel);
    const VD inv_area = hn::Div(one, hn::Sub(hn::Mul(e1x, e2y), hn::Mul(e2x, e1y)));
    const VD to_ref_x = hn::Sub(hn::Add(min_x, half), x0),
             to_ref_y = hn::Sub(hn::Add(min_y, half), y0);
    const auto plane = [&](VD f0, VD f1, VD f2, float* c, float* dx_out, float* dy_out) {
      const VD d1 = hn::Sub(f1, f0), d2 = hn::Sub(f2, f0);
      const VD dx = hn::Mul(hn::Sub(hn::Mul(d1, e2y), hn::Mul(d2, e1y)), inv_area);
      const VD dy = hn::Mul(hn::Sub(hn::Mul(d2, e1x), hn::Mul(d1, e2x)), inv_area);
      store_float(hn::Add(hn::Add(f0, hn::Mul(dx, to_ref_x)), hn::Mul(dy, to_ref_y)), c);
      store_float(dx, dx_out);
      store_float(dy, dy_out);
    };
    plane(v[0].z, v[1].z, v[2].z, out.plane[0], out.plane[1], out.plane[2]);
    plane(v[0].inv_w, v[1].inv_w, v[2].inv_w, out.plane[3], out.plane[4], out.plane[5]);
    for (int i = 0; i < 3; ++i) {
      store_int32(e[i].a, out.a[i]), store_int32(e[i].b, out.b[i]);
      hn::Store(hn::ConvertTo(di, e[i].c), di, out.c[i]);
    }
    store_int32(min_x, out.min_x), store_int32(min_y, out.min_y), store_int32(max_x, out.max_x),
        store_int32(max_y, out.max_y);
    store_int32(int32_edges, out.int32_edges);
    store_int32(covered_centres, out.covered_centres);
    store_float(hn::Add(min_x, half), out.ref_x), store_float(hn::Add(min_y, half), out.ref_y);
    hn::Store(x0, dd, out.x0), hn::Store(y0, dd, out.y0), hn::Store(inv_area, dd, out.inv_area);
    hn::Store(e1x, dd, out.e1x), hn::Store(e1y, dd, out.e1y), hn::Store(e2x, dd, out.e2x),
        hn::Store(e2y, dd, out.e2y);
    uint8_t keep_bits[8] = {}, front_bits[8] = {};
    hn::StoreMaskBits(dd, keep, keep_bits);
    hn::StoreMaskBits(dd, front, front_bits);

    // The records, as SetupProjectedTriangle writes them.
    for (unsigned lanes_kept = keep_bits[0]; lanes_kept != 0; lanes_kept &= lanes_kept - 1) {
      const int i = __builtin_ctz(lanes_kept);
      TriangleSetup& r = *reinterpret_cast<TriangleSetup*>(records + written++ * record_stride);
      for (int j = 0; j < 3; ++j) r.edges[j] = {out.a[j][i], out.b[j][i], out.c[j][i]};
      r.int32_edges = static_cast<uint8_t>(out.int32_edges[i]);
      r.covered_centres = static_cast<uint16_t>(out.covered_centres[i]);
      r.min_x = static_cast<int16_t>(out.min_x[i]);
      r.min_y = static_cast<int16_t>(out.min_y[i]);
      r.max_x = static_cast<int16_t>(out.max_x[i]);
      r.max_y = static_cast<int16_t>(out.max_y[i]);
      r.ref_x = out.ref_x[i];
      r.ref_y = out.ref_y[i];
      const bool front_facing = (front_bits[0] >> i) & 1;
      r.front_facing = front_facing;
      r.varying_count = static_cast<uint16_t>(varying_count);
      r.depth = {out.plane[0][i], out.plane[1][i], out.plane[2][i]};
      r.inv_w = {out.plane[3][i], out.plane[4][i], out.plane[5][i]};
      const PlaneFrame frame{out.x0[i],  out.y0[i],       out.e1x[i], out.e1y[i], out.e2x[i],
                             out.e2y[i], out.inv_area[i], r.ref_x,    r.ref_y};
      const ScreenVertex& p1 = vertices[front_facing ? corner[2][i] : corner[1][i]];
      const ScreenVertex& p2 = vertices[front_facing ? corner[1][i] : corner[2][i]];
      VaryingPlanes(frame, vertices[corner[0][i]], p1, p2, varying_count, r.VaryingPlanes());
    }
  }
  return written;
}

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace knurl {
HWY_EXPORT(SetupProjectedTrianglesImpl);

size_t SetupProjectedTriangles(std::span<const ScreenVertex> vertices,
                               std::span<const uint32_t> corners, int varying_count,
                               const Viewport& viewport, CullMode cull, std::byte* records,
                               size_t record_stride) {
  return HWY_DYNAMIC_DISPATCH(SetupProjectedTrianglesImpl)(vertices, corners, varying_count,
                                                           viewport, cull, records, record_stride);
}

}  // namespace knurl
#endif
