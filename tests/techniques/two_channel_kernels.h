// Runs the two-channel normal-map path of the SIMD sampler (SampleRgBilinear, SampleRgTrilinear in
// techniques/texture_sampler-inl.h) and its decode (DecodeNormalRg in surface_shading-inl.h) on
// arrays with the current Highway target, returning plain per-lane values for the tests to compare
// with the scalar reference sampler and with closed forms. On HWY_SCALAR every function returns an
// empty vector (one lane cannot hold a quad).
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "techniques/texture_view.h"

namespace knurl::test {

// R and G of a kRg8 PackedTexture, bilinear at uv[i] on levels[i].
std::vector<glm::vec2> RunSampleRgBilinear(const TextureView& texture, const std::vector<int>& levels,
                                           const std::vector<glm::vec2>& uv);

// R and G, trilinear at uv[i] with LOD lods[i].
std::vector<glm::vec2> RunSampleRgTrilinear(const TextureView& texture, const std::vector<glm::vec2>& uv,
                                            const std::vector<float>& lods);

// DecodeNormalRg of the channel values rg[i] (bytes / 255 as the sampler returns them, or any
// float), with the green channel flipped when `green_down`.
std::vector<glm::vec3> RunDecodeNormalRg(const std::vector<glm::vec2>& rg, bool green_down);

}  // namespace knurl::test
