// The uv metric of compare --reference on hand-made pixels: a texel of tolerance, whole repeats
// ignored, and coverage in only one image counted as off.
#include "reference/uv_agreement.h"

#include <catch2/catch.hpp>

namespace knurl {

TEST_CASE("uv agreement counts pixels more than a texel off or covered once", "[metrics]") {
  ReferenceImage reference;
  reference.width = 6, reference.height = 1;
  reference.object = {0, 0, 0, 0, 0, -1};
  reference.uv = {{0.5f, 0.5f},   {0.5f, 0.5f}, {0.5f, 0.5f},
                  {0.25f, 0.75f}, {0.1f, 0.1f}, {0.0f, 0.0f}};
  reference.object_texels = {{100.0f, 50.0f}};  // a texel: 0.01 in u, 0.02 in v
  const float t = 1.0f / 100.0f;
  const std::vector<float> uv = {0.5f + 0.9f * t,
                                 0.5f,
                                 0,
                                 1,  // within a texel in u
                                 0.5f,
                                 0.5f + 1.5f * 0.02f,
                                 0,
                                 1,  // 1.5 texels off in v
                                 0.5f + 1.1f * t,
                                 0.5f,
                                 0,
                                 1,  // 1.1 texels off in u
                                 1.25f,
                                 2.75f,
                                 0,
                                 1,  // whole repeats away: the same texel
                                 0.0f,
                                 0.0f,
                                 0,
                                 1,  // not covered in the technique
                                 0.3f,
                                 0.3f,
                                 0,
                                 1};  // covered only in the technique
  const std::vector<float> depth = {0.5f, 0.5f, 0.5f, 0.5f, 1.0f, 0.5f};
  const UvAgreement a = CompareUv(reference, uv, depth);
  CHECK(a.covered == 6);
  CHECK(a.off == 4);
  CHECK(a.OffFraction() == Approx(4.0 / 6.0));
  CHECK_THROWS(CompareUv(reference, std::vector<float>(4), depth));
}

}  // namespace knurl
