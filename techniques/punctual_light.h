// Punctual lights (surface_params.h's Lighting) evaluated at one world point, in scalar code: the
// unit direction towards the light and the falloff that scales its direct terms. Used per vertex
// (lighting in tangent space), by the shadow pass, and by tests as the reference of the SIMD
// evaluation in surface_shading-inl.h (SampleLight), which follows the same formulas.
#pragma once

#include <glm/glm.hpp>

#include "techniques/surface_params.h"

namespace knurl {

// Distances below this are treated as this (a light inside the surface would divide by zero).
constexpr float kMinLightDistance = 1e-3f;

// Unit vector from `point` towards the light (the light's direction for a directional light).
glm::vec3 DirectionToLight(const Lighting& light, const glm::vec3& point);

// Factor on the direct terms: 1 for a directional light; intensity / d^2 with glTF's range window
// clamp(1 - (d / range)^4, 0, 1)^2 for point and spot lights; times the spot's cone falloff.
float LightFalloff(const Lighting& light, const glm::vec3& point);

// The spot's cone as glTF's shaders evaluate it: cd = cos of the angle off the axis, falloff =
// clamp(cd * scale + offset, 0, 1)^2 with scale = 1 / (cos inner - cos outer), offset = -cos outer
// * scale. Inner is clamped just inside outer so scale stays finite.
struct SpotCone {
  float scale, offset;
};
SpotCone SpotConeOf(const Lighting& light);

// Checks a light's values (finite, unit axis, 0 <= inner <= outer < 90 degrees, intensity >= 0);
// throws std::invalid_argument naming `where` and the value.
void ValidateLight(const Lighting& light, const char* where);

}  // namespace knurl
