// Mesh files ready to shade: an OBJ or glTF 2.0 (.gltf/.glb) file's meshes, each with the textures
// its own material brings — glTF baseColor (sRGB) and normal (linear; glTF normal maps are
// OpenGL-style, green = +Y, knurl's convention) — with normals (angle-weighted) and MikkTSpace
// tangents generated where the file has none, as glTF 2.0 asks. Tangents a file supplies are used
// as given. glTF's baseColorFactor and normalTexture.scale come along for the material.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "techniques/mesh.h"
#include "techniques/surface_params.h"
#include "techniques/texture.h"

namespace knurl {

struct FileMesh {
  std::shared_ptr<const Mesh> mesh;
  std::shared_ptr<const Texture> albedo, normal;  // null when the file brings none (OBJ: always)
  glm::vec4 base_color_factor{1.0f};  // glTF: multiplies the albedo (or white when there is none)
  float normal_scale = 1.0f;          // glTF normalTexture.scale: multiplies the normal's x and y
};

// The file material's constants (baseColorFactor, normal scale) into a surface's parameters.
void ApplyFileMaterial(const FileMesh& mesh, SurfaceParams& params);

// ".obj", ".gltf" or ".glb", whatever the case of the letters.
bool IsMeshFilePath(const std::string& path);

// Normals where the mesh has none; MikkTSpace tangents where it has uvs and no tangents.
void PrepareForShading(Mesh& mesh);

// Throws std::invalid_argument for another extension, and the loaders' std::runtime_error (which
// name the file) for bad files.
std::vector<FileMesh> LoadMeshFile(const std::string& path);

}  // namespace knurl
