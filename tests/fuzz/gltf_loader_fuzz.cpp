// Fuzz entry for glTF 2.0: the bytes as a .gltf (JSON) or, when they start with "glTF", a GLB.
// LoadMeshFile (tinygltf, knurl's accessor checks, normals and MikkTSpace tangents, embedded
// textures) either refuses with "gltf 'path': ..." or returns shadable meshes.
#include <limits>

#include "scenes/mesh_file.h"
#include "tests/fuzz/fuzz_entries.h"
#include "tests/fuzz/mesh_invariants.h"

namespace knurl::fuzz {

void FuzzGltfLoader(std::span<const uint8_t> data) {
  const std::string path = WriteInputFile(data, "input.gltf");
  std::vector<FileMesh> meshes;
  try {
    meshes = LoadMeshFile(path);
  } catch (const std::runtime_error& e) {
    ExpectErrorLine(e.what(), "gltf '" + path + "': ");
    return;
  }
  if (meshes.empty()) throw FuzzFinding("LoadMeshFile accepted a glTF with no mesh");
  // Positions are in world space after node matrices; the loader bounds the file's values only.
  for (const FileMesh& m : meshes) CheckShadableMesh(*m.mesh, std::numeric_limits<float>::max());
}

}  // namespace knurl::fuzz
