// Interior patch points interpolated in SIMD (techniques/patch_interpolation.h) get the scalar
// blend's values bit for bit, for every varying count and on every target; the points not asked for
// and the varyings past the last whole vector are left alone.
#include <catch2/catch.hpp>

#include <cstring>
#include <random>
#include <vector>

#include "techniques/patch_interpolation.h"
#include "tests/for_each_target.h"

namespace knurl::test {
namespace {

TEST_CASE("SIMD interpolation of patch points equals the scalar blend on every target", "[displacement][simd]") {
  std::mt19937 rng(31);
  std::uniform_real_distribution<float> value(-50.0f, 50.0f), weight(0.0f, 1.0f);
  std::vector<PatchPoint> points(37);
  for (PatchPoint& p : points) {
    const float a = weight(rng), b = weight(rng) * (1 - a);
    p.barycentric = glm::vec3(a, b, 1 - a - b);
  }
  points[5].barycentric = glm::vec3(0.0f, 1.0f, 0.0f);  // -0 products meet +0 sums here
  std::vector<uint32_t> chosen;
  for (uint32_t i = 0; i < points.size(); i += 2) chosen.push_back(i);
  float corner_values[3][kMaxVaryings];
  for (auto& corner : corner_values) {
    for (float& f : corner) f = value(rng);
  }
  corner_values[1][3] = -0.0f, corner_values[0][3] = -0.0f, corner_values[2][3] = -0.0f;
  const float* const corners[3] = {corner_values[0], corner_values[1], corner_values[2]};
  for (int count = 1; count <= kMaxVaryings; ++count) {
    INFO(count << " varyings");
    ForEachTarget([&] {
      std::vector<ClipVertex> out(points.size());
      for (ClipVertex& v : out) v.varyings.fill(-99.0f);
      InterpolateCorners(corners, count, points.data(), chosen.data(), chosen.size(), out.data());
      int differing = 0, untouched = 0;
      for (size_t i = 0; i < points.size(); ++i) {
        const bool asked = i % 2 == 0;
        const glm::vec3& w = points[i].barycentric;
        for (int k = 0; k < count; ++k) {
          // Products in their own statements: a build that contracts multiply-adds (clang with
          // -march, the sanitizer build) would fuse `sum += a * w`.
          const float p0 = corner_values[0][k] * w.x, p1 = corner_values[1][k] * w.y;
          const float p2 = corner_values[2][k] * w.z;
          float sum = 0.0f;
          sum = sum + p0;
          sum = sum + p1;
          sum = sum + p2;
          if (asked) differing += std::memcmp(&out[i].varyings[k], &sum, sizeof(float)) != 0;
        }
        for (int k = 0; k < kMaxVaryings; ++k) untouched += !asked && out[i].varyings[k] != -99.0f;
      }
      CHECK(differing == 0);
      CHECK(untouched == 0);
    });
  }
}

}  // namespace
}  // namespace knurl::test
