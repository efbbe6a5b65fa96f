// Tests for techniques/height_search-inl.h and techniques/texture_sampler-inl.h on every runnable
// Highway target: the searches against the exact intersections of rays with analytic height fields
// (plane, ramp, step, sinusoid), the parallax offsets against hand-computed ones, grazing views,
// self-shadowing behind a ridge, and the SIMD sampler against the scalar reference
// (techniques/texture_sampler_reference.h).
//
// The ray: the searches move uv by -scale v.xy / max(v.z, kMinViewZ) per unit of depth
// (LinearSearch: du = vx scale / max(vz, 0.05) / layers per layer of depth 1 / layers), so at depth
// s the ray is at uv(s) = uv0 - s g with g = scale v.xy / max(v.z, kMinViewZ), and the exact hit is
// the smallest s with s >= d(uv(s)).
#include <hwy/targets.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "techniques/surface_params.h"
#include "techniques/texture.h"
#include "techniques/texture_sampler_reference.h"
#include "techniques/texture_view.h"
#include "tests/rasterizer/test_functors.h"
#include "tests/techniques/height_search_kernels.h"
#include "tests/for_each_target.h"

namespace knurl::test {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMinViewZ =
    0.05;                       // height_search-inl.h's floor on the view z the searches divide by
constexpr float kScale = 0.1f;  // height scale of every search test
// Float slack on top of the analytic bounds: uv accumulates up to 128 float steps (~1e-7 each) and
// the SIMD sin is a few ulp off std::sin.
constexpr double kDepthEps = 2e-5;
constexpr double kUvEps = 2e-5;

// The ray through ViewRay r: uv(s) = uv0 - s g.
struct RayPath {
  double u0, v0, gu, gv;
  double U(double s) const { return u0 - s * gu; }
  double V(double s) const { return v0 - s * gv; }
  double UvStep() const { return std::hypot(gu, gv); }  // uv travel per unit of depth
};

RayPath PathOf(const ViewRay& r, float scale) {
  const double vz = std::max(static_cast<double>(r.vz), kMinViewZ);
  return {r.u, r.v, scale * static_cast<double>(r.vx) / vz, scale * static_cast<double>(r.vy) / vz};
}

// Tatarchuk's layer count, lerp(max, min, |v.z|), as LayerCount.
double Layers(float vz, int min_layers, int max_layers) {
  const double t = std::min(std::abs(static_cast<double>(vz)), 1.0);
  return max_layers + t * (min_layers - max_layers);
}

// d = 0.2 for u < edge, else 0.8, entered at u0 moving by -g in u per unit of depth.
double StepHit(double edge, double u0, double g) {
  if (u0 < edge) {                         // starts on the plateau (d = 0.2)
    if (g >= 0) return 0.2;                // moves away from the edge
    const double cross = (u0 - edge) / g;  // depth where u(s) = edge
    return cross >= 0.2 ? 0.2 : 0.8;       // lands on the plateau first, or falls into the pit
  }
  if (g <= 0) return 0.8;  // in the pit, moving away from the wall
  const double cross = (u0 - edge) / g;
  if (cross >= 0.8) return 0.8;  // reaches the pit's floor before the wall
  return std::max(cross, 0.2);   // hits the wall, or the plateau if it passes above it
}

// The smallest s in [0, 1] with s >= d(uv(s)).
double ExactHit(const DepthField& f, const RayPath& p) {
  switch (f.kind) {
    case DepthField::Kind::kPlane:
      return f.a;
    case DepthField::Kind::kRamp:
      // s = a (u0 - s gu) + b; the tests keep a u + b inside [0, 1], where the clamp is inactive.
      return (f.a * p.u0 + f.b) / (1.0 + f.a * p.gu);
    case DepthField::Kind::kStep:
      return StepHit(f.a, p.u0, p.gu);
    case DepthField::Kind::kSinusoid: {
      // s - d(uv(s)) has slope 1 + 0.4 a gu cos(.) > 0: one root, found by bisection.
      INFO("ray slope " << p.gu << " makes s - d(uv(s)) non-monotonic");
      REQUIRE(0.4 * f.a * std::abs(p.gu) < 1.0);
      double lo = 0.0, hi = 1.0;
      for (int i = 0; i < 64; ++i) {
        const double mid = 0.5 * (lo + hi);
        (mid < f(p.U(mid)) ? lo : hi) = mid;
      }
      return 0.5 * (lo + hi);
    }
    case DepthField::Kind::kRidge:
      break;
  }
  FAIL("no closed-form hit for this field");
  return 0.0;
}

// On the step, a ray that reaches the plateau's top (0.2) and leaves through its edge into the pit
// less than one layer deeper can pass the corner between two samples, steep parallax's classic
// miss of thin features: a layered search then finds the pit's floor (0.8) instead. Returns that
// second hit for such rays, NaN for every other.
double MissableCornerHit(const DepthField& f, const RayPath& p, double layer) {
  const double none = std::numeric_limits<double>::quiet_NaN();
  if (f.kind != DepthField::Kind::kStep || !(p.u0 < f.a) || !(p.gu < 0)) return none;
  const double cross = (p.u0 - f.a) / p.gu;
  return cross >= 0.2 && cross < 0.2 + layer ? 0.8 : none;
}

struct NamedField {
  const char* name;
  DepthField field;
};

const NamedField kPlane{"plane d = 0.3", {DepthField::Kind::kPlane, 0.3f, 0.0f}};
const NamedField kRamp{"ramp d = 0.4 u + 0.3", {DepthField::Kind::kRamp, 0.4f, 0.3f}};
const NamedField kStep{"step at u = 0.5", {DepthField::Kind::kStep, 0.5f, 0.0f}};
const NamedField kSinusoid{"sinusoid 0.5 + 0.4 sin(2 pi u)",
                           {DepthField::Kind::kSinusoid, static_cast<float>(2 * kPi), 0.0f}};

// Rays entering at uv in [0.25, 0.75]^2 from unit view vectors with v.z in [min_vz, 1], azimuth
// uniform. With scale 0.1 the ray travels at most 0.32 in uv: the ramp stays inside [0, 1].
std::vector<ViewRay> RandomRays(int count, uint32_t seed, float min_vz) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> start(0.25f, 0.75f), z(min_vz, 1.0f),
      angle(0.0f, static_cast<float>(2 * kPi));
  std::vector<ViewRay> rays;
  for (int i = 0; i < count; ++i) {
    const float vz = z(rng), phi = angle(rng), xy = std::sqrt(1.0f - vz * vz);
    rays.push_back({start(rng), start(rng), xy * std::cos(phi), xy * std::sin(phi), vz});
  }
  return rays;
}

struct SearchErrors {
  double max_depth = 0.0, mean_depth = 0.0;                     // |depth - s*|
  double max_uv = 0.0;                                          // |uv - uv(s*)|
  double min_signed = std::numeric_limits<double>::infinity();  // min of depth - s*
  // Max over rays of (error - bound), for the depth and the uv error; <= 0: every ray is in bounds.
  double worst_excess = -std::numeric_limits<double>::infinity();
  int nonfinite = 0;
  int corner_misses = 0;  // rays measured against MissableCornerHit, nearer than the first hit
};

// Errors of `config`'s search against the exact hits (or the missable corner's second hit, where
// nearer); the bound is `layers_bound` layers of depth (and of uv travel) plus the float slack.
SearchErrors MeasureSearch(const DepthField& field, const SearchConfig& config,
                           const std::vector<ViewRay>& rays, double layers_bound) {
  const std::vector<SearchHit> hits = RunSearch(field, config, rays);
  REQUIRE(hits.size() == rays.size());
  SearchErrors e;
  for (size_t i = 0; i < rays.size(); ++i) {
    const SearchHit& h = hits[i];
    if (!std::isfinite(h.u) || !std::isfinite(h.v) || !std::isfinite(h.depth)) {
      ++e.nonfinite;
      continue;
    }
    const RayPath p = PathOf(rays[i], config.scale);
    const double layer = 1.0 / Layers(rays[i].vz, config.min_layers, config.max_layers);
    double exact = ExactHit(field, p);
    const double corner = MissableCornerHit(field, p, layer);
    if (std::abs(h.depth - corner) < std::abs(h.depth - exact)) exact = corner, ++e.corner_misses;
    const double depth_error = std::abs(h.depth - exact);
    const double uv_error = std::hypot(h.u - p.U(exact), h.v - p.V(exact));
    e.max_depth = std::max(e.max_depth, depth_error);
    e.mean_depth += depth_error / rays.size();
    e.max_uv = std::max(e.max_uv, uv_error);
    e.min_signed = std::min(e.min_signed, h.depth - exact);
    e.worst_excess = std::max({e.worst_excess, depth_error - (layers_bound * layer + kDepthEps),
                               uv_error - (layers_bound * layer * p.UvStep() + kUvEps)});
  }
  return e;
}

SearchConfig Config(SearchKind kind, int min_layers, int max_layers, int refine_steps = 0) {
  SearchConfig c;
  c.kind = kind;
  c.scale = kScale;
  c.min_layers = min_layers;
  c.max_layers = max_layers;
  c.refine_steps = refine_steps;
  return c;
}

}  // namespace

TEST_CASE("relief refined in turn, three batches at a time, equals each batch refined alone",
          "[height_search]") {
  // The relief functor refines its groups of batches in turn (ReliefRefineInTurn); every ray must
  // end where ReliefRefine alone takes it, bit for bit. 100 rays: three batches in turn and the
  // rest alone on every target's lane count.
  const std::vector<ViewRay> rays = RandomRays(100, 12, 0.2f);
  ForEachTarget([&] {
    for (const NamedField& f : {kRamp, kStep, kSinusoid}) {
      INFO(f.name);
      SearchConfig config = Config(SearchKind::kRelief, 8, 32, 6);
      const std::vector<SearchHit> alone = RunSearch(f.field, config, rays);
      config.refine_in_turn = true;
      const std::vector<SearchHit> in_turn = RunSearch(f.field, config, rays);
      REQUIRE(in_turn.size() == alone.size());
      size_t differing = 0, moved = 0;
      for (size_t i = 0; i < rays.size(); ++i) {
        const SearchHit& a = alone[i];
        const SearchHit& b = in_turn[i];
        differing += a.u != b.u || a.v != b.v || a.depth != b.depth || a.steps != b.steps ? 1 : 0;
        moved += a.u != rays[i].u ? 1 : 0;
      }
      CHECK(moved > rays.size() / 2);  // the searches went somewhere
      CHECK(differing == 0);
    }
  });
}

TEST_CASE("steep, relief and pom stay within their layer bounds of the exact hit",
          "[height_search]") {
  const std::vector<ViewRay> rays = RandomRays(256, 11, 0.3f);
  constexpr int kRefine = 4;
  ForEachTarget([&] {
    for (const NamedField& f : {kPlane, kRamp, kStep, kSinusoid}) {
      INFO(f.name);
      for (const auto& [min_layers, max_layers] : {std::pair{8, 32}, std::pair{16, 128}}) {
        INFO("layers " << min_layers << ".." << max_layers);
        // Steep stops at the first layer below the surface: within one layer, never above the hit.
        const SearchErrors steep =
            MeasureSearch(f.field, Config(SearchKind::kSteep, min_layers, max_layers), rays, 1.0);
        INFO("steep: max depth error " << steep.max_depth << ", mean " << steep.mean_depth
                                       << ", max uv error " << steep.max_uv << ", worst excess "
                                       << steep.worst_excess << ", min signed " << steep.min_signed
                                       << ", corner misses " << steep.corner_misses);
        CHECK(steep.nonfinite == 0);
        CHECK(steep.worst_excess <= 0.0);
        CHECK(steep.min_signed >= -kDepthEps);
        // Relief: after k halvings, the midpoint of a bracket layer / 2^k wide.
        const double relief_bound = 1.0 / (1 << (kRefine + 1));
        const SearchErrors relief =
            MeasureSearch(f.field, Config(SearchKind::kRelief, min_layers, max_layers, kRefine),
                          rays, relief_bound);
        INFO("relief (" << kRefine << " steps): max depth error " << relief.max_depth << ", mean "
                        << relief.mean_depth << ", max uv error " << relief.max_uv
                        << ", worst excess " << relief.worst_excess);
        CHECK(relief.nonfinite == 0);
        CHECK(relief.worst_excess <= 0.0);
        // POM interpolates inside the last layer.
        const SearchErrors pom =
            MeasureSearch(f.field, Config(SearchKind::kPom, min_layers, max_layers), rays, 1.0);
        INFO("pom: max depth error " << pom.max_depth << ", mean " << pom.mean_depth
                                     << ", max uv error " << pom.max_uv << ", worst excess "
                                     << pom.worst_excess);
        CHECK(pom.nonfinite == 0);
        CHECK(pom.worst_excess <= 0.0);
      }
    }
  });
}

TEST_CASE("pom beats steep on smooth fields and is exact on linear ones", "[height_search]") {
  const std::vector<ViewRay> rays = RandomRays(256, 12, 0.3f);
  ForEachTarget([&] {
    for (const int layers : {8, 32, 128}) {
      INFO("layers " << layers);
      for (const NamedField& f : {kPlane, kRamp}) {
        INFO(f.name);
        // Along the ray a linear profile stays linear: the segment crossing is the hit itself.
        const SearchErrors pom =
            MeasureSearch(f.field, Config(SearchKind::kPom, layers, layers), rays, 1.0);
        const SearchErrors steep =
            MeasureSearch(f.field, Config(SearchKind::kSteep, layers, layers), rays, 1.0);
        INFO("pom max depth error " << pom.max_depth << ", max uv error " << pom.max_uv
                                    << "; steep mean depth error " << steep.mean_depth);
        CHECK(pom.max_depth <= 1e-5);
        CHECK(pom.max_uv <= 1e-5);
        CHECK(steep.mean_depth > 10 * pom.max_depth);
      }
      const SearchErrors pom =
          MeasureSearch(kSinusoid.field, Config(SearchKind::kPom, layers, layers), rays, 1.0);
      const SearchErrors steep =
          MeasureSearch(kSinusoid.field, Config(SearchKind::kSteep, layers, layers), rays, 1.0);
      INFO(kSinusoid.name << ": pom mean depth error " << pom.mean_depth << " (max "
                          << pom.max_depth << "), steep mean " << steep.mean_depth << " (max "
                          << steep.max_depth << ")");
      CHECK(pom.mean_depth < steep.mean_depth);
      CHECK(pom.max_depth < steep.max_depth);
    }
  });
}

TEST_CASE("search errors shrink as max_layers grows from 8 to 32 to 128", "[height_search]") {
  const std::vector<ViewRay> rays = RandomRays(256, 13, 0.3f);
  struct Case {
    NamedField field;
    SearchKind kind;
    const char* name;
  };
  // POM on the plane and the ramp is exact at every layer count (previous test), so not here.
  const Case cases[] = {
      {kRamp, SearchKind::kSteep, "steep"},       {kRamp, SearchKind::kRelief, "relief"},
      {kStep, SearchKind::kSteep, "steep"},       {kStep, SearchKind::kRelief, "relief"},
      {kStep, SearchKind::kPom, "pom"},           {kSinusoid, SearchKind::kSteep, "steep"},
      {kSinusoid, SearchKind::kRelief, "relief"}, {kSinusoid, SearchKind::kPom, "pom"},
  };
  ForEachTarget([&] {
    for (const Case& c : cases) {
      INFO(c.field.name << ", " << c.name);
      double previous_mean = std::numeric_limits<double>::infinity();
      double previous_max = std::numeric_limits<double>::infinity();
      for (const int layers : {8, 32, 128}) {
        // Equal min and max: exactly `layers` layers whatever the view angle. Relief: 3 steps.
        const double bound = c.kind == SearchKind::kRelief ? 1.0 / 16 : 1.0;
        const SearchErrors e =
            MeasureSearch(c.field.field, Config(c.kind, layers, layers, 3), rays, bound);
        INFO(layers << " layers: mean depth error " << e.mean_depth << " (previous "
                    << previous_mean << "), max " << e.max_depth << " (previous " << previous_max
                    << "), corner misses " << e.corner_misses);
        CHECK(e.worst_excess <= 0.0);
        CHECK(e.mean_depth < previous_mean);
        CHECK(e.max_depth <= previous_max);
        previous_mean = e.mean_depth;
        previous_max = e.max_depth;
      }
    }
  });
}

TEST_CASE("Kaneko parallax offset is uv + (h scale + bias) v.xy / v.z", "[height_search]") {
  std::vector<ViewRay> rays = RandomRays(200, 21, 0.05f);
  rays.push_back({0.5f, 0.5f, 0.6f, 0.0f, 0.01f});  // below the floor: divides by kMinViewZ
  rays.push_back({0.5f, 0.5f, 0.0f, -0.8f, 0.0f});
  std::mt19937 rng(22);
  std::uniform_real_distribution<float> height(0.0f, 1.0f);
  std::vector<float> heights;
  for (size_t i = 0; i < rays.size(); ++i) heights.push_back(height(rng));
  const float scale = 0.08f, bias = -0.04f;  // the usual bias: -scale / 2 centres the relief
  ForEachTarget([&] {
    const std::vector<glm::vec2> uv = RunParallaxOffset(heights, rays, scale, bias, false);
    REQUIRE(uv.size() == rays.size());
    double max_error = 0.0;
    for (size_t i = 0; i < rays.size(); ++i) {
      const ViewRay& r = rays[i];
      const double amount = (heights[i] * static_cast<double>(scale) + bias) /
                            std::max(static_cast<double>(r.vz), kMinViewZ);
      max_error = std::max({max_error, std::abs(uv[i].x - (r.u + amount * r.vx)),
                            std::abs(uv[i].y - (r.v + amount * r.vy))});
    }
    INFO("max error against the hand-computed offset " << max_error);
    CHECK(max_error <= 1e-6);
  });
}

TEST_CASE("offset limiting shifts uv by h scale + bias along v.xy, never further, even at v.z = 0",
          "[height_search]") {
  std::mt19937 rng(23);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f), height(0.0f, 1.0f);
  const float z_values[] = {1.0f, 0.5f, 0.05f, 1e-6f, 0.0f};
  std::vector<ViewRay> rays;
  std::vector<float> heights;
  for (int i = 0; i < 250; ++i) {
    float vx, vy;
    do vx = unit(rng), vy = unit(rng);
    while (vx * vx + vy * vy > 1.0f);  // |v.xy| <= 1
    if (i % 10 == 0) {                 // some on the unit circle: the longest allowed shift
      const float length = std::hypot(vx, vy);
      vx /= length, vy /= length;
    }
    rays.push_back({0.5f + 0.2f * unit(rng), 0.5f + 0.2f * unit(rng), vx, vy, z_values[i % 5]});
    heights.push_back(height(rng));
  }
  const float scale = 0.08f, bias = -0.04f;
  ForEachTarget([&] {
    const std::vector<glm::vec2> uv = RunParallaxOffset(heights, rays, scale, bias, true);
    REQUIRE(uv.size() == rays.size());
    double max_error = 0.0, worst_excess = -1.0;
    int nonfinite = 0;
    for (size_t i = 0; i < rays.size(); ++i) {
      const ViewRay& r = rays[i];
      if (!std::isfinite(uv[i].x) || !std::isfinite(uv[i].y)) {
        ++nonfinite;
        continue;
      }
      const double amount = heights[i] * static_cast<double>(scale) + bias;  // Welsh: no 1 / v.z
      max_error = std::max({max_error, std::abs(uv[i].x - (r.u + amount * r.vx)),
                            std::abs(uv[i].y - (r.v + amount * r.vy))});
      const double shift = std::hypot(uv[i].x - r.u, uv[i].y - r.v);
      worst_excess = std::max(worst_excess, shift - std::abs(amount));
    }
    INFO("max error " << max_error << ", max of |shift| - |h scale + bias| " << worst_excess);
    CHECK(nonfinite == 0);
    CHECK(max_error <= 1e-6);
    CHECK(worst_excess <= 1e-7);  // float rounding of the shifted uv
  });
}

TEST_CASE("every search and offset stays finite and bounded at grazing and back-facing views",
          "[height_search]") {
  const float z_values[] = {0.0f, 1e-8f, 1e-6f, -1e-8f, -0.3f, -1.0f};
  std::vector<ViewRay> rays;
  for (int i = 0; i < 96; ++i) {
    const double phi = 2 * kPi * i / 96;
    const float xy = z_values[i % 6] == -1.0f ? 0.0f : 1.0f;  // v = (0, 0, -1): straight from below
    rays.push_back({0.5f, 0.5f, xy * static_cast<float>(std::cos(phi)),
                    xy * static_cast<float>(std::sin(phi)), z_values[i % 6]});
  }
  std::vector<float> heights(rays.size(), 1.0f);
  const float bias = -0.05f;
  ForEachTarget([&] {
    for (const NamedField& f : {kPlane, kStep, kSinusoid}) {
      INFO(f.name);
      for (const SearchKind kind : {SearchKind::kSteep, SearchKind::kRelief, SearchKind::kPom}) {
        INFO("search " << static_cast<int>(kind));
        const std::vector<SearchHit> hits = RunSearch(f.field, Config(kind, 8, 32, 5), rays);
        REQUIRE(hits.size() == rays.size());
        for (size_t i = 0; i < rays.size(); ++i) {
          const ViewRay& r = rays[i];
          const SearchHit& h = hits[i];
          INFO("ray " << i << " v = (" << r.vx << ", " << r.vy << ", " << r.vz << "): uv (" << h.u
                      << ", " << h.v << ") depth " << h.depth);
          REQUIRE(std::isfinite(h.u));
          REQUIRE(std::isfinite(h.v));
          REQUIRE(std::isfinite(h.depth));
          CHECK(h.depth >= 0.0f);
          CHECK(h.depth <= 1.0f + 1e-5f);
          // At most the full depth at the floored v.z: scale / kMinViewZ = 2 in uv.
          const double max_travel = kScale / kMinViewZ * std::hypot(r.vx, r.vy) + 1e-5;
          CHECK(std::hypot(h.u - r.u, h.v - r.v) <= max_travel);
        }
      }
    }
    for (const bool limited : {false, true}) {
      const std::vector<glm::vec2> uv = RunParallaxOffset(heights, rays, kScale, bias, limited);
      REQUIRE(uv.size() == rays.size());
      const double amount = std::abs(kScale + bias) * (limited ? 1.0 : 1.0 / kMinViewZ);
      for (size_t i = 0; i < rays.size(); ++i) {
        const ViewRay& r = rays[i];
        INFO((limited ? "limited" : "Kaneko")
             << " ray " << i << " v.z " << r.vz << ": uv (" << uv[i].x << ", " << uv[i].y << ")");
        REQUIRE(std::isfinite(uv[i].x));
        REQUIRE(std::isfinite(uv[i].y));
        CHECK(std::hypot(uv[i].x - r.u, uv[i].y - r.v) <= amount * std::hypot(r.vx, r.vy) + 1e-6);
      }
    }
  });
}

TEST_CASE("self-shadowing: a point behind a ridge is in shadow, a point on the light's side is lit",
          "[height_search]") {
  // Floor at depth 0.8, a wall up to the polygon for u in [0.55, 0.6], for every v.
  const DepthField ridge{DepthField::Kind::kRidge, 0.55f, 0.6f};
  // The hits, found by POM from straight above (no uv travel): on the floor before the wall, on
  // the floor past it, on top of the wall.
  const std::vector<ViewRay> from_above = {{0.5f, 0.5f, 0.0f, 0.0f, 1.0f},
                                           {0.65f, 0.5f, 0.0f, 0.0f, 1.0f},
                                           {0.575f, 0.5f, 0.0f, 0.0f, 1.0f}};
  const float inv_sqrt2 = static_cast<float>(1.0 / std::sqrt(2.0));
  struct Case {
    const char* name;
    size_t hit;
    glm::vec3 light;
    float lit;
  };
  // With scale 0.1 a 45-degree light climbs 0.08 in u from the floor to the top: from u = 0.5 it
  // passes the wall at depth 0.3; a light at atan(0.2) from the normal climbs only 0.016.
  const Case cases[] = {
      {"floor before the wall, light beyond it at 45 degrees", 0, {inv_sqrt2, 0, inv_sqrt2}, 0.0f},
      {"floor past the wall, same light", 1, {inv_sqrt2, 0, inv_sqrt2}, 1.0f},
      {"floor before the wall, light from the other side", 0, {-inv_sqrt2, 0, inv_sqrt2}, 1.0f},
      {"floor before the wall, light along the wall", 0, {0, inv_sqrt2, inv_sqrt2}, 1.0f},
      {"floor before the wall, steep light", 0, glm::normalize(glm::vec3(0.2f, 0, 1)), 1.0f},
      {"top of the wall, grazing light", 2, glm::normalize(glm::vec3(1, 0, 0.05f)), 1.0f},
      {"floor past the wall, light below the horizon", 1, {inv_sqrt2, 0, -inv_sqrt2}, 0.0f},
  };
  ForEachTarget([&] {
    const std::vector<SearchHit> hits =
        RunSearch(ridge, Config(SearchKind::kPom, 8, 32), from_above);
    REQUIRE(hits.size() == 3);
    INFO("hit depths " << hits[0].depth << ", " << hits[1].depth << ", " << hits[2].depth);
    CHECK(hits[0].depth == Approx(0.8f).margin(1e-6));
    CHECK(hits[1].depth == Approx(0.8f).margin(1e-6));
    CHECK(hits[2].depth == 0.0f);
    for (const Case& c : cases) {
      INFO(c.name);
      // 16 = max_layers / 2, as the functors march it.
      const std::vector<float> lit = RunHardShadow(ridge, {hits[c.hit]}, c.light, kScale, 16);
      REQUIRE(lit.size() == 1);
      CHECK(lit[0] == c.lit);
    }
  });
}

namespace {

TextureLevel Level(int width, int height, std::vector<uint32_t> texels) {
  TextureLevel level;
  level.width = width;
  level.height = height;
  level.texels = std::move(texels);
  return level;
}

// A texture of random bytes (seeded), 64 x 32 unless told, with its mip chain down to 1 x 1.
Texture RandomTexture(uint32_t seed, WrapMode wrap, ColorSpace color_space, int width = 64, int height = 32) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<uint32_t> byte(0, 255);
  std::vector<uint32_t> texels(static_cast<size_t>(width) * height);
  for (uint32_t& t : texels) t = PackRgba8(byte(rng), byte(rng), byte(rng), byte(rng));
  return MakeMipmappedTexture(Level(width, height, std::move(texels)), 4, color_space, wrap, "random");
}

const char* WrapName(WrapMode wrap) {
  switch (wrap) {
    case WrapMode::kRepeat:
      return "repeat";
    case WrapMode::kClamp:
      return "clamp";
    case WrapMode::kMirror:
      return "mirror";
  }
  return "?";
}

double MaxChannelError(glm::vec4 a, glm::vec4 b) {
  double e = 0.0;
  for (int c = 0; c < 4; ++c) e = std::max(e, static_cast<double>(std::abs(a[c] - b[c])));
  return std::isnan(a[0] + a[1] + a[2] + a[3]) ? std::numeric_limits<double>::infinity() : e;
}

struct SamplePoints {
  std::vector<glm::vec2> uv;
  std::vector<int> levels;
  std::vector<float> lods;
};

// Random uv in [-2, 3]^2 (every wrap period boundary is crossed), levels of a 7-level chain and
// LODs from magnification to past the last level.
SamplePoints RandomSamplePoints(int count, uint32_t seed, int level_count) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> coordinate(-2.0f, 3.0f), lod(-1.0f, level_count + 0.5f);
  std::uniform_int_distribution<int> level(0, level_count - 1);
  SamplePoints p;
  for (int i = 0; i < count; ++i) {
    p.uv.push_back({coordinate(rng), coordinate(rng)});
    p.levels.push_back(level(rng));
    p.lods.push_back(lod(rng));
  }
  // Exact texel edges and the unit square's corners, where the wraps differ most.
  for (const float u : {0.0f, 1.0f, -1.0f, 0.5f / 64, 1.0f - 0.5f / 64}) {
    for (const float v : {0.0f, 1.0f, 0.5f / 32, 2.0f}) {
      p.uv.push_back({u, v});
      p.levels.push_back(0);
      p.lods.push_back(0.5f);
    }
  }
  return p;
}

// Linear RGBA8 is filtered in fixed point (texture_sampler-inl.h): channels with 7 fraction bits,
// Q15 weights; each lerp is off by at most one unit of 1/(128 * 255) (half from the weight's
// rounding, half from the product's), and lerps of lerps add their units: 2 for bilinear, 3 for
// trilinear, plus the float reference's own rounding.
constexpr double kFixedUnit = 1.0 / (128.0 * 255.0);
constexpr double kBilinearBound = 2 * kFixedUnit + 1e-5;
constexpr double kTrilinearBound = 3 * kFixedUnit + 1e-5;

// Max over samples of the SIMD bilinear and trilinear errors against the reference.
std::pair<double, double> SamplerErrors(const Texture& texture, const SamplePoints& p) {
  const PackedTexture packed(texture, PackedTexture::Layout::kRgba8);
  const std::vector<glm::vec4> bilinear = RunSampleBilinear(packed.View(), p.levels, p.uv);
  const std::vector<glm::vec4> trilinear = RunSampleTrilinear(packed.View(), p.uv, p.lods);
  REQUIRE(bilinear.size() == p.uv.size());
  REQUIRE(trilinear.size() == p.uv.size());
  double bilinear_error = 0.0, trilinear_error = 0.0;
  for (size_t i = 0; i < p.uv.size(); ++i) {
    bilinear_error =
        std::max(bilinear_error,
                 MaxChannelError(bilinear[i], SampleBilinear(texture, p.levels[i], p.uv[i])));
    trilinear_error = std::max(
        trilinear_error, MaxChannelError(trilinear[i], SampleAtLod(texture, p.uv[i], p.lods[i])));
  }
  return {bilinear_error, trilinear_error};
}

}  // namespace

TEST_CASE("SIMD bilinear and trilinear equal the scalar reference for every wrap mode",
          "[height_search][sampler]") {
  ForEachTarget([&] {
    for (const WrapMode wrap : {WrapMode::kRepeat, WrapMode::kClamp, WrapMode::kMirror}) {
      INFO("wrap " << WrapName(wrap));
      const Texture texture = RandomTexture(31, wrap, ColorSpace::kLinear);
      REQUIRE(texture.levels.size() == 7);
      const auto [bilinear, trilinear] = SamplerErrors(
          texture, RandomSamplePoints(1000, 32, static_cast<int>(texture.levels.size())));
      INFO("max error: bilinear " << bilinear << ", trilinear " << trilinear);
      // Float texel coordinates below 256 in magnitude round the bilinear fraction by at most
      // 2^-17 = 7.6e-6 (one bit is lost where u w - 0.5 crosses a power of two): the 1e-5 in the
      // bounds.
      CHECK(bilinear <= kBilinearBound);
      CHECK(trilinear <= kTrilinearBound);
    }
  });
}

TEST_CASE("a paired texture samples both textures exactly as SampleTrilinear samples each",
          "[height_search][sampler]") {
  ForEachTarget([&] {
    for (const WrapMode wrap : {WrapMode::kRepeat, WrapMode::kClamp, WrapMode::kMirror}) {
      INFO("wrap " << WrapName(wrap));
      const Texture first = RandomTexture(51, wrap, ColorSpace::kLinear);
      const Texture second = RandomTexture(52, wrap, ColorSpace::kLinear);
      const PackedTexture paired(first, second);
      const PackedTexture alone_first(first, PackedTexture::Layout::kRgba8);
      const PackedTexture alone_second(second, PackedTexture::Layout::kRgba8);
      const SamplePoints p = RandomSamplePoints(1000, 53, static_cast<int>(first.levels.size()));
      const auto both = RunSampleTrilinearPair(paired.View(), p.uv, p.lods);
      const std::vector<glm::vec4> a = RunSampleTrilinear(alone_first.View(), p.uv, p.lods);
      const std::vector<glm::vec4> b = RunSampleTrilinear(alone_second.View(), p.uv, p.lods);
      REQUIRE(both.size() == p.uv.size());
      size_t differing = 0;
      for (size_t i = 0; i < p.uv.size(); ++i) differing += both[i].first != a[i] || both[i].second != b[i];
      CHECK(differing == 0);
      // The two textures differ, so a sampler that swapped or mixed them would fail above.
      CHECK(a != b);
    }
  });
}

TEST_CASE("the vertical-pairs layout samples exactly as SampleTrilinear samples the texture",
          "[height_search][sampler]") {
  const Texture texture = RandomTexture(71, WrapMode::kRepeat, ColorSpace::kLinear);
  const PackedTexture pairs(texture, PackedTexture::Layout::kRgba8VerticalPairs);
  const PackedTexture alone(texture, PackedTexture::Layout::kRgba8);
  REQUIRE(pairs.View().power_of_two_repeat);
  // Random points (lanes on unrelated texels: most batches have a lane whose +x texel wraps to
  // column 0, which fetches the two columns apart), and a coherent grid across the texture's last
  // row and column and their wrap (whole batches on adjacent texels: the one-load footprints).
  SamplePoints p = RandomSamplePoints(1000, 72, static_cast<int>(texture.levels.size()));
  for (int j = 0; j < 32; ++j) {
    for (int i = 0; i < 32; ++i) {
      p.uv.push_back({0.9f + i * 0.011f, 0.85f + j * 0.013f});
      p.lods.push_back(0.25f + 0.01f * j);
    }
  }
  ForEachTarget([&] {
    const std::vector<glm::vec4> from_pairs = RunSampleTrilinearVerticalPairs(pairs.View(), p.uv, p.lods);
    const std::vector<glm::vec4> expected = RunSampleTrilinear(alone.View(), p.uv, p.lods);
    REQUIRE(from_pairs.size() == p.uv.size());
    size_t differing = 0;
    for (size_t i = 0; i < p.uv.size(); ++i) differing += from_pairs[i] != expected[i];
    CHECK(differing == 0);
  });
  // Only linear RGBA8 that repeats on power-of-two sizes: elsewhere the texel below is not always
  // the footprint's bottom row.
  CHECK(PackedTexture::CanPairVertically(texture));
  for (const Texture& refused : {RandomTexture(73, WrapMode::kRepeat, ColorSpace::kSrgb),
                                 RandomTexture(74, WrapMode::kClamp, ColorSpace::kLinear),
                                 RandomTexture(75, WrapMode::kRepeat, ColorSpace::kLinear, 48, 32)}) {
    CHECK_FALSE(PackedTexture::CanPairVertically(refused));
    CHECK_THROWS_WITH(PackedTexture(refused, PackedTexture::Layout::kRgba8VerticalPairs),
                      Catch::Matchers::Contains("vertical texel pairs need linear RGBA8"));
  }
}

TEST_CASE("only linear RGBA8 textures of one size, level chain and wrap pair", "[sampler]") {
  const Texture base = RandomTexture(61, WrapMode::kRepeat, ColorSpace::kLinear);
  CHECK(PackedTexture::CanPair(base, RandomTexture(62, WrapMode::kRepeat, ColorSpace::kLinear)));
  CHECK_FALSE(PackedTexture::CanPair(base, RandomTexture(62, WrapMode::kClamp, ColorSpace::kLinear)));
  CHECK_FALSE(PackedTexture::CanPair(base, RandomTexture(62, WrapMode::kRepeat, ColorSpace::kSrgb)));
  Texture smaller = MakeMipmappedTexture(Level(32, 32, std::vector<uint32_t>(32 * 32, 0xFF00FF00u)), 4,
                                         ColorSpace::kLinear, WrapMode::kRepeat, "smaller");
  CHECK_FALSE(PackedTexture::CanPair(base, smaller));
  CHECK_THROWS_WITH(PackedTexture(base, smaller), Catch::Matchers::Contains("cannot be paired"));
}

TEST_CASE("SIMD anisotropic filtering equals the reference's EXT_texture_filter_anisotropic",
          "[height_search][sampler]") {
  // Footprints from isotropic to 40:1, in every direction, from 0.1 to 64 level-0 texels, plus a
  // line footprint (one derivative zero) and a point (both zero).
  std::mt19937 rng(77);
  std::uniform_real_distribution<float> coordinate(-2.0f, 3.0f), angle(0.0f, 6.2831853f);
  std::uniform_real_distribution<float> log_length(std::log(0.1f), std::log(64.0f)), log_ratio(0.0f, std::log(40.0f));
  std::vector<glm::vec2> uv, ddx, ddy;
  while (uv.size() < 2000) {
    const float a = angle(rng), major = std::exp(log_length(rng)) / 64.0f;
    const float ratio = std::exp(log_ratio(rng));
    // Near an integer ratio, float and double ceil may pick different sample counts.
    if (std::abs(ratio - std::round(ratio)) < 1e-3f) continue;
    uv.push_back({coordinate(rng), coordinate(rng)});
    const glm::vec2 along(std::cos(a), std::sin(a) * 2.0f);  // the texture is 64 x 32
    const glm::vec2 across(-std::sin(a), std::cos(a) * 2.0f);
    const bool x_major = uv.size() % 2 == 0;
    (x_major ? ddx : ddy).push_back(along * major);
    (x_major ? ddy : ddx).push_back(across * (major / ratio));
  }
  for (const glm::vec2 d : {glm::vec2(0.1f, 0.0f), glm::vec2(0.0f)}) {
    uv.push_back({0.3f, 0.7f}), ddx.push_back(d), ddy.push_back(glm::vec2(0.0f));
  }
  ForEachTarget([&] {
    const Texture texture = RandomTexture(41, WrapMode::kRepeat, ColorSpace::kLinear);
    const PackedTexture packed(texture, PackedTexture::Layout::kRgba8);
    for (const int max_aniso : {1, 2, 4, 16}) {
      const std::vector<glm::vec4> simd = RunSampleAnisotropic(packed.View(), uv, ddx, ddy, max_aniso);
      REQUIRE(simd.size() == uv.size());
      double error = 0.0;
      for (size_t i = 0; i < uv.size(); ++i) {
        error = std::max(error, MaxChannelError(simd[i], SampleAnisotropic(texture, uv[i], ddx[i], ddy[i], max_aniso)));
      }
      INFO("max_aniso " << max_aniso << ": max error " << error);
      // The average of trilinear samples; float LOD (Highway's log2) against double moves the
      // blend weight by ~1e-6.
      CHECK(error <= kTrilinearBound + 1e-5);
    }
  });
}

TEST_CASE("SIMD sRGB sampling is within the cubic decode fit's error of the reference",
          "[height_search][sampler]") {
  // The fit's error per byte, measured through the SIMD sampler: bilinear at texel centres (zero
  // weights) of a 16 x 16 texture whose texel i holds byte i in R, G, B and A.
  std::vector<uint32_t> ramp(256);
  for (uint32_t i = 0; i < 256; ++i) ramp[i] = PackRgba8(i, i, i, i);
  const Texture bytes = MakeMipmappedTexture(Level(16, 16, ramp), 4, ColorSpace::kSrgb,
                                             WrapMode::kRepeat, "srgb bytes");
  std::vector<glm::vec2> centres;
  for (int i = 0; i < 256; ++i) centres.push_back({(i % 16 + 0.5f) / 16, (i / 16 + 0.5f) / 16});
  const std::vector<int> level0(256, 0);
  ForEachTarget([&] {
    const PackedTexture packed(bytes, PackedTexture::Layout::kRgba8);
    const std::vector<glm::vec4> decoded = RunSampleBilinear(packed.View(), level0, centres);
    REQUIRE(decoded.size() == 256);
    double fit_error = 0.0, alpha_error = 0.0;
    for (int i = 0; i < 256; ++i) {
      const double exact = SrgbToLinear(i / 255.0);
      for (int c = 0; c < 3; ++c) fit_error = std::max(fit_error, std::abs(decoded[i][c] - exact));
      alpha_error = std::max(alpha_error, std::abs(decoded[i].a - i / 255.0));
    }
    // Measured 1.67e-3 (at byte 21); the comment at SrgbToLinear promises below 0.3%.
    INFO("cubic fit: max decode error " << fit_error << ", alpha (linear) " << alpha_error);
    CHECK(fit_error <= 2e-3);
    CHECK(alpha_error <= 1e-7);
    // Filtering is a convex combination of decoded texels: the error cannot exceed the fit's.
    for (const WrapMode wrap : {WrapMode::kRepeat, WrapMode::kClamp, WrapMode::kMirror}) {
      INFO("wrap " << WrapName(wrap));
      const Texture texture = RandomTexture(33, wrap, ColorSpace::kSrgb);
      const auto [bilinear, trilinear] = SamplerErrors(
          texture, RandomSamplePoints(1000, 34, static_cast<int>(texture.levels.size())));
      INFO("max error: bilinear " << bilinear << ", trilinear " << trilinear);
      CHECK(bilinear <= fit_error + 1e-5);
      CHECK(trilinear <= fit_error + 1e-5);
    }
  });
}

TEST_CASE("SIMD TextureLod from quad derivatives equals the reference on a perspective plane",
          "[height_search][sampler]") {
  // A 64 x 64 pixel view of the ground plane y = -1 from the origin, pixel (x, y) looking along
  // (px, py - 0.6, -1), px, py in [-0.5, 0.5]; uv = 0.25 (X, -Z): footprints from magnified near
  // the bottom to several texels far away.
  auto uv_at = [](int x, int y) {
    const double px = (x + 0.5) / 64 - 0.5, py = 0.5 - (y + 0.5) / 64;
    const double t = 1.0 / (0.6 - py);  // ray parameter at the plane
    return glm::vec2(static_cast<float>(0.25 * t * px), static_cast<float>(0.25 * t));
  };
  std::vector<glm::vec2> uv;
  for (int qy = 0; qy < 64; qy += 2) {
    for (int qx = 0; qx < 64; qx += 2) {
      for (const auto& [dx, dy] :
           {std::pair{0, 0}, std::pair{1, 0}, std::pair{0, 1}, std::pair{1, 1}}) {
        uv.push_back(uv_at(qx + dx, qy + dy));
      }
    }
  }
  const Texture texture = RandomTexture(35, WrapMode::kRepeat, ColorSpace::kLinear);
  // The footprint keeps the LOD of one texture size: a texture of that size reads it, one of
  // another size computes its own.
  const Texture other_size = MakeMipmappedTexture({16, 16, std::vector<uint32_t>(256, 0xFF808080u)}, 4,
                                                  ColorSpace::kLinear, WrapMode::kRepeat, "16x16");
  const PackedTexture packed_other(other_size, PackedTexture::Layout::kRgba8);
  for (const bool same_size : {true, false}) ForEachTarget([&] {
    const PackedTexture packed(texture, PackedTexture::Layout::kRgba8);
    const std::vector<float> lods = RunQuadLod(packed.View(), uv, same_size ? packed.View() : packed_other.View());
    INFO((same_size ? "the footprint's LOD is the texture's own" : "the footprint's LOD is another size's"));
    REQUIRE(lods.size() == uv.size());
    double max_error = 0.0, min_lod = 1e9, max_lod = -1e9;
    for (size_t q = 0; q < uv.size(); q += 4) {
      // Coarse derivatives, as the quad sees them: the float differences of its float uv.
      const glm::vec2 ddx = uv[q + 1] - uv[q], ddy = uv[q + 2] - uv[q];
      const double reference = TextureLod(texture, ddx, ddy);
      min_lod = std::min(min_lod, reference), max_lod = std::max(max_lod, reference);
      for (size_t lane = q; lane < q + 4; ++lane) {
        max_error = std::max(max_error, std::abs(lods[lane] - reference));
      }
    }
    INFO("LOD range " << min_lod << " .. " << max_lod << ", max error " << max_error);
    CHECK(min_lod < 0.0);  // the test spans magnification and minification
    CHECK(max_lod > 3.0);
    CHECK(max_error <= 1e-4);
  });
}

TEST_CASE("the samplers' log2 is within 4e-7 of log2 and exact on powers of two", "[height_search][sampler]") {
  // Every octave the LODs reach (rho^2 from the 1e-20 floor up, and infinity), densely across each.
  std::vector<float> x;
  for (int e = -67; e <= 60; ++e) {
    for (int k = 0; k < 512; ++k) x.push_back(std::ldexp(1.0f + k / 512.0f, e));
  }
  x.push_back(1e-20f);
  x.push_back(std::nextafter(std::sqrt(2.0f), 0.0f));  // both sides of the mantissa's range split
  x.push_back(std::sqrt(2.0f));
  x.push_back(std::numeric_limits<float>::max());
  ForEachTarget([&] {
    const std::vector<float> log2s = RunLog2OfPositive(x);
    REQUIRE(log2s.size() == x.size());
    // Within 4e-7 of the mantissa's log2, plus the rounding of e + t P(t) to float (half a unit
    // in the last place of the result: 3.8e-6 at |e| = 67).
    int beyond = 0, inexact_powers = 0;
    double worst = 0.0;
    for (size_t i = 0; i < x.size(); ++i) {
      const double exact = std::log2(static_cast<double>(x[i]));
      const float rounded = static_cast<float>(exact);
      const double half_ulp = 0.5 * (std::nextafter(std::abs(rounded), std::numeric_limits<float>::infinity()) - std::abs(rounded));
      const double error = std::abs(log2s[i] - exact);
      worst = std::max(worst, error - half_ulp);
      beyond += error > 4e-7 + half_ulp ? 1 : 0;
      if (x[i] == std::exp2(std::round(exact)) && log2s[i] != static_cast<float>(std::round(exact))) ++inexact_powers;
    }
    INFO("largest error beyond half an ulp: " << worst);
    CHECK(beyond == 0);
    CHECK(inexact_powers == 0);
    CHECK(RunLog2OfPositive({std::numeric_limits<float>::infinity()})[0] == 128.0f);
  });
}

TEST_CASE("the LOD matches the analytic footprint: 4 texels per pixel is exactly level 2",
          "[height_search][sampler]") {
  const Texture texture = RandomTexture(36, WrapMode::kRepeat, ColorSpace::kLinear);
  // A plane tilted by theta away from the viewer, the view rolled by phi: one pixel spans 4 texels
  // along the tilt axis and 4 / cos(theta) across it (texel space; the texture is 64 x 32), so
  // rho = 4 / cos(theta) and lambda = 2 - log2(cos(theta)).
  struct Footprint {
    double theta, phi;
  };
  std::vector<Footprint> footprints = {{0, 0}};  // facing the viewer: exactly 2
  for (const double theta : {0.0, 30.0, 45.0, 60.0, 75.0}) {
    for (const double phi : {0.0, 20.0, 90.0, 135.0, 250.0}) {
      footprints.push_back({theta * kPi / 180, phi * kPi / 180});
    }
  }
  std::vector<glm::vec2> uv;
  for (const Footprint& f : footprints) {
    const double ax = 4 * std::cos(f.phi), ay = 4 * std::sin(f.phi);  // pixel x step in texels
    const double stretch = 4 / std::cos(f.theta);
    const double bx = -stretch * std::sin(f.phi), by = stretch * std::cos(f.phi);
    auto at = [&](int x, int y) {
      return glm::vec2(static_cast<float>(0.25 + (x * ax + y * bx) / 64),
                       static_cast<float>(0.25 + (x * ay + y * by) / 32));
    };
    uv.insert(uv.end(), {at(0, 0), at(1, 0), at(0, 1), at(1, 1)});
  }
  ForEachTarget([&] {
    const PackedTexture packed(texture, PackedTexture::Layout::kRgba8);
    const std::vector<float> lods = RunQuadLod(packed.View(), uv, packed.View());
    REQUIRE(lods.size() == uv.size());
    INFO("facing the viewer: LOD " << lods[0] << " - 2 = " << lods[0] - 2.0f);
    CHECK(lods[0] == 2.0f);
    double max_error = 0.0;
    for (size_t i = 0; i < footprints.size(); ++i) {
      const double analytic = 2.0 - std::log2(std::cos(footprints[i].theta));
      for (size_t lane = 4 * i; lane < 4 * i + 4; ++lane) {
        max_error = std::max(max_error, std::abs(lods[lane] - analytic));
      }
    }
    INFO("max error against 2 - log2(cos theta): " << max_error);
    CHECK(max_error <= 1e-5);
  });
}

TEST_CASE("the height sampler that knows its map wraps by AND equals the one that checks",
          "[height_search][sampler]") {
  // The searches pick the compile-time instantiation once per batch for power-of-two repeat maps;
  // it must give the same heights bit for bit, on coordinates far outside [0, 1) too.
  ForEachTarget([&] {
    const Texture texture = RandomTexture(41, WrapMode::kRepeat, ColorSpace::kLinear);
    const PackedTexture packed(texture, PackedTexture::Layout::kHeightFootprint);
    REQUIRE(packed.View().power_of_two_repeat);
    SamplePoints p = RandomSamplePoints(1000, 42, static_cast<int>(texture.levels.size()));
    for (size_t i = 0; i < p.uv.size(); i += 3) p.uv[i] = p.uv[i] * 700.0f - glm::vec2(350.0f);
    const std::vector<float> checked = RunSampleHeightBilinear(packed.View(), p.levels, p.uv, false);
    const std::vector<float> known = RunSampleHeightBilinear(packed.View(), p.levels, p.uv, true);
    REQUIRE(known.size() == checked.size());
    size_t differing = 0;
    for (size_t i = 0; i < known.size(); ++i) differing += known[i] != checked[i] ? 1 : 0;
    CHECK(differing == 0);
  });
}

TEST_CASE("the searches' depth sampler on bounded coordinates equals the sampler that bounds every sample",
          "[height_search][sampler]") {
  // LinearSearch and SelfShadow bound their start and steps once (BoundedCoordinate) and their
  // DepthSampler skips the bound, filtering in byte units: the same heights as the checking
  // SampleHeightTrilinear, bit for bit in the depth convention (both scale the filtered bytes by
  // 1/255 once) and within the rounding of 1 - h (one fused multiply-add against a product and a
  // subtraction) in the height convention; on hostile coordinates too, which both take to texel 0.
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  ForEachTarget([&] {
    struct Map {
      const char* name;
      Texture texture;
    };
    const Map maps[] = {
        {"64x32 repeat", RandomTexture(72, WrapMode::kRepeat, ColorSpace::kLinear)},
        {"64x32 clamp", RandomTexture(73, WrapMode::kClamp, ColorSpace::kLinear)},
        {"64x32 mirror", RandomTexture(74, WrapMode::kMirror, ColorSpace::kLinear)},
        {"48x20 repeat", RandomTexture(71, WrapMode::kRepeat, ColorSpace::kLinear, 48, 20)},
    };
    for (const Map& map : maps) {
      INFO(map.name);
      const PackedTexture packed(map.texture, PackedTexture::Layout::kHeightFootprint);
      SamplePoints p = RandomSamplePoints(1000, 75, static_cast<int>(map.texture.levels.size()));
      for (size_t i = 0; i < p.uv.size(); i += 3) p.uv[i] = p.uv[i] * 700.0f - glm::vec2(350.0f);
      for (const glm::vec2 hostile : {glm::vec2(nan, 0.3f), glm::vec2(0.3f, -inf), glm::vec2(inf, nan),
                                      glm::vec2(1e6f, 0.7f), glm::vec2(-2.5e6f, 1e30f), glm::vec2(999999.0f, -999999.0f)}) {
        p.uv.push_back(hostile);
        p.lods.push_back(0.75f);
      }
      for (const bool known : {false, true}) {
        if (known && !packed.View().power_of_two_repeat) continue;
        for (const HeightConvention convention : {HeightConvention::kDepth, HeightConvention::kHeight}) {
          INFO("wrap by AND known: " << known << ", depth convention: " << (convention == HeightConvention::kDepth));
          SurfaceParams params;
          params.height = packed.View();
          params.height_convention = convention;
          const SearchDepthSamples s = RunSearchDepthSamples(params, p.uv, p.lods, known);
          REQUIRE(s.searched.size() == p.uv.size());
          REQUIRE(s.heights.size() == p.uv.size());
          size_t differing = 0, worst = 0;
          double max_error = 0.0;
          for (size_t i = 0; i < p.uv.size(); ++i) {
            if (convention == HeightConvention::kDepth) {
              differing += s.searched[i] != s.heights[i] ? 1 : 0;
              continue;
            }
            double error = std::abs(static_cast<double>(s.searched[i]) - (1.0 - s.heights[i]));
            if (!std::isfinite(error)) error = std::numeric_limits<double>::infinity();
            if (error > max_error) max_error = error, worst = i;
          }
          CHECK(differing == 0);
          INFO("max error " << max_error << " at uv (" << p.uv[worst].x << ", " << p.uv[worst].y << ")");
          CHECK(max_error <= 0x1p-24);
        }
      }
    }
  });
}

TEST_CASE("SampleHeightBilinear on the 2x2 footprint layout equals the reference's bilinear red",
          "[height_search][sampler]") {
  ForEachTarget([&] {
    for (const WrapMode wrap : {WrapMode::kRepeat, WrapMode::kClamp, WrapMode::kMirror}) {
      INFO("wrap " << WrapName(wrap));
      const Texture texture = RandomTexture(37, wrap, ColorSpace::kLinear);
      const PackedTexture packed(texture, PackedTexture::Layout::kHeightFootprint);
      const SamplePoints p = RandomSamplePoints(1000, 38, static_cast<int>(texture.levels.size()));
      const std::vector<float> heights = RunSampleHeightBilinear(packed.View(), p.levels, p.uv);
      REQUIRE(heights.size() == p.uv.size());
      double max_error = 0.0;
      size_t worst = 0;
      for (size_t i = 0; i < p.uv.size(); ++i) {
        double error = std::abs(heights[i] - SampleBilinear(texture, p.levels[i], p.uv[i]).r);
        if (std::isnan(error)) error = std::numeric_limits<double>::infinity();
        if (error > max_error) max_error = error, worst = i;
      }
      INFO("max error " << max_error << " at uv (" << p.uv[worst].x << ", " << p.uv[worst].y
                        << ") level " << p.levels[worst]);
      CHECK(max_error <= 1e-5);
    }
  });
}

}  // namespace knurl::test
