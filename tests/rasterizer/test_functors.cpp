#include "tests/rasterizer/test_functors.h"

#include <atomic>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "tests/rasterizer/test_functors.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "rasterizer/tile_raster-inl.h"
#include "rasterizer/visibility_raster-inl.h"

#ifndef KNURL_TESTS_PIXEL_BATCHES_
#define KNURL_TESTS_PIXEL_BATCHES_
namespace knurl::test {
inline std::atomic<size_t> g_pixel_batches{0};  // batches the per-pixel functor shaded
}  // namespace knurl::test
#endif

HWY_BEFORE_NAMESPACE();
namespace knurl::test {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using namespace knurl::HWY_NAMESPACE;

#if HWY_TARGET != HWY_SCALAR
struct ConstantColor {
  static constexpr bool kWritesDepth = false;
  explicit ConstantColor(const void* p) : params(*static_cast<const ConstantColorParams*>(p)) {}
  void operator()(const Fragments&, FragmentOutput& out) const {
    const DF d;
    out.r = hn::Set(d, params.color.r);
    out.g = hn::Set(d, params.color.g);
    out.b = hn::Set(d, params.color.b);
    out.a = hn::Set(d, params.color.a);
    out.nx = out.ny = out.nz = out.u = out.v = hn::Zero(d);
  }
  const ConstantColorParams& params;
};

struct CountWrites {
  static constexpr bool kWritesDepth = false;
  explicit CountWrites(const void* p) : params(*static_cast<const CountWritesParams*>(p)) {}
  void operator()(const Fragments& in, FragmentOutput& out) const {
    const DF d;
    alignas(64) float xs[16], ys[16];
    hn::Store(in.x, d, xs);
    hn::Store(in.y, d, ys);
    uint8_t bits[8] = {};
    hn::StoreMaskBits(d, in.active, bits);
    for (size_t i = 0; i < hn::Lanes(d); ++i) {
      if (bits[i / 8] & (1 << (i % 8))) {
        (*params.counts)[static_cast<size_t>(ys[i]) * params.width + static_cast<size_t>(xs[i])]++;
      }
    }
    out.r = out.g = out.b = out.a = hn::Set(d, 1.0f);
    out.nx = out.ny = out.nz = out.u = out.v = hn::Zero(d);
  }
  const CountWritesParams& params;
};

struct Varyings {
  static constexpr bool kWritesDepth = false;
  explicit Varyings(const void*) {}
  void operator()(const Fragments& in, FragmentOutput& out) const {
    const DF d;
    out.r = in.Varying(0);
    out.g = in.Varying(1);
    out.b = in.Varying(2);
    out.a = in.Varying(3);
    out.nx = out.ny = out.nz = out.u = out.v = hn::Zero(d);
  }
};

// Varyings, shaded three batches at a time (tile_raster-inl.h's groups).
struct GroupedVaryings : Varyings {
  static constexpr size_t kGroupBatches = 3;
  explicit GroupedVaryings(const void* p) : Varyings(p) {}
  void ShadeGroup(FragmentBatch* const* batches, size_t count) const {
    for (size_t i = 0; i < count; ++i) (*this)(batches[i]->in, batches[i]->out);
  }
};

struct Derivatives {
  static constexpr bool kWritesDepth = false;
  explicit Derivatives(const void*) {}
  void operator()(const Fragments& in, FragmentOutput& out) const {
    const DF d;
    const VF a = in.Varying(0), b = in.Varying(1);
    out.r = Ddx(a);
    out.g = Ddy(a);
    out.b = Ddx(b);
    out.a = Ddy(b);
    out.nx = out.ny = out.nz = out.u = out.v = hn::Zero(d);
  }
};

// Varyings 0 and 1 with the derivatives the tile raster's quads give them: (v0, ddx v0, ddy v1,
// v1 + the other varyings weighted by their number), for visibility_raster-inl.h, whose per-pixel
// functor (kPixelsAlone) reads them from Fragments::quad_derivatives instead. Draws need
// kDerivativeTestVaryings varyings.
template <bool kPixelsAlone>
struct VaryingsAndDerivatives {
  static constexpr bool kWritesDepth = false;
  static constexpr int kDerivativeVarying = 0;
  explicit VaryingsAndDerivatives(const void*) {}
  bool ShadesPixelsAlone() const { return true; }
  void operator()(const Fragments& in, FragmentOutput& out) const {
    const DF d;
    if (kPixelsAlone) ++g_pixel_batches;
    const VF a = in.Varying(0), b = in.Varying(1);
    out.r = a;
    out.g = kPixelsAlone ? in.quad_derivatives[0] : Ddx(a);
    out.b = kPixelsAlone ? in.quad_derivatives[3] : Ddy(b);
    VF others = hn::Zero(d);
    for (int k = 2; k < kDerivativeTestVaryings; ++k) others = hn::MulAdd(in.Varying(k), hn::Set(d, static_cast<float>(k)), others);
    out.a = hn::Add(b, others);
    out.nx = out.ny = out.nz = out.u = out.v = hn::Zero(d);
  }
};

TileShadeFn GetConstantColor() { return &RasterizeTile<ConstantColor>; }
TileShadeFn GetCountWrites() { return &RasterizeTile<CountWrites>; }
TileShadeFn GetVaryings() { return &RasterizeTile<Varyings>; }
TileShadeFn GetGroupedVaryings() { return &RasterizeTile<GroupedVaryings>; }
TileShadeFn GetDerivatives() { return &RasterizeTile<Derivatives>; }
TileShadeFn GetQuadShaded() { return &RasterizeTile<VaryingsAndDerivatives<false>>; }
TileShadeFn GetVisibleFirst() {
  return &RasterizeTileVisibleFirst<VaryingsAndDerivatives<false>, VaryingsAndDerivatives<true>>;
}
#else
TileShadeFn GetConstantColor() { return nullptr; }
TileShadeFn GetCountWrites() { return nullptr; }
TileShadeFn GetVaryings() { return nullptr; }
TileShadeFn GetGroupedVaryings() { return nullptr; }
TileShadeFn GetDerivatives() { return nullptr; }
TileShadeFn GetQuadShaded() { return nullptr; }
TileShadeFn GetVisibleFirst() { return nullptr; }
#endif

}  // namespace HWY_NAMESPACE
}  // namespace knurl::test
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace knurl::test {
HWY_EXPORT(GetConstantColor);
HWY_EXPORT(GetCountWrites);
HWY_EXPORT(GetVaryings);
HWY_EXPORT(GetGroupedVaryings);
HWY_EXPORT(GetDerivatives);
HWY_EXPORT(GetQuadShaded);
HWY_EXPORT(GetVisibleFirst);
TileShadeFn ConstantColorShader() { return HWY_DYNAMIC_DISPATCH(GetConstantColor)(); }
TileShadeFn CountWritesShader() { return HWY_DYNAMIC_DISPATCH(GetCountWrites)(); }
TileShadeFn VaryingsShader() { return HWY_DYNAMIC_DISPATCH(GetVaryings)(); }
TileShadeFn GroupedVaryingsShader() { return HWY_DYNAMIC_DISPATCH(GetGroupedVaryings)(); }
TileShadeFn DerivativesShader() { return HWY_DYNAMIC_DISPATCH(GetDerivatives)(); }
TileShadeFn QuadShadedDerivativesShader() { return HWY_DYNAMIC_DISPATCH(GetQuadShaded)(); }
TileShadeFn VisibleFirstDerivativesShader() { return HWY_DYNAMIC_DISPATCH(GetVisibleFirst)(); }
size_t VisibleFirstPixelBatches() { return g_pixel_batches.load(); }

std::vector<int64_t> RunnableTargets() {
  std::vector<int64_t> targets;
  for (int64_t t : hwy::SupportedAndGeneratedTargets()) {
    if (t != HWY_SCALAR) targets.push_back(t);
  }
  return targets;
}
const char* TargetName(int64_t target) { return hwy::TargetName(target); }
}  // namespace knurl::test
#endif
