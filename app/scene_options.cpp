#include "app/scene_options.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "app/cli_parse.h"
#include "scenes/builtin_scenes.h"
#include "scenes/loaders/image_loader.h"
#include "scenes/mesh_file.h"
#include "scenes/scene_file.h"

namespace knurl::cli {
namespace {

template <class T>
T PickByName(const std::string& flag, const std::string& value,
             std::initializer_list<std::pair<const char*, T>> choices) {
  std::string names;
  for (const auto& [name, choice] : choices) {
    if (value == name) return choice;
    names += names.empty() ? name : std::string("|") + name;
  }
  throw std::invalid_argument(flag + ": '" + value + "' is not one of " + names);
}

// The light flags over the scene's light. A light switched to point or spot keeps the look of
// the scene's directional one at the camera target unless told otherwise: placed along the light
// direction as far from the target as the camera, with intensity d^2 (irradiance 1 there), aimed
// at the target.
void ApplyLightOptions(const SceneOptions& o, Scene& scene) {
  Lighting& light = scene.light;
  if (o.light_dir) {
    const glm::vec3 l = ParseVec3("--light-dir", *o.light_dir);
    if (glm::length(l) < 1e-6f) throw std::invalid_argument("--light-dir: the zero vector has no direction");
    light.direction = glm::normalize(l);
  }
  const LightType before = light.type;
  if (o.light_type) {
    light.type = PickByName<LightType>("--light", *o.light_type,
                                       {{"directional", LightType::kDirectional},
                                        {"point", LightType::kPoint},
                                        {"spot", LightType::kSpot}});
  }
  const glm::vec3 target = o.light_target ? ParseVec3("--light-target", *o.light_target) : scene.camera.target;
  if (o.light_pos) {
    light.position = ParseVec3("--light-pos", *o.light_pos);
  } else if (before == LightType::kDirectional && light.type != LightType::kDirectional) {
    light.position = target + light.direction * glm::length(scene.camera.eye - scene.camera.target);
  }
  const bool became_punctual = before == LightType::kDirectional && light.type != LightType::kDirectional;
  if (o.light_intensity) {
    light.intensity = *o.light_intensity;
  } else if (became_punctual) {
    const glm::vec3 d = light.position - target;
    light.intensity = glm::dot(d, d);
  }
  if (o.light_range) light.range = *o.light_range;
  if (light.type == LightType::kSpot && (o.light_target || o.light_pos || became_punctual)) {
    if (glm::length(target - light.position) < 1e-6f) {
      throw std::invalid_argument("--light-target: the spot light is at its target and has no axis");
    }
    light.spot_axis = glm::normalize(target - light.position);
  }
  if (o.spot_inner) light.inner_cone_degrees = *o.spot_inner;
  if (o.spot_outer) light.outer_cone_degrees = *o.spot_outer;
  if (light.inner_cone_degrees > light.outer_cone_degrees) {
    throw std::invalid_argument("--spot-inner (" + std::to_string(light.inner_cone_degrees) +
                                ") exceeds --spot-outer (" + std::to_string(light.outer_cone_degrees) + ")");
  }
}

}  // namespace

void AddSceneOptions(CLI::App& c, SceneOptions& o, const std::string& default_scene) {
  o.scene = default_scene;
  c.add_option("--scene", o.scene, "built-in scene (see `knurl list`) or scene file (.json, scenes/README.md)")
      ->capture_default_str();
  c.add_option("--technique", o.technique, "technique (see `knurl list`); default: the scene's");
  c.add_option("--width", o.width, "image width in pixels")->check(CLI::Range(1, kMaxViewportSize));
  c.add_option("--height", o.height, "image height in pixels")->check(CLI::Range(1, kMaxViewportSize));
  c.add_option("--threads", o.threads, "worker threads (0 = all cores)")->check(CLI::Range(0, 256))->capture_default_str();
  c.add_option("--camera-eye", o.camera_eye, "camera position x,y,z");
  c.add_option("--camera-target", o.camera_target, "point the camera looks at x,y,z");
  c.add_option("--fov", o.fov, "vertical field of view in degrees")->check(FiniteRange(1.0f, 179.0f));
  c.add_option("--light-dir", o.light_dir, "direction towards the light x,y,z");
  c.add_option("--light", o.light_type, "light type: directional|point|spot (glTF KHR_lights_punctual)");
  c.add_option("--light-pos", o.light_pos, "point/spot light position x,y,z (default: along the light direction, "
                                           "as far from the camera target as the camera)");
  c.add_option("--light-target", o.light_target, "point a spot light aims at x,y,z (default: the camera target)");
  c.add_option("--light-intensity", o.light_intensity,
               "point/spot intensity: colour x intensity / d^2 (default: d^2 to the camera target)")
      ->check(FiniteRange(0.0f, 1e9f));
  c.add_option("--light-range", o.light_range, "point/spot range, falloff to 0 there (0: unlimited)")
      ->check(FiniteRange(0.0f, 1e9f));
  c.add_option("--spot-inner", o.spot_inner, "spot inner cone half-angle in degrees")->check(FiniteRange(0.0f, 89.0f));
  c.add_option("--spot-outer", o.spot_outer, "spot outer cone half-angle in degrees")->check(FiniteRange(0.0f, 89.0f));
  c.add_option("--anisotropy", o.anisotropy, "anisotropic filtering of albedo and normal maps: max samples 1-16 "
                                             "(1: trilinear)")
      ->check(CLI::Range(1, 16));
  c.add_option("--aov", o.aov, "buffer to write: color|depth|normal|uv")->capture_default_str();
  c.add_option("--mesh", o.mesh, "OBJ or glTF (.gltf/.glb, with its baseColor and normal textures) mesh file to render instead of the scene's objects");
  c.add_option("--albedo", o.albedo, "albedo (base colour) texture, sRGB");
  c.add_option("--normal-map", o.normal_map, "normal map texture, linear");
  c.add_option("--height-map", o.height_map, "height map texture, linear");
  c.add_option("--normal-space", o.normal_space, "space of the normal map: tangent|object|world (world: the scene's cube map by direction, else the map by uv)");
  c.add_option("--lighting-space", o.lighting_space,
               "tangent-per-vertex (L, V by the transposed TBN per vertex, interpolated)|world-per-pixel (default)");
  c.add_option("--normal-format", o.normal_format, "normal map channels kept in memory: rgb (RGBA8, 4 bytes/texel)|rg (RG8, 2 bytes/texel, z rebuilt; tangent space only)");
  c.add_flag("--normal-green-down", o.normal_green_down, "normal map is DirectX-style (green = -Y)");
  c.add_option("--height-convention", o.height_convention, "height map meaning: height (bright = high)|depth");
  c.add_option("--height-scale", o.height_scale, "height of white, in UV units")->check(FiniteRange(0.0f, 1.0f));
  c.add_option("--height-bias", o.height_bias, "parallax bias, in UV units")->check(FiniteRange(-1.0f, 1.0f));
  c.add_option("--displacement-bias", o.displacement_bias,
               "displacement (and reference): offset of height 0 along the normal, world units; 0 rises above "
               "the polygon, -scale sinks below it as the per-pixel searches assume")
      ->check(FiniteRange(-1.0f, 1.0f));
  c.add_option("--min-layers", o.min_layers, "search layers head-on")->check(CLI::Range(1, 512));
  c.add_option("--max-layers", o.max_layers, "search layers at grazing angles")->check(CLI::Range(1, 512));
  c.add_option("--refine-steps", o.refine_steps, "relief binary refinement steps")->check(CLI::Range(0, 32));
  c.add_option("--exact-surface", o.exact_surface, "relief-exact: surface it hits, bilinear (default)|texel-flat");
  c.add_option("--exact-step-cap", o.exact_step_cap, "relief-exact: traversal steps per ray before its fallback search")
      ->check(CLI::Range(1, 65536));
  c.add_option("--self-shadow", o.self_shadow, "height-field self-shadowing: none|hard|soft");
  c.add_option("--shadow-softness", o.shadow_softness, "soft self-shadow strength")->check(FiniteRange(0.0f, 1000.0f));
  c.add_flag("--discard-outside-uv", o.discard_outside_uv, "discard fragments whose offset UV leaves [0,1]");
  c.add_flag("--depth-out", o.depth_out, "relief/pom/steep/relief-exact write the depth of the found intersection");
  c.add_option("--shadows", o.shadows, "shadow map from the light: on|off (default: the scene's, off for built-ins)")
      ->check(CLI::IsMember({"on", "off"}));
  c.add_option("--shadow-map-size", o.shadow_map_size, "shadow map resolution (default 1024)")->check(CLI::Range(64, 8192));
  c.add_option("--shadow-filter", o.shadow_filter, "PCF radius in texels ((2r+1)^2 taps; default 1)")->check(CLI::Range(0, 4));
  c.add_option("--dice-rate", o.dice_rate, "displacement: target micro-triangle edge in pixels")
      ->check(FiniteRange(0.25f, 64.0f));
  c.add_option("--displacement-normals", o.displacement_normals,
               "displacement shading normals: normal-map (of the same height field; default)|surface (of the "
               "displaced micro-triangles, from the height gradient)");
  c.add_option("--max-micro-triangles", o.max_micro_triangles,
               "displacement: refuse a draw that would dice more micro-triangles than this")
      ->check(CLI::Range(size_t{1}, size_t{1} << 40))
      ->capture_default_str();
}

Scene BuildScene(const SceneOptions& o) {
  Scene scene = IsSceneFilePath(o.scene) ? LoadSceneFile(o.scene) : MakeBuiltinScene(o.scene);
  if (o.width) scene.width = *o.width;
  if (o.height) scene.height = *o.height;
  if (o.camera_eye) scene.camera.eye = ParseVec3("--camera-eye", *o.camera_eye);
  if (o.camera_target) scene.camera.target = ParseVec3("--camera-target", *o.camera_target);
  if (o.fov) scene.camera.fov_y_degrees = *o.fov;
  if (glm::length(scene.camera.eye - scene.camera.target) < 1e-6f) {
    throw std::invalid_argument("--camera-eye and --camera-target are the same point");
  }
  ApplyLightOptions(o, scene);
  if (o.mesh) {
    // Every mesh of the file, shaded with the scene's first material and parameters; a glTF file's
    // own baseColor and normal textures replace the scene's (none: white, flat), OBJ keeps them.
    std::string ext = std::filesystem::path(*o.mesh).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    const bool gltf = ext == ".gltf" || ext == ".glb";
    const SceneObject base = scene.objects.front();
    std::vector<FileMesh> meshes = LoadMeshFile(*o.mesh);
    scene.objects.clear();
    for (size_t i = 0; i < meshes.size(); ++i) {
      SceneObject object = base;
      object.name = meshes.size() == 1 ? *o.mesh : *o.mesh + " mesh " + std::to_string(i);
      object.mesh = meshes[i].mesh;
      object.model = glm::mat4(1.0f);
      object.quad_patches.clear();  // they index the scene's own mesh
      if (gltf) {
        object.material.albedo = meshes[i].albedo;
        object.material.normal = meshes[i].normal;
        object.material.normal_cube.reset();
        ApplyFileMaterial(meshes[i], object.material.params);
      }
      scene.objects.push_back(std::move(object));
    }
  }
  const bool two_channel_normals =
      o.normal_format && PickByName<bool>("--normal-format", *o.normal_format, {{"rgb", false}, {"rg", true}});
  // Two-channel maps keep only R and G in memory (2 bytes per texel); shared maps convert once.
  std::map<const Texture*, std::shared_ptr<const Texture>> two_channel_copies;
  const auto two_channel_copy = [&](const std::shared_ptr<const Texture>& normal) {
    if (!normal || normal->format == TexelFormat::kRg8) return normal;
    auto& copy = two_channel_copies[normal.get()];
    if (!copy) copy = std::make_shared<Texture>(ToRg8(*normal));
    return copy;
  };
  for (SceneObject& object : scene.objects) {
    Material& m = object.material;
    if (o.albedo) m.albedo = std::make_shared<Texture>(LoadTexture(*o.albedo, ColorSpace::kSrgb, WrapMode::kRepeat));
    if (o.normal_map) {
      m.normal = std::make_shared<Texture>(LoadTexture(*o.normal_map, ColorSpace::kLinear, WrapMode::kRepeat));
    }
    if (o.height_map) {
      m.height = std::make_shared<Texture>(LoadTexture(*o.height_map, ColorSpace::kLinear, WrapMode::kRepeat, 1));
    }
    SurfaceParams& p = m.params;
    if (o.normal_space) {
      p.normal_space = PickByName<NormalSpace>("--normal-space", *o.normal_space,
                                               {{"tangent", NormalSpace::kTangent},
                                                {"object", NormalSpace::kObject},
                                                {"world", NormalSpace::kWorld}});
    }
    if (o.lighting_space) {
      p.lighting_space = PickByName<LightingSpace>("--lighting-space", *o.lighting_space,
                                                   {{"tangent-per-vertex", LightingSpace::kTangentPerVertex},
                                                    {"world-per-pixel", LightingSpace::kWorldPerPixel}});
    }
    if (o.normal_format) p.normal_two_channel = two_channel_normals;
    if (p.normal_two_channel) m.normal = two_channel_copy(m.normal);
    p.normal_green_down = p.normal_green_down || o.normal_green_down;
    if (o.height_convention) {
      p.height_convention = PickByName<HeightConvention>(
          "--height-convention", *o.height_convention,
          {{"height", HeightConvention::kHeight}, {"depth", HeightConvention::kDepth}});
    }
    if (o.height_scale) p.height_scale = object.displacement.scale = *o.height_scale;
    if (o.height_bias) p.height_bias = *o.height_bias;
    else if (o.height_scale) p.height_bias = -0.5f * *o.height_scale;
    if (o.displacement_bias) object.displacement.bias = *o.displacement_bias;
    if (o.min_layers) p.min_layers = *o.min_layers;
    if (o.max_layers) p.max_layers = *o.max_layers;
    if (p.min_layers > p.max_layers) {
      throw std::invalid_argument("--min-layers (" + std::to_string(p.min_layers) + ") exceeds --max-layers (" +
                                  std::to_string(p.max_layers) + ")");
    }
    if (o.refine_steps) p.refine_steps = *o.refine_steps;
    if (o.anisotropy) p.max_anisotropy = *o.anisotropy;
    if (o.self_shadow) {
      p.self_shadow = PickByName<ShadowMode>("--self-shadow", *o.self_shadow,
                                             {{"none", ShadowMode::kNone}, {"hard", ShadowMode::kHard},
                                              {"soft", ShadowMode::kSoft}});
    }
    if (o.shadow_softness) p.shadow_softness = *o.shadow_softness;
    if (o.exact_surface) {
      p.exact_surface = PickByName<ExactSurface>("--exact-surface", *o.exact_surface,
                                                 {{"bilinear", ExactSurface::kBilinear},
                                                  {"texel-flat", ExactSurface::kTexelFlat}});
    }
    if (o.exact_step_cap) p.exact_step_cap = *o.exact_step_cap;
    if (o.displacement_normals) {
      object.displacement.normals = PickByName<DisplacementNormals>(
          "--displacement-normals", *o.displacement_normals,
          {{"normal-map", DisplacementNormals::kNormalMap}, {"surface", DisplacementNormals::kSurface}});
    }
    p.discard_outside_uv = p.discard_outside_uv || o.discard_outside_uv;
    p.write_depth = p.write_depth || o.depth_out;
  }
  return scene;
}

Technique ChosenTechnique(const SceneOptions& o, const Scene& scene) {
  if (o.technique.empty()) return scene.technique;
  const auto t = ParseTechnique(o.technique);
  if (!t) throw std::invalid_argument("--technique: unknown technique '" + o.technique + "' (see `knurl list`)");
  return *t;
}

RenderSettings ChosenSettings(const SceneOptions& o, const Scene& scene) {
  RenderSettings settings;
  settings.technique = ChosenTechnique(o, scene);
  settings.output = ChosenOutput(o);
  settings.dice_rate = o.dice_rate;
  settings.max_micro_triangles = o.max_micro_triangles;
  settings.shadows = o.shadows ? *o.shadows == "on" : scene.shadows.enabled;
  settings.shadow_map_size = o.shadow_map_size.value_or(scene.shadows.map_size);
  settings.shadow_filter = o.shadow_filter.value_or(scene.shadows.filter);
  return settings;
}

OutputChannel ChosenOutput(const SceneOptions& o) {
  return PickByName<OutputChannel>("--aov", o.aov,
                                   {{"color", OutputChannel::kColor}, {"depth", OutputChannel::kDepth},
                                    {"normal", OutputChannel::kNormal}, {"uv", OutputChannel::kUv}});
}

}  // namespace knurl::cli
