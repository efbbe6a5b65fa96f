// Setup's SIMD varying planes (rasterizer/varying_planes.h) equal PlaneOf, varying by varying, bit
// for bit on every target, for every varying count, and write no plane past the count.
#include <catch2/catch.hpp>

#include <array>
#include <cstring>
#include <random>
#include <vector>

#include "rasterizer/varying_planes.h"
#include "tests/for_each_target.h"

namespace knurl::test {

TEST_CASE("SIMD varying planes equal PlaneOf bit for bit on every target", "[setup][simd]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> position(-300.0, 2300.0), unit(-1.0, 1.0), inv_w(1e-3, 20.0);
  std::uniform_int_distribution<int> exponent(-20, 20);
  struct Case {
    PlaneFrame frame;
    std::array<std::array<float, kMaxVaryings>, 3> varyings;
    double inv_w[3];
  };
  std::vector<Case> cases(300);
  for (Case& c : cases) {
    double x[3], y[3];
    do {
      for (int i = 0; i < 3; ++i) x[i] = position(rng), y[i] = position(rng);
    } while ((x[1] - x[0]) * (y[2] - y[0]) == (x[2] - x[0]) * (y[1] - y[0]));
    c.frame = {x[0], y[0], x[1] - x[0], y[1] - y[0], x[2] - x[0], y[2] - y[0],
               1.0 / ((x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0])),
               std::floor(std::min({x[0], x[1], x[2]})) + 0.5, std::floor(std::min({y[0], y[1], y[2]})) + 0.5};
    for (int i = 0; i < 3; ++i) {
      c.inv_w[i] = inv_w(rng);
      for (float& v : c.varyings[i]) v = static_cast<float>(std::ldexp(unit(rng), exponent(rng)));
    }
  }
  const Plane sentinel{-7.0f, -7.0f, -7.0f};
  ForEachTarget([&] {
    int wrong = 0, written_past = 0;
    for (const Case& c : cases) {
      ScreenVertex v[3];
      for (int i = 0; i < 3; ++i) v[i] = {0, 0, 0.5, c.inv_w[i], c.varyings[i].data()};
      for (int count = 0; count <= kMaxVaryings; ++count) {
        std::array<Plane, kMaxVaryings> planes;
        planes.fill(sentinel);
        BuildVaryingPlanes(c.frame, v[0], v[1], v[2], count, planes.data());
        for (int k = 0; k < kMaxVaryings; ++k) {
          const Plane expected = k < count ? PlaneOf(c.frame, c.varyings[0][k] * c.inv_w[0], c.varyings[1][k] * c.inv_w[1],
                                                     c.varyings[2][k] * c.inv_w[2])
                                           : sentinel;
          const bool same = std::memcmp(&planes[k], &expected, sizeof(Plane)) == 0;
          (k < count ? wrong : written_past) += !same;
        }
      }
    }
    CHECK(wrong == 0);
    CHECK(written_past == 0);
  });
}

}  // namespace knurl::test
