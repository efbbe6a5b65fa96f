// Scene renderer: turns a Scene and a technique into draw commands for the rasterizer — world-space
// vertices and varyings per object, packed textures (cached per texture), the parameter block of
// each functor — and renders frames of it. Preparation happens once; each frame only re-binds.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <tuple>
#include <vector>

#include "rasterizer/frame_buffer.h"
#include "rasterizer/renderer.h"
#include "rasterizer/vertex_stage.h"
#include "scenes/scene.h"
#include "techniques/displacement_stage.h"
#include "techniques/shadow_map.h"
#include "techniques/surface_geometry.h"
#include "techniques/max_mip_chain.h"
#include "techniques/patch_occlusion.h"
#include "techniques/texture_view.h"

namespace knurl {

struct RenderSettings {
  Technique technique = Technique::kNormal;
  OutputChannel output = OutputChannel::kColor;
  int width = 0;   // 0: the scene's
  int height = 0;
  std::optional<float> dice_rate;  // displacement: target micro-edge in pixels (adaptive dicing)
  size_t max_micro_triangles = kDefaultMaxMicroTriangles;  // displacement: cap per draw
  bool shadows = false;            // shadow map from the directional or spot light
  int shadow_map_size = 1024;
  int shadow_filter = 1;           // PCF radius: (2r + 1)^2 taps
};

class SceneRenderer {
 public:
  SceneRenderer(const Scene& scene, const RenderSettings& settings);
  ~SceneRenderer();

  int Width() const { return width_; }
  int Height() const { return height_; }

  // Renders animation frame `frame` (turntable angle; 0 = the scene's camera). `tile_done` and
  // `tile_color` as in Renderer::RenderFrame.
  FrameStats Render(Renderer& renderer, FrameBuffer& target, int frame = 0, const Renderer::TileDone& tile_done = {},
                    Renderer::TileColor tile_color = Renderer::TileColor::kFloatPlanes);

  glm::mat4 ViewProjection(int frame) const;
  glm::vec3 EyeAt(int frame) const;

 private:
  struct ObjectDraw;
  const TextureView& Packed(const std::shared_ptr<const Texture>& texture, PackedTexture::Layout layout);
  const TextureView& Paired(const std::shared_ptr<const Texture>& first, const std::shared_ptr<const Texture>& second);
  const MaxMipView& MaxMip(const Texture& height, const SurfaceParams& params);
  // `dice_scale` multiplies the dicing rate (coarser shadow-map geometry). `shadow_pass`: depth only
  // and no back-face culling, so no shading normals and no skipping of back-facing patches.
  std::unique_ptr<GeometrySource> MakeGeometry(size_t object, const glm::mat4& view_projection, int width,
                                               int height, float dice_scale, bool shadow_pass) const;
  std::unique_ptr<IndexedMeshSource> MakeMeshSource(size_t object, const glm::mat4& view_projection) const;
  void RenderShadowMap(Renderer& renderer);

  const Scene& scene_;
  RenderSettings settings_;
  int width_, height_;
  std::map<std::pair<const Texture*, int>, std::unique_ptr<PackedTexture>> packed_;
  std::map<std::pair<const Texture*, const Texture*>, std::unique_ptr<PackedTexture>> paired_;
  std::map<const CubeMap*, std::unique_ptr<PackedCubeMap>> packed_cubes_;
  // relief-exact's chains, per height texture x depth convention x surface.
  std::map<std::tuple<const Texture*, bool, ExactSurface>, std::unique_ptr<MaxMipChain>> max_mips_;
  std::vector<std::unique_ptr<ObjectDraw>> objects_;
  std::unique_ptr<FrameBuffer> shadow_frame_;
  bool occlusion_passes_ = false;  // the adaptive displacements draw in passes (fixed by the scene)
  OccluderDepth depth_so_far_;     // the passes' depth so far, reused from frame to frame
  std::vector<float> shadow_depth_;
  ShadowMapView shadow_view_;
  TextureView flat_normal_;  // stands in for a missing normal map: (0.5, 0.5, 1)
  TextureView white_;        // stands in for a missing albedo or height
  std::unique_ptr<PackedTexture> flat_normal_storage_, white_storage_;
};

}  // namespace knurl
