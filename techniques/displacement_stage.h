// Displacement stage: a geometry stage before the rasterizer. Each input triangle (or quad) patch
// is tessellated — uniformly at a fixed level (bench-spec's D) or adaptively, each edge's level
// from its own projected length over the dicing rate (Reyes dicing), the interior's from the
// patch's projected area — and every micro-vertex is displaced along the interpolated normal by
// height * scale + bias before visibility is resolved.
// Shared edges are diced identically and their vertices computed in a canonical order, so the
// displaced mesh is crack-free bit for bit. Patches are diced chunk by chunk, straight into the
// binner: memory stays bounded however fine the dicing. Before any dicing, Prepare() plans every
// patch (frustum and back-face culling with conservative bounds, edge levels) and refuses a draw
// whose micro-triangle count exceeds the cap, so a too-fine request fails at once instead of
// running for hours.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "rasterizer/geometry_source.h"
#include "techniques/height_points.h"
#include "techniques/surface_geometry.h"
#include "techniques/surface_params.h"
#include "techniques/technique.h"
#include "techniques/texture.h"

namespace knurl {

class OccluderDepth;

// Micro-triangles one displacement draw may produce: 2^26, about 11x bench-sphere's uniform 6.2M,
// i.e. a few seconds of dicing on two cores at the measured tens of millions per second. Binned
// memory stays bounded anyway (chunks are drained in waves); the cap bounds the time.
constexpr size_t kDefaultMaxMicroTriangles = size_t{1} << 26;

// What back-face culling before dicing (DisplacedSurfaceSource::CulledAsBackFacing) knows of a
// triangle patch whatever the view: its flat normal, its unit corner normals and the terms of the
// micro-normals' cone bound that depend neither on the eye nor on the dicing levels.
struct PatchCone {
  glm::vec3 normal{0.0f}, corner_normals[3] = {};
  float bend = 0.0f;             // H: the bound on the micro-edges' rise off the distorted plane
  float inverse_stretch = 0.0f;  // bound on |T^-1|
  float det_min = 0.0f;          // lower bound of det T
  float spread = 0.0f;           // rho: what the displacement's in-plane drift adds
  float reference_condition = 0.0f, reach = 0.0f;
  bool usable = false;  // false: degenerate, or curved too much for the bound; never culled
};

struct DisplacementSettings {
  bool uniform = false;       // true: every patch at uniform_level (bench-spec D)
  int uniform_level = 16;
  // Mip level of the height fetch. 0: the height field itself, the surface `knurl reference`
  // ray-marches (bench-sphere at 1 px, interiors at the longest edge's level: 31.4 dB against it,
  // 29.0 dB prefiltered per micro-edge).
  // < 0: prefiltered, each point from the mip whose texel is one micro-edge long (smoother, less
  // geometric aliasing when minified, but brick edges become ramps).
  float height_lod = 0.0f;
  float dice_rate = 1.0f;     // adaptive: target micro-triangle edge, pixels
  int max_level = 64;         // cap per edge: at most ~6k micro-triangles per patch
  float scale = 0.08f;        // world units per unit of height
  float bias = 0.0f;
  HeightConvention convention = HeightConvention::kHeight;
  DisplacementNormals normals = DisplacementNormals::kNormalMap;  // kSurface: micro-vertex normals
  size_t max_micro_triangles = kDefaultMaxMicroTriangles;          // Prepare() throws above this
  // The draw culls back faces (CullMode::kBack): skip triangle patches none of whose micro-triangles
  // can face the eye. Needs a fixed height_lod (see CulledAsBackFacing) and a perspective view.
  bool cull_back_faces = false;
  float height_slope = -1.0f;  // HeightSlopeBound(height), if known; < 0: computed when needed
  // PatchCones of these vertices, triangle patches and settings, if the caller keeps them for a
  // mesh it draws in many frames (else each frame works them out again: a twentieth of
  // bench-sphere's adaptive frame). Empty, or one per triangle patch.
  std::span<const PatchCone> patch_cones;
  // Occlusion culling in passes (any base; triangle patches, a perspective view): the patches are
  // drawn in kOcclusionPasses frames over the same tiles, nearest first (SplitPasses), and each
  // pass skips the patches the depth of those before hides (BeginPass). Only for a draw that tests
  // and writes depth in a sequence of frames whose every draw does (Renderer::TileContinuity).
  bool occlusion_passes = false;
  // The height map's kHeightFootprint packing (PackedTexture), if the caller has one: each
  // micro-vertex's four texels are then one fetch (HeightMap::footprint; the same heights).
  const TextureView* height_footprint = nullptr;
};

// Bound on |grad h| of the bilinear (and trilinear) height over uv, in height units per UV unit,
// over every mip level and across the wrap: sqrt(Sx^2 + Sy^2) with Sx the largest difference of
// horizontal neighbours times the level's width (a bilinear function's x-derivative is a convex
// combination of those differences), Sy likewise. O(texels); compute once per texture.
float HeightSlopeBound(const Texture& height);

// Each triangle patch's PatchCone, for settings' scale, bias and height_slope (which must be set).
std::vector<PatchCone> PatchCones(const SurfaceVertices& vertices, std::span<const uint32_t> triangles,
                                  const DisplacementSettings& settings);

// Triangles TessellateTriangle(outer, inner) produces, without tessellating.
size_t PatternTriangleCount(const std::array<int, 3>& outer, int inner);

class DisplacedSurfaceSource final : public GeometrySource {
 public:
  // `triangles`: three indices per triangle patch; `quads`: four per quad patch (corners in
  // order p0, p1, p2, p3, interpolated bilinearly as bench-spec's TES). All spans must outlive
  // the source.
  DisplacedSurfaceSource(const SurfaceVertices& vertices, std::span<const uint32_t> triangles,
                         std::span<const uint32_t> quads, const Texture& height,
                         const DisplacementSettings& settings, const glm::mat4& view_projection,
                         int viewport_width, int viewport_height);

  int VaryingCount() const override { return kSurfaceVaryingCount; }
  // Plans every patch (culling, edge levels; in parallel) and counts the micro-triangles; throws
  // std::runtime_error naming the cap as soon as the count passes settings.max_micro_triangles.
  // Plans once: later calls (the later passes' frames) keep the plans, and after BeginPass skip the
  // pass's patches its depth hides.
  void Prepare() override;
  size_t ChunkCount() const override;
  void EmitChunk(size_t chunk, Binner& sink) const override;

  // The micro-vertices (displaced, projected) and triangles of patch `patch` (triangle patches
  // first, then quads), whether or not it is culled: what EmitChunk bins for it. Needs Prepare().
  // The triangles are the thread's cached pattern's, or in `scratch`: valid until the thread dices
  // its next patch (copying the pattern's was 2 % of bench-sphere's adaptive frame).
  std::span<const uint32_t> DicePatch(size_t patch, std::vector<ClipVertex>& vertices, std::vector<uint32_t>& scratch) const;
  size_t PatchCount() const { return triangles_.size() / 3 + quads_.size() / 4; }

  // settings.occlusion_passes: how many frames the draw takes (1: no passes apply, it draws all in
  // the first), and, after the frames of passes 0 .. pass - 1, the start of pass `pass`: the source
  // emits that pass's patches from now on, skipping (at the next Prepare, which the frame calls in
  // its threads) those behind `depth`: the frame's depth so far, reduced per block, at the
  // viewport's size, which must outlive that call. Pass 0 skips nothing (a source drawn again
  // starts over from it).
  static constexpr int kOcclusionPasses = 3;
  int Passes() const { return passes_; }
  void BeginPass(int pass, const OccluderDepth& depth);
  // After the first pass's Prepare: whether pass `pass` has patches to draw (before its occlusion
  // cull), so a frame need not be drawn for it.
  bool DrawsInPass(int pass) const { return pass < passes_ && pass_patches_[pass] > 0; }

  // After Prepare(): micro-triangles the draw dices, and patches skipped by each cull.
  size_t MicroTriangleCount() const { return micro_triangles_; }
  size_t FrustumCulledPatches() const { return frustum_culled_; }
  size_t BackFaceCulledPatches() const { return back_face_culled_; }
  size_t OccludedPatches() const { return occluded_; }
  bool PatchCulled(size_t patch) const { return plans_[patch].cull != Cull::kKept; }

  // Conservative bound of the displacement (largest |offset| along the normal).
  float MaxDisplacement() const { return max_displacement_; }

 private:
  enum class Cull : uint8_t { kKept, kFrustum, kBackFace, kOccluded };
  struct PatchPlan {
    std::array<uint8_t, 3> outer;  // levels of edges 0-1, 1-2, 2-0 (quads: unused)
    uint8_t inner;                 // inner level (quads: the level)
    Cull cull;
    uint8_t pass = 0;              // occlusion passes: the one that draws the patch
  };
  // settings.occlusion_passes: each patch's pass.
  void SplitPasses();
  // BeginPass's cull: the emitted pass's kept patches behind `depth`.
  void CullHiddenPatches(const OccluderDepth& depth);
  PatchPlan PlanTriangle(size_t patch) const;
  PatchPlan PlanQuad(size_t patch) const;
  std::span<const uint32_t> DiceTriangle(size_t patch, std::vector<ClipVertex>& vertices, std::vector<uint32_t>& scratch) const;
  std::span<const uint32_t> DiceQuad(size_t patch, std::vector<ClipVertex>& vertices, std::vector<uint32_t>& scratch) const;
  // A patch's corner normals and how far along them its displaced points can get (BoundOf); not
  // valid where the normals spread too far for a useful bound.
  struct PatchBound {
    glm::vec3 normals[4];
    float reach = 0.0f;
    bool valid = false;
  };
  PatchBound BoundOf(std::span<const uint32_t> corners) const;
  bool CulledByFrustum(std::span<const uint32_t> corners, const PatchBound& bound) const;
  bool CulledAsBackFacing(const uint32_t (&corners)[3], const PatchCone& cone, const std::array<int, 3>& outer,
                          int inner) const;
  // Whether every block of `depth` holding a pixel the patch's prism may cover (OccluderDepth::Hides)
  // is nearer than the prism by OccluderDepth::kMargin.
  bool HiddenBehind(const uint32_t (&corners)[3], const PatchBound& bound, const OccluderDepth& depth) const;
  void ProjectCorners();  // adaptive dicing: every vertex's pixel position, for PixelPosition
  bool PixelPosition(uint32_t index, glm::vec2& pixels) const;  // false at or behind the eye plane
  int EdgeLevel(uint32_t a, uint32_t b) const;
  // Adaptive: from the patch's projected area, at most the longest edge's level.
  int InnerLevel(const uint32_t (&corners)[3], const std::array<int, 3>& outer) const;
  HeightMap Map() const { return {height_, settings_.convention, settings_.height_footprint}; }
  // A patch's micro-vertices between interpolation and displacement: where each is, its LOD group
  // (the group's LOD in group_lod: for a triangle patch its corners, edge 0, 1, 2 and interior
  // each take one, a quad patch one for all) and for surface normals its uv gradients (per thread,
  // reused from patch to patch).
  struct MicroVertexHeights {
    std::vector<float> u, v, height;
    std::span<const uint8_t> group;  // the cached pattern's, or all_zero's
    std::vector<uint8_t> all_zero;   // a quad patch's groups: only ever grown, so zero throughout
    std::array<float, 5> group_lod;
    std::array<float, 5> group_step_lod;  // whose texel the surface normals' differences span
    std::vector<glm::vec3> grad_u, grad_v;
    // SampleHeights': the points sampled (with surface normals, their neighbours after them), one
    // texel of each group's step mip in uv (the neighbours' distance), the height's slopes along u, v.
    std::vector<float> sample_u, sample_v, sample_h, slope_u, slope_v;
    std::vector<uint8_t> sample_group;
    std::array<glm::vec2, 5> group_texel;
    void Resize(size_t count);  // u, v, height and the gradients; each dicer sets the groups
  };
  static MicroVertexHeights& ThreadHeights();
  // Every micro-vertex's height, and for surface normals its slopes, in SIMD batches (one LOD, or
  // one LOD group at a time).
  void SampleHeights(bool one_lod, bool surface_normals, MicroVertexHeights& heights) const;
  // SampleHeights, then displacement along the interpolated normal and, for surface normals, the
  // displaced surface's normal.
  void DisplaceMicroVertices(bool one_lod, bool surface_normals, MicroVertexHeights& heights,
                             std::vector<ClipVertex>& vertices) const;
  // Unit normal of the displaced surface at a micro-vertex (DisplacementNormals::kSurface), from
  // the height's slopes along u and v.
  glm::vec3 SurfaceNormal(const glm::vec3& normal, const glm::vec3& grad_u, const glm::vec3& grad_v, float h_u,
                          float h_v) const;
  glm::vec2 UvOf(uint32_t index) const;
  float MicroEdgeLod(float uv_step) const;  // mip whose texel is one micro-edge long
  void ComputeUvGradients();

  const SurfaceVertices& vertices_;
  std::span<const uint32_t> triangles_, quads_;
  const Texture& height_;
  DisplacementSettings settings_;
  glm::mat4 view_projection_;
  glm::vec2 viewport_;
  float max_displacement_;
  size_t patches_per_chunk_;
  // Back-face culling: the eye (the view-projection's centre of projection), usable only for a
  // perspective view with the orientation of glm::perspective * glm::lookAt.
  bool eye_known_ = false;
  glm::vec3 eye_{0.0f};
  // DisplacementNormals::kSurface: per vertex, the surface gradients of u and v (world units^-1).
  std::vector<glm::vec3> grad_u_, grad_v_;
  std::vector<glm::vec2> pixel_positions_;  // ProjectCorners': NaN at or behind the eye plane
  std::vector<PatchPlan> plans_;
  bool planned_ = false;
  int passes_ = 1;        // kOcclusionPasses where settings.occlusion_passes applies (SplitPasses)
  std::array<size_t, kOcclusionPasses> pass_patches_{};  // kept patches of each pass (SplitPasses)
  int emitted_pass_ = 0;
  const OccluderDepth* pass_depth_ = nullptr;  // BeginPass's, until the next Prepare
  size_t micro_triangles_ = 0, frustum_culled_ = 0, back_face_culled_ = 0, occluded_ = 0;
};

}  // namespace knurl
