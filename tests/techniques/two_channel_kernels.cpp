// Per-target drivers of the two-channel sampler and decode for the tests: load arrays into batches
// of lanes (the last item repeated past the end), call the -inl.h function, store the valid lanes.
#include "tests/techniques/two_channel_kernels.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "tests/techniques/two_channel_kernels.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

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
using kn::VF;
using kn::VI;

HWY_INLINE void StoreRg(const kn::Rg& c, size_t first, std::vector<glm::vec2>& out) {
  StoreLanes(c.r, first, out, [](glm::vec2& p, float x) { p.x = x; });
  StoreLanes(c.g, first, out, [](glm::vec2& p, float x) { p.y = x; });
}

std::vector<glm::vec2> RgBilinear(const TextureView& texture, const std::vector<int>& levels,
                                  const std::vector<glm::vec2>& uv) {
  std::vector<glm::vec2> out(uv.size());
  for (size_t i = 0; i < uv.size(); i += hn::Lanes(DF())) {
    StoreRg(kn::SampleRgBilinear(texture, LoadLevels(levels, i), LoadU(uv, i), LoadV(uv, i)), i, out);
  }
  return out;
}

std::vector<glm::vec2> RgTrilinear(const TextureView& texture, const std::vector<glm::vec2>& uv,
                                   const std::vector<float>& lods) {
  std::vector<glm::vec2> out(uv.size());
  for (size_t i = 0; i < uv.size(); i += hn::Lanes(DF())) {
    const VF lod = LoadLanes(lods, i, [](float x) { return x; });
    StoreRg(kn::SampleRgTrilinear(texture, LoadU(uv, i), LoadV(uv, i), lod), i, out);
  }
  return out;
}

std::vector<glm::vec3> DecodeRg(const std::vector<glm::vec2>& rg, bool green_down) {
  SurfaceParams params;
  params.normal_green_down = green_down;
  std::vector<glm::vec3> out(rg.size());
  for (size_t i = 0; i < rg.size(); i += hn::Lanes(DF())) {
    const kn::Vec3 n = kn::DecodeNormalRg(params, kn::Rg{LoadU(rg, i), LoadV(rg, i)});
    StoreLanes(n.x, i, out, [](glm::vec3& p, float x) { p.x = x; });
    StoreLanes(n.y, i, out, [](glm::vec3& p, float x) { p.y = x; });
    StoreLanes(n.z, i, out, [](glm::vec3& p, float x) { p.z = x; });
  }
  return out;
}

#else
std::vector<glm::vec2> RgBilinear(const TextureView&, const std::vector<int>&, const std::vector<glm::vec2>&) {
  return {};
}
std::vector<glm::vec2> RgTrilinear(const TextureView&, const std::vector<glm::vec2>&, const std::vector<float>&) {
  return {};
}
std::vector<glm::vec3> DecodeRg(const std::vector<glm::vec2>&, bool) { return {}; }
#endif  // HWY_TARGET != HWY_SCALAR

}  // namespace HWY_NAMESPACE
}  // namespace knurl::test
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace knurl::test {

HWY_EXPORT(RgBilinear);
HWY_EXPORT(RgTrilinear);
HWY_EXPORT(DecodeRg);

std::vector<glm::vec2> RunSampleRgBilinear(const TextureView& texture, const std::vector<int>& levels,
                                           const std::vector<glm::vec2>& uv) {
  return HWY_DYNAMIC_DISPATCH(RgBilinear)(texture, levels, uv);
}
std::vector<glm::vec2> RunSampleRgTrilinear(const TextureView& texture, const std::vector<glm::vec2>& uv,
                                            const std::vector<float>& lods) {
  return HWY_DYNAMIC_DISPATCH(RgTrilinear)(texture, uv, lods);
}
std::vector<glm::vec3> RunDecodeNormalRg(const std::vector<glm::vec2>& rg, bool green_down) {
  return HWY_DYNAMIC_DISPATCH(DecodeRg)(rg, green_down);
}

}  // namespace knurl::test
#endif  // HWY_ONCE
