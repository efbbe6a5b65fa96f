#include "techniques/surface_geometry.h"

#include <algorithm>
#include <stdexcept>

#include "techniques/punctual_light.h"
#include "techniques/surface_params.h"
#include "techniques/tangent_frame.h"

namespace knurl {

SurfaceVertices BuildSurfaceVertices(const Mesh& mesh, const glm::mat4& model) {
  if (!mesh.HasNormals()) throw std::invalid_argument("mesh '" + mesh.name + "' has no normals");
  const size_t n = mesh.VertexCount();
  const glm::mat3 linear(model);
  const glm::mat3 normal_matrix = glm::transpose(glm::inverse(linear));
  SurfaceVertices out;
  out.positions.resize(n);
  out.varyings.resize(n * kSurfaceVaryingCount);
  for (size_t i = 0; i < n; ++i) {
    const glm::vec3 p = glm::vec3(model * glm::vec4(mesh.positions[i], 1.0f));
    const glm::vec3 normal = glm::normalize(normal_matrix * mesh.normals[i]);
    glm::vec4 tangent = mesh.HasTangents() ? mesh.tangents[i] : glm::vec4(AnyPerpendicular(mesh.normals[i]), 1.0f);
    const glm::vec3 t = linear * glm::vec3(tangent);
    const glm::vec2 uv = mesh.HasUvs() ? mesh.uvs[i] : glm::vec2(0.0f);
    out.positions[i] = p;
    float* v = out.varyings.data() + i * kSurfaceVaryingCount;
    v[kVaryingPosition + 0] = p.x, v[kVaryingPosition + 1] = p.y, v[kVaryingPosition + 2] = p.z;
    v[kVaryingNormal + 0] = normal.x, v[kVaryingNormal + 1] = normal.y, v[kVaryingNormal + 2] = normal.z;
    v[kVaryingTangent + 0] = t.x, v[kVaryingTangent + 1] = t.y, v[kVaryingTangent + 2] = t.z;
    v[kVaryingTangent + 3] = tangent.w < 0.0f ? -1.0f : 1.0f;
    v[kVaryingUv + 0] = uv.x, v[kVaryingUv + 1] = uv.y;
  }
  return out;
}

void WriteTangentLighting(const SurfaceVertices& vertices, const Lighting& light, const glm::vec3& eye,
                          std::vector<float>& out) {
  const size_t n = vertices.positions.size();
  out.resize(n * kTangentLitVaryingCount);
  for (size_t i = 0; i < n; ++i) {
    const float* src = vertices.varyings.data() + i * kSurfaceVaryingCount;
    float* dst = out.data() + i * kTangentLitVaryingCount;
    std::copy(src, src + kSurfaceVaryingCount, dst);
    const glm::vec3 normal = glm::normalize(glm::vec3(src[kVaryingNormal], src[kVaryingNormal + 1], src[kVaryingNormal + 2]));
    const glm::vec3 t = OrthonormalizeTangent(
        normal, glm::vec3(src[kVaryingTangent], src[kVaryingTangent + 1], src[kVaryingTangent + 2]));
    const glm::vec3 b = (src[kVaryingTangent + 3] < 0.0f ? -1.0f : 1.0f) * glm::cross(normal, t);
    const glm::vec3 view = glm::normalize(eye - vertices.positions[i]);
    const glm::mat3 tbn_transposed = glm::transpose(glm::mat3(t, b, normal));  // rows T, B, N
    const glm::vec3 to_light = DirectionToLight(light, vertices.positions[i]);
    const glm::vec3 light_t = tbn_transposed * to_light, view_t = tbn_transposed * view;
    for (int k = 0; k < 3; ++k) dst[kVaryingLightTangent + k] = light_t[k], dst[kVaryingViewTangent + k] = view_t[k];
  }
}

int WriteTexturedVaryings(const SurfaceVertices& vertices, bool with_position, std::vector<float>& out) {
  const int count = with_position ? kTexturedVaryingCount : kTexturedPosition;
  const size_t n = vertices.positions.size();
  out.resize(n * static_cast<size_t>(count));
  for (size_t i = 0; i < n; ++i) {
    const float* src = vertices.varyings.data() + i * kSurfaceVaryingCount;
    float* dst = out.data() + i * static_cast<size_t>(count);
    std::copy(src + kVaryingNormal, src + kVaryingNormal + 3, dst + kTexturedNormal);
    std::copy(src + kVaryingUv, src + kVaryingUv + 2, dst + kTexturedUv);
    if (with_position) std::copy(src + kVaryingPosition, src + kVaryingPosition + 3, dst + kTexturedPosition);
  }
  return count;
}

}  // namespace knurl
