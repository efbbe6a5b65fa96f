// The fractal terrain (scenes/fractal_terrain.h) and the built-in `landscape` scene: the height field
// spans [0, 1], tiles and follows its seed; the displaced terrain's ridges stand above the horizon of
// the base plane against the sky, where relief's silhouette is the plane's straight edge.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "scenes/builtin_scenes.h"
#include "scenes/fractal_terrain.h"
#include "scenes/scene_renderer.h"
#include "tests/techniques/surface_images.h"

namespace knurl {
namespace {

FractalTerrainParams SmallTerrain(uint32_t seed) {
  FractalTerrainParams p;
  p.size = 128;
  p.base_period = 2;
  p.octaves = 6;  // finest period 64: 2 texels per cell
  p.seed = seed;
  return p;
}

TEST_CASE("the ridged multifractal spans [0, 1], tiles across its borders and follows its seed", "[landscape]") {
  const FractalTerrainParams params = SmallTerrain(3);
  const std::vector<double> h = RidgedMultifractal(params);
  const int n = params.size;
  REQUIRE(h.size() == static_cast<size_t>(n) * n);
  CHECK(*std::min_element(h.begin(), h.end()) == 0.0);
  CHECK(*std::max_element(h.begin(), h.end()) == 1.0);
  // Tiling: a step across the border (last column to the first, last row to the first) is no larger
  // than the largest step between neighbours inside the tile.
  double inside = 0.0, across = 0.0;
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x + 1 < n; ++x) {
      inside = std::max({inside, std::abs(h[y * n + x + 1] - h[y * n + x]), std::abs(h[x * n + y] - h[(x + 1) * n + y])});
    }
    across = std::max({across, std::abs(h[y * n] - h[y * n + n - 1]), std::abs(h[y] - h[(n - 1) * n + y])});
  }
  INFO("largest neighbour step inside " << inside << ", across the borders " << across);
  CHECK(across > 0.0);
  CHECK(across <= inside);
  CHECK(RidgedMultifractal(params) == h);
  CHECK(RidgedMultifractal(SmallTerrain(4)) != h);
}

TEST_CASE("fractal terrain parameters that would alias or make no field are errors naming them", "[landscape]") {
  FractalTerrainParams p = SmallTerrain(1);
  p.octaves = 7;  // finest period 128 on 128 texels: 1 texel per cell
  CHECK_THROWS_WITH(RidgedMultifractal(p), Catch::Contains("finest octave"));
  p = SmallTerrain(1);
  p.size = 4;
  CHECK_THROWS_WITH(RidgedMultifractal(p), Catch::Contains("size 4"));
  p = SmallTerrain(1);
  p.octaves = 0;
  CHECK_THROWS_WITH(RidgedMultifractal(p), Catch::Contains("octaves 0"));
}

// Per column, the first (topmost) covered row, or `height` where the whole column is sky.
std::vector<int> SkylineRows(const FrameBuffer& frame) {
  std::vector<int> rows(frame.Width(), frame.Height());
  for (int x = 0; x < frame.Width(); ++x) {
    for (int y = 0; y < frame.Height(); ++y) {
      if (frame.DepthAt(x, y) < 1.0f) {
        rows[x] = y;
        break;
      }
    }
  }
  return rows;
}

// Largest distance in rows of a skyline from the straight line through its two ends.
double LargestDeviationFromLine(const std::vector<int>& rows) {
  const double first = rows.front(), last = rows.back();
  double worst = 0.0;
  for (size_t x = 0; x < rows.size(); ++x) {
    worst = std::max(worst, std::abs(rows[x] - (first + (last - first) * x / (rows.size() - 1.0))));
  }
  return worst;
}

TEST_CASE("the displaced landscape's ridges rise above the base plane's horizon, relief's stay on it",
          "[landscape][displacement]") {
  const Scene scene = MakeBuiltinScene("landscape");
  CHECK(scene.technique == Technique::kDisplacement);
  CHECK(scene.shadows.enabled);
  constexpr int kWidth = 192, kHeight = 108;
  RenderSettings settings;
  settings.shadows = false;  // the silhouette does not depend on them, and the test stays fast
  settings.technique = Technique::kDisplacement;
  const auto displaced = test::RenderScene(scene, settings, kWidth, kHeight);
  settings.technique = Technique::kRelief;
  const auto relief = test::RenderScene(scene, settings, kWidth, kHeight);
  const std::vector<int> d = SkylineRows(*displaced), r = SkylineRows(*relief);
  int above = 0, sky_above_ridges = 0;
  for (int x = 0; x < kWidth; ++x) {
    above += d[x] + 3 <= r[x];   // the ridge is at least 3 rows above the plane's horizon
    sky_above_ridges += d[x] > 0;  // and sky is seen above it (the nearest peaks may leave the frame)
  }
  const double relief_bend = LargestDeviationFromLine(r), displaced_bend = LargestDeviationFromLine(d);
  if (std::getenv("KNURL_WRITE_TEST_IMAGES")) test::WriteComparison("landscape", *displaced, *relief);
  INFO("columns with the ridge 3+ rows above the horizon: " << above << " of " << kWidth << "; with sky above: "
                                                            << sky_above_ridges << "; skyline off a straight line by "
                                                            << displaced_bend << " rows (relief " << relief_bend << ")");
  // Relief's silhouette is the plane's far edge, a straight line in the image (1 row of rasterisation).
  CHECK(relief_bend <= 1.0);
  // The displaced ridges stand above that line nearly everywhere, jagged, with sky above them.
  CHECK(above >= kWidth * 9 / 10);
  CHECK(sky_above_ridges >= kWidth * 9 / 10);
  CHECK(displaced_bend >= 8.0);
}

}  // namespace
}  // namespace knurl
