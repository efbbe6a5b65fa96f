// The height-field searches of the parallax family, per lane on SIMD batches, written once and used
// by the functors and by the tests against exact intersections:
//   ParallaxOffset   Kaneko 2001 (h v.xy / v.z) or Welsh 2004 offset limiting (h v.xy);
//   LinearSearch     steep parallax (McGuire & McGuire 2005): march depth layers until below;
//   ReliefRefine     relief mapping (Policarpo et al. 2005): binary search between the last layers;
//   PomIntersect     parallax occlusion (Tatarchuk 2006): intersect the last two samples' segments.
// Depth convention: d(uv) in [0,1] is the depth below the polygon (the polygon is the relief's top).
// The search walks along -Vt.xy, the view ray entering the surface. Lanes that have found their
// layer stop updating (masked), and the loop ends once every lane has. Every coordinate handed to
// depth_at is finite and below a few million: the start and the steps go through the samplers'
// BoundedCoordinate once, and a search takes at most its layer count of steps.
#if defined(KNURL_TECHNIQUES_HEIGHT_SEARCH_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef KNURL_TECHNIQUES_HEIGHT_SEARCH_INL_H_
#undef KNURL_TECHNIQUES_HEIGHT_SEARCH_INL_H_
#else
#define KNURL_TECHNIQUES_HEIGHT_SEARCH_INL_H_
#endif

#include <hwy/highway.h>

#include "rasterizer/fragments-inl.h"
#include "techniques/texel_gather-inl.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {

#if HWY_TARGET != HWY_SCALAR

// Smallest tangent-space view z the searches divide by: bounds the ray's UV travel at grazing views
// to scale / 0.05 = 20 x scale, so no runaway offsets or NaN as v.z -> 0 (LearnOpenGL and the bench
// spec use the same floor).
constexpr float kMinViewZ = 0.05f;

// Kaneko: uv + (h scale + bias) v.xy / v.z, with v.z floored at kMinViewZ. Welsh (limited): drop
// the division, so the shift never exceeds the (scaled) height.
HWY_INLINE void ParallaxOffset(VF height, VF vx, VF vy, VF vz, float scale, float bias, bool limited,
                               VF& u, VF& v) {
  const DF df;
  VF amount = hn::MulAdd(height, hn::Set(df, scale), hn::Set(df, bias));
  if (!limited) amount = hn::Div(amount, hn::Max(vz, hn::Set(df, kMinViewZ)));
  u = hn::MulAdd(amount, vx, u);
  v = hn::MulAdd(amount, vy, v);
}

struct SearchState {
  VF u, v;       // current sample position
  VF du, dv;     // UV step per layer (along -v.xy)
  VF layer;      // depth step per layer
  VF depth;      // ray depth at (u, v)
  VF sampled;    // d(u, v)
  VF previous;   // d at the previous sample
  VF steps;      // samples taken, for counters
};

// Layers between min and max by the view angle (Tatarchuk: lerp(max, min, |v.z|)), not rounded.
HWY_INLINE VF LayerCount(VF vz, int min_layers, int max_layers) {
  const DF df;
  const VF t = hn::Min(hn::Abs(vz), hn::Set(df, 1.0f));
  return hn::MulAdd(t, hn::Set(df, static_cast<float>(min_layers - max_layers)),
                    hn::Set(df, static_cast<float>(max_layers)));
}

// Steep parallax's linear search from the polygon (depth 0) down, at most max_layers steps:
// stops at the first sample with ray depth >= d. `depth_at(u, v)` returns d.
// The probe walks on in every lane, and a lane's state only copies it while the lane is going: so
// the next sample's address does not wait for this sample's comparison (a chain through the mask
// would make every step wait for the previous fetch), and the loop's fetches overlap. A going lane
// takes the same sums in the same order as if it were updated in place, so results are unchanged.
template <class DepthAt>
HWY_INLINE SearchState LinearSearch(const DepthAt& depth_at, VF u, VF v, VF vx, VF vy, VF vz,
                                    float scale, int min_layers, int max_layers, MF active) {
  const DF df;
  const VF layers = LayerCount(vz, min_layers, max_layers);
  const VF inv_layers = hn::Div(hn::Set(df, 1.0f), layers);
  const VF travel = hn::Mul(hn::Div(hn::Set(df, scale), hn::Max(vz, hn::Set(df, kMinViewZ))), inv_layers);
  SearchState s;
  u = BoundedCoordinate(u), v = BoundedCoordinate(v);
  s.u = u, s.v = v;
  s.du = BoundedCoordinate(hn::Mul(vx, travel));
  s.dv = BoundedCoordinate(hn::Mul(vy, travel));
  s.layer = inv_layers;
  s.depth = hn::Zero(df);
  s.sampled = depth_at(u, v);
  s.previous = s.sampled;
  s.steps = hn::Set(df, 1.0f);
  VF probe_u = u, probe_v = v, probe_depth = s.depth;
  MF going = hn::And(active, hn::Lt(s.depth, s.sampled));
  for (int i = 0; i < max_layers && !hn::AllFalse(df, going); ++i) {
    probe_u = hn::Sub(probe_u, s.du);
    probe_v = hn::Sub(probe_v, s.dv);
    probe_depth = hn::Add(probe_depth, s.layer);
    const VF probed = depth_at(probe_u, probe_v);
    s.previous = hn::IfThenElse(going, s.sampled, s.previous);
    s.u = hn::IfThenElse(going, probe_u, s.u);
    s.v = hn::IfThenElse(going, probe_v, s.v);
    s.sampled = hn::IfThenElse(going, probed, s.sampled);
    s.depth = hn::IfThenElse(going, probe_depth, s.depth);
    s.steps = hn::IfThenElse(going, hn::Add(s.steps, hn::Set(df, 1.0f)), s.steps);
    going = hn::And(going, hn::Lt(probe_depth, probed));
  }
  return s;
}

// Relief mapping's binary refinement between the last two layers (bench-spec 5, R): `steps` halvings.
// A halving's step sizes, and one halving: sample, then move half a step deeper or back up.
struct Halving {
  VF du, dv, layer;
};
HWY_INLINE Halving StartRefine(SearchState& s) {
  const DF df;
  const VF half = hn::Set(df, 0.5f);
  Halving h{hn::Mul(s.du, half), hn::Mul(s.dv, half), hn::Mul(s.layer, half)};
  s.u = hn::Add(s.u, h.du), s.v = hn::Add(s.v, h.dv), s.depth = hn::Sub(s.depth, h.layer);
  return h;
}
template <class DepthAt>
HWY_INLINE void RefineOnce(const DepthAt& depth_at, SearchState& s, Halving& h) {
  const DF df;
  const VF half = hn::Set(df, 0.5f);
  const VF d = depth_at(s.u, s.v);
  h.du = hn::Mul(h.du, half), h.dv = hn::Mul(h.dv, half), h.layer = hn::Mul(h.layer, half);
  const MF above = hn::Lt(s.depth, d);  // still above the surface: go deeper
  s.u = hn::IfThenElse(above, hn::Sub(s.u, h.du), hn::Add(s.u, h.du));
  s.v = hn::IfThenElse(above, hn::Sub(s.v, h.dv), hn::Add(s.v, h.dv));
  s.depth = hn::IfThenElse(above, hn::Add(s.depth, h.layer), hn::Sub(s.depth, h.layer));
  s.sampled = d;
}
template <class DepthAt>
HWY_INLINE void ReliefRefine(const DepthAt& depth_at, SearchState& s, int steps) {
  Halving h = StartRefine(s);
  for (int i = 0; i < steps; ++i) RefineOnce(depth_at, s, h);
  s.steps = hn::Add(s.steps, hn::Set(DF(), static_cast<float>(steps)));
}
// ReliefRefine of N searches, halving them in turn: each search's halvings are one chain of
// dependent fetches (where to sample next waits for the last sample), so alone it leaves the core
// waiting; in turn, one search's fetch is in flight while the others compute. Every search gets
// the operations ReliefRefine would give it.
template <size_t N, class DepthAt>
HWY_INLINE void ReliefRefineInTurn(const DepthAt (&depth_at)[N], SearchState (&s)[N], int steps) {
  Halving h[N];
  for (size_t k = 0; k < N; ++k) h[k] = StartRefine(s[k]);
  for (int i = 0; i < steps; ++i) {
    for (size_t k = 0; k < N; ++k) RefineOnce(depth_at[k], s[k], h[k]);
  }
  for (size_t k = 0; k < N; ++k) s[k].steps = hn::Add(s[k].steps, hn::Set(DF(), static_cast<float>(steps)));
}

// POM: the ray and the height profile are straight between the last two samples; their crossing
// (bench-spec 5, S). Where both samples are on the same side (the search ran out), the crossing
// parameter is clamped to the segment, which lands on whichever sample is nearer the surface.
HWY_INLINE void PomIntersect(SearchState& s) {
  const DF df;
  const VF after = hn::Sub(s.sampled, s.depth);
  const VF before = hn::Add(hn::Sub(s.previous, s.depth), s.layer);
  const VF denom = hn::Sub(after, before);
  const VF w = hn::IfThenElseZero(hn::Ne(denom, hn::Zero(df)), hn::Div(after, denom));
  const VF wc = hn::Min(hn::Max(w, hn::Zero(df)), hn::Set(df, 1.0f));
  s.u = hn::MulAdd(s.du, wc, s.u);
  s.v = hn::MulAdd(s.dv, wc, s.v);
  s.depth = hn::NegMulAdd(s.layer, wc, s.depth);
}

// Self-shadowing (McGuire & McGuire; Tatarchuk's soft variant): march from the hit towards the
// light in tangent space. Hard: 0 if any sample is above the ray, else 1. Soft: 1 - max over
// samples of softness * (height above the ray) * a weight falling linearly from 1 at the hit to
// 1/layers at the top, clamped.
template <class DepthAt>
HWY_INLINE VF SelfShadow(const DepthAt& depth_at, const SearchState& hit, VF lx, VF ly, VF lz,
                         float scale, int layers, bool soft, float softness, MF active) {
  const DF df;
  const MF facing = hn::Gt(lz, hn::Zero(df));
  const VF inv_layers = hn::Set(df, 1.0f / static_cast<float>(layers));
  const VF layer = hn::Mul(hit.depth, inv_layers);  // climb from the hit depth to the top
  const VF travel = hn::Mul(hn::Div(hn::Set(df, scale), hn::Max(lz, hn::Set(df, kMinViewZ))), layer);
  const VF du = BoundedCoordinate(hn::Mul(lx, travel)), dv = BoundedCoordinate(hn::Mul(ly, travel));
  VF u = BoundedCoordinate(hit.u), v = BoundedCoordinate(hit.v), depth = hit.depth;
  VF occlusion = hn::Zero(df);
  MF going = hn::And(active, hn::And(facing, hn::Gt(hit.depth, hn::Zero(df))));
  for (int i = 1; i <= layers && !hn::AllFalse(df, going); ++i) {
    u = hn::Add(u, du), v = hn::Add(v, dv), depth = hn::Sub(depth, layer);
    const VF above = hn::Sub(depth, depth_at(u, v));  // > 0: the surface is above the ray
    if (soft) {
      const VF weight = hn::Set(df, softness * (1.0f - static_cast<float>(i - 1) / layers));
      occlusion = hn::IfThenElse(going, hn::Max(occlusion, hn::Mul(above, weight)), occlusion);
    } else {
      occlusion = hn::IfThenElse(hn::And(going, hn::Gt(above, hn::Zero(df))), hn::Set(df, 1.0f), occlusion);
    }
  }
  const VF lit = hn::Sub(hn::Set(df, 1.0f), hn::Min(hn::Max(occlusion, hn::Zero(df)), hn::Set(df, 1.0f)));
  return hn::IfThenElse(facing, lit, hn::Zero(df));
}

#endif  // HWY_TARGET != HWY_SCALAR

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#endif  // include guard
