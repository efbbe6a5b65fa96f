// The parameter block every surface-detail functor reads: textures, light, camera and the
// technique's constants. Plain data shared by all SIMD targets; owned by the caller for the frame.
#pragma once

#include <glm/glm.hpp>

#include "techniques/cube_map.h"
#include "techniques/max_mip_chain.h"
#include "techniques/shadow_map.h"
#include "techniques/texture_view.h"

namespace knurl {

// Varyings a mesh-based technique interpolates, in this order (see surface_geometry.h). Lighting in
// tangent space per vertex appends the light and view directions in each vertex's tangent frame.
enum SurfaceVarying : int {
  kVaryingPosition = 0,  // world position, 3 floats
  kVaryingNormal = 3,    // world normal, 3
  kVaryingTangent = 6,   // world tangent xyz + handedness w, 4
  kVaryingUv = 10,       // texture coordinate, 2
  kSurfaceVaryingCount = 12,
  kVaryingLightTangent = 12,  // LightingSpace::kTangentPerVertex only: TBN^T L, 3
  kVaryingViewTangent = 15,   // TBN^T V, 3
  kTangentLitVaryingCount = 18,
};

// What `texture` reads, in the layout of its own draws (WriteTexturedVaryings): the normal and uv,
// then the position, only where the light or a shadow map needs it. Its draws interpolate these 5
// or 8 instead of the 12 above, as a GL linker drops the varyings a fragment shader does not read.
enum TexturedVarying : int {
  kTexturedNormal = 0,    // world normal, 3
  kTexturedUv = 3,        // texture coordinate, 2
  kTexturedPosition = 5,  // world position, 3
  kTexturedVaryingCount = 8,
};

enum class NormalSpace { kTangent, kObject, kWorld };
enum class HeightConvention { kHeight, kDepth };  // bright = high (mybrick) or bright = deep (LearnOpenGL)
enum class ShadowMode { kNone, kHard, kSoft };
// Where lighting happens: light and view into tangent space per vertex by the transposed TBN,
// interpolated (the varyings above), or the normal into world space per pixel, n = T n.x + B n.y +
// N n.z, lit with the world light and view. They differ only where interpolating L and V differs
// from evaluating them per pixel (tests state by how much).
enum class LightingSpace { kTangentPerVertex, kWorldPerPixel };

// Punctual lights as glTF's KHR_lights_punctual defines them: a directional light (parallel rays,
// no falloff), a point light, and a spot light (a point light with a cone about its axis).
enum class LightType { kDirectional, kPoint, kSpot };

struct Lighting {
  LightType type = LightType::kDirectional;
  glm::vec3 direction{-0.5f, 0.6f, 0.6f};  // directional: towards the light, unit length
  glm::vec3 position{0.0f, 3.0f, 0.0f};    // point and spot: where the light is (world)
  glm::vec3 spot_axis{0.0f, -1.0f, 0.0f};  // spot: the direction it shines in, unit length
  // Point and spot: radiant intensity; the direct terms are color * intensity / d^2 (glTF's
  // inverse-square law), windowed to zero at `range` when range > 0.
  float intensity = 1.0f;
  float range = 0.0f;
  // Spot: full intensity inside the inner cone, none outside the outer one, and glTF's falloff
  // between: ((cos a - cos outer) / (cos inner - cos outer))^2 clamped to [0, 1]. Half-angles.
  float inner_cone_degrees = 20.0f;
  float outer_cone_degrees = 30.0f;
  glm::vec3 color{1.0f};
  float ambient = 0.1f;
  float specular = 0.3f;
  float shininess = 32.0f;  // must be a power of two up to 256 for the fast path
  bool diffuse_only_no_ambient = false;  // bench T: albedo * max(Ng.L, 0)
};

// Whether `texture` under `light` reads the position (a shadow map too: `shadows`).
inline bool TexturedReadsPosition(const Lighting& light, bool shadows) {
  return light.type != LightType::kDirectional || shadows;
}

struct SurfaceParams {
  TextureView albedo;
  TextureView normal;          // tangent-, object- or world-space normal map; RG8: two-channel tangent space
  // The albedo and normal maps paired texel by texel (PackedTexture's two-texture layout) where
  // both are linear RGBA8 of one size: fetched together at the shading coordinate. level_count 0:
  // not paired.
  TextureView albedo_normal;
  // The albedo as vertical texel pairs (PackedTexture::Layout::kRgba8VerticalPairs) where it is
  // linear RGBA8 repeating on power-of-two sizes, for the techniques that fetch it alone.
  // level_count 0: none.
  TextureView albedo_pairs;
  TextureView height;          // kHeightFootprint layout
  glm::vec3 eye{0.0f};         // world-space camera position
  Lighting light;
  NormalSpace normal_space = NormalSpace::kTangent;
  LightingSpace lighting_space = LightingSpace::kWorldPerPixel;  // per vertex needs the 18-float layout
  bool normal_green_down = false;  // DirectX-style map: flip the green channel
  bool normal_two_channel = false; // the map is packed as RG8 and z = sqrt(1 - x^2 - y^2) rebuilt (tangent space only)
  float normal_scale = 1.0f;       // glTF normalTexture.scale: n = normalize(n * (s, s, 1))
  glm::vec4 albedo_factor{1.0f};   // glTF baseColorFactor: multiplies the albedo texel (linear)
  glm::mat3 object_to_world{1.0f}; // for object-space normal maps (rotation * uniform scale)
  // World-space normals by direction (kWorld): looked up with P - cube_centre, the direction from
  // the object's origin; nullptr: kWorld reads `normal` by uv.
  const CubeMapView* normal_cube = nullptr;
  glm::vec3 cube_centre{0.0f};
  HeightConvention height_convention = HeightConvention::kHeight;
  float height_scale = 0.08f;  // UV units per unit of height
  float height_bias = -0.04f;  // parallax: offset = (h * scale + bias)
  float bump_strength = 1.0f;  // bump: multiplies height_scale for the gradient
  int min_layers = 8;
  int max_layers = 32;
  int refine_steps = 6;
  int max_anisotropy = 1;  // albedo and normal maps: 1 trilinear, up to 16 anisotropic samples
  // relief-exact: the height map's max-mip chain (filled in at render time), the level-0 surface it
  // hits, and the hierarchy iterations per ray before the fallback (height_field_traversal-inl.h;
  // 128 covers more than 99.9 % of bench-wall's rays, README).
  MaxMipView height_bounds;
  ExactSurface exact_surface = ExactSurface::kBilinear;
  int exact_step_cap = 128;
  ShadowMode self_shadow = ShadowMode::kNone;
  float shadow_softness = 4.0f;
  bool discard_outside_uv = false;  // silhouettes on non-tiling surfaces
  bool write_depth = false;         // relief/pom: depth of the found intersection
  glm::mat4 view_projection{1.0f};  // for depth out
  ShadowMapView shadow_map;         // depth == nullptr: no shadow map
};

}  // namespace knurl
