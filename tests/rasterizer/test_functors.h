// Minimal fragment functors that drive the rasterizer in tests: no technique involved.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "rasterizer/renderer.h"

namespace knurl::test {

struct ConstantColorParams {
  glm::vec4 color;
};
// Writes params.color.
TileShadeFn ConstantColorShader();

struct CountWritesParams {
  int width = 0;
  std::vector<uint32_t>* counts = nullptr;  // one per pixel, incremented per shaded fragment
};
// Counts how often each pixel is shaded (run with depth test off); writes white.
TileShadeFn CountWritesShader();

// Writes varyings 0..3 (perspective-correct) as RGBA.
TileShadeFn VaryingsShader();
// The same, from a functor that shades batches in groups of three.
TileShadeFn GroupedVaryingsShader();

// Writes (ddx(varying 0), ddy(varying 0), ddx(varying 1), ddy(varying 1)) as RGBA.
TileShadeFn DerivativesShader();
// Write (varying 0, ddx(varying 0), ddy(varying 1), varying 1 + sum of k * varying k for k >= 2) as
// RGBA: quad shading (RasterizeTile), and visibility first with each visible pixel shaded once
// (visibility_raster-inl.h). Their draws have kDerivativeTestVaryings varyings: every one a draw
// may have, so the visibility pass reads the longest triangle records.
constexpr int kDerivativeTestVaryings = kMaxVaryings;
TileShadeFn QuadShadedDerivativesShader();
TileShadeFn VisibleFirstDerivativesShader();
// How many batches of unrelated pixels VisibleFirstDerivativesShader has shaded so far.
size_t VisibleFirstPixelBatches();

// All Highway targets this machine runs, for "SIMD equals scalar on every target" tests.
std::vector<int64_t> RunnableTargets();
const char* TargetName(int64_t target);

}  // namespace knurl::test
