// Image tests of the normal-mapping family (techniques/surface_functor-inl.h: MappedNormal in
// tangent, object and world space, the world-space cube lookup, bump from height): small frames
// rendered through SceneRenderer, compared pixel by pixel with a stated bound (max abs channel
// difference in linear colour, silhouette pixels left out). Failing frames go to OutputDir().
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <glm/gtc/matrix_transform.hpp>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "scenes/cube_normal_bake.h"
#include "scenes/procedural_textures.h"
#include "scenes/shapes.h"
#include "tests/techniques/surface_images.h"

namespace knurl {
namespace {

using test::CompareFrames;
using test::FrameDiff;
using test::RenderScene;
using test::WriteComparison;

Scene OneObject(Mesh mesh, Material material, const glm::mat4& model, glm::vec3 eye) {
  Scene s;
  s.name = "test";
  s.camera.eye = eye;
  s.camera.target = glm::vec3(model[3]);
  s.light.direction = glm::normalize(glm::vec3(-0.5f, 0.6f, 0.6f));
  SceneObject object;
  object.name = mesh.name;
  object.mesh = std::make_shared<Mesh>(std::move(mesh));
  object.model = model;
  object.material = std::move(material);
  s.objects.push_back(std::move(object));
  return s;
}

RenderSettings WithTechnique(Technique technique) {
  RenderSettings settings;
  settings.technique = technique;
  return settings;
}

// Checks that a and b agree within `bound` (max abs linear channel difference) wherever both are
// covered, away from silhouettes; writes both and their difference when they do not (or when
// KNURL_WRITE_TEST_IMAGES is set). Returns the measured difference.
FrameDiff CheckClose(const std::string& name, const FrameBuffer& a, const FrameBuffer& b,
                     float bound) {
  const FrameDiff d = CompareFrames(a, b);
  const bool write = d.max_abs > bound || std::getenv("KNURL_WRITE_TEST_IMAGES");
  const std::string where =
      write ? " (images in " + WriteComparison(name, a, b) + ")" : std::string();
  INFO(name << ": max " << d.max_abs << ", mean " << d.mean_abs << " over " << d.compared
            << " pixels, bound " << bound << where);
  CHECK(d.compared > 2000);
  CHECK(d.max_abs <= bound);
  return d;
}

// One texel of `texel` (data, linear), repeated.
std::shared_ptr<Texture> Solid(uint32_t texel) {
  return std::make_shared<Texture>(MakeMipmappedTexture(
      TextureLevel{1, 1, {texel}}, 4, ColorSpace::kLinear, WrapMode::kRepeat, "solid"));
}

// A 256^2 brick height field and its tangent-space normal map baked for height_scale (UV units of
// white): BakeNormalMap's strength is the height of white in texels, height_scale * 256.
Material BakedBricks(float height_scale) {
  BrickParams bricks;
  bricks.size = 256;
  bricks.mortar = 6.0;
  bricks.bevel = 3.0;
  bricks.noise_cell = 4;
  const TextureLevel height = BrickHeight(bricks);
  Material m;
  m.height = std::make_shared<Texture>(
      MakeMipmappedTexture(height, 1, ColorSpace::kLinear, WrapMode::kRepeat, "brick height"));
  m.normal = std::make_shared<Texture>(
      MakeMipmappedTexture(BakeNormalMap(height, height_scale * bricks.size, true), 4,
                           ColorSpace::kLinear, WrapMode::kRepeat, "brick normal"));
  m.albedo = Solid(PackRgba8(110, 110, 110, 255));  // 0.43 linear: lit values stay below 1
  m.params.height_scale = height_scale;
  return m;
}

// Blinn-Phong of bench-spec section 1 in double (grey albedo, white light): the functor's formula.
double BlinnPhongReference(const Lighting& light, double albedo, glm::dvec3 n, glm::dvec3 l,
                           glm::dvec3 v) {
  const double n_dot_l = glm::dot(n, l);
  const double n_dot_h = std::max(glm::dot(n, glm::normalize(l + v)), 0.0);
  const double spec = n_dot_l > 0.0 ? light.specular * std::pow(n_dot_h, light.shininess) : 0.0;
  return albedo * (light.ambient + std::max(n_dot_l, 0.0)) + spec;
}

// A 64^2 height field of smooth periodic bumps (two and three periods per side), in [0.05, 0.95].
TextureLevel SmoothBumps() {
  TextureLevel level{64, 64, std::vector<uint32_t>(64 * 64)};
  for (int y = 0; y < 64; ++y) {
    for (int x = 0; x < 64; ++x) {
      const double h = 0.5 + 0.25 * std::sin(2 * std::numbers::pi * 2 * x / 64.0) +
                       0.2 * std::cos(2 * std::numbers::pi * 3 * y / 64.0);
      level.texels[y * 64 + x] = PackRgba8(static_cast<uint32_t>(std::lround(h * 255)), 0, 0, 255);
    }
  }
  return level;
}

// MakeQuad's mesh (T = +x, B = +y, N = +z) turned by `frame` inside the object, so that its
// object-space normals differ from its tangent-space ones.
Mesh TurnedQuad(const glm::mat3& frame, int cells) {
  Mesh m = MakeQuad(2.0f, 1.0f, cells);
  for (size_t i = 0; i < m.VertexCount(); ++i) {
    m.positions[i] = frame * m.positions[i];
    m.normals[i] = frame * m.normals[i];
    m.tangents[i] = glm::vec4(frame * glm::vec3(m.tangents[i]), m.tangents[i].w);
  }
  return m;
}

// The object-space map of a planar surface whose tangent frame is the constant `tbn`: each texel
// decoded, n_obj = TBN n_tangent, encoded again (as a baker does from a tangent-space map).
TextureLevel ObjectSpaceFromTangent(const TextureLevel& tangent_map, const glm::dmat3& tbn) {
  TextureLevel out = tangent_map;
  const auto q8 = [](double v) {
    return static_cast<uint32_t>(std::floor(std::clamp(v, 0.0, 1.0) * 255.0 + 0.5));
  };
  for (uint32_t& texel : out.texels) {
    const glm::dvec3 n_t(((texel >> 0) & 0xFFu) / 255.0 * 2 - 1,
                         ((texel >> 8) & 0xFFu) / 255.0 * 2 - 1,
                         ((texel >> 16) & 0xFFu) / 255.0 * 2 - 1);
    const glm::dvec3 n = glm::normalize(tbn * glm::normalize(n_t));
    texel = PackRgba8(q8(n.x * 0.5 + 0.5), q8(n.y * 0.5 + 0.5), q8(n.z * 0.5 + 0.5), 255);
  }
  return out;
}

// A light about 45 degrees off the normal of the surface whose (T, B, N) is `frame` in the world.
glm::vec3 LightOn(const glm::mat3& frame) {
  return glm::normalize(frame * glm::vec3(-0.55f, 0.45f, 0.7f));
}

// A rotated and translated placement (rotation about a skewed axis, not a multiple of 90 degrees).
glm::mat4 Placed() {
  return glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(0.4f, -0.3f, -0.5f)),
                     glm::radians(40.0f), glm::normalize(glm::vec3(0.4f, 1.0f, 0.2f)));
}

TEST_CASE("a flat normal map and bump of a constant height give the geometric shading",
          "[normal_mapping]") {
  // Reference per pixel centre, in double: the ray through it meets the quad's plane at P; V =
  // normalize(eye - P); Blinn-Phong of the geometric normal N. Bump of a constant height is N
  // itself; the flat map's bytes (128, 128, 255) decode to normalize(1/255, 1/255, 1) in tangent
  // space, so its reference is that vector through the quad's TBN (the bytes cannot say 0.5
  // exactly).
  constexpr int kW = 160, kH = 120;
  const glm::mat4 model = Placed();
  const glm::vec3 eye = glm::vec3(model[3]) + glm::mat3(model) * glm::vec3(0.3f, 0.2f, 1.8f);
  Material flat, constant;
  flat.normal = Solid(PackRgba8(128, 128, 255, 255));
  flat.albedo = constant.albedo = Solid(PackRgba8(110, 110, 110, 255));
  const double albedo = 110.0 / 255.0;
  constant.height = Solid(PackRgba8(90, 90, 90, 255));
  Scene flat_scene = OneObject(MakeQuad(2.0f, 1.0f), flat, model, eye);
  const glm::dvec3 n_world = glm::normalize(glm::dvec3(glm::mat3(model) * glm::vec3(0, 0, 1)));
  const glm::dvec3 t_world = glm::normalize(glm::dvec3(glm::mat3(model) * glm::vec3(1, 0, 0)));
  const glm::dvec3 b_world = glm::cross(n_world, t_world);
  const glm::dvec3 centre(model[3]);
  const glm::dvec3 eye_d(eye);
  // Light mirrored about N from the view of the quad's centre, a little off: the highlight is in
  // view.
  const glm::dvec3 v0 = glm::normalize(eye_d - centre);
  flat_scene.light.direction =
      glm::vec3(glm::normalize(2.0 * glm::dot(n_world, v0) * n_world - v0 + 0.3 * t_world));
  Scene bump_scene = flat_scene;
  bump_scene.objects.front().material = constant;
  const auto normal_frame = RenderScene(flat_scene, WithTechnique(Technique::kNormal), kW, kH);
  const auto bump_frame = RenderScene(bump_scene, WithTechnique(Technique::kBump), kW, kH);
  RenderSettings sizing;
  sizing.width = kW, sizing.height = kH;
  const glm::dmat4 inverse_vp =
      glm::inverse(glm::dmat4(SceneRenderer(flat_scene, sizing).ViewProjection(0)));
  const glm::dvec3 l(flat_scene.light.direction);
  const double d = 1.0 / 255.0;
  const glm::dvec3 n_flat = glm::normalize(t_world * d + b_world * d + n_world);
  double flat_error = 0.0, bump_error = 0.0, byte_effect = 0.0;
  int pixels = 0;
  for (int y = 1; y < kH - 1; ++y) {
    for (int x = 1; x < kW - 1; ++x) {
      bool interior = true;  // the pixel and its 8 neighbours covered: no edge pixels
      for (int k = 0; k < 9; ++k)
        interior = interior && normal_frame->DepthAt(x + k % 3 - 1, y + k / 3 - 1) < 1.0f;
      if (!interior) continue;
      const double ndc_x = (x + 0.5) / kW * 2.0 - 1.0, ndc_y = 1.0 - (y + 0.5) / kH * 2.0;
      const glm::dvec4 near = inverse_vp * glm::dvec4(ndc_x, ndc_y, -1.0, 1.0);
      const glm::dvec4 far = inverse_vp * glm::dvec4(ndc_x, ndc_y, 1.0, 1.0);
      const glm::dvec3 a = glm::dvec3(near) / near.w, dir = glm::dvec3(far) / far.w - a;
      const glm::dvec3 p = a + dir * (glm::dot(centre - a, n_world) / glm::dot(dir, n_world));
      const glm::dvec3 v = glm::normalize(eye_d - p);
      const double geometric = BlinnPhongReference(flat_scene.light, albedo, n_world, l, v);
      const double flat_ref = BlinnPhongReference(flat_scene.light, albedo, n_flat, l, v);
      flat_error = std::max(flat_error, std::abs(normal_frame->ColorAt(x, y).g - flat_ref));
      bump_error = std::max(bump_error, std::abs(bump_frame->ColorAt(x, y).g - geometric));
      byte_effect = std::max(byte_effect, std::abs(flat_ref - geometric));
      ++pixels;
    }
  }
  INFO("pixels " << pixels << "; bump vs geometric " << bump_error << ", flat map vs its reference "
                 << flat_error << ", the byte 128's own effect " << byte_effect);
  CHECK(pixels > 5000);
  CHECK(bump_error < 1e-4);   // measured 8e-6: float rounding, 1/256-pixel vertex snapping
  CHECK(flat_error < 1e-4);   // measured 8e-6
  CHECK(byte_effect < 0.01);  // 0.0058 here, the most a 1/255 tilt changes this picture
  CheckClose("flat-map-vs-constant-bump", *normal_frame, *bump_frame,
             static_cast<float>(byte_effect) + 1e-4f);
}

TEST_CASE(
    "object- and tangent-space maps of one height field give the same image on a placed object",
    "[normal_mapping]") {
  // The quad is turned inside its object (frame), then rotated and translated into the world; its
  // object-space map holds TBN n_tangent of the tangent-space map's texels. Both quantise normals
  // to 8 bits independently, which bounds the difference.
  const glm::mat3 frame =
      glm::mat3(glm::rotate(glm::mat4(1.0f), glm::radians(50.0f), glm::vec3(1.0f, 0.5f, 0.0f)));
  const Material tangent = BakedBricks(0.04f);
  const TextureLevel& tangent_map = tangent.normal->levels[0];
  Material object = tangent;
  object.normal = std::make_shared<Texture>(
      MakeMipmappedTexture(ObjectSpaceFromTangent(tangent_map, glm::dmat3(frame)), 4,
                           ColorSpace::kLinear, WrapMode::kRepeat, "object"));
  object.params.normal_space = NormalSpace::kObject;
  const glm::mat4 model = Placed();
  const glm::vec3 eye =
      glm::vec3(model[3]) + glm::mat3(model) * frame * glm::vec3(0.4f, 0.3f, 2.6f);
  Scene with_tangent = OneObject(TurnedQuad(frame, 4), tangent, model, eye);
  with_tangent.light.direction = LightOn(glm::mat3(model) * frame);
  Scene with_object = with_tangent;
  with_object.objects.front().material = object;
  const auto a = RenderScene(with_tangent, WithTechnique(Technique::kNormal), 192, 144);
  const auto b = RenderScene(with_object, WithTechnique(Technique::kNormal), 192, 144);
  const FrameDiff d = CheckClose("object-vs-tangent", *a, *b, 0.025f);  // measured 0.011
  CHECK(d.mean_abs < 0.003f);                                           // measured 0.0011
}

TEST_CASE("a normal map that is not unit length shades as its normalised version", "[normal_mapping]") {
  // Texels (160, 128, 191) decode to c * 2 - 1 = (0.255, 0.004, 0.498), length 0.56. The shader
  // normalises, so they must shade like (186, 128, 241), the bytes nearest that direction (0.26
  // degrees off it after decoding): a short map must neither darken nor produce NaN.
  const glm::mat4 model = Placed();
  const glm::vec3 eye = glm::vec3(model[3]) + glm::mat3(model) * glm::vec3(0.3f, 0.2f, 1.8f);
  Material short_normals, unit_normals;
  short_normals.albedo = unit_normals.albedo = Solid(PackRgba8(110, 110, 110, 255));
  short_normals.normal = Solid(PackRgba8(160, 128, 191, 255));
  unit_normals.normal = Solid(PackRgba8(186, 128, 241, 255));
  Material flat = short_normals;
  flat.normal = Solid(PackRgba8(128, 128, 255, 255));
  for (LightingSpace space : {LightingSpace::kWorldPerPixel, LightingSpace::kTangentPerVertex}) {
    short_normals.params.lighting_space = unit_normals.params.lighting_space = space;
    flat.params.lighting_space = space;
    const Scene short_scene = OneObject(MakeQuad(2.0f, 1.0f), short_normals, model, eye);
    Scene unit_scene = short_scene, flat_scene = short_scene;
    unit_scene.objects.front().material = unit_normals;
    flat_scene.objects.front().material = flat;
    const auto a = RenderScene(short_scene, WithTechnique(Technique::kNormal), 128, 96);
    const auto b = RenderScene(unit_scene, WithTechnique(Technique::kNormal), 128, 96);
    const auto c = RenderScene(flat_scene, WithTechnique(Technique::kNormal), 128, 96);
    const FrameDiff d = CheckClose("short-vs-unit-normal-map", *a, *b, 0.005f);  // measured 0
    CHECK(d.compared > 3000);
    CHECK(CompareFrames(*a, *c).max_abs > 0.02f);  // the map's 27-degree tilt shows (0.026)
  }
}

TEST_CASE("bump from a height field and the normal map baked from it agree", "[normal_mapping]") {
  // Bump differentiates the bilinear height one texel either side; the map holds the same central
  // differences at texel centres, interpolated between them. Magnified (LOD 0), a smooth field.
  constexpr float kHeightScale = 0.05f;  // UV units of white; BakeNormalMap wants texels: * 64
  const TextureLevel height = SmoothBumps();
  Material bump, mapped;
  bump.height = std::make_shared<Texture>(
      MakeMipmappedTexture(height, 1, ColorSpace::kLinear, WrapMode::kRepeat, "h"));
  bump.params.height_scale = kHeightScale;
  bump.albedo = mapped.albedo = Solid(PackRgba8(110, 110, 110, 255));
  mapped.normal = std::make_shared<Texture>(
      MakeMipmappedTexture(BakeNormalMap(height, kHeightScale * 64, true), 4, ColorSpace::kLinear,
                           WrapMode::kRepeat, "n"));
  const glm::mat4 model = Placed();
  const glm::vec3 eye = glm::vec3(model[3]) + glm::mat3(model) * glm::vec3(0.3f, 0.4f, 2.4f);
  Scene with_bump = OneObject(MakeQuad(2.0f, 1.0f), bump, model, eye);
  with_bump.light.direction = LightOn(glm::mat3(model));
  Scene with_map = with_bump;
  with_map.objects.front().material = mapped;
  const auto a = RenderScene(with_bump, WithTechnique(Technique::kBump), 192, 144);
  const auto b = RenderScene(with_map, WithTechnique(Technique::kNormal), 192, 144);
  const FrameDiff d = CheckClose("bump-vs-baked", *a, *b, 0.015f);  // measured 0.0068
  CHECK(d.mean_abs < 0.002f);                                       // measured 0.0009
}

TEST_CASE("lighting in tangent space per vertex matches world space per pixel on a fine grid",
          "[normal_mapping][lighting_space]") {
  // Per vertex, L and V go through the transposed TBN and are interpolated; per pixel, the map's
  // normal goes to world space. They differ only by interpolating V (L is constant) across a
  // triangle: on a 16 x 16 grid that is small, on 2 triangles close to the eye visibly larger.
  Material m = BakedBricks(0.04f);
  const glm::mat4 model =
      glm::rotate(glm::mat4(1.0f), glm::radians(35.0f), glm::vec3(0.3f, 1.0f, 0.0f));
  const glm::vec3 eye(0.5f, 0.4f, 2.4f);
  float fine_max = 0.0f;
  for (const int cells : {16, 1}) {
    Material per_vertex = m;
    per_vertex.params.lighting_space = LightingSpace::kTangentPerVertex;
    const auto a = RenderScene(OneObject(MakeQuad(2.0f, 2.0f, cells), m, model, eye),
                               WithTechnique(Technique::kNormal), 192, 144);
    const auto b = RenderScene(OneObject(MakeQuad(2.0f, 2.0f, cells), per_vertex, model, eye),
                               WithTechnique(Technique::kNormal), 192, 144);
    if (cells == 16) {
      fine_max = CheckClose("lighting-space-fine", *a, *b, 0.001f)
                     .max_abs;  // measured 0.00008; 2 triangles: 0.027
    } else {
      const FrameDiff coarse = CompareFrames(*a, *b);
      INFO("2 triangles: max " << coarse.max_abs << " (16 x 16 cells: " << fine_max << ")");
      CHECK(coarse.max_abs > 2.0f * fine_max);  // the difference is the interpolation of V
    }
  }
}

TEST_CASE("a world-space cube map of an undisplaced sphere shades like the geometric normal",
          "[normal_mapping][cube_map]") {
  // On a sphere the direction from the centre is the interpolated vertex normal exactly, so only
  // the map's 8-bit quantisation and bilinear filtering of the directions remain.
  Material flat;  // no normal map: (0.5, 0.5, 1) everywhere, the geometric normal
  Material cube;
  cube.normal_cube = std::make_shared<CubeMap>(
      MakeCubeMap(BakeSphereNormalCube(64, 1.0, 0.0, [](const glm::dvec3&) { return 0.0; }),
                  ColorSpace::kLinear, "round"));
  cube.params.normal_space = NormalSpace::kWorld;
  const glm::mat4 model = glm::translate(glm::mat4(1.0f), glm::vec3(0.3f, -0.2f, 0.1f));
  const glm::vec3 eye(0.3f, 0.2f, 3.3f);
  const auto a = RenderScene(OneObject(MakeUvSphere(1.0f, 96, 48), flat, model, eye),
                             WithTechnique(Technique::kNormal), 160, 160);
  const auto b = RenderScene(OneObject(MakeUvSphere(1.0f, 96, 48), cube, model, eye),
                             WithTechnique(Technique::kNormal), 160, 160);
  CheckClose("cube-undisplaced", *a, *b, 0.02f);  // measured 0.012
}

}  // namespace
TEST_CASE("glTF's baseColorFactor scales the albedo and normalTexture.scale 0 flattens the map",
          "[normal_mapping]") {
  constexpr int kW = 96, kH = 72;
  const glm::mat4 model = Placed();
  const glm::vec3 eye = glm::vec3(model[3]) + glm::mat3(model) * glm::vec3(0.3f, 0.2f, 1.8f);
  Material tilted;
  tilted.albedo = Solid(PackRgba8(110, 110, 110, 255));
  tilted.normal = Solid(PackRgba8(230, 40, 180, 255));
  Scene scene = OneObject(MakeQuad(2.0f, 1.0f), tilted, model, eye);
  scene.light.specular = 0.0f;  // the specular term is not scaled by the albedo
  const RenderSettings normal = WithTechnique(Technique::kNormal);
  const auto plain = RenderScene(scene, normal, kW, kH);
  Scene factored = scene;
  factored.objects[0].material.params.albedo_factor = glm::vec4(0.5f, 0.25f, 1.0f, 1.0f);
  const auto scaled = RenderScene(factored, normal, kW, kH);
  double worst = 0.0;
  int pixels = 0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      if (plain->DepthAt(x, y) >= 1.0f) continue;
      const glm::vec4 a = plain->ColorAt(x, y), b = scaled->ColorAt(x, y);
      worst = std::max({worst, std::abs(b.r - 0.5 * a.r), std::abs(b.g - 0.25 * a.g), std::abs(double{b.b} - a.b)});
      ++pixels;
    }
  }
  INFO("pixels " << pixels << ", worst deviation from the factor " << worst);
  CHECK(pixels > 2000);
  CHECK(worst < 1e-6);

  // Scale 0 leaves (0, 0, z): the tilted map and the flat one shade alike, which they do not at 1.
  Scene flattened = scene, flat_scale0 = scene;
  flattened.objects[0].material.params.normal_scale = 0.0f;
  flat_scale0.objects[0].material.normal = Solid(PackRgba8(128, 128, 255, 255));
  flat_scale0.objects[0].material.params.normal_scale = 0.0f;
  const auto tilted_flat = RenderScene(flattened, normal, kW, kH);
  const auto flat_flat = RenderScene(flat_scale0, normal, kW, kH);
  CHECK(CompareFrames(*tilted_flat, *flat_flat).max_abs < 1e-6f);
  CHECK(CompareFrames(*plain, *tilted_flat).max_abs > 0.02f);
}

}  // namespace knurl
