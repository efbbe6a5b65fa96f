// Arrays to SIMD batches and back for the per-target test and benchmark kernels: load lanes
// [first, first + N) of a field of a vector's items (the last item repeated past the end), store
// the valid lanes of a batch back into items. Included after the -inl.h code under test, inside
// nothing: it opens knurl::test::HWY_NAMESPACE itself.
#if defined(KNURL_TESTS_TECHNIQUES_LANE_IO_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef KNURL_TESTS_TECHNIQUES_LANE_IO_INL_H_
#undef KNURL_TESTS_TECHNIQUES_LANE_IO_INL_H_
#else
#define KNURL_TESTS_TECHNIQUES_LANE_IO_INL_H_
#endif

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>
#include <hwy/highway.h>

#include "rasterizer/fragments-inl.h"

HWY_BEFORE_NAMESPACE();
namespace knurl::test {
namespace HWY_NAMESPACE {

#if HWY_TARGET != HWY_SCALAR

constexpr size_t kMaxLanes = 16;  // DF is capped at 16 float lanes

// get(items[first + j]) in lane j, repeating the last item past the end.
template <class T, class Get>
HWY_INLINE knurl::HWY_NAMESPACE::VF LoadLanes(const std::vector<T>& items, size_t first, Get get) {
  const knurl::HWY_NAMESPACE::DF df;
  alignas(64) float lanes[kMaxLanes];
  for (size_t j = 0; j < hwy::HWY_NAMESPACE::Lanes(df); ++j) lanes[j] = get(items[std::min(first + j, items.size() - 1)]);
  return hwy::HWY_NAMESPACE::Load(df, lanes);
}

// levels[first + j] in lane j, repeating the last past the end.
HWY_INLINE knurl::HWY_NAMESPACE::VI LoadLevels(const std::vector<int>& levels, size_t first) {
  const knurl::HWY_NAMESPACE::DI di;
  alignas(64) int32_t lanes[kMaxLanes];
  for (size_t j = 0; j < hwy::HWY_NAMESPACE::Lanes(di); ++j) lanes[j] = levels[std::min(first + j, levels.size() - 1)];
  return hwy::HWY_NAMESPACE::Load(di, lanes);
}

// The u (x) and v (y) of uv[first + j] in lane j.
HWY_INLINE knurl::HWY_NAMESPACE::VF LoadU(const std::vector<glm::vec2>& uv, size_t first) {
  return LoadLanes(uv, first, [](const glm::vec2& p) { return p.x; });
}
HWY_INLINE knurl::HWY_NAMESPACE::VF LoadV(const std::vector<glm::vec2>& uv, size_t first) {
  return LoadLanes(uv, first, [](const glm::vec2& p) { return p.y; });
}

// Hands the valid lanes of `value` to put(out[first + j], lane j).
template <class T, class Put>
HWY_INLINE void StoreLanes(knurl::HWY_NAMESPACE::VF value, size_t first, std::vector<T>& out, Put put) {
  const knurl::HWY_NAMESPACE::DF df;
  alignas(64) float lanes[kMaxLanes];
  hwy::HWY_NAMESPACE::Store(value, df, lanes);
  for (size_t j = 0; j < hwy::HWY_NAMESPACE::Lanes(df) && first + j < out.size(); ++j) put(out[first + j], lanes[j]);
}

#endif  // HWY_TARGET != HWY_SCALAR

}  // namespace HWY_NAMESPACE
}  // namespace knurl::test
HWY_AFTER_NAMESPACE();

#endif  // include guard
