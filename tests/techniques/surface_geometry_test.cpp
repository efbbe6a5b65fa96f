#include "techniques/surface_geometry.h"

#include <catch2/catch.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace knurl {
namespace {

// A triangle with distinct normals and uvs at its corners, placed by a rotation, scale and shift.
SurfaceVertices PlacedTriangle() {
  Mesh mesh;
  mesh.name = "triangle";
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0.5f}};
  mesh.normals = {glm::normalize(glm::vec3(0, 0, 1)), glm::normalize(glm::vec3(0.2f, 0, 1)),
                  glm::normalize(glm::vec3(0, -0.3f, 1))};
  mesh.uvs = {{0.1f, 0.2f}, {0.9f, 0.25f}, {0.3f, 0.8f}};
  mesh.indices = {0, 1, 2};
  const glm::mat4 model = glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(2, -1, 3)), 0.7f, glm::vec3(1, 2, 0)) *
                          glm::scale(glm::mat4(1.0f), glm::vec3(2.0f));
  return BuildSurfaceVertices(mesh, model);
}

TEST_CASE("texture's draws carry the normal, uv and, when asked, the position of each vertex") {
  const SurfaceVertices vertices = PlacedTriangle();
  const bool with_position = GENERATE(false, true);
  std::vector<float> textured;
  const int count = WriteTexturedVaryings(vertices, with_position, textured);
  REQUIRE(count == (with_position ? 8 : 5));
  REQUIRE(textured.size() == 3u * static_cast<size_t>(count));
  for (size_t i = 0; i < 3; ++i) {
    const float* general = vertices.varyings.data() + i * kSurfaceVaryingCount;
    const float* own = textured.data() + i * static_cast<size_t>(count);
    for (int k = 0; k < 3; ++k) CHECK(own[kTexturedNormal + k] == general[kVaryingNormal + k]);
    for (int k = 0; k < 2; ++k) CHECK(own[kTexturedUv + k] == general[kVaryingUv + k]);
    if (with_position) {
      for (int k = 0; k < 3; ++k) CHECK(own[kTexturedPosition + k] == vertices.positions[i][k]);
    }
  }
}

TEST_CASE("texture reads the position for point and spot lights and for shadows only") {
  Lighting light;
  CHECK_FALSE(TexturedReadsPosition(light, false));
  CHECK(TexturedReadsPosition(light, true));
  light.type = LightType::kPoint;
  CHECK(TexturedReadsPosition(light, false));
  light.type = LightType::kSpot;
  CHECK(TexturedReadsPosition(light, false));
}

}  // namespace
}  // namespace knurl
