#include "scenes/cube_normal_bake.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "rasterizer/parallel_loop.h"
#include "scenes/bench_spec.h"

namespace knurl {
namespace {

// Unit vectors e1, e2 with (e1, e2, d) right-handed (Duff et al. 2017's branchless basis).
void Basis(const glm::dvec3& d, glm::dvec3& e1, glm::dvec3& e2) {
  const double sign = std::copysign(1.0, d.z);
  const double a = -1.0 / (sign + d.z);
  const double b = d.x * d.y * a;
  e1 = {1.0 + sign * d.x * d.x * a, sign * b, -sign * d.x};
  e2 = {b, sign + d.y * d.y * a, -d.y};
}

}  // namespace

std::array<TextureLevel, kCubeFaceCount> BakeSphereNormalCube(int face_size, double radius,
                                                              double amplitude,
                                                              const SphereHeight& height) {
  if (face_size < 1) {
    throw std::invalid_argument("BakeSphereNormalCube: face size " + std::to_string(face_size) +
                                " must be at least 1");
  }
  if (!(radius > 0.0) || !std::isfinite(amplitude)) {
    throw std::invalid_argument("BakeSphereNormalCube: radius must be > 0, amplitude finite");
  }
  // Half a texel's angle at a face's centre (a face spans 90 degrees): the difference step.
  const double step = std::numbers::pi / (4.0 * face_size);
  const auto surface = [&](const glm::dvec3& d) {
    const glm::dvec3 u = glm::normalize(d);
    return (radius + amplitude * height(u)) * u;
  };
  std::array<TextureLevel, kCubeFaceCount> faces;
  for (int f = 0; f < kCubeFaceCount; ++f) {
    faces[f].width = faces[f].height = face_size;
    faces[f].texels.resize(static_cast<size_t>(face_size) * face_size);
  }
  ParallelFor(0, kCubeFaceCount * face_size, [&](int row) {
    const int f = row / face_size, y = row % face_size;
    for (int x = 0; x < face_size; ++x) {
      const float s = (x + 0.5f) / face_size, t = (y + 0.5f) / face_size;
      const glm::dvec3 d = glm::normalize(glm::dvec3(CubeFaceDirection(f, s, t)));
      glm::dvec3 e1, e2;
      Basis(d, e1, e2);
      // dP/de1 x dP/de2 points outwards because (e1, e2, d) is right-handed.
      const glm::dvec3 p1 = surface(d + step * e1) - surface(d - step * e1);
      const glm::dvec3 p2 = surface(d + step * e2) - surface(d - step * e2);
      glm::dvec3 n = glm::cross(p1, p2);
      n = glm::length(n) > 0.0 ? glm::normalize(n) : d;
      faces[f].texels[static_cast<size_t>(y) * face_size + x] =
          PackRgba8(bench_spec::Quantize8(n.x * 0.5 + 0.5), bench_spec::Quantize8(n.y * 0.5 + 0.5),
                    bench_spec::Quantize8(n.z * 0.5 + 0.5), 255);
    }
  });
  return faces;
}

SphereHeight UvSphereHeight(const TextureLevel& height, glm::dvec2 uv_repeat) {
  return [&height, uv_repeat](const glm::dvec3& d) {
    // MakeUvSphere: d = (sin(theta) sin(phi), cos(theta), sin(theta) cos(phi)), theta = pi (1 - v),
    // phi = 2 pi u.
    const double theta = std::acos(std::clamp(d.y, -1.0, 1.0));
    const double u = std::atan2(d.x, d.z) / (2.0 * std::numbers::pi);
    const double v = 1.0 - theta / std::numbers::pi;
    const int w = height.width, h = height.height;
    const double x = u * uv_repeat.x * w - 0.5, y = v * uv_repeat.y * h - 0.5;
    const double x0 = std::floor(x), y0 = std::floor(y);
    const auto at = [&](double tx, double ty) {
      const int ix = ((static_cast<int>(tx) % w) + w) % w,
                iy = ((static_cast<int>(ty) % h) + h) % h;
      return (height.texels[static_cast<size_t>(iy) * w + ix] & 0xFFu) / 255.0;
    };
    const double fx = x - x0, fy = y - y0;
    const double top = at(x0, y0) * (1 - fx) + at(x0 + 1, y0) * fx;
    const double bottom = at(x0, y0 + 1) * (1 - fx) + at(x0 + 1, y0 + 1) * fx;
    return top * (1 - fy) + bottom * fy;
  };
}

}  // namespace knurl
