#include "reference/uv_agreement.h"

#include <cmath>
#include <stdexcept>

namespace knurl {
namespace {

// |a - b| up to whole repeats of the texture, in [0, 0.5].
float WrappedDistance(float a, float b) {
  const float d = std::fabs(a - b);
  return std::fabs(d - std::round(d));
}

}  // namespace

UvAgreement CompareUv(const ReferenceImage& reference, std::span<const float> uv_rgba,
                      std::span<const float> depth, float tolerance) {
  const size_t pixels = reference.object.size();
  if (uv_rgba.size() != pixels * 4 || depth.size() != pixels) {
    throw std::invalid_argument("uv comparison: the image and the reference differ in size");
  }
  UvAgreement a;
  for (size_t i = 0; i < pixels; ++i) {
    const bool in_reference = reference.object[i] >= 0, in_technique = depth[i] < 1.0f;
    if (!in_reference && !in_technique) continue;
    ++a.covered;
    if (in_reference != in_technique) {
      ++a.off;
      continue;
    }
    const glm::vec2 texels = reference.object_texels[reference.object[i]];
    const glm::vec2 exact = reference.uv[i];
    const bool far = WrappedDistance(uv_rgba[4 * i], exact.x) * texels.x > tolerance ||
                     WrappedDistance(uv_rgba[4 * i + 1], exact.y) * texels.y > tolerance;
    a.off += far;
  }
  return a;
}

}  // namespace knurl
