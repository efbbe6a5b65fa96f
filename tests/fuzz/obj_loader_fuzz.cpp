// Fuzz entry for OBJ files: LoadMeshFile (tinyobjloader, knurl's checks, normals and MikkTSpace
// tangents) either refuses with "obj 'path': ..." or returns shadable meshes.
#include "scenes/loaders/obj_loader.h"
#include "scenes/mesh_file.h"
#include "tests/fuzz/fuzz_entries.h"
#include "tests/fuzz/mesh_invariants.h"

namespace knurl::fuzz {

void FuzzObjLoader(std::span<const uint8_t> data) {
  const std::string path = WriteInputFile(data, "input.obj");
  std::vector<FileMesh> meshes;
  try {
    meshes = LoadMeshFile(path);
  } catch (const std::runtime_error& e) {
    ExpectErrorLine(e.what(), "obj '" + path + "': ");
    return;
  }
  if (meshes.empty()) throw FuzzFinding("LoadMeshFile accepted an OBJ with no mesh");
  for (const FileMesh& m : meshes) CheckShadableMesh(*m.mesh, kMaxObjCoordinate);
}

}  // namespace knurl::fuzz
