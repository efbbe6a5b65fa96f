#include "rasterizer/triangle_setup_batch.h"

#include <algorithm>
#include <cstddef>

#include "rasterizer/varying_planes.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "rasterizer/triangle_setup_batch.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The vertices are read with gathers of 64-bit words: x, y, z and 1/w are words 0-3 of 5.
static_assert(sizeof(ScreenVertex) == 5 * sizeof(int64_t) && offsetof(ScreenVertex, x) == 0 &&
              offsetof(ScreenVertex, y) == 8 && offsetof(ScreenVertex, z) == 16 && offsetof(ScreenVertex, inv_w) == 24);
constexpr int64_t kScreenVertexWords = 5;

// The integer arithmetic of setup is done in double, exactly: snapped positions are below 2^23
// sub-pixels (kMaxFixedCoordinate), so edge vectors are below 2^24, and areas, edge constants and
// edge values at pixel centres below 2^50 < 2^53. The planes' arithmetic is PlaneOf's, operation
// for operation (the file is compiled without floating-point contraction).
size_t SetupProjectedTrianglesImpl(std::span<const ScreenVertex> vertices, std::span<const uint32_t> corners,
                                   int varying_count, const Viewport& viewport, CullMode cull,
                                   std::byte* HWY_RESTRICT records, size_t record_stride) {
  const hn::ScalableTag<double> dd;
  const hn::RebindToSigned<decltype(dd)> di;
  using VD = hn::Vec<decltype(dd)>;
  using MD = hn::Mask<decltype(dd)>;
  constexpr size_t kMaxLanes = hn::MaxLanes(dd);
  const size_t n = hn::Lanes(dd);
  const int64_t* words = reinterpret_cast<const int64_t*>(vertices.data());
  const double* reals = reinterpret_cast<const double*>(vertices.data());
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
  // What the record writer reads per lane.
  struct LaneValues {
    alignas(64) double a[3][kMaxLanes], b[3][kMaxLanes], c[3][kMaxLanes];
    alignas(64) double min_x[kMaxLanes], min_y[kMaxLanes], max_x[kMaxLanes], max_y[kMaxLanes];
    alignas(64) double x0[kMaxLanes], y0[kMaxLanes], e1x[kMaxLanes], e1y[kMaxLanes], e2x[kMaxLanes], e2y[kMaxLanes];
    alignas(64) double inv_area[kMaxLanes], plane[6][kMaxLanes];  // depth c, dx, dy, then 1/w's
    alignas(64) double int32_edges[kMaxLanes], front[kMaxLanes], keep[kMaxLanes];
  } out;

  const size_t count = corners.size() / 3;
  size_t written = 0;
  for (size_t t = 0; t < count; t += n) {
    const size_t lanes = std::min(n, count - t);
    // Lanes past the last triangle repeat it (and are not kept).
    uint32_t corner[3][kMaxLanes];
    alignas(64) int64_t word[3][kMaxLanes];
    for (size_t i = 0; i < n; ++i) {
      const size_t k = 3 * (t + std::min(i, lanes - 1));
      for (int j = 0; j < 3; ++j) corner[j][i] = corners[k + j], word[j][i] = kScreenVertexWords * corners[k + j];
    }
    Corner v[3];
    for (int j = 0; j < 3; ++j) {
      const auto at = hn::Load(di, word[j]);
      v[j] = {hn::ConvertTo(dd, hn::GatherIndex(di, words, at)), hn::ConvertTo(dd, hn::GatherIndex(di, words + 1, at)),
              hn::GatherIndex(dd, reals + 2, at), hn::GatherIndex(dd, reals + 3, at)};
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
            hn::IfThenElse(front, second.z, v[2].z), hn::IfThenElse(front, second.inv_w, v[2].inv_w)};

    // PixelBoxOf: floor((min - 128 + 255) / 256) and floor((max - 128) / 256), clamped.
    const VD min_x = hn::Max(hn::Floor(hn::Mul(hn::Add(hn::Min(hn::Min(v[0].x, v[1].x), v[2].x), hn::Set(dd, 127.0)), per_subpixel)), zero);
    const VD min_y = hn::Max(hn::Floor(hn::Mul(hn::Add(hn::Min(hn::Min(v[0].y, v[1].y), v[2].y), hn::Set(dd, 127.0)), per_subpixel)), zero);
    const VD max_x = hn::Min(hn::Floor(hn::Mul(hn::Sub(hn::Max(hn::Max(v[0].x, v[1].x), v[2].x), hn::Set(dd, 128.0)), per_subpixel)), last_x);
    const VD max_y = hn::Min(hn::Floor(hn::Mul(hn::Sub(hn::Max(hn::Max(v[0].y, v[1].y), v[2].y), hn::Set(dd, 128.0)), per_subpixel)), last_y);
    keep = hn::And(keep, hn::And(hn::Le(min_x, max_x), hn::Le(min_y, max_y)));

    // EdgeFrom(v[i], v[i + 1]) and the int32 flag of each.
    Edge e[3];
    VD int32_edges = zero;
    for (int i = 0; i < 3; ++i) {
      const Corner& p = v[i];
      const Corner& q = v[(i + 1) % 3];
      const VD a = hn::Sub(p.y, q.y), b = hn::Sub(q.x, p.x);
      const MD top_left = hn::Or(hn::Gt(a, zero), hn::And(hn::Eq(a, zero), hn::Gt(b, zero)));
      e[i] = {a, b, hn::Sub(hn::Neg(hn::Add(hn::Mul(a, p.x), hn::Mul(b, p.y))), hn::IfThenZeroElse(top_left, one))};
      const MD fits = hn::Lt(hn::Add(hn::Abs(a), hn::Abs(b)), step_limit);
      int32_edges = hn::Add(int32_edges, hn::IfThenElseZero(fits, hn::Set(dd, static_cast<double>(1 << i))));
    }

    // CoversACentre on boxes of up to four pixels: 1 to 4 wide, 1 to 4 tall, or 2 x 2.
    const VD span_x = hn::Sub(max_x, min_x), span_y = hn::Sub(max_y, min_y);
    const MD small = hn::Le(hn::Mul(hn::Add(span_x, one), hn::Add(span_y, one)), hn::Set(dd, 4.0));
    if (!hn::AllFalse(dd, hn::And(keep, small))) {
      const VD centre_x = hn::Add(hn::Mul(min_x, subpixel), hn::Set(dd, 128.0));
      const VD centre_y = hn::Add(hn::Mul(min_y, subpixel), hn::Set(dd, 128.0));
      MD covers = hn::Lt(one, zero);
      for (int dy = 0; dy < 4; ++dy) {
        for (int dx = 0; (dx + 1) * (dy + 1) <= 4; ++dx) {
          const VD ox = hn::Set(dd, dx), oy = hn::Set(dd, dy);
          MD inside = hn::And(hn::Le(ox, span_x), hn::Le(oy, span_y));
          const VD x = hn::Add(centre_x, hn::Mul(ox, subpixel)), y = hn::Add(centre_y, hn::Mul(oy, subpixel));
          for (const Edge& edge : e) {
            inside = hn::And(inside, hn::Ge(hn::Add(hn::Add(hn::Mul(edge.a, x), hn::Mul(edge.b, y)), edge.c), zero));
          }
          covers = hn::Or(covers, inside);
        }
      }
      keep = hn::AndNot(hn::AndNot(covers, small), keep);
    }
    if (hn::AllFalse(dd, keep)) continue;

    // The PlaneFrame and the depth and 1/w planes (PlaneOf).
    const VD x0 = hn::Mul(v[0].x, per_subpixel), y0 = hn::Mul(v[0].y, per_subpixel);
    const VD e1x = hn::Mul(hn::Sub(v[1].x, v[0].x), per_subpixel), e1y = hn::Mul(hn::Sub(v[1].y, v[0].y), per_subpixel);
    const VD e2x = hn::Mul(hn::Sub(v[2].x, v[0].x), per_subpixel), e2y = hn::Mul(hn::Sub(v[2].y, v[0].y), per_subpixel);
    const VD inv_area = hn::Div(one, hn::Sub(hn::Mul(e1x, e2y), hn::Mul(e2x, e1y)));
    const VD to_ref_x = hn::Sub(hn::Add(min_x, half), x0), to_ref_y = hn::Sub(hn::Add(min_y, half), y0);
    const auto plane = [&](VD f0, VD f1, VD f2, double* c, double* dx_out, double* dy_out) {
      const VD d1 = hn::Sub(f1, f0), d2 = hn::Sub(f2, f0);
      const VD dx = hn::Mul(hn::Sub(hn::Mul(d1, e2y), hn::Mul(d2, e1y)), inv_area);
      const VD dy = hn::Mul(hn::Sub(hn::Mul(d2, e1x), hn::Mul(d1, e2x)), inv_area);
      hn::Store(hn::Add(hn::Add(f0, hn::Mul(dx, to_ref_x)), hn::Mul(dy, to_ref_y)), dd, c);
      hn::Store(dx, dd, dx_out);
      hn::Store(dy, dd, dy_out);
    };
    plane(v[0].z, v[1].z, v[2].z, out.plane[0], out.plane[1], out.plane[2]);
    plane(v[0].inv_w, v[1].inv_w, v[2].inv_w, out.plane[3], out.plane[4], out.plane[5]);
    for (int i = 0; i < 3; ++i) {
      hn::Store(e[i].a, dd, out.a[i]), hn::Store(e[i].b, dd, out.b[i]), hn::Store(e[i].c, dd, out.c[i]);
    }
    hn::Store(min_x, dd, out.min_x), hn::Store(min_y, dd, out.min_y);
    hn::Store(max_x, dd, out.max_x), hn::Store(max_y, dd, out.max_y);
    hn::Store(x0, dd, out.x0), hn::Store(y0, dd, out.y0), hn::Store(inv_area, dd, out.inv_area);
    hn::Store(e1x, dd, out.e1x), hn::Store(e1y, dd, out.e1y), hn::Store(e2x, dd, out.e2x), hn::Store(e2y, dd, out.e2y);
    hn::Store(int32_edges, dd, out.int32_edges);
    hn::Store(hn::IfThenElseZero(front, one), dd, out.front);
    hn::Store(hn::IfThenElseZero(keep, one), dd, out.keep);

    // The records, as SetupProjectedTriangle writes them.
    for (size_t i = 0; i < lanes; ++i) {
      if (out.keep[i] == 0.0) continue;
      TriangleSetup& r = *reinterpret_cast<TriangleSetup*>(records + written++ * record_stride);
      for (int j = 0; j < 3; ++j) {
        r.edges[j] = {static_cast<int32_t>(out.a[j][i]), static_cast<int32_t>(out.b[j][i]),
                      static_cast<int64_t>(out.c[j][i])};
      }
      r.int32_edges = static_cast<uint8_t>(out.int32_edges[i]);
      r.min_x = static_cast<int16_t>(out.min_x[i]);
      r.min_y = static_cast<int16_t>(out.min_y[i]);
      r.max_x = static_cast<int16_t>(out.max_x[i]);
      r.max_y = static_cast<int16_t>(out.max_y[i]);
      r.ref_x = static_cast<float>(out.min_x[i]) + 0.5f;
      r.ref_y = static_cast<float>(out.min_y[i]) + 0.5f;
      const bool front_facing = out.front[i] != 0.0;
      r.front_facing = front_facing;
      r.varying_count = static_cast<uint16_t>(varying_count);
      r.depth = {static_cast<float>(out.plane[0][i]), static_cast<float>(out.plane[1][i]), static_cast<float>(out.plane[2][i])};
      r.inv_w = {static_cast<float>(out.plane[3][i]), static_cast<float>(out.plane[4][i]), static_cast<float>(out.plane[5][i])};
      const PlaneFrame frame{out.x0[i], out.y0[i], out.e1x[i], out.e1y[i], out.e2x[i], out.e2y[i], out.inv_area[i],
                             r.ref_x, r.ref_y};
      const ScreenVertex& p1 = vertices[front_facing ? corner[2][i] : corner[1][i]];
      const ScreenVertex& p2 = vertices[front_facing ? corner[1][i] : corner[2][i]];
      BuildVaryingPlanes(frame, vertices[corner[0][i]], p1, p2, varying_count, r.VaryingPlanes());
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

size_t SetupProjectedTriangles(std::span<const ScreenVertex> vertices, std::span<const uint32_t> corners,
                               int varying_count, const Viewport& viewport, CullMode cull, std::byte* records,
                               size_t record_stride) {
  return HWY_DYNAMIC_DISPATCH(SetupProjectedTrianglesImpl)(vertices, corners, varying_count, viewport, cull, records,
                                                           record_stride);
}

}  // namespace knurl
#endif
