// Micro-vertices displaced in SIMD (techniques/micro_vertex_displacement.h) get the contract's scalar
// sums bit for bit on every target — whole vectors and the last vertices alike, zero normals not
// moved — and keep every varying but the position.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "techniques/micro_vertex_displacement.h"
#include "tests/for_each_target.h"

namespace knurl::test {
namespace {

// The header's formulas, one rounding per statement (a build that contracts multiply-adds must not
// fuse them here either).
ClipVertex DisplacedReference(ClipVertex v, int position, float height, float scale, float bias, const glm::mat4& m) {
  float* p = v.varyings.data() + position;
  const float* n = p + 3;
  const float nx2 = n[0] * n[0], ny2 = n[1] * n[1], nz2 = n[2] * n[2];
  const float len = std::sqrt((nx2 + ny2) + nz2);
  const float hs = height * scale;
  const float o = hs + bias;
  for (int k = 0; k < 3; ++k) {
    const float unit = len > 0.0f ? n[k] / len : 0.0f;
    const float step = unit * o;
    p[k] = p[k] + step;
  }
  for (int r = 0; r < 4; ++r) {
    const float x = m[0][r] * p[0], y = m[1][r] * p[1], z = m[2][r] * p[2];
    const float xy = x + y, zw = z + m[3][r];
    v.clip[r] = xy + zw;
  }
  return v;
}

TEST_CASE("SIMD displacement of micro-vertices equals the scalar sums on every target", "[displacement][simd]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coordinate(-3.0f, 3.0f), unit(0.0f, 1.0f);
  const glm::mat4 view_projection =
      glm::perspective(0.9f, 16.0f / 9.0f, 0.1f, 50.0f) *
      glm::lookAt(glm::vec3(0.3f, 1.5f, 6.0f), glm::vec3(0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
  const float scale = 0.08f, bias = -0.02f;
  // The position first (the displacement stage's layout, right after the clip coordinates: AVX-512
  // loads and stores each vertex's fields whole there) or further on (gathers and scatters).
  for (int position : {0, 2}) {
    const int normal = position + 3;
    for (size_t count : {size_t{0}, size_t{5}, size_t{16}, size_t{37}}) {
      INFO(count << " vertices, the position at varying " << position);
      std::vector<ClipVertex> vertices(count);
      std::vector<float> heights(count);
      for (size_t i = 0; i < count; ++i) {
        for (float& f : vertices[i].varyings) f = coordinate(rng);
        vertices[i].clip = glm::vec4(-7.0f);
        heights[i] = unit(rng);
      }
      if (count > 3) {
        vertices[3].varyings[normal] = vertices[3].varyings[normal + 1] = vertices[3].varyings[normal + 2] = 0.0f;
        vertices[count - 1].varyings[normal + 1] = 0.0f;  // the scalar tail: a zero normal there too
        vertices[count - 1].varyings[normal] = vertices[count - 1].varyings[normal + 2] = -0.0f;
      }
      std::vector<ClipVertex> expected(count);
      for (size_t i = 0; i < count; ++i) expected[i] = DisplacedReference(vertices[i], position, heights[i], scale, bias, view_projection);
      ForEachTarget([&] {
        std::vector<ClipVertex> out = vertices;
        DisplaceAlongNormals(heights.data(), scale, bias, view_projection, position, out.data(), count);
        int differing = 0;
        for (size_t i = 0; i < count; ++i) differing += std::memcmp(&out[i], &expected[i], sizeof(ClipVertex)) != 0;
        CHECK(differing == 0);
        if (count > 3) {
          for (int k = 0; k < 3; ++k) CHECK(out[3].varyings[position + k] == vertices[3].varyings[position + k]);
        }
      });
    }
  }
}

}  // namespace
}  // namespace knurl::test
