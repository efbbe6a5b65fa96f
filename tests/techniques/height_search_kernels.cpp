// Per-target drivers of height_search-inl.h and texture_sampler-inl.h for the tests: load arrays
// into batches of lanes (the last item repeated past the end), call the -inl.h function, store
// the valid lanes back.
#include "tests/techniques/height_search_kernels.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "tests/techniques/height_search_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>
#include <hwy/contrib/math/math-inl.h>  // Sin, for the analytic height fields

#include "techniques/height_search-inl.h"
#include "techniques/surface_functor-inl.h"
#include "techniques/surface_shading-inl.h"
#include "techniques/texture_sampler-inl.h"
#include "tests/techniques/lane_io-inl.h"

HWY_BEFORE_NAMESPACE();
namespace knurl::test {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

#if HWY_TARGET != HWY_SCALAR
namespace kn = knurl::HWY_NAMESPACE;
using kn::DF;
using kn::DI;
using kn::MF;
using kn::VF;
using kn::VI;

// DepthField evaluated per lane, the `depth_at` of the searches.
struct AnalyticDepth {
  DepthField field;
  HWY_INLINE VF operator()(VF u, VF /*v*/) const {
    const DF df;
    const VF a = hn::Set(df, field.a), b = hn::Set(df, field.b);
    switch (field.kind) {
      case DepthField::Kind::kPlane:
        return a;
      case DepthField::Kind::kRamp:
        return hn::Min(hn::Max(hn::MulAdd(a, u, b), hn::Zero(df)), hn::Set(df, 1.0f));
      case DepthField::Kind::kStep:
        return hn::IfThenElse(hn::Lt(u, a), hn::Set(df, 0.2f), hn::Set(df, 0.8f));
      case DepthField::Kind::kSinusoid:
        return hn::MulAdd(hn::Set(df, 0.4f), hn::Sin(df, hn::Mul(a, u)), hn::Set(df, 0.5f));
      case DepthField::Kind::kRidge:
      default:
        return hn::IfThenElse(hn::And(hn::Ge(u, a), hn::Le(u, b)), hn::Zero(df), hn::Set(df, 0.8f));
    }
  }
};

struct RayLanes {
  VF u, v, vx, vy, vz;
};

HWY_INLINE RayLanes LoadRays(const std::vector<ViewRay>& rays, size_t first) {
  return {LoadLanes(rays, first, [](const ViewRay& r) { return r.u; }),
          LoadLanes(rays, first, [](const ViewRay& r) { return r.v; }),
          LoadLanes(rays, first, [](const ViewRay& r) { return r.vx; }),
          LoadLanes(rays, first, [](const ViewRay& r) { return r.vy; }),
          LoadLanes(rays, first, [](const ViewRay& r) { return r.vz; })};
}

std::vector<SearchHit> Search(const DepthField& field, const SearchConfig& config,
                              const std::vector<ViewRay>& rays) {
  const DF df;
  const size_t lanes = hn::Lanes(df);
  const AnalyticDepth depth_at{field};
  const MF all = hn::FirstN(df, lanes);
  std::vector<SearchHit> hits(rays.size());
  const auto linear = [&](size_t first) {
    const RayLanes r = LoadRays(rays, first);
    return kn::LinearSearch(depth_at, r.u, r.v, r.vx, r.vy, r.vz, config.scale, config.min_layers,
                            config.max_layers, all);
  };
  const auto store = [&](const kn::SearchState& s, size_t first) {
    StoreLanes(s.u, first, hits, [](SearchHit& h, float x) { h.u = x; });
    StoreLanes(s.v, first, hits, [](SearchHit& h, float x) { h.v = x; });
    StoreLanes(s.depth, first, hits, [](SearchHit& h, float x) { h.depth = x; });
    StoreLanes(s.steps, first, hits, [](SearchHit& h, float x) { h.steps = x; });
  };
  constexpr size_t kInTurn = 3;
  size_t i = 0;
  if (config.kind == SearchKind::kRelief && config.refine_in_turn) {
    const AnalyticDepth depths[kInTurn] = {depth_at, depth_at, depth_at};
    for (; i + kInTurn * lanes <= rays.size(); i += kInTurn * lanes) {
      kn::SearchState s[kInTurn];
      for (size_t k = 0; k < kInTurn; ++k) s[k] = linear(i + k * lanes);
      kn::ReliefRefineInTurn(depths, s, config.refine_steps);
      for (size_t k = 0; k < kInTurn; ++k) store(s[k], i + k * lanes);
    }
  }
  for (; i < rays.size(); i += lanes) {
    kn::SearchState s = linear(i);
    if (config.kind == SearchKind::kRelief) kn::ReliefRefine(depth_at, s, config.refine_steps);
    if (config.kind == SearchKind::kPom) kn::PomIntersect(s);
    store(s, i);
  }
  return hits;
}

std::vector<glm::vec2> Offset(const std::vector<float>& heights, const std::vector<ViewRay>& rays,
                              float scale, float bias, bool limited) {
  const DF df;
  std::vector<glm::vec2> uv(rays.size());
  for (size_t i = 0; i < rays.size(); i += hn::Lanes(df)) {
    RayLanes r = LoadRays(rays, i);
    const VF h = LoadLanes(heights, i, [](float x) { return x; });
    kn::ParallaxOffset(h, r.vx, r.vy, r.vz, scale, bias, limited, r.u, r.v);
    StoreLanes(r.u, i, uv, [](glm::vec2& p, float x) { p.x = x; });
    StoreLanes(r.v, i, uv, [](glm::vec2& p, float x) { p.y = x; });
  }
  return uv;
}

std::vector<float> HardShadow(const DepthField& field, const std::vector<SearchHit>& hits,
                              glm::vec3 light, float scale, int layers) {
  const DF df;
  const AnalyticDepth depth_at{field};
  const MF all = hn::FirstN(df, hn::Lanes(df));
  std::vector<float> lit(hits.size());
  for (size_t i = 0; i < hits.size(); i += hn::Lanes(df)) {
    kn::SearchState s;  // SelfShadow reads only the hit's position and depth
    s.u = LoadLanes(hits, i, [](const SearchHit& h) { return h.u; });
    s.v = LoadLanes(hits, i, [](const SearchHit& h) { return h.v; });
    s.depth = LoadLanes(hits, i, [](const SearchHit& h) { return h.depth; });
    s.du = s.dv = s.layer = s.sampled = s.previous = s.steps = hn::Zero(df);
    const VF shadow = kn::SelfShadow(depth_at, s, hn::Set(df, light.x), hn::Set(df, light.y),
                                     hn::Set(df, light.z), scale, layers, false, 0.0f, all);
    StoreLanes(shadow, i, lit, [](float& out, float x) { out = x; });
  }
  return lit;
}

// Writes the four channels of `c` into out[first ..].
HWY_INLINE void StoreRgba(const kn::Rgba& c, size_t first, std::vector<glm::vec4>& out) {
  StoreLanes(c.r, first, out, [](glm::vec4& p, float x) { p.r = x; });
  StoreLanes(c.g, first, out, [](glm::vec4& p, float x) { p.g = x; });
  StoreLanes(c.b, first, out, [](glm::vec4& p, float x) { p.b = x; });
  StoreLanes(c.a, first, out, [](glm::vec4& p, float x) { p.a = x; });
}

std::vector<glm::vec4> Bilinear(const TextureView& texture, const std::vector<int>& levels,
                                const std::vector<glm::vec2>& uv) {
  const DF df;
  std::vector<glm::vec4> out(uv.size());
  for (size_t i = 0; i < uv.size(); i += hn::Lanes(df)) {
    StoreRgba(kn::SampleBilinear(texture, LoadLevels(levels, i), LoadU(uv, i), LoadV(uv, i)), i,
              out);
  }
  return out;
}

// sample(u, v, lod) -> Rgba at uv[i] with LOD lods[i].
template <class Sample>
std::vector<glm::vec4> SampleAtLods(const Sample& sample, const std::vector<glm::vec2>& uv, const std::vector<float>& lods) {
  const DF df;
  std::vector<glm::vec4> out(uv.size());
  for (size_t i = 0; i < uv.size(); i += hn::Lanes(df)) {
    const VF lod = LoadLanes(lods, i, [](float x) { return x; });
    StoreRgba(sample(LoadU(uv, i), LoadV(uv, i), lod), i, out);
  }
  return out;
}

std::vector<glm::vec4> Trilinear(const TextureView& texture, const std::vector<glm::vec2>& uv,
                                 const std::vector<float>& lods) {
  return SampleAtLods([&](VF u, VF v, VF lod) { return kn::SampleTrilinear(texture, u, v, lod); }, uv, lods);
}

std::vector<std::pair<glm::vec4, glm::vec4>> TrilinearPair(const TextureView& paired, const std::vector<glm::vec2>& uv,
                                                           const std::vector<float>& lods) {
  const DF df;
  std::vector<glm::vec4> first(uv.size()), second(uv.size());
  for (size_t i = 0; i < uv.size(); i += hn::Lanes(df)) {
    const VF lod = LoadLanes(lods, i, [](float x) { return x; });
    const kn::RgbaPair c = kn::SampleTrilinearPair(paired, LoadU(uv, i), LoadV(uv, i), lod);
    StoreRgba(c.first, i, first);
    StoreRgba(c.second, i, second);
  }
  std::vector<std::pair<glm::vec4, glm::vec4>> out;
  for (size_t i = 0; i < uv.size(); ++i) out.emplace_back(first[i], second[i]);
  return out;
}

std::vector<glm::vec4> TrilinearVerticalPairs(const TextureView& pairs, const std::vector<glm::vec2>& uv,
                                               const std::vector<float>& lods) {
  return SampleAtLods([&](VF u, VF v, VF lod) { return kn::SampleTrilinearVerticalPairs(pairs, u, v, lod); }, uv,
                      lods);
}

std::vector<float> HeightBilinear(const TextureView& texture, const std::vector<int>& levels,
                                  const std::vector<glm::vec2>& uv, bool power_of_two_repeat_known) {
  const DF df;
  std::vector<float> out(uv.size());
  for (size_t i = 0; i < uv.size(); i += hn::Lanes(df)) {
    const VI level = LoadLevels(levels, i);
    const VF h = power_of_two_repeat_known
                     ? kn::SampleHeightBilinear<true>(texture, kn::LevelsOf(texture, level), LoadU(uv, i), LoadV(uv, i))
                     : kn::SampleHeightBilinear(texture, level, LoadU(uv, i), LoadV(uv, i));
    StoreLanes(h, i, out, [](float& o, float x) { o = x; });
  }
  return out;
}

template <bool kPowerOfTwoRepeat>
SearchDepthSamples SearchDepths(const SurfaceParams& params, const std::vector<glm::vec2>& uv,
                                const std::vector<float>& lods) {
  const DF df;
  const TextureView& t = params.height;
  SearchDepthSamples out{std::vector<float>(uv.size()), std::vector<float>(uv.size())};
  for (size_t i = 0; i < uv.size(); i += hn::Lanes(df)) {
    const kn::MipPair mips = kn::SelectMips(t, LoadLanes(lods, i, [](float x) { return x; }));
    const VF u = LoadU(uv, i), v = LoadV(uv, i);
    const typename kn::SurfaceFunctor<Technique::kRelief>::template DepthSampler<kPowerOfTwoRepeat> depth_at(
        params, kn::HeightMipsOf(t, mips));
    StoreLanes(depth_at(kn::BoundedCoordinate(u), kn::BoundedCoordinate(v)), i, out.searched,
               [](float& o, float x) { o = x; });
    StoreLanes(kn::SampleHeightTrilinear(t, mips, u, v), i, out.heights, [](float& o, float x) { o = x; });
  }
  return out;
}
SearchDepthSamples SearchDepthSamplesOf(const SurfaceParams& params, const std::vector<glm::vec2>& uv,
                                        const std::vector<float>& lods, bool power_of_two_repeat_known) {
  return power_of_two_repeat_known ? SearchDepths<true>(params, uv, lods) : SearchDepths<false>(params, uv, lods);
}

std::vector<glm::vec4> Anisotropic(const TextureView& texture, const std::vector<glm::vec2>& uv,
                                   const std::vector<glm::vec2>& ddx, const std::vector<glm::vec2>& ddy,
                                   int max_aniso) {
  const DF df;
  std::vector<glm::vec4> out(uv.size());
  for (size_t i = 0; i < uv.size(); i += hn::Lanes(df)) {
    StoreRgba(kn::SampleAnisotropic(texture, LoadU(uv, i), LoadV(uv, i), LoadU(ddx, i), LoadV(ddx, i),
                                    LoadU(ddy, i), LoadV(ddy, i), max_aniso),
              i, out);
  }
  return out;
}

std::vector<float> QuadLod(const TextureView& texture, const std::vector<glm::vec2>& uv, const TextureView& sized_like) {
  const DF df;
  std::vector<float> out(uv.size());
  // Batches start at multiples of N (itself a multiple of 4), so every real quad stays whole.
  for (size_t i = 0; i < uv.size(); i += hn::Lanes(df)) {
    VF varyings[kMaxVaryings];
    varyings[kVaryingUv] = LoadU(uv, i), varyings[kVaryingUv + 1] = LoadV(uv, i);
    kn::Fragments in;
    in.varyings = varyings;
    const VF lod = kn::LodOf(texture, kn::UvWithDerivatives(in, sized_like));
    StoreLanes(lod, i, out, [](float& o, float x) { o = x; });
  }
  return out;
}

std::vector<float> Log2s(const std::vector<float>& x) {
  std::vector<float> out(x.size());
  for (size_t i = 0; i < x.size(); i += hn::Lanes(DF())) {
    StoreLanes(kn::Log2OfPositive(LoadLanes(x, i, [](float v) { return v; })), i, out, [](float& o, float y) { o = y; });
  }
  return out;
}

#else
std::vector<SearchHit> Search(const DepthField&, const SearchConfig&, const std::vector<ViewRay>&) {
  return {};
}
std::vector<glm::vec2> Offset(const std::vector<float>&, const std::vector<ViewRay>&, float, float,
                              bool) {
  return {};
}
std::vector<float> HardShadow(const DepthField&, const std::vector<SearchHit>&, glm::vec3, float,
                              int) {
  return {};
}
std::vector<glm::vec4> Bilinear(const TextureView&, const std::vector<int>&,
                                const std::vector<glm::vec2>&) {
  return {};
}
std::vector<glm::vec4> Trilinear(const TextureView&, const std::vector<glm::vec2>&,
                                 const std::vector<float>&) {
  return {};
}
std::vector<float> HeightBilinear(const TextureView&, const std::vector<int>&,
                                  const std::vector<glm::vec2>&, bool) {
  return {};
}
SearchDepthSamples SearchDepthSamplesOf(const SurfaceParams&, const std::vector<glm::vec2>&, const std::vector<float>&,
                                        bool) {
  return {};
}
std::vector<glm::vec4> Anisotropic(const TextureView&, const std::vector<glm::vec2>&,
                                   const std::vector<glm::vec2>&, const std::vector<glm::vec2>&, int) {
  return {};
}
std::vector<float> QuadLod(const TextureView&, const std::vector<glm::vec2>&, const TextureView&) { return {}; }
std::vector<float> Log2s(const std::vector<float>&) { return {}; }
std::vector<std::pair<glm::vec4, glm::vec4>> TrilinearPair(const TextureView&, const std::vector<glm::vec2>&,
                                                           const std::vector<float>&) {
  return {};
}
std::vector<glm::vec4> TrilinearVerticalPairs(const TextureView&, const std::vector<glm::vec2>&,
                                               const std::vector<float>&) {
  return {};
}
#endif  // HWY_TARGET != HWY_SCALAR

}  // namespace HWY_NAMESPACE
}  // namespace knurl::test
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace knurl::test {

double DepthField::operator()(double u) const {
  switch (kind) {
    case Kind::kPlane:
      return a;
    case Kind::kRamp:
      return std::clamp(a * u + b, 0.0, 1.0);
    case Kind::kStep:
      return u < a ? 0.2 : 0.8;
    case Kind::kSinusoid:
      return 0.5 + 0.4 * std::sin(a * u);
    case Kind::kRidge:
      break;
  }
  return u >= a && u <= b ? 0.0 : 0.8;
}

HWY_EXPORT(Search);
HWY_EXPORT(Offset);
HWY_EXPORT(HardShadow);
HWY_EXPORT(Bilinear);
HWY_EXPORT(Trilinear);
HWY_EXPORT(TrilinearPair);
HWY_EXPORT(TrilinearVerticalPairs);
HWY_EXPORT(HeightBilinear);
HWY_EXPORT(QuadLod);
HWY_EXPORT(Log2s);
HWY_EXPORT(Anisotropic);
HWY_EXPORT(SearchDepthSamplesOf);

std::vector<SearchHit> RunSearch(const DepthField& field, const SearchConfig& config,
                                 const std::vector<ViewRay>& rays) {
  return HWY_DYNAMIC_DISPATCH(Search)(field, config, rays);
}
std::vector<glm::vec2> RunParallaxOffset(const std::vector<float>& heights,
                                         const std::vector<ViewRay>& rays, float scale, float bias,
                                         bool limited) {
  return HWY_DYNAMIC_DISPATCH(Offset)(heights, rays, scale, bias, limited);
}
std::vector<float> RunHardShadow(const DepthField& field, const std::vector<SearchHit>& hits,
                                 glm::vec3 light, float scale, int layers) {
  return HWY_DYNAMIC_DISPATCH(HardShadow)(field, hits, light, scale, layers);
}
std::vector<glm::vec4> RunSampleBilinear(const TextureView& texture, const std::vector<int>& levels,
                                         const std::vector<glm::vec2>& uv) {
  return HWY_DYNAMIC_DISPATCH(Bilinear)(texture, levels, uv);
}
std::vector<glm::vec4> RunSampleTrilinear(const TextureView& texture,
                                          const std::vector<glm::vec2>& uv,
                                          const std::vector<float>& lods) {
  return HWY_DYNAMIC_DISPATCH(Trilinear)(texture, uv, lods);
}
std::vector<std::pair<glm::vec4, glm::vec4>> RunSampleTrilinearPair(const TextureView& paired,
                                                                    const std::vector<glm::vec2>& uv,
                                                                    const std::vector<float>& lods) {
  return HWY_DYNAMIC_DISPATCH(TrilinearPair)(paired, uv, lods);
}
std::vector<glm::vec4> RunSampleTrilinearVerticalPairs(const TextureView& pairs, const std::vector<glm::vec2>& uv,
                                                       const std::vector<float>& lods) {
  return HWY_DYNAMIC_DISPATCH(TrilinearVerticalPairs)(pairs, uv, lods);
}
std::vector<float> RunSampleHeightBilinear(const TextureView& texture,
                                           const std::vector<int>& levels,
                                           const std::vector<glm::vec2>& uv, bool power_of_two_repeat_known) {
  return HWY_DYNAMIC_DISPATCH(HeightBilinear)(texture, levels, uv, power_of_two_repeat_known);
}
std::vector<float> RunQuadLod(const TextureView& texture, const std::vector<glm::vec2>& uv,
                              const TextureView& sized_like) {
  return HWY_DYNAMIC_DISPATCH(QuadLod)(texture, uv, sized_like);
}
SearchDepthSamples RunSearchDepthSamples(const SurfaceParams& params, const std::vector<glm::vec2>& uv,
                                         const std::vector<float>& lods, bool power_of_two_repeat_known) {
  return HWY_DYNAMIC_DISPATCH(SearchDepthSamplesOf)(params, uv, lods, power_of_two_repeat_known);
}
std::vector<glm::vec4> RunSampleAnisotropic(const TextureView& texture, const std::vector<glm::vec2>& uv,
                                            const std::vector<glm::vec2>& ddx, const std::vector<glm::vec2>& ddy,
                                            int max_aniso) {
  return HWY_DYNAMIC_DISPATCH(Anisotropic)(texture, uv, ddx, ddy, max_aniso);
}
std::vector<float> RunLog2OfPositive(const std::vector<float>& x) { return HWY_DYNAMIC_DISPATCH(Log2s)(x); }

}  // namespace knurl::test
#endif  // HWY_ONCE
