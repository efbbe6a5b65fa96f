#include "scenes/builtin_scenes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "scenes/bench_spec.h"
#include "scenes/cube_normal_bake.h"
#include "scenes/procedural_materials.h"
#include "scenes/shapes.h"

namespace knurl {
namespace {

constexpr std::array kScenes = {
    BuiltinSceneInfo{"brick-wall", "a brick wall seen at a grazing angle (the default)"},
    BuiltinSceneInfo{"bench-wall", "bench-spec.md scene A: 2x2 wall, 60 degrees from its normal, 1920x1080"},
    BuiltinSceneInfo{"bench-sphere", "bench-spec.md scene B: brick sphere of radius 4/pi, 1920x1080"},
    BuiltinSceneInfo{"quad", "one brick quad, head-on"},
    BuiltinSceneInfo{"cube", "a brick cube"},
    BuiltinSceneInfo{"sphere", "a brick UV sphere"},
    BuiltinSceneInfo{"torus", "a brick torus"},
    BuiltinSceneInfo{"mirrored-quad", "a quad whose right half mirrors its UVs (tangent handedness)"},
    BuiltinSceneInfo{"world-normal-sphere", "a brick sphere shaded from a world-space cube normal map"},
    BuiltinSceneInfo{"stone-sphere", "a cobblestone-covered sphere, displaced (real silhouettes)"},
    BuiltinSceneInfo{"cobblestone-floor", "a cobblestone floor (pom) with a plain box on it"},
    BuiltinSceneInfo{"landscape", "Musgrave's ridged fractal terrain, displaced at 1 px, low sun, shadows, sky"},
};

// The bench-spec brick textures and constants (section 5), shared by the brick scenes.
Material BrickMaterial() {
  const ProceduralMaps maps = BenchBrickMaps();
  Material m;
  m.albedo = maps.albedo;
  m.normal = maps.normal;
  m.height = maps.height;
  m.params.height_scale = static_cast<float>(bench_spec::kHeightScale);
  m.params.height_bias = -0.5f * m.params.height_scale;
  return m;
}

// Cobblestones, 8 x 8 stones per tile; the normal map is baked for the same height scale.
Material CobblestoneMaterial(float height_scale) {
  constexpr int kSize = 1024;
  constexpr uint32_t kSeed = 7;
  const ProceduralMaps maps = CobblestoneMaps(kSize, kSeed, 8, height_scale);
  Material m;
  m.albedo = maps.albedo;
  m.normal = maps.normal;
  m.height = maps.height;
  m.params.height_scale = height_scale;
  m.params.height_bias = -0.5f * height_scale;
  return m;
}

// An untextured surface of one linear colour.
Material PlainMaterial(glm::vec3 linear_rgb) {
  const auto byte = [](float c) { return static_cast<uint32_t>(std::lround(std::clamp(c, 0.0f, 1.0f) * 255.0f)); };
  TextureLevel texel{1, 1, {PackRgba8(byte(linear_rgb.r), byte(linear_rgb.g), byte(linear_rgb.b), 255)}};
  Material m;
  m.albedo = std::make_shared<Texture>(
      MakeMipmappedTexture(std::move(texel), 4, ColorSpace::kLinear, WrapMode::kRepeat, "plain"));
  return m;
}

// World-space normal cube of the brick sphere: the brick height wrapped as MakeUvSphere maps it (4 x 2
// repeats) and displaced by height_scale UV units. At the equator one UV unit is pi/2 world units
// along u and v alike, so the bricks are as deep as the tangent-space map draws them there; 512^2
// per face is about the brick texture's level 1 at the equator.
std::shared_ptr<const CubeMap> BrickSphereNormalCube(const Texture& height, float height_scale) {
  constexpr int kFaceSize = 512;
  const double amplitude = height_scale * std::numbers::pi / 2.0;
  return std::make_shared<CubeMap>(MakeCubeMap(
      BakeSphereNormalCube(kFaceSize, 1.0, amplitude, UvSphereHeight(height.levels[0], {4.0, 2.0})),
      ColorSpace::kLinear, "brick sphere world normals"));
}

Lighting SpecLight() {
  Lighting light;
  light.direction = bench_spec::LightDirection();
  return light;
}

Scene BenchScene(bool wall) {
  Scene s;
  s.name = wall ? "bench-wall" : "bench-sphere";
  s.description = wall ? "bench-spec.md scene A" : "bench-spec.md scene B";
  const bench_spec::Camera c = wall ? bench_spec::WallCamera() : bench_spec::SphereCamera();
  s.camera = {c.eye, c.target, c.up, bench_spec::kFovyDegrees, bench_spec::kNear, bench_spec::kFar};
  s.light = SpecLight();
  s.clear_color = bench_spec::kClearColor;
  s.width = bench_spec::kFrameWidth;
  s.height = bench_spec::kFrameHeight;
  s.linear_output = true;
  SceneObject object;
  object.name = wall ? "wall" : "sphere";
  object.mesh = std::make_shared<Mesh>(wall ? bench_spec::MakeWallMesh() : bench_spec::MakeSphereMesh());
  object.material = BrickMaterial();
  // bench-spec 5, D: uniform levels and fixed height mips; the wall is one quad patch.
  object.displacement.uniform = true;
  object.displacement.uniform_level = wall ? bench_spec::kWallTessLevel : bench_spec::kSphereTessLevel;
  object.displacement.height_lod = wall ? bench_spec::kWallDisplacementLod : bench_spec::kSphereDisplacementLod;
  object.displacement.scale = static_cast<float>(bench_spec::kHeightScale);
  if (wall) object.quad_patches = {0, 1, 2, 3};
  s.objects.push_back(std::move(object));
  return s;
}

Scene SingleObject(const char* name, const char* description, Mesh mesh, const CameraSettings& camera) {
  Scene s;
  s.name = name;
  s.description = description;
  s.camera = camera;
  s.light = SpecLight();
  SceneObject object;
  object.name = name;
  object.mesh = std::make_shared<Mesh>(std::move(mesh));
  object.material = BrickMaterial();
  object.displacement.scale = object.material.params.height_scale;
  s.objects.push_back(std::move(object));
  return s;
}

// The lecture's displaced landscape (after Musgrave's fractal terrains): a ridged multifractal height
// field tiled 2 x 2 on a 32 x 32 plane (wide enough that its sides stay out of view), displaced by
// up to 1.6 world units at about one pixel per micro-edge, seen from low over the valley floor so
// the ridges stand against the sky, lit by a low sun with shadow maps. The plane is 256 x 256 cells:
// a patch edge dices to at most 64 levels, so only cells nearer than about 1.4 units to the eye get
// micro-edges above 1 px.
Scene Landscape() {
  constexpr float kSide = 32.0f;   // world units
  constexpr float kTiles = 2.0f;   // terrain tiles per side: one tile spans 16 world units
  constexpr float kRelief = 1.6f;  // world units of white (the highest ridge)
  constexpr int kCells = 256;
  constexpr float kUvRelief = kRelief * kTiles / kSide;  // the same relief in UV units
  // Built once per process: 2048^2 texels of nine octaves take about a second.
  static const ProceduralMaps maps = FractalTerrainMaps(FractalTerrainParams{}, kUvRelief);
  Scene s;
  s.name = "landscape";
  s.description = "Musgrave's ridged multifractal terrain, displaced";
  // Over a valley floor (terrain about 0.1 high here), looking across it at the ranges beyond.
  s.camera.eye = {-1.8f, 0.55f, 10.0f};
  s.camera.target = {-2.6f, 0.0f, 0.0f};
  s.camera.fov_y_degrees = 35.0f;
  s.camera.far_plane = 60.0f;
  s.light.direction = glm::normalize(glm::vec3(-0.9f, 0.18f, -0.1f));  // from the left, 11 degrees up
  s.light.color = glm::vec3(1.0f, 0.9f, 0.75f);                          // a low, warm sun
  s.light.ambient = 0.22f;                                               // sky light in the shadows
  s.light.specular = 0.04f;                                              // rock and grass are matte
  s.clear_color_top = glm::vec4(0.13f, 0.27f, 0.62f, 1.0f);  // linear: deep blue overhead,
  s.clear_color = glm::vec4(0.55f, 0.66f, 0.80f, 1.0f);      // pale and hazy towards the horizon
  s.technique = Technique::kDisplacement;
  s.shadows.enabled = true;
  SceneObject terrain;
  terrain.name = "terrain";
  terrain.mesh = std::make_shared<Mesh>(MakeQuad(kSide, kTiles, kCells));
  terrain.model = glm::rotate(glm::mat4(1.0f), glm::radians(-90.0f), glm::vec3(1.0f, 0.0f, 0.0f));  // +z up to +y
  terrain.material.albedo = maps.albedo;
  terrain.material.normal = maps.normal;
  terrain.material.height = maps.height;
  SurfaceParams& p = terrain.material.params;
  p.height_scale = kUvRelief;  // for relief, pom and the normal map
  p.height_bias = -0.5f * p.height_scale;
  p.min_layers = 16;
  p.max_layers = 64;
  terrain.displacement.scale = kRelief;
  terrain.displacement.dice_rate = 1.0f;
  s.objects.push_back(std::move(terrain));
  return s;
}

}  // namespace

std::span<const BuiltinSceneInfo> BuiltinScenes() { return kScenes; }

bool IsBuiltinScene(std::string_view name) {
  for (const auto& info : kScenes) {
    if (name == info.name) return true;
  }
  return false;
}

Scene MakeBuiltinScene(std::string_view name) {
  if (name == "bench-wall") return BenchScene(true);
  if (name == "bench-sphere") return BenchScene(false);
  if (name == "brick-wall") {
    CameraSettings camera;
    camera.eye = {-1.1f, 0.35f, 1.0f};
    camera.target = {0.2f, 0.0f, 0.0f};
    Scene s = SingleObject("brick-wall", "a brick wall at a grazing angle", MakeQuad(3.0f, 3.0f), camera);
    s.technique = Technique::kPom;
    s.light.direction = glm::normalize(glm::vec3(-0.8f, 0.5f, 0.45f));
    return s;
  }
  if (name == "quad") {
    CameraSettings camera;
    camera.eye = {0.0f, 0.0f, 2.2f};
    return SingleObject("quad", "one brick quad, head-on", MakeQuad(2.0f, 1.0f), camera);
  }
  if (name == "cube") {
    CameraSettings camera;
    camera.eye = {1.6f, 1.3f, 2.0f};
    Scene s = SingleObject("cube", "a brick cube", MakeCube(1.4f, 1.0f), camera);
    s.turntable.enabled = true;
    return s;
  }
  if (name == "sphere") {
    CameraSettings camera;
    camera.eye = {0.0f, 0.4f, 3.2f};
    Scene s = SingleObject("sphere", "a brick UV sphere", MakeUvSphere(1.0f, 96, 48, {4, 2}), camera);
    s.turntable.enabled = true;
    return s;
  }
  if (name == "torus") {
    CameraSettings camera;
    camera.eye = {0.0f, 1.6f, 2.6f};
    Scene s = SingleObject("torus", "a brick torus", MakeTorus(), camera);
    s.turntable.enabled = true;
    return s;
  }
  if (name == "mirrored-quad") {
    CameraSettings camera;
    camera.eye = {0.0f, 0.0f, 2.0f};
    return SingleObject("mirrored-quad", "mirrored UVs", MakeMirroredQuad(2.0f), camera);
  }
  if (name == "world-normal-sphere") {
    CameraSettings camera;
    camera.eye = {0.0f, 0.4f, 3.2f};
    Scene s = SingleObject("world-normal-sphere", "world-space cube normal map", MakeUvSphere(1.0f, 96, 48, {4, 2}),
                           camera);
    Material& m = s.objects.front().material;
    m.normal_cube = BrickSphereNormalCube(*m.height, m.params.height_scale);
    m.params.normal_space = NormalSpace::kWorld;  // --normal-space tangent: the same bricks by uv
    s.turntable.enabled = true;  // the camera turns, the map stays right: it is fixed to the world
    return s;
  }
  if (name == "stone-sphere") {
    CameraSettings camera;
    camera.eye = {0.0f, 0.9f, 3.0f};
    Scene s = SingleObject("stone-sphere", "a cobblestone-covered sphere, displaced", MakeUvSphere(1.0f, 96, 48, {4, 2}),
                           camera);
    SceneObject& sphere = s.objects.front();
    sphere.material = CobblestoneMaterial(0.04f);
    sphere.displacement.scale = sphere.material.params.height_scale;
    s.technique = Technique::kDisplacement;
    s.turntable.enabled = true;
    return s;
  }
  if (name == "cobblestone-floor") {
    CameraSettings camera;
    camera.eye = {2.4f, 1.7f, 2.8f};
    camera.target = {0.0f, 0.2f, 0.0f};
    Scene s = SingleObject("cobblestone-floor", "a cobblestone floor with a box on it", MakeQuad(5.0f, 2.5f), camera);
    s.technique = Technique::kPom;
    s.light.direction = glm::normalize(glm::vec3(-0.55f, 0.6f, 0.6f));  // front left: the box's shadow falls in view
    s.turntable.enabled = true;
    SceneObject& floor = s.objects.front();
    floor.name = "floor";
    floor.model = glm::rotate(glm::mat4(1.0f), glm::radians(-90.0f), glm::vec3(1.0f, 0.0f, 0.0f));  // +z up to +y
    floor.material = CobblestoneMaterial(0.03f);
    floor.displacement.scale = floor.material.params.height_scale;
    SceneObject box;
    box.name = "box";
    box.mesh = std::make_shared<Mesh>(MakeCube(0.8f));
    box.model = glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.4f, 0.0f)), glm::radians(30.0f),
                            glm::vec3(0.0f, 1.0f, 0.0f));
    box.material = PlainMaterial({0.55f, 0.42f, 0.3f});
    box.technique = Technique::kTexture;  // plain: no surface detail, whatever the floor's technique
    s.objects.push_back(std::move(box));
    return s;
  }
  if (name == "landscape") return Landscape();
  throw std::invalid_argument("unknown scene '" + std::string(name) + "' (see `knurl list`)");
}

}  // namespace knurl
