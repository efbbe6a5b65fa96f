// Runs the parallax family's per-lane math (techniques/height_search-inl.h) and the SIMD sampler
// (techniques/texture_sampler-inl.h) on arrays of inputs with the current Highway target (pick it
// with hwy::SetSupportedTargetsForTest), and returns plain per-lane floats, so tests can compare
// them with closed forms and with the scalar reference sampler. On HWY_SCALAR (one lane cannot
// hold a quad) every function returns an empty vector.
#pragma once

#include <glm/glm.hpp>
#include <utility>
#include <vector>

#include "techniques/surface_params.h"
#include "techniques/texture_view.h"

namespace knurl::test {

// An analytic depth field d(u, v) in [0, 1] below the polygon, evaluated exactly per lane in the
// search (not sampled from a texture), with parameters a and b:
//   kPlane     d = a
//   kRamp      d = clamp(a u + b, 0, 1)
//   kStep      d = 0.2 for u < a, else 0.8
//   kSinusoid  d = 0.5 + 0.4 sin(a u)
//   kRidge     d = 0 (a wall up to the polygon) for a <= u <= b, else 0.8 (the floor)
struct DepthField {
  enum class Kind { kPlane, kRamp, kStep, kSinusoid, kRidge };
  Kind kind = Kind::kPlane;
  float a = 0.0f, b = 0.0f;
  // The same field in double, for references.
  double operator()(double u) const;
};

enum class SearchKind { kSteep, kRelief, kPom };

struct SearchConfig {
  SearchKind kind = SearchKind::kSteep;
  float scale = 0.1f;  // height scale: UV travel per unit of depth at v.z = 1
  int min_layers = 8, max_layers = 32;
  int refine_steps = 0;  // relief's binary steps
  // relief: refine three consecutive batches of rays in turn (ReliefRefineInTurn; the rays left
  // over one by one), as the functor refines its groups, instead of each batch alone.
  bool refine_in_turn = false;
};

// A ray entering the surface at (u, v) on the polygon, seen from the tangent-space view vector
// (vx, vy, vz) (towards the eye).
struct ViewRay {
  float u, v, vx, vy, vz;
};

// Where a search stopped: the position, its depth below the polygon and the samples taken.
struct SearchHit {
  float u, v, depth, steps;
};

// LinearSearch, followed by ReliefRefine or PomIntersect as `config.kind` says, per ray.
std::vector<SearchHit> RunSearch(const DepthField& field, const SearchConfig& config,
                                 const std::vector<ViewRay>& rays);

// ParallaxOffset of (ray.u, ray.v) by heights[i] seen along ray i; returns the shifted uv.
std::vector<glm::vec2> RunParallaxOffset(const std::vector<float>& heights,
                                         const std::vector<ViewRay>& rays, float scale, float bias,
                                         bool limited);

// Hard SelfShadow at each hit (u, v, depth) towards the tangent-space light direction: 0 shadowed,
// 1 lit.
std::vector<float> RunHardShadow(const DepthField& field, const std::vector<SearchHit>& hits,
                                 glm::vec3 light, float scale, int layers);

// SampleBilinear at uv[i] on mip level levels[i].
std::vector<glm::vec4> RunSampleBilinear(const TextureView& texture, const std::vector<int>& levels,
                                         const std::vector<glm::vec2>& uv);

// SampleTrilinear at uv[i] with LOD lods[i].
std::vector<glm::vec4> RunSampleTrilinear(const TextureView& texture,
                                          const std::vector<glm::vec2>& uv,
                                          const std::vector<float>& lods);
// SampleTrilinearPair of a paired view at uv[i] with LOD lods[i]: (first, second).
std::vector<std::pair<glm::vec4, glm::vec4>> RunSampleTrilinearPair(const TextureView& paired,
                                                                    const std::vector<glm::vec2>& uv,
                                                                    const std::vector<float>& lods);

// SampleTrilinearVerticalPairs of a kRgba8VerticalPairs view at uv[i] with LOD lods[i].
std::vector<glm::vec4> RunSampleTrilinearVerticalPairs(const TextureView& pairs, const std::vector<glm::vec2>& uv,
                                                       const std::vector<float>& lods);

// SampleHeightBilinear (a PackedTexture of Layout::kHeightFootprint) at uv[i] on levels[i]; with
// power_of_two_repeat_known, its instantiation for a map the caller knows to wrap by AND.
std::vector<float> RunSampleHeightBilinear(const TextureView& texture,
                                           const std::vector<int>& levels,
                                           const std::vector<glm::vec2>& uv, bool power_of_two_repeat_known = false);

// The height field as the searches sample it and as the checking sampler does, on the mip pair of
// lods[i] of params.height: `searched`, the functors' DepthSampler (which leaves bounding the
// coordinates to its callers) at BoundedCoordinate(uv[i]), as LinearSearch and SelfShadow hand it
// coordinates, in params.height_convention's depth; `heights`, SampleHeightTrilinear (which bounds
// every sample) at uv[i]. power_of_two_repeat_known: the sampler instantiation for maps that wrap
// by AND, as the functors pick it.
struct SearchDepthSamples {
  std::vector<float> searched, heights;
};
SearchDepthSamples RunSearchDepthSamples(const SurfaceParams& params, const std::vector<glm::vec2>& uv,
                                         const std::vector<float>& lods, bool power_of_two_repeat_known);

// SampleAnisotropic at uv[i] with the uv derivatives ddx[i], ddy[i] and at most max_aniso samples.
std::vector<glm::vec4> RunSampleAnisotropic(const TextureView& texture, const std::vector<glm::vec2>& uv,
                                            const std::vector<glm::vec2>& ddx, const std::vector<glm::vec2>& ddy,
                                            int max_aniso);

// The LOD on `texture` from coarse quad derivatives (Ddx, Ddy), as the functors take it: the
// footprint of uv (UvWithDerivatives, which keeps the LOD for textures sized like `sized_like`),
// then LodOf. uv holds 2x2 quads of four consecutive entries, pixels (0,0), (1,0), (0,1), (1,1);
// the size is a multiple of 4.
std::vector<float> RunQuadLod(const TextureView& texture, const std::vector<glm::vec2>& uv,
                              const TextureView& sized_like);

// Log2OfPositive (the samplers' LOD log2) of each x.
std::vector<float> RunLog2OfPositive(const std::vector<float>& x);

}  // namespace knurl::test
