// Shadow maps for a directional light (the light's orthographic view of the scene's bounding
// sphere) and for a spot light (its perspective view through the cone), rendered by the same
// pipeline (displacement included) into a depth map that the surface functors test with PCF and a
// slope-scaled bias.
#pragma once

#include <vector>

#include <glm/glm.hpp>

namespace knurl {

struct ShadowMapView {
  const float* depth = nullptr;  // size x size window depths, row 0 = top of the light's view
  int size = 0;
  glm::mat4 light_view_projection{1.0f};
  // Orthographic: window-depth units. Perspective: fractions of the point's distance along the
  // light's axis (one texel's footprint there is distance * texel angle), so the bias keeps its
  // size in texels at every distance.
  float constant_bias = 0.002f;
  float slope_bias = 0.004f;     // times tan(angle between normal and light)
  int pcf_radius = 1;            // (2r + 1)^2 taps
  bool perspective = false;      // spot light: divide by w; the planes give window depth back
  float near_plane = 0.0f, far_plane = 1.0f;
};

// A spot light's perspective view: the cone's full angle plus a margin for PCF taps, square, with
// near and far planes bracketing the sphere (centre, radius) seen from the light.
struct SpotShadowProjection {
  glm::mat4 view_projection;
  float near_plane, far_plane;
  float texel_angle;  // tan-space width of one texel of a size x size map, times size
};
SpotShadowProjection SpotShadowMatrix(const glm::vec3& position, const glm::vec3& axis, float outer_cone_degrees,
                                      const glm::vec3& centre, float radius);

// Orthographic light view-projection enclosing the sphere (centre, radius), looking along
// -towards_light.
glm::mat4 DirectionalShadowMatrix(const glm::vec3& towards_light, const glm::vec3& centre, float radius);

}  // namespace knurl
