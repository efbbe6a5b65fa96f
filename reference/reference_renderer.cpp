#include "reference/reference_renderer.h"

#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <variant>

#include "rasterizer/parallel_loop.h"
#include "rasterizer/raster_limits.h"
#include "rasterizer/resolve.h"
#include "reference/base_surfaces.h"
#include "reference/height_field.h"
#include "reference/height_field_march.h"
#include "scenes/scene_camera.h"
#include "techniques/punctual_light.h"
#include "techniques/surface_geometry.h"
#include "techniques/texture_sampler_reference.h"

namespace knurl {
namespace {

// An undisplaced triangle mesh (objects the scene draws with `texture`), intersected triangle by
// triangle (Moeller & Trumbore 1997), front faces only as the rasterizer culls back faces.
struct PlainMesh {
  SurfaceVertices vertices;
  std::span<const uint32_t> indices;
  glm::vec3 lo, hi;  // bounds, tested first
};

struct MeshHit {
  float t;
  glm::vec2 uv;
  glm::vec3 normal;
};

bool RayMeetsBox(const glm::vec3& o, const glm::vec3& d, RayInterval t, const glm::vec3& lo,
                 const glm::vec3& hi) {
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0f) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    float ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t.t0 = std::max(t.t0, ta), t.t1 = std::min(t.t1, tb);
  }
  return t.t0 <= t.t1;
}

std::optional<MeshHit> IntersectPlainMesh(const PlainMesh& m, const glm::vec3& o,
                                          const glm::vec3& d, RayInterval range) {
  if (!RayMeetsBox(o, d, range, m.lo, m.hi)) return std::nullopt;
  std::optional<MeshHit> best;
  const auto varying = [&](uint32_t i, int first) {
    return m.vertices.varyings.data() + size_t{i} * kSurfaceVaryingCount + first;
  };
  for (size_t k = 0; k + 2 < m.indices.size(); k += 3) {
    const uint32_t i0 = m.indices[k], i1 = m.indices[k + 1], i2 = m.indices[k + 2];
    const glm::vec3 p0 = m.vertices.positions[i0];
    const glm::vec3 e1 = m.vertices.positions[i1] - p0, e2 = m.vertices.positions[i2] - p0;
    const glm::vec3 pv = glm::cross(d, e2);
    const float det = glm::dot(e1, pv);
    if (!(det > 0.0f)) continue;  // back face (CCW seen from the front) or parallel
    const glm::vec3 tv = o - p0;
    const float b1 = glm::dot(tv, pv) / det;
    if (b1 < 0.0f || b1 > 1.0f) continue;
    const glm::vec3 qv = glm::cross(tv, e1);
    const float b2 = glm::dot(d, qv) / det;
    if (b2 < 0.0f || b1 + b2 > 1.0f) continue;
    const float t = glm::dot(e2, qv) / det;
    if (t < range.t0 || t > range.t1 || (best && t >= best->t)) continue;
    const float b0 = 1.0f - b1 - b2;
    MeshHit hit{t, {}, {}};
    for (int c = 0; c < 2; ++c) {
      hit.uv[c] = b0 * varying(i0, kVaryingUv)[c] + b1 * varying(i1, kVaryingUv)[c] +
                  b2 * varying(i2, kVaryingUv)[c];
    }
    for (int c = 0; c < 3; ++c) {
      hit.normal[c] = b0 * varying(i0, kVaryingNormal)[c] + b1 * varying(i1, kVaryingNormal)[c] +
                      b2 * varying(i2, kVaryingNormal)[c];
    }
    hit.normal = glm::normalize(hit.normal);
    best = hit;
  }
  return best;
}

struct TracedObject {
  // Planar pieces are traced as their union: the nearest hit of any.
  std::variant<std::vector<PlanarPatch>, UvSphere, UvTorus, PlainMesh> shape;
  std::shared_ptr<const HeightField> height;  // shared: `displacement` points into it
  Displacement displacement{};
  const Texture* albedo = nullptr;
  bool texture_shading = false;  // `texture`: albedo (max(n.l, 0) + ambient), no specular
  bool diffuse_only = false;     // bench-spec T: no ambient either
};

// What a ray found: where, on which object, the uv and the shading normal there.
struct SurfaceHit {
  float t;
  int object;
  glm::vec2 uv;
  glm::vec3 normal;
};

// The normal of S(uv) = B(uv) + N(uv) offset(uv) from central differences one height texel apart,
// on the side of the base normal. Degenerate (a sphere's pole): the base normal.
template <class Surface>
glm::vec3 DisplacedNormal(const Surface& s, const Displacement& disp, glm::vec2 uv) {
  const auto point = [&](glm::vec2 at) {
    return s.BasePoint(at) + s.BaseNormal(at) * disp.Offset(at);
  };
  const glm::vec2 du(1.0f / disp.height->Width(), 0.0f), dv(0.0f, 1.0f / disp.height->Height());
  glm::vec3 n = glm::cross(point(uv + du) - point(uv - du), point(uv + dv) - point(uv - dv));
  const glm::vec3 base = s.BaseNormal(uv);
  const float length = glm::length(n);
  if (!(length > 1e-12f)) return base;
  n /= length;
  return glm::dot(n, base) < 0.0f ? -n : n;
}

class Tracer {
 public:
  Tracer(const Scene& scene, const ReferenceSettings& settings)
      : scene_(scene), settings_(settings) {
    for (const SceneObject& object : scene.objects) objects_.push_back(Prepare(object));
  }

  std::optional<SurfaceHit> Trace(const glm::vec3& o, const glm::vec3& d, float t_far) const {
    std::optional<SurfaceHit> best;
    for (size_t i = 0; i < objects_.size(); ++i) {
      const TracedObject& obj = objects_[i];
      const auto range = [&] { return RayInterval{0.0f, best ? best->t : t_far}; };
      const auto march = [&](const auto& surface) {
        if (const auto hit = MarchHeightField(surface, obj.displacement, o, d, range(),
                                              settings_.step_texels)) {
          best = SurfaceHit{hit->t, static_cast<int>(i), hit->uv,
                            DisplacedNormal(surface, obj.displacement, hit->uv)};
        }
      };
      std::visit(
          [&](const auto& shape) {
            using Shape = std::decay_t<decltype(shape)>;
            if constexpr (std::is_same_v<Shape, PlainMesh>) {
              if (const auto hit = IntersectPlainMesh(shape, o, d, range())) {
                best = SurfaceHit{hit->t, static_cast<int>(i), hit->uv, hit->normal};
              }
            } else if constexpr (std::is_same_v<Shape, std::vector<PlanarPatch>>) {
              for (const PlanarPatch& patch : shape) march(patch);
            } else {
              march(shape);
            }
          },
          obj.shape);
    }
    return best;
  }

  // Linear colour of a hit, lit as the rasterized techniques light it (surface_shading-inl.h).
  glm::vec3 Shade(const SurfaceHit& hit, const glm::vec3& position, const glm::vec3& eye) const {
    const TracedObject& obj = objects_[hit.object];
    const Lighting& light = scene_.light;
    const glm::vec3 albedo =
        obj.albedo ? glm::vec3(SampleBilinear(*obj.albedo, 0, hit.uv)) : glm::vec3(1.0f);
    const glm::vec3 to_light = DirectionToLight(light, position);
    const float falloff = LightFalloff(light, position);  // scales the direct terms, as in the functors
    const float n_dot_l = glm::dot(hit.normal, to_light);
    const float diffuse = std::max(n_dot_l, 0.0f) * falloff;
    if (obj.texture_shading) return albedo * (obj.diffuse_only ? diffuse : diffuse + light.ambient);
    // Blinn-Phong of bench-spec section 1.
    const glm::vec3 h = glm::normalize(to_light + glm::normalize(eye - position));
    const float spec =
        n_dot_l > 0.0f
            ? std::pow(std::max(glm::dot(hit.normal, h), 0.0f), light.shininess) * light.specular * falloff
            : 0.0f;
    return albedo * (light.ambient + diffuse) * light.color + spec * light.color;
  }

  glm::vec2 TexelsOf(size_t object) const {
    const TracedObject& obj = objects_[object];
    if (obj.height)
      return {static_cast<float>(obj.height->Width()), static_cast<float>(obj.height->Height())};
    if (obj.albedo)
      return {static_cast<float>(obj.albedo->Width()), static_cast<float>(obj.albedo->Height())};
    return {1.0f, 1.0f};
  }

 private:
  TracedObject Prepare(const SceneObject& object) const {
    TracedObject t;
    t.albedo = object.material.albedo.get();
    SurfaceVertices vertices = BuildSurfaceVertices(*object.mesh, object.model);
    if (object.technique == Technique::kTexture) {
      t.texture_shading = true;
      t.diffuse_only = scene_.linear_output;  // as the scene renderer sets it for bench-spec T
      PlainMesh mesh{std::move(vertices), object.mesh->indices, glm::vec3(1e30f),
                     glm::vec3(-1e30f)};
      for (const glm::vec3& p : mesh.vertices.positions)
        mesh.lo = glm::min(mesh.lo, p), mesh.hi = glm::max(mesh.hi, p);
      t.shape = std::move(mesh);
      return t;
    }
    const std::string what = "reference: object '" + object.name + "'";
    if (object.technique) {
      throw std::invalid_argument(
          what + " is drawn with technique '" + std::string(InfoOf(*object.technique).name) +
          "'; the reference displaces objects of the scene's technique and traces 'texture' ones");
    }
    if (!object.material.height)
      throw std::invalid_argument(what + " has no height map to displace");
    if (!object.mesh->HasUvs())
      throw std::invalid_argument(what + ": mesh '" + object.mesh->name + "' has no uvs");
    if (auto patches = PlanarPatch::FitPieces(vertices, object.mesh->indices)) {
      t.shape = std::move(*patches);
    } else if (auto sphere = UvSphere::Fit(vertices, object.model)) {
      t.shape = *sphere;
    } else if (auto torus = UvTorus::Fit(vertices, object.model)) {
      t.shape = *torus;
    } else {
      throw std::invalid_argument(
          what + ": mesh '" + object.mesh->name +
          "' is neither planar patches each covering its uv rectangle nor a UV sphere nor a torus, "
          "the shapes the reference displaces");
    }
    t.height = std::make_shared<HeightField>(*object.material.height,
                                             object.material.params.height_convention);
    t.displacement = {t.height.get(), object.displacement.scale, object.displacement.bias};
    return t;
  }

  const Scene& scene_;
  ReferenceSettings settings_;
  std::vector<TracedObject> objects_;
};

// A camera ray through window position (x, y) (pixels, row 0 = top): from the near plane to the
// far plane, both unprojected in double precision.
struct CameraRay {
  glm::vec3 origin, direction;
  float length;  // to the far plane
};

CameraRay RayThrough(const glm::dmat4& inverse_view_projection, double x, double y, int width,
                     int height) {
  const double nx = 2.0 * x / width - 1.0, ny = 1.0 - 2.0 * y / height;
  const glm::dvec4 n = inverse_view_projection * glm::dvec4(nx, ny, -1.0, 1.0);
  const glm::dvec4 f = inverse_view_projection * glm::dvec4(nx, ny, 1.0, 1.0);
  const glm::dvec3 a = glm::dvec3(n) / n.w, b = glm::dvec3(f) / f.w;
  const double length = glm::length(b - a);
  return {glm::vec3(a), glm::vec3((b - a) / length), static_cast<float>(length)};
}

}  // namespace

ReferenceImage RenderReference(const Scene& scene, const ReferenceSettings& settings,
                               const ReferenceProgress& progress) {
  if (settings.samples < 1 || settings.samples > 16)
    throw std::invalid_argument("reference: samples must be in 1..16");
  if (!(settings.step_texels >= 0.01f && settings.step_texels <= 4.0f)) {
    throw std::invalid_argument("reference: step must be in 0.01..4 texels");
  }
  ReferenceImage image;
  image.width = settings.width > 0 ? settings.width : scene.width;
  image.height = settings.height > 0 ? settings.height : scene.height;
  if (image.width > kMaxViewportSize || image.height > kMaxViewportSize) {
    throw std::invalid_argument("reference: image larger than " + std::to_string(kMaxViewportSize) +
                                " pixels");
  }
  const Tracer tracer(scene, settings);
  for (size_t i = 0; i < scene.objects.size(); ++i)
    image.object_texels.push_back(tracer.TexelsOf(i));
  const size_t pixels = static_cast<size_t>(image.width) * image.height;
  image.rgba.resize(pixels * 4);
  image.uv.assign(pixels, glm::vec2(0.0f));
  image.depth.assign(pixels, 1.0f);
  image.object.assign(pixels, -1);
  const glm::mat4 view_projection =
      ViewProjectionAtFrame(scene, image.width, image.height, settings.frame);
  const glm::dmat4 inverse = glm::inverse(glm::dmat4(view_projection));
  const glm::vec3 eye = EyeAtFrame(scene, settings.frame);
  const int n = settings.samples;
  std::mutex progress_mutex;
  int rows_done = 0;
  ParallelFor(0, image.height, [&](int y) {
    for (int x = 0; x < image.width; ++x) {
      const size_t pixel = static_cast<size_t>(y) * image.width + x;
      glm::vec4 out = scene.clear_color;
      // The centre ray: AOVs, uv and object.
      const CameraRay centre = RayThrough(inverse, x + 0.5, y + 0.5, image.width, image.height);
      if (const auto hit = tracer.Trace(centre.origin, centre.direction, centre.length)) {
        const glm::vec3 p = centre.origin + hit->t * centre.direction;
        const glm::vec4 clip = view_projection * glm::vec4(p, 1.0f);
        image.uv[pixel] = hit->uv;
        image.depth[pixel] = clip.z / clip.w * 0.5f + 0.5f;
        image.object[pixel] = hit->object;
        switch (settings.output) {
          case OutputChannel::kColor:
            break;
          case OutputChannel::kDepth:
            out = glm::vec4(glm::vec3(image.depth[pixel]), 1.0f);
            break;
          case OutputChannel::kNormal:
            out = glm::vec4(hit->normal, 1.0f);
            break;
          case OutputChannel::kUv:
            out = glm::vec4(hit->uv, 0.0f, 1.0f);
            break;
        }
      }
      if (settings.output == OutputChannel::kColor) {
        glm::vec3 sum(0.0f);
        for (int sy = 0; sy < n; ++sy) {
          for (int sx = 0; sx < n; ++sx) {
            const CameraRay ray = RayThrough(inverse, x + (sx + 0.5) / n, y + (sy + 0.5) / n,
                                             image.width, image.height);
            const auto hit = tracer.Trace(ray.origin, ray.direction, ray.length);
            sum += hit ? tracer.Shade(*hit, ray.origin + hit->t * ray.direction, eye)
                       : glm::vec3(scene.clear_color);
          }
        }
        out = glm::vec4(sum / static_cast<float>(n * n), 1.0f);
      }
      for (int c = 0; c < 4; ++c) image.rgba[pixel * 4 + c] = out[c];
    }
    if (progress) {
      const std::lock_guard lock(progress_mutex);
      progress(++rows_done, image.height);
    }
  });
  return image;
}

std::vector<uint8_t> ReferenceRgba8(const ReferenceImage& image, Encoding8 encoding) {
  std::vector<uint8_t> bytes(image.rgba.size());
  for (size_t i = 0; i < bytes.size(); ++i) {
    const bool colour = i % 4 != 3;  // alpha is never sRGB-encoded
    bytes[i] = encoding == Encoding8::kSrgb && colour ? LinearToSrgb8(image.rgba[i])
                                                      : ToUnorm8(image.rgba[i]);
  }
  return bytes;
}

}  // namespace knurl
