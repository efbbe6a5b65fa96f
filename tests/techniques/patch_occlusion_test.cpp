// The occlusion passes' block test (techniques/patch_occlusion.h): a tile's depth reduced to the
// farthest per 4x4 block, and which pixel boxes it hides. The passes' effect on images is tested
// with the other patch culls (displacement_culling_test.cpp).
#include "techniques/patch_occlusion.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

namespace knurl {
namespace {

TEST_CASE("the depth hides a box only where the blocks of the pixels within half a pixel of it are nearer by the margin",
          "[displacement][occlusion]") {
  // A 64 x 40 frame (one tile): depth 0.5 left of x = 32, nothing (the clear, 1) right of it.
  OccluderDepth depth_so_far(64, 40);
  float depth[kPixelsPerTile];
  for (int y = 0; y < kTileSize; ++y) {
    for (int x = 0; x < kTileSize; ++x) depth[SwizzledPixelOffset(x, y)] = x < 32 ? 0.5f : 1.0f;
  }
  FinishedTile tile;
  tile.depth = depth;
  depth_so_far.AddTile({0, 0, 64, 40}, tile);
  const float behind = 0.6f;
  CHECK(depth_so_far.Hides(4, 4, 10, 10, behind));
  CHECK(depth_so_far.Hides(17, 30, 23, 39, behind));  // and the last row of blocks
  // Pixel 31's centre 31.5 lies within half a pixel of a box ending below 32; from 32 on, pixel 32's does.
  CHECK(depth_so_far.Hides(25, 4, 31.9f, 10, behind));
  CHECK_FALSE(depth_so_far.Hides(25, 4, 32.0f, 10, behind));
  CHECK_FALSE(depth_so_far.Hides(40, 4, 50, 10, behind));
  CHECK_FALSE(depth_so_far.Hides(4, 4, 10, 10, 0.5f + OccluderDepth::kMargin / 2));  // not nearer by the margin
  CHECK(depth_so_far.Hides(4, 4, 10, 10, 0.5f + 2 * OccluderDepth::kMargin));
  CHECK(depth_so_far.Hides(-30, -30, 10, 10, behind));  // clamped to the frame
  CHECK_FALSE(depth_so_far.Hides(4, 4, 10, 10, std::numeric_limits<float>::quiet_NaN()));
  CHECK_FALSE(OccluderDepth().Hides(4, 4, 10, 10, behind));

  // An untouched tile holds the clear's depth, whatever its depth buffer says.
  tile.untouched = true;
  depth_so_far.AddTile({0, 0, 64, 40}, tile);
  CHECK_FALSE(depth_so_far.Hides(4, 4, 10, 10, behind));
  CHECK_FALSE(depth_so_far.Hides(4, 4, 10, 10, 0.99f));
}

}  // namespace
}  // namespace knurl
