// The plane equations of a triangle's attributes, c + dx (x - ref_x) + dy (y - ref_y) in pixels,
// from their values at the three vertices. Setup builds depth and 1/w with PlaneOf and the
// varyings (each times the vertex's 1/w, for perspective-correct interpolation) with
// BuildVaryingPlanes, several at a time in SIMD: on diced micro-triangles, twelve varyings one at a
// time in double were 40 % of setup (perf, bench-sphere D). The SIMD planes are PlaneOf's bit for
// bit (the source is compiled without floating-point contraction).
#pragma once

#include "rasterizer/triangle_setup.h"

namespace knurl {

// A triangle's vertex 0 and edge vectors in pixels, 1 / (e1 x e2), and the reference pixel centre
// the planes are expressed at.
struct PlaneFrame {
  double x0, y0, e1x, e1y, e2x, e2y, inv_area;
  double ref_x, ref_y;
};

// One attribute's plane from its values at vertices 0, 1, 2.
Plane PlaneOf(const PlaneFrame& frame, double f0, double f1, double f2);

// out[k] = PlaneOf(frame, v0.varyings[k] v0.inv_w, v1..., v2...) for k < count.
void BuildVaryingPlanes(const PlaneFrame& frame, const ScreenVertex& v0, const ScreenVertex& v1,
                        const ScreenVertex& v2, int count, Plane* out);

}  // namespace knurl
