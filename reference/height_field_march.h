// Exact ray casting of a displaced height field S(uv) = B(uv) + N(uv) (h(uv) scale + bias) over a
// base surface (base_surfaces.h). Along the ray the signed gap f(t) = height above the base -
// (h(uv(t)) scale + bias) is positive above the surface and negative inside it. The ray is walked
// from where it enters the displacement shell to where it leaves it in fine steps — each moving uv
// by at most `step_texels` level-0 texels, so no bump wider than that is stepped over, and none
// longer than the base surface allows (MaxStep) — except where the ray is outside the shell
// [lowest, highest offset]: there it skips as far as the height's distance bound proves the gap
// keeps its sign. The first step where f changes from positive to negative (entering the surface
// from outside, i.e. a front face) brackets the hit, and bisection narrows the bracket to float
// precision (root refinement).
#pragma once

#include <algorithm>
#include <glm/glm.hpp>
#include <optional>

#include "reference/base_surfaces.h"
#include "reference/height_field.h"

namespace knurl {

struct Displacement {
  const HeightField* height;
  float scale, bias;  // offset along the base normal = h * scale + bias (world units)
  float Offset(glm::vec2 uv) const { return height->At(uv) * scale + bias; }
  float Lowest() const {
    return std::min(height->Lowest() * scale, height->Highest() * scale) + bias;
  }
  float Highest() const {
    return std::max(height->Lowest() * scale, height->Highest() * scale) + bias;
  }
};

struct MarchHit {
  float t;
  glm::vec2 uv;
};

// A walk never takes more steps than this: at the poles of a sphere uv moves arbitrarily fast,
// and the step bound there would otherwise never end the walk.
constexpr int kMaxMarchSteps = 1 << 16;
// Bisection halvings of the final bracket (a step of at most a quarter texel): 2^-24 of it is below
// float resolution of t.
constexpr int kRefineHalvings = 24;
// The shell is widened by this fraction of its extent plus an absolute epsilon, so a flat field
// (scale 0: a shell of zero thickness) still brackets its plane.
constexpr float kShellPad = 1e-5f;

template <class Surface>
std::optional<MarchHit> MarchHeightField(const Surface& surface, const Displacement& displacement,
                                         const glm::vec3& o, const glm::vec3& d, RayInterval range,
                                         float step_texels) {
  const float low = displacement.Lowest(), high = displacement.Highest();
  const float pad = kShellPad * (1.0f + high - low);
  const RayInterval t = surface.Clip(o, d, range, low - pad, high + pad);
  if (!(t.t0 < t.t1)) return std::nullopt;
  const glm::vec2 texels(static_cast<float>(displacement.height->Width()),
                         static_cast<float>(displacement.height->Height()));
  float height = 0.0f;  // above the base at the last point the gap was taken
  const auto gap = [&](float s, glm::vec2& uv) {
    const HeightAndUv at = surface.Locate(o + s * d);
    uv = at.uv, height = at.height;
    return at.height - displacement.Offset(at.uv);
  };
  const float min_step = (t.t1 - t.t0) / kMaxMarchSteps;
  const float inverse_speed = 1.0f / glm::length(d);  // the distance bound is per unit of length
  glm::vec2 uv;
  float t_prev = t.t0, f_prev = gap(t_prev, uv);
  while (t_prev < t.t1) {
    const float rate = surface.TexelsPerUnit(o + t_prev * d, d, texels);
    const float outside = std::max(height - (high + pad), (low - pad) - height) * inverse_speed;
    const float texel_step = rate > 0.0f ? std::max(step_texels / rate, min_step) : t.t1 - t_prev;
    const float step = std::max(std::min(texel_step, surface.MaxStep()), outside);
    const float t_next = std::min(t_prev + step, t.t1);
    const float f_next = gap(t_next, uv);
    if (f_prev > 0.0f && f_next <= 0.0f) {
      float a = t_prev, b = t_next;  // f(a) > 0 >= f(b)
      for (int i = 0; i < kRefineHalvings; ++i) {
        const float m = 0.5f * (a + b);
        (gap(m, uv) > 0.0f ? a : b) = m;
      }
      gap(b, uv);
      return MarchHit{b, uv};
    }
    t_prev = t_next, f_prev = f_next;
  }
  return std::nullopt;
}

}  // namespace knurl
