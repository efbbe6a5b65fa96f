#include "tests/fuzz/mesh_invariants.h"

#include <cmath>
#include <string>

#include "tests/fuzz/fuzz_entries.h"

namespace knurl::fuzz {
namespace {

// Generated normals and tangents are normalized in float: a few ulps off unit length.
constexpr float kUnitTolerance = 1e-4f;

bool Finite(glm::vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }
bool Finite(glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
bool Unit(glm::vec3 v) { return Finite(v) && std::abs(glm::length(v) - 1.0f) <= kUnitTolerance; }

[[noreturn]] void Broken(const Mesh& mesh, const std::string& what) {
  throw FuzzFinding("mesh '" + mesh.name + "': " + what);
}

}  // namespace

void CheckShadableMesh(const Mesh& mesh, float max_coordinate) {
  const size_t n = mesh.VertexCount();
  if (mesh.indices.empty() || mesh.indices.size() % 3 != 0) Broken(mesh, "index count not 3k > 0");
  for (uint32_t index : mesh.indices) {
    if (index >= n) Broken(mesh, "index " + std::to_string(index) + " out of range");
  }
  for (const glm::vec3& p : mesh.positions) {
    if (!Finite(p)) Broken(mesh, "non-finite position");
    if (std::abs(p.x) > max_coordinate || std::abs(p.y) > max_coordinate ||
        std::abs(p.z) > max_coordinate) {
      Broken(mesh, "position beyond the loader's limit");
    }
  }
  if (mesh.HasUvs() && mesh.uvs.size() != n) Broken(mesh, "uv count differs from position count");
  for (const glm::vec2& uv : mesh.uvs) {
    if (!Finite(uv)) Broken(mesh, "non-finite uv");
  }
  if (mesh.normals.size() != n) Broken(mesh, "normal count differs from position count");
  for (const glm::vec3& normal : mesh.normals) {
    if (!Unit(normal)) Broken(mesh, "normal not unit length");
  }
  if (mesh.HasTangents() && mesh.tangents.size() != n) Broken(mesh, "tangent count differs");
  for (const glm::vec4& t : mesh.tangents) {
    if (!Unit(glm::vec3(t))) Broken(mesh, "tangent not unit length");
    if (t.w != 1.0f && t.w != -1.0f) Broken(mesh, "tangent handedness not +-1");
  }
}

}  // namespace knurl::fuzz
