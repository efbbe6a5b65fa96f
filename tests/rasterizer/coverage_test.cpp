// Coverage properties of triangle setup + tile rasterization: watertightness, the top-left rule,
// and the SIMD coverage equal to a scalar evaluation of the same edge functions on every target.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "rasterizer/triangle_setup.h"
#include "tests/for_each_target.h"
#include "tests/rasterizer/raster_test_util.h"
#include "tests/rasterizer/test_functors.h"

namespace knurl::test {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<ClipVertex> Fan(double cx, double cy, double radius, int segments, int w, int h) {
  std::vector<ClipVertex> v;
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2 * kPi * i / segments, a1 = 2 * kPi * (i + 1) / segments;
    v.push_back(ScreenVertex(cx, cy, w, h));
    v.push_back(ScreenVertex(cx + radius * std::cos(a0), cy + radius * std::sin(a0), w, h));
    v.push_back(ScreenVertex(cx + radius * std::cos(a1), cy + radius * std::sin(a1), w, h));
  }
  return v;
}

// Grid of (n x n) cells each split into two triangles, corners jittered (shared between cells).
std::vector<ClipVertex> JitteredGrid(double x0, double y0, double size, int n, std::mt19937& rng,
                                     int w, int h) {
  std::uniform_real_distribution<double> jitter(-0.3, 0.3);
  std::vector<glm::dvec2> corners((n + 1) * (n + 1));
  const double cell = size / n;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const bool border = i == 0 || j == 0 || i == n || j == n;
      corners[j * (n + 1) + i] = {x0 + i * cell + (border ? 0 : jitter(rng) * cell),
                                  y0 + j * cell + (border ? 0 : jitter(rng) * cell)};
    }
  }
  std::vector<ClipVertex> v;
  auto push = [&](int i, int j) {
    const glm::dvec2 c = corners[j * (n + 1) + i];
    v.push_back(ScreenVertex(c.x, c.y, w, h));
  };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      push(i, j), push(i + 1, j), push(i + 1, j + 1);
      push(i, j), push(i + 1, j + 1), push(i, j + 1);
    }
  }
  return v;
}

// Draws each triangle alone, on every Highway target, and requires its coverage to equal its edge
// functions evaluated in scalar at every pixel centre; returns how many pixels they cover.
int CoveredAgainstScalarEdges(const std::vector<ClipVertex>& triangles, int w, int h) {
  int covered_pixels = 0;
  ForEachTarget([&] {
    covered_pixels = 0;
    for (size_t t = 0; t < triangles.size() / 3; ++t) {
      std::vector<ClipVertex> one(triangles.begin() + 3 * t, triangles.begin() + 3 * t + 3);
      const auto counts = CountCoverage(one, w, h, 1);
      alignas(8) std::byte storage[TriangleSetupBytes(0)];
      auto& setup = *reinterpret_cast<TriangleSetup*>(storage);
      const bool any = SetupTriangle(one[0], one[1], one[2], 0, {w, h}, CullMode::kNone, setup);
      int mismatches = 0, first_x = -1, first_y = -1;
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          bool covered = any && x >= setup.min_x && x <= setup.max_x && y >= setup.min_y && y <= setup.max_y;
          for (int e = 0; e < 3 && covered; ++e) covered = EvaluateEdge(setup.edges[e], x, y) >= 0;
          covered_pixels += covered;
          if (counts[y * w + x] != (covered ? 1u : 0u) && mismatches++ == 0) first_x = x, first_y = y;
        }
      }
      INFO("triangle " << t << " first mismatch " << first_x << "," << first_y);
      REQUIRE(mismatches == 0);
    }
  });
  return covered_pixels;
}

}  // namespace

TEST_CASE("a fan of 1000 triangles covers every interior pixel exactly once", "[coverage]") {
  const int w = 256, h = 256;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> offset(0.0, 1.0);
  for (int trial = 0; trial < 4; ++trial) {
    const double cx = 128 + offset(rng), cy = 128 + offset(rng), r = 100;
    const auto counts = CountCoverage(Fan(cx, cy, r, 1000, w, h), w, h);
    int inside = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const uint32_t c = counts[y * w + x];
        const double d = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
        INFO("pixel " << x << "," << y << " distance " << d << " trial " << trial);
        REQUIRE(c <= 1);
        if (d < r * std::cos(kPi / 1000) - 0.01) {
          REQUIRE(c == 1);
          ++inside;
        }
        if (d > r + 0.01) REQUIRE(c == 0);
      }
    }
    REQUIRE(inside > 31000);
  }
}

TEST_CASE("a jittered grid of shared-edge triangles covers its square exactly once", "[coverage]") {
  const int w = 300, h = 200;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> offset(0.0, 1.0);
  for (int trial = 0; trial < 4; ++trial) {
    const double x0 = 10 + offset(rng), y0 = 10 + offset(rng), size = 170;
    const auto counts = CountCoverage(JitteredGrid(x0, y0, size, 40, rng, w, h), w, h);
    int mismatches = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const bool inside = px > x0 && px < x0 + size && py > y0 && py < y0 + size;
        if (counts[y * w + x] != (inside ? 1u : 0u)) {
          UNSCOPED_INFO("pixel " << x << "," << y << " shaded " << counts[y * w + x] << " times");
          ++mismatches;
        }
      }
    }
    INFO("trial " << trial);
    REQUIRE(mismatches == 0);
  }
}

TEST_CASE("a grid of micro-triangles covers its square exactly once, and setup keeps only those covering a pixel",
          "[coverage]") {
  // Cells of 0.3 px (a displaced surface diced finer than its pixels): setup drops the triangles
  // whose small box holds no covered pixel centre before binning them; a wrong drop leaves a hole.
  const int w = 64, h = 48;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> offset(0.0, 1.0);
  for (int trial = 0; trial < 4; ++trial) {
    const double x0 = 10 + offset(rng), y0 = 10 + offset(rng), size = 24;
    const std::vector<ClipVertex> grid = JitteredGrid(x0, y0, size, 80, rng, w, h);
    const auto counts = CountCoverage(grid, w, h);
    int mismatches = 0, inside_pixels = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const bool inside = px > x0 && px < x0 + size && py > y0 && py < y0 + size;
        inside_pixels += inside;
        mismatches += counts[y * w + x] != (inside ? 1u : 0u);
      }
    }
    int kept = 0;
    for (size_t t = 0; t < grid.size(); t += 3) {
      alignas(8) std::byte storage[TriangleSetupBytes(0)];
      auto& setup = *reinterpret_cast<TriangleSetup*>(storage);
      kept += SetupTriangle(grid[t], grid[t + 1], grid[t + 2], 0, {w, h}, CullMode::kNone, setup);
    }
    INFO("trial " << trial << ": " << kept << " of " << grid.size() / 3 << " triangles kept for " << inside_pixels
                  << " pixels");
    REQUIRE(mismatches == 0);
    // Each kept triangle covers a pixel of its own (pixels are covered once).
    CHECK(kept <= inside_pixels);
  }
}

TEST_CASE("top-left rule on edges through pixel centres", "[coverage]") {
  const int w = 16, h = 16;
  SECTION("horizontal and vertical edges: a square covers pixels with left/top centres only") {
    // Square from (2.5, 2.5) to (6.5, 6.5): its edges pass exactly through pixel centres.
    std::vector<ClipVertex> v = {
        ScreenVertex(2.5, 2.5, w, h), ScreenVertex(6.5, 2.5, w, h), ScreenVertex(6.5, 6.5, w, h),
        ScreenVertex(2.5, 2.5, w, h), ScreenVertex(6.5, 6.5, w, h), ScreenVertex(2.5, 6.5, w, h)};
    const auto counts = CountCoverage(v, w, h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const bool expect = x >= 2 && x <= 5 && y >= 2 && y <= 5;  // top/left in, bottom/right out
        INFO(x << "," << y);
        REQUIRE(counts[y * w + x] == (expect ? 1u : 0u));
      }
    }
  }
  SECTION("a diagonal edge through centres belongs to exactly one of its two triangles") {
    std::vector<ClipVertex> v = {
        ScreenVertex(0.5, 0.5, w, h), ScreenVertex(12.5, 0.5, w, h), ScreenVertex(12.5, 12.5, w, h),
        ScreenVertex(0.5, 0.5, w, h), ScreenVertex(12.5, 12.5, w, h), ScreenVertex(0.5, 12.5, w, h)};
    const auto both = CountCoverage(v, w, h);
    const auto upper = CountCoverage({v.begin(), v.begin() + 3}, w, h);
    for (int i = 1; i < 12; ++i) {
      INFO("diagonal pixel " << i);
      REQUIRE(both[i * w + i] == 1);
      // The diagonal is the upper-right triangle's left edge (its interior lies to the right), so
      // that triangle owns it; for the lower-left one it is a right edge.
      REQUIRE(upper[i * w + i] == 1);
    }
  }
}

TEST_CASE("SIMD coverage equals scalar edge evaluation on every Highway target", "[coverage][simd]") {
  const int w = 200, h = 150;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coord(-40.0, 240.0);
  std::vector<ClipVertex> triangles;
  for (int i = 0; i < 300; ++i) {
    for (int k = 0; k < 3; ++k) triangles.push_back(ScreenVertex(coord(rng), coord(rng) * 0.75, w, h));
  }
  CoveredAgainstScalarEdges(triangles, w, h);
}

TEST_CASE("small triangles' strip coverage equals scalar edge evaluation on every Highway target",
          "[coverage][simd]") {
  // Within a 32x32 box, over several 4x4 blocks (ShadeInStrips), and across the tiles' and the
  // image's right and bottom edges (203 x 151: the last tiles are 11 x 23 pixels, so an edge of the
  // image runs between a quad's two columns and two rows).
  const int w = 203, h = 151;
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> centre_x(-8.0, 211.0), centre_y(-8.0, 159.0), corner(-15.9, 15.9);
  std::vector<ClipVertex> triangles;
  for (int i = 0; i < 400; ++i) {
    const double cx = centre_x(rng), cy = centre_y(rng);
    for (int k = 0; k < 3; ++k) triangles.push_back(ScreenVertex(cx + corner(rng), cy + corner(rng), w, h));
  }
  CHECK(CoveredAgainstScalarEdges(triangles, w, h) > 400 * 40);
}

TEST_CASE("setup records which centres of a box of up to 4 x 4 pixels its triangle covers", "[coverage][setup]") {
  const int w = 97, h = 61;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> px(-2.0, w + 2.0), py(-2.0, h + 2.0), corner(-2.6, 2.6);
  int small = 0, masks_seen = 0;
  std::vector<bool> seen(1 << 16);
  for (int t = 0; t < 20000; ++t) {
    const double cx = px(rng), cy = py(rng);
    alignas(8) std::byte storage[TriangleSetupBytes(0)];
    auto& setup = *reinterpret_cast<TriangleSetup*>(storage);
    if (!SetupTriangle(ScreenVertex(cx + corner(rng), cy + corner(rng), w, h), ScreenVertex(cx + corner(rng), cy + corner(rng), w, h),
                       ScreenVertex(cx + corner(rng), cy + corner(rng), w, h), 0, {w, h}, CullMode::kNone, setup)) {
      continue;
    }
    const int box_w = setup.max_x - setup.min_x + 1, box_h = setup.max_y - setup.min_y + 1;
    uint16_t expected = 0;
    if (box_w <= kCentreTestSide && box_h <= kCentreTestSide) {
      ++small;
      for (int dy = 0; dy < box_h; ++dy) {
        for (int dx = 0; dx < box_w; ++dx) {
          bool covered = true;
          for (int e = 0; e < 3; ++e) covered = covered && EvaluateEdge(setup.edges[e], setup.min_x + dx, setup.min_y + dy) >= 0;
          if (covered) expected |= static_cast<uint16_t>(1u << (4 * dy + dx));
        }
      }
      REQUIRE(expected != 0);  // a small box that covers no centre is not set up
    }
    INFO("triangle " << t << ", box " << box_w << " x " << box_h);
    REQUIRE(setup.covered_centres == expected);
    masks_seen += !seen[expected];
    seen[expected] = true;
  }
  CHECK(small > 5000);
  CHECK(masks_seen > 200);  // boxes of every shape up to 4 x 4, wholly and partly covered
}

}  // namespace knurl::test
