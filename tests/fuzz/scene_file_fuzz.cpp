// Fuzz entry for scene files: LoadSceneFile either refuses with "scene 'path': ..." or returns a
// scene whose every object has a shadable mesh.
#include <limits>

#include "scenes/scene_file.h"
#include "tests/fuzz/fuzz_entries.h"
#include "tests/fuzz/mesh_invariants.h"

namespace knurl::fuzz {

void FuzzSceneFile(std::span<const uint8_t> data) {
  const std::string path = WriteInputFile(data, "input.json");
  Scene scene;
  try {
    scene = LoadSceneFile(path);
  } catch (const std::runtime_error& e) {
    ExpectErrorLine(e.what(), "scene '" + path + "': ");
    return;
  }
  if (scene.objects.empty()) throw FuzzFinding("a scene without objects was accepted");
  for (const SceneObject& object : scene.objects) {
    if (!object.mesh) throw FuzzFinding("object '" + object.name + "' has no mesh");
    CheckShadableMesh(*object.mesh, std::numeric_limits<float>::max());
  }
}

}  // namespace knurl::fuzz
