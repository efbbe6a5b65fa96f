// Runs relief-exact's per-lane searches (techniques/height_field_traversal-inl.h) on arrays of rays
// with the current Highway target, for tests and benchmarks: the view-ray hit (uv, depth, steps,
// whether the step cap sent it to the fallback) and the hard self-shadow from given hits. Rays are
// packed into lanes in the order given, N at a time, so a caller that orders them like the
// rasterizer (2x2 quads, 4x4 blocks) sees the lane divergence the rasterizer sees. On HWY_SCALAR
// every function returns an empty vector.
#pragma once

#include <glm/glm.hpp>
#include <vector>

#include "techniques/max_mip_chain.h"
#include "tests/techniques/height_search_kernels.h"

namespace knurl::test {

struct ExactSearchConfig {
  float scale = 0.08f;
  int step_cap = 128;
  int fallback_layers = 32;
  int refine_steps = 6;
  int start_level = 0;  // height_field_traversal-inl.h's kExactStartLevel
  int group = 1;  // batches stepped in turn (ExactViewHits), 1 to 4; the rasterizer's is kExactGroup
};

struct ExactSearchHit {
  float u, v, depth, steps;
  bool capped;
};

std::vector<ExactSearchHit> RunExactSearch(const MaxMipView& chain, const ExactSearchConfig& config,
                                           const std::vector<ViewRay>& rays);

// ExactSelfShadow at each hit towards the tangent-space light: 0 shadowed, 1 lit.
std::vector<float> RunExactShadow(const MaxMipView& chain, const ExactSearchConfig& config,
                                  const std::vector<ExactSearchHit>& hits, glm::vec3 light);

// Lanes per batch of the current target (0 on HWY_SCALAR), for utilisation figures.
size_t ExactSearchLanes();

}  // namespace knurl::test
