// Per-target drivers of height_field_traversal-inl.h for tests and benchmarks: load rays into
// batches of lanes (the last ray repeated past the end), search, store the valid lanes back.
#include "tests/techniques/relief_exact_kernels.h"

#include <algorithm>
#include <cstddef>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "tests/techniques/relief_exact_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "techniques/height_field_traversal-inl.h"
#include "tests/techniques/lane_io-inl.h"

HWY_BEFORE_NAMESPACE();
namespace knurl::test {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET != HWY_SCALAR
namespace kn = knurl::HWY_NAMESPACE;
using kn::DF;
using kn::MF;
using kn::VF;

kn::ExactSearchSettings Settings(const ExactSearchConfig& c) {
  return {c.scale, c.step_cap, c.fallback_layers, c.refine_steps, c.start_level};
}

void StoreHit(const kn::ExactHit& h, size_t i, std::vector<ExactSearchHit>& hits) {
  StoreLanes(h.u, i, hits, [](ExactSearchHit& o, float x) { o.u = x; });
  StoreLanes(h.v, i, hits, [](ExactSearchHit& o, float x) { o.v = x; });
  StoreLanes(h.depth, i, hits, [](ExactSearchHit& o, float x) { o.depth = x; });
  StoreLanes(h.steps, i, hits, [](ExactSearchHit& o, float x) { o.steps = x; });
  StoreLanes(hn::IfThenElseZero(h.capped, hn::Set(DF(), 1.0f)), i, hits,
             [](ExactSearchHit& o, float x) { o.capped = x > 0.5f; });
}

// Batches of N rays' batches stepped in turn (ExactViewHits), the last group short of batches
// padded with idle ones as the rasterizer's functor pads it.
template <size_t N>
void SearchGroups(const MaxMipView& chain, const kn::ExactSearchSettings& settings, const std::vector<ViewRay>& rays,
                  std::vector<ExactSearchHit>& hits) {
  const DF df;
  const size_t n = hn::Lanes(df);
  const auto view_ray = [&](size_t at) {
    return kn::MakeExactViewRay(
        chain, LoadLanes(rays, at, [](const ViewRay& r) { return r.u; }), LoadLanes(rays, at, [](const ViewRay& r) { return r.v; }),
        LoadLanes(rays, at, [](const ViewRay& r) { return r.vx; }), LoadLanes(rays, at, [](const ViewRay& r) { return r.vy; }),
        LoadLanes(rays, at, [](const ViewRay& r) { return r.vz; }), settings);
  };
  for (size_t i = 0; i < rays.size(); i += N * n) {
    kn::ExactViewRay group[N];
    MF active[N];
    for (size_t k = 0; k < N; ++k) {
      const bool real = i + k * n < rays.size();
      group[k] = view_ray(real ? i + k * n : i);
      active[k] = hn::FirstN(df, real ? n : 0);
    }
    kn::ExactHit found[N];
    kn::ExactViewHits(chain, group, active, settings, found);
    for (size_t k = 0; k < N && i + k * n < rays.size(); ++k) StoreHit(found[k], i + k * n, hits);
  }
}

std::vector<ExactSearchHit> Search(const MaxMipView& chain, const ExactSearchConfig& config,
                                   const std::vector<ViewRay>& rays) {
  const kn::ExactSearchSettings settings = Settings(config);
  std::vector<ExactSearchHit> hits(rays.size());
  switch (config.group) {
    case 1: SearchGroups<1>(chain, settings, rays, hits); break;
    case 2: SearchGroups<2>(chain, settings, rays, hits); break;
    case 3: SearchGroups<3>(chain, settings, rays, hits); break;
    default: SearchGroups<4>(chain, settings, rays, hits); break;
  }
  return hits;
}

std::vector<float> Shadow(const MaxMipView& chain, const ExactSearchConfig& config,
                          const std::vector<ExactSearchHit>& hits, glm::vec3 light) {
  const DF df;
  const MF all = hn::FirstN(df, hn::Lanes(df));
  std::vector<float> lit(hits.size());
  for (size_t i = 0; i < hits.size(); i += hn::Lanes(df)) {
    kn::ExactHit h;  // ExactSelfShadow reads the hit's position and depth only
    h.u = LoadLanes(hits, i, [](const ExactSearchHit& x) { return x.u; });
    h.v = LoadLanes(hits, i, [](const ExactSearchHit& x) { return x.v; });
    h.depth = LoadLanes(hits, i, [](const ExactSearchHit& x) { return x.depth; });
    h.steps = hn::Zero(df);
    h.capped = hn::FirstN(df, 0);
    const VF shadow = kn::ExactSelfShadow(chain, h, hn::Set(df, light.x), hn::Set(df, light.y), hn::Set(df, light.z),
                                          Settings(config), all);
    StoreLanes(shadow, i, lit, [](float& o, float x) { o = x; });
  }
  return lit;
}

size_t Lanes() { return hn::Lanes(DF()); }

#else
std::vector<ExactSearchHit> Search(const MaxMipView&, const ExactSearchConfig&, const std::vector<ViewRay>&) {
  return {};
}
std::vector<float> Shadow(const MaxMipView&, const ExactSearchConfig&, const std::vector<ExactSearchHit>&, glm::vec3) {
  return {};
}
size_t Lanes() { return 0; }
#endif  // HWY_TARGET != HWY_SCALAR

}  // namespace HWY_NAMESPACE
}  // namespace knurl::test
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace knurl::test {
HWY_EXPORT(Search);
HWY_EXPORT(Shadow);
HWY_EXPORT(Lanes);

std::vector<ExactSearchHit> RunExactSearch(const MaxMipView& chain, const ExactSearchConfig& config,
                                           const std::vector<ViewRay>& rays) {
  return HWY_DYNAMIC_DISPATCH(Search)(chain, config, rays);
}
std::vector<float> RunExactShadow(const MaxMipView& chain, const ExactSearchConfig& config,
                                  const std::vector<ExactSearchHit>& hits, glm::vec3 light) {
  return HWY_DYNAMIC_DISPATCH(Shadow)(chain, config, hits, light);
}
size_t ExactSearchLanes() { return HWY_DYNAMIC_DISPATCH(Lanes)(); }
}  // namespace knurl::test
#endif  // HWY_ONCE
