// Fine march + bisection of height_field_exact_reference.h.
#include "tests/techniques/height_field_exact_reference.h"

#include <algorithm>
#include <cmath>

namespace knurl::test {
namespace {

constexpr double kMinViewZ = 0.05;      // the parallax family's floor on v.z
constexpr int kMinSteps = 64;
constexpr int kBisections = 50;          // far below float precision

int Wrap(int i, int n) { return ((i % n) + n) % n; }

}  // namespace

double ReferenceHeightField::Depth(glm::dvec2 uv) const {
  const TextureLevel& l = *level0;
  auto texel = [&](int x, int y) {
    const double r = (l.texels[static_cast<size_t>(Wrap(y, l.height)) * l.width + Wrap(x, l.width)] & 0xFFu) / 255.0;
    return depth_convention ? r : 1.0 - r;
  };
  if (surface == ExactSurface::kTexelFlat) {
    return texel(static_cast<int>(std::floor(uv.x * l.width)), static_cast<int>(std::floor(uv.y * l.height)));
  }
  const double x = uv.x * l.width - 0.5, y = uv.y * l.height - 0.5;
  const double x0 = std::floor(x), y0 = std::floor(y);
  const int ix = static_cast<int>(x0), iy = static_cast<int>(y0);
  const double fx = x - x0, fy = y - y0;
  const double top = texel(ix, iy) * (1 - fx) + texel(ix + 1, iy) * fx;
  const double bottom = texel(ix, iy + 1) * (1 - fx) + texel(ix + 1, iy + 1) * fx;
  return top * (1 - fy) + bottom * fy;
}

ReferenceHit ReferenceViewHit(const ReferenceHeightField& field, glm::dvec2 uv, glm::dvec3 view_t) {
  const glm::dvec2 g = glm::dvec2(view_t) * (field.scale / std::max(view_t.z, kMinViewZ));
  const double travel = std::max(std::abs(g.x) * field.level0->width, std::abs(g.y) * field.level0->height);
  const int steps = std::max(kMinSteps, static_cast<int>(std::ceil(travel * field.steps_per_texel)));
  const auto below = [&](double s) { return s >= field.Depth(uv - s * g); };
  double lo = 0.0, hi = 0.0;
  if (!below(0.0)) {
    hi = 1.0;  // d <= 1: the ray is below the surface at depth 1 at the latest
    for (int i = 1; i <= steps; ++i) {
      const double s = static_cast<double>(i) / steps;
      if (below(s)) {
        lo = static_cast<double>(i - 1) / steps, hi = s;
        break;
      }
    }
    for (int i = 0; i < kBisections; ++i) {
      const double mid = 0.5 * (lo + hi);
      (below(mid) ? hi : lo) = mid;
    }
  }
  return {uv - hi * g, hi};
}

bool ReferenceShadowed(const ReferenceHeightField& field, const ReferenceHit& hit, glm::dvec3 light_t,
                       double start_offset) {
  if (light_t.z <= 0.0) return true;
  const double start = hit.depth - start_offset;
  if (start <= 0.0) return false;
  const glm::dvec2 g = glm::dvec2(light_t) * (field.scale / std::max(light_t.z, kMinViewZ));
  const double travel = start * std::max(std::abs(g.x) * field.level0->width, std::abs(g.y) * field.level0->height);
  const int steps = std::max(kMinSteps, static_cast<int>(std::ceil(travel * field.steps_per_texel)));
  for (int i = 0; i <= steps; ++i) {
    const double rise = start * i / steps;
    if (start - rise >= field.Depth(hit.uv + rise * g)) return true;
  }
  return false;
}

}  // namespace knurl::test
