#include "techniques/punctual_light.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace knurl {

glm::vec3 DirectionToLight(const Lighting& light, const glm::vec3& point) {
  if (light.type == LightType::kDirectional) return light.direction;
  const glm::vec3 to = light.position - point;
  const float d = glm::length(to);
  return d > kMinLightDistance ? to / d : glm::vec3(0.0f, 0.0f, 1.0f);
}

SpotCone SpotConeOf(const Lighting& light) {
  const float cos_outer = std::cos(glm::radians(light.outer_cone_degrees));
  // 1e-4 keeps the scale finite for a hard-edged cone (inner == outer).
  const float cos_inner = std::max(std::cos(glm::radians(light.inner_cone_degrees)), cos_outer + 1e-4f);
  const float scale = 1.0f / (cos_inner - cos_outer);
  return {scale, -cos_outer * scale};
}

float LightFalloff(const Lighting& light, const glm::vec3& point) {
  if (light.type == LightType::kDirectional) return 1.0f;
  const glm::vec3 to = light.position - point;
  const float d2 = std::max(glm::dot(to, to), kMinLightDistance * kMinLightDistance);
  float falloff = light.intensity / d2;
  if (light.range > 0.0f) {
    const float ratio2 = d2 / (light.range * light.range);
    const float window = std::clamp(1.0f - ratio2 * ratio2, 0.0f, 1.0f);
    falloff *= window * window;
  }
  if (light.type == LightType::kSpot) {
    const SpotCone cone = SpotConeOf(light);
    const float cd = glm::dot(-to / std::sqrt(d2), light.spot_axis);
    const float t = std::clamp(cd * cone.scale + cone.offset, 0.0f, 1.0f);
    falloff *= t * t;
  }
  return falloff;
}

void ValidateLight(const Lighting& light, const char* where) {
  auto fail = [&](const std::string& what) { throw std::invalid_argument(std::string(where) + ": " + what); };
  auto finite = [](const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  if (!finite(light.position)) fail("light position must be finite");
  if (!(light.intensity >= 0.0f && std::isfinite(light.intensity))) fail("light intensity must be >= 0");
  if (!(light.range >= 0.0f && std::isfinite(light.range))) fail("light range must be >= 0 (0: unlimited)");
  if (light.type == LightType::kSpot) {
    if (!finite(light.spot_axis) || std::abs(glm::length(light.spot_axis) - 1.0f) > 1e-3f) {
      fail("spot axis must be a unit vector");
    }
    if (!(light.inner_cone_degrees >= 0.0f && light.inner_cone_degrees <= light.outer_cone_degrees &&
          light.outer_cone_degrees < 90.0f)) {
      fail("spot cone needs 0 <= inner <= outer < 90 degrees");
    }
  }
}

}  // namespace knurl
