// The options shared by `render`, `bench` and `compare`: which scene, which technique, and every
// override of the scene's camera, light, meshes, textures and technique parameters. Registered on
// a CLI11 subcommand, then applied to a Scene: every flag given wins over the scene's own value.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "rasterizer/renderer.h"
#include "scenes/scene.h"
#include "scenes/scene_renderer.h"

namespace knurl::cli {

struct SceneOptions {
  std::string scene;
  std::string technique;
  std::optional<int> width, height;
  int threads = 0;
  std::optional<std::string> camera_eye, camera_target, light_dir;
  std::optional<std::string> light_type, light_pos, light_target;
  std::optional<float> light_intensity, light_range, spot_inner, spot_outer;
  std::optional<int> anisotropy;
  std::optional<float> fov;
  std::string aov = "color";
  std::optional<std::string> mesh, albedo, normal_map, height_map;
  std::optional<std::string> normal_space, normal_format, height_convention, self_shadow, lighting_space;
  std::optional<std::string> exact_surface;
  std::optional<int> exact_step_cap;
  std::optional<std::string> displacement_normals;
  size_t max_micro_triangles = kDefaultMaxMicroTriangles;
  bool normal_green_down = false;
  std::optional<float> height_scale, height_bias, displacement_bias, shadow_softness, dice_rate;
  std::optional<int> min_layers, max_layers, refine_steps;
  bool discard_outside_uv = false;
  bool depth_out = false;
  std::optional<std::string> shadows;  // unset: the scene's
  std::optional<int> shadow_map_size, shadow_filter;
};

void AddSceneOptions(CLI::App& command, SceneOptions& options, const std::string& default_scene);

// The scene with every override applied; throws std::invalid_argument / std::runtime_error with a
// one-line message on bad values or unreadable files.
Scene BuildScene(const SceneOptions& options);
Technique ChosenTechnique(const SceneOptions& options, const Scene& scene);
OutputChannel ChosenOutput(const SceneOptions& options);
// Technique, output, dicing and shadows as the options ask, for the scene.
RenderSettings ChosenSettings(const SceneOptions& options, const Scene& scene);

}  // namespace knurl::cli
