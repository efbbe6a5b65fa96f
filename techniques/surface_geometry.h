// Surface geometry: a mesh placed in the world, as the vertex stage's input for every surface
// technique — world positions and the varyings of surface_params.h (world position, normal,
// tangent with handedness, uv). Normals transform by the inverse transpose; tangents by the model
// matrix, keeping w.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "techniques/mesh.h"
#include "techniques/surface_params.h"

namespace knurl {

struct SurfaceVertices {
  std::vector<glm::vec3> positions;  // world space
  std::vector<float> varyings;       // kSurfaceVaryingCount per vertex
};

// Requires normals; missing tangents become AnyPerpendicular(N) with w = +1, missing UVs (0, 0).
SurfaceVertices BuildSurfaceVertices(const Mesh& mesh, const glm::mat4& model);

// The layout of LightingSpace::kTangentPerVertex: each vertex's kSurfaceVaryingCount varyings, then
// the direction towards the light L (punctual_light.h, at the vertex) and V = normalize(eye - P) in the vertex's
// tangent frame by the transposed TBN, Lt = (T.L, B.L, N.L), with the frame built as the functor
// builds it per pixel (N normalised, T orthogonalised against N, B = w cross(N, T)).
// kTangentLitVaryingCount floats per vertex into `out`; V depends on the eye, so once per frame.
void WriteTangentLighting(const SurfaceVertices& vertices, const Lighting& light, const glm::vec3& eye,
                          std::vector<float>& out);

// The layout of `texture`'s draws (TexturedVarying): each vertex's normal and uv, then its position
// if `with_position`; returns the floats per vertex (5 or 8).
int WriteTexturedVaryings(const SurfaceVertices& vertices, bool with_position, std::vector<float>& out);

}  // namespace knurl
