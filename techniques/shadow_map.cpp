#include "techniques/shadow_map.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace knurl {

glm::mat4 DirectionalShadowMatrix(const glm::vec3& towards_light, const glm::vec3& centre, float radius) {
  const glm::vec3 l = glm::normalize(towards_light);
  // Any up vector not parallel to the light.
  const glm::vec3 up = std::abs(l.y) < 0.99f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::mat4 view = glm::lookAt(centre + l * (2.0f * radius), centre, up);
  const glm::mat4 projection = glm::ortho(-radius, radius, -radius, radius, 0.5f * radius, 3.5f * radius);
  return projection * view;
}

SpotShadowProjection SpotShadowMatrix(const glm::vec3& position, const glm::vec3& axis, float outer_cone_degrees,
                                      const glm::vec3& centre, float radius) {
  const glm::vec3 a = glm::normalize(axis);
  const glm::vec3 up = std::abs(a.y) < 0.99f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::mat4 view = glm::lookAt(position, position + a, up);
  // 2 degrees beyond the cone on each side: PCF taps at the cone's edge stay inside the map.
  const float half_angle = std::min(outer_cone_degrees + 2.0f, 89.0f);
  const float distance = glm::length(centre - position);
  const float far_plane = distance + radius;
  // The near plane as far out as the scene allows (depth precision), but never beyond 1/1000 of
  // the far one's distance in, nor behind the light.
  const float near_plane = std::max(distance - radius, 1e-3f * far_plane);
  const glm::mat4 projection = glm::perspective(glm::radians(2.0f * half_angle), 1.0f, near_plane, far_plane);
  return {projection * view, near_plane, far_plane, 2.0f * std::tan(glm::radians(half_angle))};
}

}  // namespace knurl
