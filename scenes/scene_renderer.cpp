#include "scenes/scene_renderer.h"

#include <cmath>
#include <stdexcept>

#include "rasterizer/depth_only.h"
#include "rasterizer/resolve.h"
#include "scenes/scene_camera.h"
#include "techniques/displacement_stage.h"
#include "techniques/patch_occlusion.h"
#include "techniques/punctual_light.h"

namespace knurl {

struct SceneRenderer::ObjectDraw {
  SurfaceVertices vertices;
  std::vector<float> tangent_lit;  // LightingSpace::kTangentPerVertex: kTangentLitVaryingCount per vertex
  std::vector<float> textured;     // `texture`: textured_count per vertex (WriteTexturedVaryings)
  int textured_count = 0;
  std::unique_ptr<GeometrySource> geometry;  // displacement: diced again for every frame's view
  std::unique_ptr<IndexedMeshSource> mesh;   // the others: one source kept across frames
  SurfaceParams params;
  Technique technique;
  DrawCommand command;
  float height_slope = -1.0f;  // displacement with a fixed height mip: HeightSlopeBound, for back-face culling
  std::vector<PatchCone> patch_cones;  // and its triangle patches' PatchCones, the same in every frame
  DisplacedSurfaceSource* displaced = nullptr;  // geometry, when it is a displacement's
};

namespace {

// Albedo maps up to this size also get the vertical-pairs layout (twice the texels' memory: 8 MB
// of 1024^2 level 0, 128 MB of 4096^2); larger ones are sampled from the plain layout only.
constexpr int kMaxVerticalPairsSize = 4096;

// The height mip a displacement draw samples: the object's, but adaptive dicing asked for by
// --dice-rate (also of the bench scenes, whose own mip is bench-spec's for uniform D) takes the
// stage's default, the height field itself.
float HeightLodOf(const SceneObject& object, const RenderSettings& settings) {
  return settings.dice_rate ? DisplacementSettings{}.height_lod : object.displacement.height_lod;
}

// Whether a displacement draw dices adaptively: --dice-rate asks for it on any scene.
bool DicesAdaptively(const SceneObject& object, const RenderSettings& settings) {
  return settings.dice_rate || !object.displacement.uniform;
}

Texture SolidTexture(uint32_t texel, const char* name) {
  TextureLevel level{1, 1, {texel}};
  return MakeMipmappedTexture(level, 4, ColorSpace::kLinear, WrapMode::kRepeat, name);
}

}  // namespace

SceneRenderer::SceneRenderer(const Scene& scene, const RenderSettings& settings)
    : scene_(scene),
      settings_(settings),
      width_(settings.width > 0 ? settings.width : scene.width),
      height_(settings.height > 0 ? settings.height : scene.height) {
  flat_normal_storage_ = std::make_unique<PackedTexture>(SolidTexture(PackRgba8(128, 128, 255, 255), "flat-normal"),
                                                         PackedTexture::Layout::kRgba8);
  white_storage_ = std::make_unique<PackedTexture>(SolidTexture(PackRgba8(255, 255, 255, 255), "white"),
                                                   PackedTexture::Layout::kHeightFootprint);
  flat_normal_ = flat_normal_storage_->View();
  white_ = white_storage_->View();
  ValidateLight(scene.light, ("scene '" + scene.name + "'").c_str());
  if (settings.shadows && scene.light.type == LightType::kPoint) {
    throw std::invalid_argument("shadow maps need a directional or spot light (a point light would need a cube "
                                "shadow map, which knurl does not have): use --shadows off or another light");
  }
  for (const SceneObject& object : scene.objects) {
    auto draw = std::make_unique<ObjectDraw>();
    draw->technique = object.technique.value_or(settings.technique);
    const TechniqueInfo& info = InfoOf(draw->technique);
    if (!object.mesh->HasUvs() && draw->technique != Technique::kTexture) {
      throw std::invalid_argument("object '" + object.name + "': technique '" + info.name +
                                  "' needs texture coordinates and mesh '" + object.mesh->name + "' has none");
    }
    if (info.uses_height && !object.material.height) {
      throw std::invalid_argument("object '" + object.name + "': technique '" + info.name + "' needs a height map");
    }
    draw->vertices = BuildSurfaceVertices(*object.mesh, object.model);
    draw->params = object.material.params;
    draw->params.light = scene.light;
    draw->params.object_to_world = glm::mat3(object.model);
    // Micro-vertices of displacement carry the 12-float layout; plain texturing has no tangent frame.
    if (draw->technique == Technique::kDisplacement || draw->technique == Technique::kTexture) {
      draw->params.lighting_space = LightingSpace::kWorldPerPixel;
    }
    if (object.material.normal_cube) {
      auto& cube = packed_cubes_[object.material.normal_cube.get()];
      if (!cube) cube = std::make_unique<PackedCubeMap>(*object.material.normal_cube);
      draw->params.normal_cube = &cube->View();
      draw->params.cube_centre = glm::vec3(object.model[3]);
    }
    draw->params.albedo = object.material.albedo ? Packed(object.material.albedo, PackedTexture::Layout::kRgba8) : white_;
    const bool two_channel = draw->params.normal_two_channel ||
                             (object.material.normal && object.material.normal->format == TexelFormat::kRg8);
    if (two_channel && draw->params.normal_space != NormalSpace::kTangent) {
      throw std::invalid_argument("object '" + object.name +
                                  "': normal format rg needs a tangent-space normal map (object- and world-space "
                                  "normals may have z < 0, which two channels cannot rebuild)");
    }
    draw->params.normal_two_channel = two_channel;
    draw->params.normal = object.material.normal
                              ? Packed(object.material.normal,
                                       two_channel ? PackedTexture::Layout::kRg8 : PackedTexture::Layout::kRgba8)
                              : flat_normal_;
    // Techniques that fetch both maps at one coordinate fetch them as one paired texture
    // (displacement with the surface's own normals reads no normal map).
    const bool maps_at_one_coordinate =
        draw->technique != Technique::kTexture && draw->technique != Technique::kBump &&
        !(draw->technique == Technique::kDisplacement && object.displacement.normals == DisplacementNormals::kSurface);
    if (maps_at_one_coordinate && object.material.albedo && object.material.normal && !two_channel &&
        !object.material.normal_cube && PackedTexture::CanPair(*object.material.albedo, *object.material.normal)) {
      draw->params.albedo_normal = Paired(object.material.albedo, object.material.normal);
    }
    const Texture* albedo = object.material.albedo.get();
    if (albedo && draw->params.albedo_normal.level_count == 0 && PackedTexture::CanPairVertically(*albedo) &&
        albedo->levels[0].width <= kMaxVerticalPairsSize && albedo->levels[0].height <= kMaxVerticalPairsSize) {
      draw->params.albedo_pairs = Packed(object.material.albedo, PackedTexture::Layout::kRgba8VerticalPairs);
    }
    draw->params.height = object.material.height
                              ? Packed(object.material.height, PackedTexture::Layout::kHeightFootprint)
                              : white_;
    if (draw->technique == Technique::kReliefExact) {
      draw->params.height_bounds = MaxMip(*object.material.height, draw->params);
    }
    if (draw->technique == Technique::kTexture) {
      if (scene.linear_output) draw->params.light.diffuse_only_no_ambient = true;  // bench-spec T
      draw->textured_count = WriteTexturedVaryings(draw->vertices, TexturedReadsPosition(scene.light, settings.shadows),
                                                   draw->textured);
    }
    draw->command.shade = draw->technique == Technique::kDisplacement
                              ? DisplacementShader(object.displacement.normals)
                              : SurfaceShader(draw->technique, draw->params.write_depth);
    if (draw->technique == Technique::kDisplacement && HeightLodOf(object, settings) >= 0.0f) {
      draw->height_slope = HeightSlopeBound(*object.material.height);  // once: O(texels)
      DisplacementSettings displacement = object.displacement;
      displacement.height_slope = draw->height_slope;
      draw->patch_cones = PatchCones(draw->vertices, object.mesh->indices, displacement);
    }
    draw->command.params = &draw->params;
    objects_.push_back(std::move(draw));
  }
  // Occlusion passes when a draw dices adaptively and every draw tests and writes depth, so that
  // drawing some patches after the rest changes nothing but exact depth ties.
  bool adaptive = false, all_depth = true;
  for (size_t i = 0; i < objects_.size(); ++i) {
    const ObjectDraw& draw = *objects_[i];
    adaptive = adaptive || (draw.technique == Technique::kDisplacement && DicesAdaptively(scene.objects[i], settings));
    all_depth = all_depth && draw.command.state.depth_test && draw.command.state.depth_write;
  }
  occlusion_passes_ = adaptive && all_depth;
}

SceneRenderer::~SceneRenderer() = default;

const TextureView& SceneRenderer::Packed(const std::shared_ptr<const Texture>& texture,
                                         PackedTexture::Layout layout) {
  auto& slot = packed_[{texture.get(), static_cast<int>(layout)}];
  if (!slot) slot = std::make_unique<PackedTexture>(*texture, layout);
  return slot->View();
}

const TextureView& SceneRenderer::Paired(const std::shared_ptr<const Texture>& first,
                                         const std::shared_ptr<const Texture>& second) {
  auto& slot = paired_[{first.get(), second.get()}];
  if (!slot) slot = std::make_unique<PackedTexture>(*first, *second);
  return slot->View();
}

const MaxMipView& SceneRenderer::MaxMip(const Texture& height, const SurfaceParams& params) {
  const bool depth_convention = params.height_convention == HeightConvention::kDepth;
  auto& slot = max_mips_[{&height, depth_convention, params.exact_surface}];
  if (!slot) slot = std::make_unique<MaxMipChain>(height, depth_convention, params.exact_surface);
  return slot->View();
}

glm::vec3 SceneRenderer::EyeAt(int frame) const { return EyeAtFrame(scene_, frame); }

glm::mat4 SceneRenderer::ViewProjection(int frame) const {
  return ViewProjectionAtFrame(scene_, width_, height_, frame);
}

std::unique_ptr<GeometrySource> SceneRenderer::MakeGeometry(size_t i, const glm::mat4& view_projection, int width,
                                                             int height, float dice_scale,
                                                             bool shadow_pass) const {
  const ObjectDraw& draw = *objects_[i];
  const SceneObject& object = scene_.objects[i];
  if (draw.technique == Technique::kDisplacement) {
    DisplacementSettings displacement = object.displacement;
    if (settings_.dice_rate) {
      displacement.uniform = false;
      displacement.dice_rate = *settings_.dice_rate * dice_scale;
      displacement.height_lod = HeightLodOf(object, settings_);
    }
    displacement.convention = draw.params.height_convention;
    displacement.max_micro_triangles = settings_.max_micro_triangles;
    displacement.cull_back_faces = !shadow_pass && draw.command.state.cull == CullMode::kBack;
    if (shadow_pass) displacement.normals = DisplacementNormals::kNormalMap;  // the map is not read
    displacement.height_slope = draw.height_slope;
    displacement.height_footprint = &draw.params.height;  // object.material.height in that layout
    // Uniform dicing dices every patch in view: it is bench-spec's D, the same work as llvmpipe's.
    displacement.occlusion_passes = !shadow_pass && occlusion_passes_ && DicesAdaptively(object, settings_);
    const bool quads = displacement.uniform && !object.quad_patches.empty();
    if (!quads) displacement.patch_cones = draw.patch_cones;
    return std::make_unique<DisplacedSurfaceSource>(
        draw.vertices, quads ? std::span<const uint32_t>() : std::span<const uint32_t>(object.mesh->indices),
        quads ? std::span<const uint32_t>(object.quad_patches) : std::span<const uint32_t>(), *object.material.height,
        displacement, view_projection, width, height);
  }
  return MakeMeshSource(i, view_projection);
}

std::unique_ptr<IndexedMeshSource> SceneRenderer::MakeMeshSource(size_t i, const glm::mat4& view_projection) const {
  const ObjectDraw& draw = *objects_[i];
  const SceneObject& object = scene_.objects[i];
  if (draw.params.lighting_space == LightingSpace::kTangentPerVertex) {
    return std::make_unique<IndexedMeshSource>(draw.vertices.positions, draw.tangent_lit, kTangentLitVaryingCount,
                                               object.mesh->indices, view_projection);
  }
  if (draw.technique == Technique::kTexture) {
    return std::make_unique<IndexedMeshSource>(draw.vertices.positions, draw.textured, draw.textured_count,
                                               object.mesh->indices, view_projection);
  }
  return std::make_unique<IndexedMeshSource>(draw.vertices.positions, draw.vertices.varyings, kSurfaceVaryingCount,
                                             object.mesh->indices, view_projection);
}

// Shadow-map dicing relative to the image's: the map spans the whole scene, so dicing it as finely
// as the image would dice everything at full detail.
constexpr float kShadowDiceScale = 2.0f;

void SceneRenderer::RenderShadowMap(Renderer& renderer) {
  // Bounding sphere of every vertex, grown by the largest displacement.
  glm::vec3 lo(1e30f), hi(-1e30f);
  float reach = 0.0f;
  for (size_t i = 0; i < objects_.size(); ++i) {
    for (const glm::vec3& p : objects_[i]->vertices.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    reach = std::max(reach, std::abs(scene_.objects[i].displacement.scale) + std::abs(scene_.objects[i].displacement.bias));
  }
  const glm::vec3 centre = 0.5f * (lo + hi);
  const float radius = 0.5f * glm::length(hi - lo) + reach + 1e-3f;
  const int size = settings_.shadow_map_size;
  shadow_view_.size = size;
  shadow_view_.pcf_radius = settings_.shadow_filter;
  // Bias of 1 shadow texel plus 1.5 texels per unit of slope, in the units ShadowMapView states.
  constexpr float kConstantBiasTexels = 1.0f, kSlopeBiasTexels = 1.5f;
  const Lighting& light = scene_.light;
  if (light.type == LightType::kSpot) {
    const SpotShadowProjection spot =
        SpotShadowMatrix(light.position, light.spot_axis, light.outer_cone_degrees, centre, radius);
    shadow_view_.light_view_projection = spot.view_projection;
    shadow_view_.perspective = true;
    shadow_view_.near_plane = spot.near_plane, shadow_view_.far_plane = spot.far_plane;
    shadow_view_.constant_bias = kConstantBiasTexels * spot.texel_angle / size;
    shadow_view_.slope_bias = kSlopeBiasTexels * spot.texel_angle / size;
  } else {
    shadow_view_.light_view_projection = DirectionalShadowMatrix(light.direction, centre, radius);
    shadow_view_.perspective = false;
    const float texel = 2.0f * radius / size;  // world units; the window depth range is 3 radii
    shadow_view_.constant_bias = kConstantBiasTexels * texel / (3.0f * radius);
    shadow_view_.slope_bias = kSlopeBiasTexels * texel / (3.0f * radius);
  }
  if (!shadow_frame_) shadow_frame_ = std::make_unique<FrameBuffer>(size, size);
  std::vector<std::unique_ptr<GeometrySource>> geometry;
  std::vector<DrawCommand> commands;
  for (size_t i = 0; i < objects_.size(); ++i) {
    // Shadows need less detail than the image: micro-edges of 2 shadow texels at least.
    geometry.push_back(MakeGeometry(i, shadow_view_.light_view_projection, size, size, kShadowDiceScale, true));
    DrawCommand command{geometry.back().get(), DepthOnlyShader(), nullptr, {}};
    command.state.cull = CullMode::kNone;  // thin and open meshes must cast shadows too
    command.state.color_write = false;
    commands.push_back(command);
  }
  renderer.RenderFrame(*shadow_frame_, glm::vec4(0.0f), commands);
  shadow_depth_ = ResolveDepth(*shadow_frame_);
  shadow_view_.depth = shadow_depth_.data();
}

FrameStats SceneRenderer::Render(Renderer& renderer, FrameBuffer& target, int frame,
                                 const Renderer::TileDone& tile_done, Renderer::TileColor tile_color) {
  for (const auto& draw : objects_) {
    if (draw->params.lighting_space == LightingSpace::kTangentPerVertex) {
      WriteTangentLighting(draw->vertices, scene_.light, EyeAt(frame), draw->tangent_lit);
    }
  }
  if (settings_.shadows) RenderShadowMap(renderer);
  const glm::mat4 view_projection = ViewProjection(frame);
  std::vector<DrawCommand> commands;
  for (size_t i = 0; i < objects_.size(); ++i) {
    ObjectDraw& draw = *objects_[i];
    draw.params.eye = EyeAt(frame);
    draw.params.view_projection = view_projection;
    draw.params.shadow_map = settings_.shadows ? shadow_view_ : ShadowMapView{};
    if (draw.technique == Technique::kDisplacement) {
      draw.geometry = MakeGeometry(i, view_projection, width_, height_, 1.0f, false);
      draw.displaced = static_cast<DisplacedSurfaceSource*>(draw.geometry.get());
      draw.command.geometry = draw.geometry.get();
    } else {
      // The vertices, varyings and tangent_lit stay where they are (rewritten in place above).
      if (!draw.mesh) draw.mesh = MakeMeshSource(i, view_projection);
      draw.mesh->SetModelViewProjection(view_projection);
      draw.command.geometry = draw.mesh.get();
    }
    commands.push_back(draw.command);
  }
  // The sky gradient in colour images only: debug views keep a flat background.
  const ClearColor clear = settings_.output == OutputChannel::kColor && scene_.clear_color_top
                               ? ClearColor(*scene_.clear_color_top, scene_.clear_color)
                               : ClearColor(scene_.clear_color);
  if (!occlusion_passes_) return renderer.RenderFrame(target, clear, commands, settings_.output, tile_done, tile_color);
  std::vector<DisplacedSurfaceSource*> displaced;
  for (const auto& draw : objects_) {
    if (draw->technique == Technique::kDisplacement) displaced.push_back(draw->displaced);  // 1 pass unless adaptive
  }
  return RenderInOcclusionPasses(renderer, target, clear, commands, displaced, settings_.output, tile_done, tile_color,
                                 depth_so_far_);
}

}  // namespace knurl
