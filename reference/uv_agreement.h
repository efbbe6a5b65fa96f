// How often a technique finds the surface point the reference finds: the share of pixels, among
// those covered in the reference or in the technique's image, whose uv (the technique's `uv` AOV)
// is more than `tolerance` level-0 texels (the measure: one) from the reference's exact uv
// — in u or in v, after removing whole repeats (a repeating texture reads the same texel one uv
// unit on) — or that only one of the two covers. Texels are those of the object the reference hit
// (its height map).
#pragma once

#include <span>

#include "reference/reference_renderer.h"

namespace knurl {

struct UvAgreement {
  size_t covered = 0;  // pixels covered in either image
  size_t off = 0;      // of those, more than a texel away or covered in only one
  double OffFraction() const { return covered ? static_cast<double>(off) / covered : 0.0; }
};

// `uv_rgba`: the technique's uv AOV (u, v in R, G; 4 floats per pixel, row 0 = top); `depth`: its
// depth, < 1 where covered. Both of the reference's size (checked: std::invalid_argument).
UvAgreement CompareUv(const ReferenceImage& reference, std::span<const float> uv_rgba,
                      std::span<const float> depth, float tolerance = 1.0f);

}  // namespace knurl
