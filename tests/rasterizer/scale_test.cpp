// Conformance-style rasterization checks at the extremes (in the spirit of the Khronos CTS
// rasterization tests): the largest frame, a million tiny triangles, triangles crossing w = 0,
// triangles far beyond the guard band, vertices on the sub-pixel grid, and sub-pixel slivers.
// Coverage is compared with exact or double-precision references; pixel centres within
// kEdgeSlack of a reference edge are skipped where snapping (at most 1/512 pixel), not the
// rasterizer, decides them.
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <random>

#include "rasterizer/triangle_setup.h"
#include "tests/rasterizer/raster_test_util.h"
#include "tests/rasterizer/test_functors.h"

namespace knurl::test {
namespace {

constexpr double kEdgeSlack = 0.01;  // pixels; > the 1/512-pixel snapping error

// Signed doubled area of (a, b, p): > 0 when p is right of a->b with y down.
double Cross(glm::dvec2 a, glm::dvec2 b, glm::dvec2 p) {
  return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
}

// A grid of n x n cells over [x0, x0 + size]^2, two triangles per cell, inner corners jittered by
// up to 0.3 cell with a hash of the corner (so neighbouring cells share them); varyings 0 and 1
// are the vertex's screen position. Generated per chunk (one row of cells), so a million
// triangles need no vertex array.
class JitteredGridSource final : public GeometrySource {
 public:
  JitteredGridSource(double x0, double size, int n, int width, int height)
      : x0_(x0), cell_(size / n), n_(n), width_(width), height_(height) {}
  int VaryingCount() const override { return 4; }
  size_t ChunkCount() const override { return static_cast<size_t>(n_); }
  void EmitChunk(size_t row, Binner& sink) const override {
    const int j = static_cast<int>(row);
    for (int i = 0; i < n_; ++i) {
      const ClipVertex a = Corner(i, j), b = Corner(i + 1, j), c = Corner(i + 1, j + 1),
                       d = Corner(i, j + 1);
      sink.Add(a, b, c);
      sink.Add(a, c, d);
    }
  }
  size_t TriangleCount() const { return 2 * static_cast<size_t>(n_) * n_; }

 private:
  double Jitter(int i, int j, uint32_t axis) const {
    uint32_t h = static_cast<uint32_t>(i) * 73856093u ^ static_cast<uint32_t>(j) * 19349663u ^ axis * 83492791u;
    h ^= h >> 13, h *= 0x5bd1e995u, h ^= h >> 15;
    return (h / 4294967295.0 - 0.5) * 0.6;
  }
  ClipVertex Corner(int i, int j) const {
    const bool border = i == 0 || j == 0 || i == n_ || j == n_;
    const double x = x0_ + (i + (border ? 0 : Jitter(i, j, 0))) * cell_;
    const double y = x0_ + (j + (border ? 0 : Jitter(i, j, 1))) * cell_;
    return ScreenVertex(x, y, width_, height_, 0.5f, 1.0f,
                        {static_cast<float>(x), static_cast<float>(y), 0.0f, 1.0f});
  }
  double x0_, cell_;
  int n_, width_, height_;
};

// Whether the ray through NDC point (nx, ny) meets clip-space triangle `t` at a visible point:
// the point sum b_i t_i with barycentrics b_i >= 0 that projects to (nx, ny), i.e.
// sum b_i (x_i - nx w_i) = 0, sum b_i (y_i - ny w_i) = 0, sum b_i = 1, has w > 0 and
// -w <= z <= w. Solved in double without clipping, so w crossing 0 needs no special case.
bool VisibleAt(const std::vector<glm::dvec4>& t, double nx, double ny) {
  const glm::dmat3 m(glm::dvec3(t[0].x - nx * t[0].w, t[0].y - ny * t[0].w, 1.0),
                     glm::dvec3(t[1].x - nx * t[1].w, t[1].y - ny * t[1].w, 1.0),
                     glm::dvec3(t[2].x - nx * t[2].w, t[2].y - ny * t[2].w, 1.0));
  if (std::abs(glm::determinant(m)) < 1e-12) return false;  // the ray lies in the triangle's plane
  const glm::dvec3 b = glm::inverse(m) * glm::dvec3(0.0, 0.0, 1.0);
  if (b.x < 0 || b.y < 0 || b.z < 0) return false;
  const glm::dvec4 p = b.x * t[0] + b.y * t[1] + b.z * t[2];
  return p.w > 0 && p.z >= -p.w && p.z <= p.w;
}

}  // namespace

TEST_CASE("a 16384x16384 frame renders tile by tile without full-frame storage", "[scale]") {
  const int side = kMaxViewportSize;
  // A triangle in the last tile row and column, on the sub-pixel grid so its coverage is exact.
  const std::vector<ClipVertex> triangle = {ScreenVertex(16330.25, 16340.5, side, side),
                                            ScreenVertex(16383.0, 16350.75, side, side),
                                            ScreenVertex(16350.5, 16384.0, side, side)};
  TriangleListSource source(triangle, 0);
  ConstantColorParams params{glm::vec4(1.0f, 0.5f, 0.25f, 1.0f)};
  DrawCommand draw{&source, ConstantColorShader(), &params, {}};
  draw.state.cull = CullMode::kNone;
  FrameBuffer frame(side, side);
  std::atomic<int> tiles_done{0}, shaded{0}, wrong_colour{0};
  Renderer renderer(2);
  renderer.RenderFrame(frame, glm::vec4(0.0f), {&draw, 1}, OutputChannel::kColor,
                       [&](int, const FinishedTile& finished) {
                         const float* color = finished.color;
                         ++tiles_done;
                         for (int i = 0; i < kPixelsPerTile; ++i) {
                           const float r = color[i], g = color[kPixelsPerTile + i];
                           if (r == 1.0f && g == 0.5f) ++shaded;
                           else if (r != 0.0f || g != 0.0f) ++wrong_colour;
                         }
                       });
  CHECK_FALSE(frame.HasStorage());  // 16384^2 RGBA float + depth would be 5 GiB
  CHECK(tiles_done == frame.TileCount());
  CHECK(wrong_colour == 0);
  alignas(8) std::byte storage[TriangleSetupBytes(0)];
  auto& setup = *reinterpret_cast<TriangleSetup*>(storage);
  REQUIRE(SetupTriangle(triangle[0], triangle[1], triangle[2], 0, {side, side}, CullMode::kNone, setup));
  int expected = 0;
  for (int y = setup.min_y; y <= setup.max_y; ++y) {
    for (int x = setup.min_x; x <= setup.max_x; ++x) {
      bool inside = true;
      for (const EdgeFunction& e : setup.edges) inside = inside && EvaluateEdge(e, x, y) >= 0;
      expected += inside;
    }
  }
  CHECK(expected > 500);
  CHECK(shaded == expected);
  CHECK_THROWS_AS(FrameBuffer(side + 1, side), std::invalid_argument);
  CHECK_THROWS_AS(FrameBuffer(side, 0), std::invalid_argument);
}

TEST_CASE("a million tiny shared-edge triangles cover their square exactly once, no NaN", "[scale]") {
  const int w = 1024, h = 1024;
  const double x0 = 11.3, size = 1000.0;
  JitteredGridSource grid(x0, size, 708, w, h);  // cells of 1.41 pixels
  REQUIRE(grid.TriangleCount() >= 1000000);
  std::vector<uint32_t> counts(static_cast<size_t>(w) * h, 0);
  {
    CountWritesParams params{w, &counts};
    DrawCommand draw{&grid, CountWritesShader(), &params, {}};
    draw.state.cull = CullMode::kNone;
    draw.state.depth_test = false;
    draw.state.depth_write = false;
    FrameBuffer frame(w, h);
    Renderer renderer(2);
    renderer.RenderFrame(frame, glm::vec4(0.0f), {&draw, 1});
  }
  const FrameBuffer frame = RenderVaryings(grid, w, h);
  int wrong_count = 0, wrong_varying = 0, inside_count = 0;
  double worst = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double px = x + 0.5, py = y + 0.5;
      const bool inside = px > x0 && px < x0 + size && py > x0 && py < x0 + size;
      inside_count += inside;
      wrong_count += counts[static_cast<size_t>(y) * w + x] != (inside ? 1u : 0u);
      if (!inside) continue;
      // Varyings 0 and 1 are screen x and y: affine in every triangle, so exact at the centre
      // up to float rounding of the plane (|value| ~ 1000, a few ulps of 6e-5).
      const glm::vec4 c = frame.ColorAt(x, y);
      const double error = std::max(std::abs(c.r - px), std::abs(c.g - py));
      worst = std::max(worst, std::isfinite(error) ? error : 1e30);
      wrong_varying += !(error < 2e-3);
    }
  }
  INFO(inside_count << " pixels inside; worst varying error " << worst << " px");
  CHECK(inside_count == 1000 * 1000);
  CHECK(wrong_count == 0);
  CHECK(wrong_varying == 0);
}

TEST_CASE("triangles crossing w = 0 cover what an exact double-precision ray test covers", "[scale][clipping]") {
  const int w = 96, h = 64;
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> xy(-2.0, 2.0), z(-1.5, 1.5), clip_w(-1.0, 1.5);
  int crossing = 0, compared = 0, mismatches = 0;
  for (int t = 0; t < 300; ++t) {
    std::vector<glm::dvec4> triangle;
    for (int k = 0; k < 3; ++k) triangle.push_back({xy(rng), xy(rng), z(rng), clip_w(rng)});
    const bool crosses = std::min({triangle[0].w, triangle[1].w, triangle[2].w}) < 0 &&
                         std::max({triangle[0].w, triangle[1].w, triangle[2].w}) > 0;
    crossing += crosses;
    std::vector<ClipVertex> vertices;
    for (const glm::dvec4& c : triangle) {
      ClipVertex v{};
      v.clip = glm::vec4(c);
      vertices.push_back(v);
    }
    // The reference uses the float vertices the rasterizer sees.
    for (int k = 0; k < 3; ++k) triangle[k] = glm::dvec4(vertices[k].clip);
    const std::vector<uint32_t> counts = CountCoverage(vertices, w, h, 1);
    auto visible = [&](double x, double y) { return VisibleAt(triangle, 2 * x / w - 1, 1 - 2 * y / h); };
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const double cx = x + 0.5, cy = y + 0.5;
        const bool inside = visible(cx, cy);
        const uint32_t c = counts[static_cast<size_t>(y) * w + x];
        if (c > 1) ++mismatches;  // a clipped polygon's fan never overlaps itself
        // Skip centres within kEdgeSlack of the visible region's boundary.
        if (visible(cx - kEdgeSlack, cy) != inside || visible(cx + kEdgeSlack, cy) != inside ||
            visible(cx, cy - kEdgeSlack) != inside || visible(cx, cy + kEdgeSlack) != inside) {
          continue;
        }
        ++compared;
        if ((c == 1) != inside) {
          ++mismatches;
          UNSCOPED_INFO("triangle " << t << " pixel " << x << "," << y << " covered " << c);
        }
      }
    }
  }
  INFO(crossing << " of 300 triangles cross w = 0; " << compared << " pixels compared");
  CHECK(crossing > 60);
  CHECK(mismatches == 0);
}

TEST_CASE("enormous triangles sharing an edge cover the viewport exactly once", "[scale]") {
  const int w = 256, h = 192;
  // Corners far outside the guard band (+-2^15 pixels); the shared diagonal crosses the viewport.
  for (double reach : {1e5, 1e7, 1e12}) {
    const glm::dvec2 a(-reach, -reach * 0.5), b(reach, -reach * 0.3), c(reach * 0.7, reach),
        d(-reach * 0.9, reach * 0.8);
    // Diagonal through the viewport: from a point left of it to one right of it.
    const glm::dvec2 p(-reach, 40.0), q(reach, 150.0);
    const std::vector<ClipVertex> quad = {
        ScreenVertex(p.x, p.y, w, h), ScreenVertex(a.x, a.y, w, h), ScreenVertex(b.x, b.y, w, h),
        ScreenVertex(p.x, p.y, w, h), ScreenVertex(b.x, b.y, w, h), ScreenVertex(q.x, q.y, w, h),
        ScreenVertex(p.x, p.y, w, h), ScreenVertex(q.x, q.y, w, h), ScreenVertex(c.x, c.y, w, h),
        ScreenVertex(p.x, p.y, w, h), ScreenVertex(c.x, c.y, w, h), ScreenVertex(d.x, d.y, w, h)};
    const std::vector<uint32_t> counts = CountCoverage(quad, w, h);
    const std::vector<uint32_t> upper = CountCoverage({quad.begin(), quad.begin() + 6}, w, h);
    // The clip-space vertices are floats: the reference line joins the float positions.
    auto screen = [&](const ClipVertex& v) {
      return glm::dvec2((v.clip.x / double(v.clip.w) * 0.5 + 0.5) * w, (0.5 - v.clip.y / double(v.clip.w) * 0.5) * h);
    };
    const glm::dvec2 fp = screen(quad[0]), fq = screen(quad[5]);
    int wrong = 0, wrong_side = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const size_t i = static_cast<size_t>(y) * w + x;
        wrong += counts[i] != 1;
        const double distance = std::abs(Cross(fp, fq, {x + 0.5, y + 0.5})) / glm::length(fq - fp);
        if (distance < kEdgeSlack) continue;
        const bool above = Cross(fp, fq, {x + 0.5, y + 0.5}) < 0;  // y down: the side of a and b
        wrong_side += (upper[i] == 1) != above;
      }
    }
    INFO("reach " << reach << " pixels");
    CHECK(wrong == 0);
    CHECK(wrong_side == 0);
  }
}

TEST_CASE("triangles with vertices on the sub-pixel grid cover exactly the pixels they contain", "[scale][coverage]") {
  // With every vertex on the 1/256 grid snapping moves nothing, so coverage must equal the exact
  // point-in-triangle test (dyadic values: the doubles are exact); centres exactly on an edge are
  // left to the top-left rule (tests in coverage_test.cpp).
  const int w = 48, h = 40;
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> fixed(-4 * 256, 52 * 256);
  int compared = 0, mismatches = 0;
  for (int t = 0; t < 400; ++t) {
    std::vector<glm::dvec2> corners;
    std::vector<ClipVertex> vertices;
    for (int k = 0; k < 3; ++k) {
      // ScreenVertex's float NDC maps back to p within 1e-3 of a sub-pixel step (float has 24
      // bits, a 48-pixel side needs 14), so snapping restores p exactly.
      const glm::dvec2 p(fixed(rng) / 256.0, std::round(fixed(rng) * 0.8) / 256.0);
      corners.push_back(p);
      vertices.push_back(ScreenVertex(p.x, p.y, w, h));
    }
    const std::vector<uint32_t> counts = CountCoverage(vertices, w, h, 1);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const glm::dvec2 c(x + 0.5, y + 0.5);
        const double e0 = Cross(corners[0], corners[1], c), e1 = Cross(corners[1], corners[2], c),
                     e2 = Cross(corners[2], corners[0], c);
        if (e0 == 0 || e1 == 0 || e2 == 0) continue;
        const bool inside = (e0 > 0 && e1 > 0 && e2 > 0) || (e0 < 0 && e1 < 0 && e2 < 0);
        ++compared;
        mismatches += (counts[static_cast<size_t>(y) * w + x] == 1) != inside;
      }
    }
  }
  INFO(compared << " pixels compared");
  CHECK(mismatches == 0);
}

TEST_CASE("a fan of 20000 sub-pixel slivers covers its disc exactly once", "[scale][coverage]") {
  const int w = 128, h = 128;
  const double cx = 64.3, cy = 63.7, radius = 50.0;
  const int segments = 20000;  // 0.016 pixels wide at the rim
  std::vector<ClipVertex> fan;
  constexpr double kTwoPi = 6.283185307179586;
  for (int i = 0; i < segments; ++i) {
    const double a0 = kTwoPi * i / segments, a1 = kTwoPi * (i + 1) / segments;
    fan.push_back(ScreenVertex(cx, cy, w, h));
    fan.push_back(ScreenVertex(cx + radius * std::cos(a0), cy + radius * std::sin(a0), w, h));
    fan.push_back(ScreenVertex(cx + radius * std::cos(a1), cy + radius * std::sin(a1), w, h));
  }
  const std::vector<uint32_t> counts = CountCoverage(fan, w, h);
  int wrong = 0, inside = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const uint32_t c = counts[static_cast<size_t>(y) * w + x];
      const double d = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
      if (c > 1) ++wrong;
      if (d < radius - kEdgeSlack) inside++, wrong += c != 1;
      if (d > radius + kEdgeSlack) wrong += c != 0;
    }
  }
  CHECK(inside > 7800);  // pi 50^2 = 7854
  CHECK(wrong == 0);
}

}  // namespace knurl::test
