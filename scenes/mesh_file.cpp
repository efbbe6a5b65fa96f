#include "scenes/mesh_file.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include "scenes/loaders/gltf_loader.h"
#include "scenes/loaders/obj_loader.h"
#include "techniques/mikktspace.h"
#include "techniques/vertex_normals.h"

namespace knurl {
namespace {

std::string LowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

}  // namespace

bool IsMeshFilePath(const std::string& path) {
  const std::string ext = LowerExtension(path);
  return ext == ".obj" || ext == ".gltf" || ext == ".glb";
}

void PrepareForShading(Mesh& mesh) {
  if (!mesh.HasNormals()) ComputeVertexNormals(mesh);
  if (mesh.HasUvs() && !mesh.HasTangents()) ComputeMikkTSpaceTangents(mesh);
}

void ApplyFileMaterial(const FileMesh& mesh, SurfaceParams& params) {
  params.albedo_factor = mesh.base_color_factor;
  params.normal_scale = mesh.normal_scale;
}

std::vector<FileMesh> LoadMeshFile(const std::string& path) {
  if (!IsMeshFilePath(path)) {
    throw std::invalid_argument("mesh '" + path + "': expected an .obj, .gltf or .glb file");
  }
  if (LowerExtension(path) == ".obj") {
    Mesh mesh = LoadObj(path);
    PrepareForShading(mesh);
    return {{std::make_shared<Mesh>(std::move(mesh)), nullptr, nullptr, glm::vec4(1.0f), 1.0f}};
  }
  GltfScene gltf = LoadGltf(path);
  // Each image becomes one texture, shared by every mesh whose material uses it.
  std::vector<std::shared_ptr<const Texture>> images(gltf.images.size());
  const auto image = [&](int index, ColorSpace space) -> std::shared_ptr<const Texture> {
    if (index < 0) return nullptr;
    GltfImage& source = gltf.images[static_cast<size_t>(index)];
    if (!images[static_cast<size_t>(index)]) {
      const std::string name =
          source.path.empty() ? path + " image " + std::to_string(index) : source.path;
      images[static_cast<size_t>(index)] = std::make_shared<Texture>(
          MakeMipmappedTexture(std::move(source.pixels), 4, space, WrapMode::kRepeat, name));
    }
    return images[static_cast<size_t>(index)];
  };
  std::vector<FileMesh> out;
  for (size_t i = 0; i < gltf.meshes.size(); ++i) {
    PrepareForShading(gltf.meshes[i]);
    const GltfMaterialRefs& material = gltf.materials[i];
    out.push_back({std::make_shared<Mesh>(std::move(gltf.meshes[i])),
                   image(material.base_color_image, ColorSpace::kSrgb),
                   image(material.normal_image, ColorSpace::kLinear), material.base_color_factor,
                   material.normal_scale});
  }
  return out;
}

}  // namespace knurl
