// Scene: what one image shows — camera, light, objects with their meshes, transforms and materials,
// the background, and an optional turntable animation. Built-in scenes (builtin_scenes.h) and scene
// files (scene_file.h) both produce it; scene_renderer.h draws it with a technique.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "techniques/cube_map.h"
#include "techniques/displacement_stage.h"
#include "techniques/mesh.h"
#include "techniques/surface_params.h"
#include "techniques/technique.h"
#include "techniques/texture.h"

namespace knurl {

struct CameraSettings {
  glm::vec3 eye{0.0f, 0.0f, 3.0f};
  glm::vec3 target{0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fov_y_degrees = 60.0f;
  float near_plane = 0.05f;
  float far_plane = 100.0f;
};

// Textures and technique constants of a surface. Shared pointers: several objects (and frames) use
// one texture without copying it.
struct Material {
  std::shared_ptr<const Texture> albedo;
  std::shared_ptr<const Texture> normal;
  std::shared_ptr<const Texture> height;
  std::shared_ptr<const CubeMap> normal_cube;  // world-space normals by direction (NormalSpace::kWorld)
  SurfaceParams params;  // constants only; texture views and camera are filled in at render time
};

struct SceneObject {
  std::string name;
  std::shared_ptr<const Mesh> mesh;
  glm::mat4 model{1.0f};
  Material material;
  // A technique for this object alone (e.g. a plain box on a relief floor); empty: the scene's.
  std::optional<Technique> technique;
  // Technique `displacement`: how to dice, and optional quad patches (4 indices each) used instead
  // of the mesh's triangles (bench-spec's wall is one quad patch).
  DisplacementSettings displacement;
  std::vector<uint32_t> quad_patches;
};

struct Turntable {
  bool enabled = false;
  int frame_count = 120;           // frames per full turn
  glm::vec3 axis{0.0f, 1.0f, 0.0f};
};

// A shadow map from the directional or spot light (techniques/shadow_map.h); `--shadows` and its flags
// override it.
struct ShadowSettings {
  bool enabled = false;
  int map_size = 1024;  // texels per side, 64 to 8192
  int filter = 1;       // PCF radius: (2r + 1)^2 taps, 0 to 4
};

struct Scene {
  std::string name;
  std::string description;
  CameraSettings camera;
  Lighting light;
  std::vector<SceneObject> objects;
  glm::vec4 clear_color{0.05f, 0.07f, 0.12f, 1.0f};
  // A sky: the image's top row in this colour, fading linearly to clear_color at the bottom row.
  std::optional<glm::vec4> clear_color_top;
  Technique technique = Technique::kNormal;  // default technique
  int width = 1280;
  int height = 720;
  bool linear_output = false;  // bench scenes: linear UNORM8 like the GL spec; others: sRGB
  Turntable turntable;
  ShadowSettings shadows;
};

}  // namespace knurl
