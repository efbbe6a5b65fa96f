// The occlusion cull's two parts (techniques/patch_occlusion.h): which base meshes may cull their
// own patches, and the block test against the base's depth. The cull's effect on images is tested
// with the other patch culls (displacement_culling_test.cpp).
#include "techniques/patch_occlusion.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "scenes/shapes.h"

namespace knurl {
namespace {

bool Convex(const Mesh& mesh) {
  return IsConvexDisplacementBase(BuildSurfaceVertices(mesh, glm::mat4(1.0f)), mesh.indices);
}

// Vertex (ring j, segment i) of MakeUvSphere(1, 48, 24): rings from the south pole, segments + 1 per ring.
uint32_t SphereVertex(int j, int i) { return static_cast<uint32_t>(j * 49 + i); }

}  // namespace

TEST_CASE("convex closed bases with one normal per position may cull their own patches", "[displacement][occlusion]") {
  const Mesh sphere = MakeUvSphere(1.0f, 48, 24, {2, 1});
  CHECK(Convex(sphere));  // its seam and poles repeat vertices: welded by position
  CHECK(Convex(MakeUvSphere(3.0f, 7, 5)));

  // A cube whose vertices at a corner share the corner's direction as normal: watertight when displaced.
  Mesh cube = MakeCube(2.0f);
  for (size_t i = 0; i < cube.positions.size(); ++i) cube.normals[i] = glm::normalize(cube.positions[i]);
  CHECK(Convex(cube));
}

TEST_CASE("open, concave, split, inside-out and broken bases may not", "[displacement][occlusion]") {
  CHECK_FALSE(Convex(MakeTorus()));       // concave
  CHECK_FALSE(Convex(MakeQuad(2.0f, 1.0f, 4)));  // open
  CHECK_FALSE(Convex(MakeCube(2.0f)));    // flat normals: displaced faces part at the edges
  const Mesh sphere = MakeUvSphere(1.0f, 48, 24, {2, 1});

  Mesh dented = sphere;
  dented.positions[SphereVertex(12, 20)] *= 0.95f;
  CHECK_FALSE(Convex(dented));

  Mesh flipped = sphere;
  std::swap(flipped.indices[300], flipped.indices[301]);
  CHECK_FALSE(Convex(flipped));

  Mesh inward = sphere;
  for (glm::vec3& n : inward.normals) n = -n;
  CHECK_FALSE(Convex(inward));  // displacement would go into the solid

  Mesh seam_split = sphere;  // the seam's two copies of a vertex with different normals: a crack
  seam_split.normals[SphereVertex(12, 48)] = glm::normalize(seam_split.normals[SphereVertex(12, 48)] + glm::vec3(0, 0.1f, 0));
  CHECK_FALSE(Convex(seam_split));

  Mesh two = sphere;  // two spheres apart: each convex, not one solid
  const uint32_t offset = static_cast<uint32_t>(sphere.positions.size());
  for (size_t i = 0; i < sphere.positions.size(); ++i) {
    two.positions.push_back(sphere.positions[i] + glm::vec3(5, 0, 0));
    two.normals.push_back(sphere.normals[i]);
    two.tangents.push_back(sphere.tangents[i]);
    two.uvs.push_back(sphere.uvs[i]);
  }
  for (uint32_t index : sphere.indices) two.indices.push_back(index + offset);
  CHECK_FALSE(Convex(two));

  Mesh missing = sphere;  // a hole
  missing.indices.erase(missing.indices.begin() + 600, missing.indices.begin() + 603);
  CHECK_FALSE(Convex(missing));

  Mesh nan = sphere;
  nan.positions[5].x = std::numeric_limits<float>::quiet_NaN();
  CHECK_FALSE(Convex(nan));
}

TEST_CASE("the base hides a box only where the blocks of its pixels and their neighbours are nearer by the margin",
          "[displacement][occlusion]") {
  // A 64 x 40 frame (one tile): the base at depth 0.5 left of x = 32, nothing (the clear, 1) right of it.
  OccluderDepth occluder(64, 40);
  float depth[kPixelsPerTile];
  for (int y = 0; y < kTileSize; ++y) {
    for (int x = 0; x < kTileSize; ++x) depth[SwizzledPixelOffset(x, y)] = x < 32 ? 0.5f : 1.0f;
  }
  occluder.AddTile({0, 0, 64, 40}, depth);
  const float behind = 0.6f;
  CHECK(occluder.Hides(4, 4, 10, 10, behind));
  CHECK(occluder.Hides(17, 30, 23, 39, behind));  // and the last row of blocks
  // Pixels up to x = 29 hold centres of [25, 30.4], their neighbours (and a pixel for snapping)
  // reach 31; from 30.5 on they reach the uncovered block at x = 32.
  CHECK(occluder.Hides(25, 4, 30.4f, 10, behind));
  CHECK_FALSE(occluder.Hides(25, 4, 30.6f, 10, behind));
  CHECK_FALSE(occluder.Hides(40, 4, 50, 10, behind));
  CHECK_FALSE(occluder.Hides(4, 4, 10, 10, 0.5f + OccluderDepth::kMargin / 2));  // not nearer by the margin
  CHECK(occluder.Hides(4, 4, 10, 10, 0.5f + 2 * OccluderDepth::kMargin));
  CHECK(occluder.Hides(-30, -30, 10, 10, behind));  // clamped to the frame
  CHECK_FALSE(occluder.Hides(4, 4, 10, 10, std::numeric_limits<float>::quiet_NaN()));
  CHECK_FALSE(OccluderDepth().Hides(4, 4, 10, 10, behind));
}

}  // namespace knurl
