// The surface-detail fragment functor, statically specialised per technique: find the texture
// coordinate to shade (unchanged, parallax offset, or a height-field search), take the normal
// (geometric, normal map in tangent/object/world space, or bump from height), and shade with
// Blinn-Phong. Everything a technique does not need compiles away (if constexpr).
#if defined(KNURL_TECHNIQUES_SURFACE_FUNCTOR_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef KNURL_TECHNIQUES_SURFACE_FUNCTOR_INL_H_
#undef KNURL_TECHNIQUES_SURFACE_FUNCTOR_INL_H_
#else
#define KNURL_TECHNIQUES_SURFACE_FUNCTOR_INL_H_
#endif

#include <utility>

#include <hwy/highway.h>

#include "rasterizer/tile_raster-inl.h"
#include "techniques/cube_map_sampler-inl.h"
#include "techniques/height_field_traversal-inl.h"
#include "techniques/height_search-inl.h"
#include "techniques/surface_params.h"
#include "techniques/surface_shading-inl.h"
#include "techniques/technique.h"
#include "techniques/texture_sampler-inl.h"

HWY_BEFORE_NAMESPACE();
namespace knurl {
namespace HWY_NAMESPACE {

#if HWY_TARGET != HWY_SCALAR

// kPixelsAlone: for the batches of unrelated pixels of visibility_raster-inl.h, which bring their
// uv derivatives (UvWithDerivatives).
template <Technique kTechnique, bool kDepthOut = false, bool kPixelsAlone = false>
struct SurfaceFunctor {
  static constexpr bool kWritesDepth = kDepthOut;
  static constexpr bool kSearches =
      kTechnique == Technique::kSteep || kTechnique == Technique::kRelief || kTechnique == Technique::kPom;
  static constexpr bool kOffsets = kTechnique == Technique::kParallax || kTechnique == Technique::kParallaxLimited;
  static constexpr bool kExact = kTechnique == Technique::kReliefExact;

  // The shading normal and final uv (FragmentOutput) are written only for the debug views that
  // show them: five vector stores per batch into the grouped batches' places (bench-wall T 0.979x,
  // bench-sphere T 0.986x at 2 threads).
  SurfaceFunctor(const void* params, OutputChannel output)
      : p(*static_cast<const SurfaceParams*>(params)),
        debug_outputs(output == OutputChannel::kNormal || output == OutputChannel::kUv) {}

  // Where the draw's layout has the uv: `texture`'s own layout (surface_params.h) or the surface's.
  static constexpr int kUvVarying = kTechnique == Technique::kTexture ? int{kTexturedUv} : int{kVaryingUv};
  // For visibility_raster-inl.h: the uv is the only varying differentiated, except by the world-space
  // cube map's LOD (the direction's derivatives); normal and displacement neither discard nor
  // write depth.
  static constexpr int kDerivativeVarying = kUvVarying;
  static_assert(!kPixelsAlone || kTechnique == Technique::kNormal || kTechnique == Technique::kDisplacement);
  bool ShadesPixelsAlone() const {
    return (kTechnique == Technique::kNormal || kTechnique == Technique::kDisplacement) && !kDepthOut && !p.normal_cube;
  }

  // Depth below the polygon, d in [0, 1], bilinear on the pair of mips chosen for the pixel.
  // kPowerOfTwoRepeat: the height map is known to wrap by AND (see Footprint); the convention is
  // copied in, so neither is looked up again at every sample of a search. Its callers bound their
  // coordinates once (BoundedCoordinate: the searches of height_search-inl.h on their start and
  // steps, BumpNormal on the pixel's uv), so the samples do not bound them again.
  template <bool kPowerOfTwoRepeat = false>
  struct DepthSampler {
    DepthSampler(const SurfaceParams& params, const HeightMips& height_mips)
        : p(params), mips(height_mips), stores_depth(params.height_convention == HeightConvention::kDepth) {}
    const SurfaceParams& p;
    HeightMips mips;
    bool stores_depth;
    HWY_INLINE VF operator()(VF u, VF v) const {
      const DF df;
      const VF bytes = HeightBytesTrilinear<kPowerOfTwoRepeat, true>(p.height, mips, u, v);
      if (stores_depth) return hn::Mul(bytes, hn::Set(df, kPerByte));
      return hn::NegMulAdd(bytes, hn::Set(df, kPerByte), hn::Set(df, 1.0f));  // 1 - height
    }
  };

  void operator()(const Fragments& in, FragmentOutput& out) const {
    const DF df;
    if constexpr (kTechnique == Technique::kTexture) {
      const UvFootprint uv = UvWithDerivatives<kPixelsAlone, kUvVarying>(in, p.albedo);
      ShadeTextured(in, uv, Albedo(uv.u, uv.v, uv), out);
      return;
    } else {
      const Setting s = Look(in);
      Found f = Unmoved(s);
      if constexpr (kOffsets) {
        const MipPair mips = SelectMips(p.height, LodOf(p.height, s.uv));
        VF h = SampleHeightTrilinear(p.height, mips, f.u, f.v);
        if (p.height_convention == HeightConvention::kDepth) h = hn::Sub(hn::Set(df, 1.0f), h);
        ParallaxOffset(h, s.view_t.x, s.view_t.y, s.view_t.z, p.height_scale, p.height_bias,
                       kTechnique == Technique::kParallaxLimited, f.u, f.v);
      }
      if constexpr (kSearches) Search(in, s, SelectMips(p.height, LodOf(p.height, s.uv)), f);
      if constexpr (kExact) {
        const ExactSearchSettings exact = ExactSettings();
        const ExactViewRay rays[1] = {
            MakeExactViewRay(p.height_bounds, f.u, f.v, s.view_t.x, s.view_t.y, s.view_t.z, exact)};
        ExactHit hits[1];
        ExactViewHits(p.height_bounds, rays, {in.active}, exact, hits);
        f = FoundExact(in, s, hits[0]);
      }
      Shade(in, s, f, out);
    }
  }

  // `texture`: the albedo times the geometric normal's diffuse term, from the varyings of the
  // textured layout (surface_params.h).
  HWY_INLINE void ShadeTextured(const Fragments& in, const UvFootprint& uv, const Rgba& albedo, FragmentOutput& out) const {
    const DF df;
    // The position only where the light or the shadow map reads it (not bench-spec T's directional
    // light, whose draws do not carry it).
    const bool reads_position = TexturedReadsPosition(p.light, p.shadow_map.depth != nullptr);
    const Vec3 position = reads_position ? VaryingVec3(in, kTexturedPosition) : Splat(glm::vec3(0.0f));
    const LightSample light_sample = SampleLight(p.light, position);
    const Vec3& light = light_sample.l;
    const Vec3 n = Normalize(VaryingVec3(in, kTexturedNormal));
    VF n_dot_l = hn::Mul(hn::Max(Dot(n, light), hn::Zero(df)), light_sample.falloff);
    if (p.shadow_map.depth) n_dot_l = hn::Mul(n_dot_l, ShadowMapVisibility(p.shadow_map, position, Dot(n, light)));
    const VF lit = p.light.diffuse_only_no_ambient ? n_dot_l : hn::Add(n_dot_l, hn::Set(df, p.light.ambient));
    out.r = hn::Mul(albedo.r, lit), out.g = hn::Mul(albedo.g, lit), out.b = hn::Mul(albedo.b, lit);
    out.a = hn::Set(df, 1.0f);
    if (debug_outputs) out.nx = n.x, out.ny = n.y, out.nz = n.z, out.u = uv.u, out.v = uv.v;
  }

  // Batches are shaded in groups where one batch alone waits on its own fetches: relief-exact's
  // traversals step in turn, so one's cell fetch is waited for while the others compute
  // (height_field_traversal-inl.h, ExactViewHits); `texture`'s batches sample back to back, so the
  // second's footprint and gathers issue while the first's are in flight (a batch's chain from
  // coordinates through LOD, footprint and gathers to the blend is long, and the shading around
  // one sample fills the core's reordering window before the next batch's sample).
  // Four `texture` batches at a time: 0.90x the frame on bench-wall, 0.92x with two; its packed
  // batches too since a batch checks the group only when that holds an earlier triangle's
  // (tile_raster-inl.h): bench-sphere T 0.915x, bench-wall T 0.987x (2 threads).
  // relief's refinement is one chain of dependent fetches per batch, so four batches refine in
  // turn (ReliefRefineInTurn): bench-wall relief 0.93x, bench-sphere 0.96x at 2 threads; two in
  // turn gave 0.93x and 0.97x.
  static constexpr size_t kReliefGroup = 4;
  static constexpr size_t kGroupBatches = kExact                                ? kExactGroup
                                          : kTechnique == Technique::kTexture ? 4
                                          : kTechnique == Technique::kRelief  ? kReliefGroup
                                                                               : 1;

  void ShadeGroup(FragmentBatch* const* batches, size_t count) const {
    if (count == 1) {
      (*this)(batches[0]->in, batches[0]->out);
      return;
    }
    if constexpr (kTechnique == Technique::kTexture) {
      UvFootprint uv[kGroupBatches];
      Rgba albedo[kGroupBatches];
      for (size_t i = 0; i < count; ++i) uv[i] = UvWithDerivatives<kPixelsAlone, kUvVarying>(batches[i]->in, p.albedo);
      for (size_t i = 0; i < count; ++i) albedo[i] = Albedo(uv[i].u, uv[i].v, uv[i]);
      for (size_t i = 0; i < count; ++i) ShadeTextured(batches[i]->in, uv[i], albedo[i], batches[i]->out);
    } else if constexpr (kTechnique == Technique::kRelief) {
      ShadeReliefGroup(batches, count);
    } else {
      ShadeExactGroup(batches, count);
    }
  }

  void ShadeExactGroup(FragmentBatch* const* batches, size_t count) const {
    const ExactSearchSettings exact = ExactSettings();
    Setting settings[kExactGroup];
    ExactViewRay rays[kExactGroup];
    MF active[kExactGroup];
    for (size_t i = 0; i < count; ++i) {
      const Setting& s = settings[i] = Look(batches[i]->in);
      rays[i] = MakeExactViewRay(p.height_bounds, s.uv.u, s.uv.v, s.view_t.x, s.view_t.y, s.view_t.z, exact);
      active[i] = batches[i]->in.active;
    }
    // A group short of batches fills its last places with idle copies of its first: no lane is
    // active there, so they never fetch.
    for (size_t i = count; i < kExactGroup; ++i) rays[i] = rays[0], active[i] = hn::FirstN(DF(), 0);
    ExactHit hits[kExactGroup];
    ExactViewHits(p.height_bounds, rays, active, exact, hits);
    for (size_t i = 0; i < count; ++i) {
      const Fragments& in = batches[i]->in;
      Shade(in, settings[i], FoundExact(in, settings[i], hits[i]), batches[i]->out);
    }
  }

  // What every technique but `texture` knows of a fragment before it looks at the height field.
  struct Setting {
    UvFootprint uv;
    Vec3 position, view;
    LightSample light_sample;
    TangentFrame frame;
    Vec3 view_t, light_t;  // view and light in tangent space
  };

  HWY_INLINE Setting Look(const Fragments& in) const {
    Setting s;
    s.uv = UvWithDerivatives<kPixelsAlone, kUvVarying>(in, p.albedo);
    s.position = VaryingVec3(in, kVaryingPosition);
    s.view = Normalize(Sub(Splat(p.eye), s.position));
    s.light_sample = SampleLight(p.light, s.position);
    s.frame = FrameFromVaryings(in);
    // Light and view in tangent space: interpolated from the vertices (the transposed TBN applied
    // per vertex, surface_geometry.h), or the per-pixel directions through the per-pixel frame.
    const bool per_vertex = p.lighting_space == LightingSpace::kTangentPerVertex;
    s.view_t = per_vertex ? Normalize(VaryingVec3(in, kVaryingViewTangent)) : ToTangent(s.frame, s.view);
    s.light_t = per_vertex ? Normalize(VaryingVec3(in, kVaryingLightTangent))
                           : ToTangent(s.frame, s.light_sample.l);
    return s;
  }

  // Where the technique moved the texture coordinate, the depth it found there and the light's
  // visibility.
  struct Found {
    VF u, v, hit_depth, shadow;
  };
  // Before any technique moves it: the pixel's own coordinate, lit as far as the light reaches.
  static HWY_INLINE Found Unmoved(const Setting& s) {
    return Found{s.uv.u, s.uv.v, hn::Zero(DF()), s.light_sample.falloff};
  }

  // A group of kReliefGroup relief batches (a shorter one goes batch by batch): searched one after
  // the other, then refined in turn.
  void ShadeReliefGroup(FragmentBatch* const* batches, size_t count) const {
    Setting settings[kReliefGroup];
    MipPair pairs[kReliefGroup];
    Found found[kReliefGroup];
    for (size_t i = 0; i < count; ++i) {
      const Setting& s = settings[i] = Look(batches[i]->in);
      pairs[i] = SelectMips(p.height, LodOf(p.height, s.uv));
      found[i] = Unmoved(s);
    }
    const auto in_turn = std::make_index_sequence<kReliefGroup>();
    if (count < kReliefGroup) {
      for (size_t i = 0; i < count; ++i) Search(batches[i]->in, settings[i], pairs[i], found[i]);
    } else if (p.height.power_of_two_repeat) {
      SearchInTurn<true>(in_turn, pairs, batches, settings, found);
    } else {
      SearchInTurn<false>(in_turn, pairs, batches, settings, found);
    }
    for (size_t i = 0; i < count; ++i) Shade(batches[i]->in, settings[i], found[i], batches[i]->out);
  }
  template <bool kPowerOfTwoRepeat, size_t... kBatch>
  HWY_INLINE void SearchInTurn(std::index_sequence<kBatch...>, const MipPair (&pairs)[kReliefGroup],
                               FragmentBatch* const* batches, const Setting* settings, Found* found) const {
    const DepthSampler<kPowerOfTwoRepeat> depth_at[kReliefGroup] = {
        DepthSampler<kPowerOfTwoRepeat>(p, HeightMipsOf(p.height, pairs[kBatch]))...};
    SearchState searches[kReliefGroup];
    for (size_t i = 0; i < kReliefGroup; ++i) searches[i] = Linear(depth_at[i], batches[i]->in, settings[i], found[i]);
    ReliefRefineInTurn(depth_at, searches, p.refine_steps);
    for (size_t i = 0; i < kReliefGroup; ++i) TakeHit(depth_at[i], batches[i]->in, settings[i], searches[i], found[i]);
  }

  // steep, relief and POM from the pixel's coordinate on the height map's levels `pair`.
  HWY_INLINE void Search(const Fragments& in, const Setting& s, const MipPair& pair, Found& f) const {
    const HeightMips mips = HeightMipsOf(p.height, pair);
    if (p.height.power_of_two_repeat) {
      Search(DepthSampler<true>(p, mips), in, s, f);
    } else {
      Search(DepthSampler<false>(p, mips), in, s, f);
    }
  }
  template <class DepthAt>
  HWY_INLINE void Search(const DepthAt& depth_at, const Fragments& in, const Setting& s, Found& f) const {
    SearchState search = Linear(depth_at, in, s, f);
    if constexpr (kTechnique == Technique::kRelief) ReliefRefine(depth_at, search, p.refine_steps);
    if constexpr (kTechnique == Technique::kPom) PomIntersect(search);
    TakeHit(depth_at, in, s, search, f);
  }

  // The linear search from f's coordinate along the view ray.
  template <class DepthAt>
  HWY_INLINE SearchState Linear(const DepthAt& depth_at, const Fragments& in, const Setting& s, const Found& f) const {
    return LinearSearch(depth_at, f.u, f.v, s.view_t.x, s.view_t.y, s.view_t.z, p.height_scale, p.min_layers,
                        p.max_layers, in.active);
  }

  // The search's hit, and its self-shadow.
  template <class DepthAt>
  HWY_INLINE void TakeHit(const DepthAt& depth_at, const Fragments& in, const Setting& s, const SearchState& search,
                          Found& f) const {
    f.u = search.u, f.v = search.v, f.hit_depth = search.depth;
    if (p.self_shadow != ShadowMode::kNone) {
      f.shadow = hn::Mul(f.shadow, SelfShadow(depth_at, search, s.light_t.x, s.light_t.y, s.light_t.z,
                                              p.height_scale, p.max_layers / 2,
                                              p.self_shadow == ShadowMode::kSoft, p.shadow_softness, in.active));
    }
  }

  HWY_INLINE ExactSearchSettings ExactSettings() const {
    return ExactSearchSettings{p.height_scale, p.exact_step_cap, p.max_layers, p.refine_steps};
  }

  // relief-exact's hit (the exact first hit on the level-0 surface, whatever the pixel's footprint:
  // no LOD) and its self-shadow.
  HWY_INLINE Found FoundExact(const Fragments& in, const Setting& s, const ExactHit& hit) const {
    Found f{hit.u, hit.v, hit.depth, s.light_sample.falloff};
    if (p.self_shadow == ShadowMode::kHard) {
      f.shadow = ExactSelfShadow(p.height_bounds, hit, s.light_t.x, s.light_t.y, s.light_t.z, ExactSettings(),
                                 in.active);
    } else if (p.self_shadow == ShadowMode::kSoft) {
      // Tatarchuk's soft estimate needs the heights along the whole light ray, so it samples them
      // as the other searches do, from the exact hit.
      SearchState search;
      search.u = f.u, search.v = f.v, search.depth = f.hit_depth;
      const DepthSampler<> depth_at(p, HeightMipsOf(p.height, SelectMips(p.height, LodOf(p.height, s.uv))));
      f.shadow = SelfShadow(depth_at, search, s.light_t.x, s.light_t.y, s.light_t.z, p.height_scale,
                            p.max_layers / 2, true, p.shadow_softness, in.active);
    }
    return f;
  }

  // Discard, normal, albedo and Blinn-Phong at the coordinate the technique found.
  HWY_INLINE void Shade(const Fragments& in, const Setting& s, const Found& f, FragmentOutput& out) const {
    const DF df;
    VF shadow = f.shadow;
    if (p.shadow_map.depth) shadow = hn::Mul(shadow, ShadowMapVisibility(p.shadow_map, s.position, s.light_t.z));
    if constexpr (kOffsets || kSearches || kExact) {
      if (p.discard_outside_uv) {
        const VF zero = hn::Zero(df), one = hn::Set(df, 1.0f);
        const MF inside = hn::And(hn::And(hn::Ge(f.u, zero), hn::Le(f.u, one)),
                                  hn::And(hn::Ge(f.v, zero), hn::Le(f.v, one)));
        out.keep = hn::And(out.keep, inside);
      }
    }

    // Textures at the shifted coordinate use the unperturbed derivatives (textureGrad).
    ShadingNormal n;
    Rgba albedo;
    if constexpr (kTechnique == Technique::kBump) {
      n.tangent = BumpNormal(s.uv);
      n.world = FromTangent(s.frame, n.tangent);
      albedo = Albedo(f.u, f.v, s.uv);
    } else if constexpr (kTechnique == Technique::kDisplacement) {
      // Micro-triangles carry the displaced surface's normal (displacement_stage.h): no map.
      n.world = s.frame.n;
      n.tangent = Vec3{hn::Zero(df), hn::Zero(df), hn::Set(df, 1.0f)};
      albedo = Albedo(f.u, f.v, s.uv);
    } else if (p.albedo_normal.level_count > 0 && p.max_anisotropy <= 1 && !p.normal_cube) {
      const RgbaPair maps = SampleTrilinearPair(p.albedo_normal, f.u, f.v, LodOf(p.albedo_normal, s.uv));
      n = InBothFrames(s.frame, DecodeNormal(p, maps.second));
      albedo = WithAlbedoFactor(maps.first);
    } else {
      n = MappedNormal(s.frame, s.uv, s.position, f.u, f.v);
      albedo = Albedo(f.u, f.v, s.uv);
    }
    const Rgba c = p.lighting_space == LightingSpace::kTangentPerVertex
                       ? BlinnPhong(p.light, albedo, n.tangent, s.light_t, s.view_t, shadow)
                       : BlinnPhong(p.light, albedo, n.world, s.light_sample.l, s.view, shadow);
    out.r = c.r, out.g = c.g, out.b = c.b, out.a = c.a;
    if (debug_outputs) out.nx = n.world.x, out.ny = n.world.y, out.nz = n.world.z, out.u = f.u, out.v = f.v;
    if constexpr (kDepthOut) out.depth = DepthOfHit(in, s.position, s.view, s.view_t, f.hit_depth);
  }

  // The albedo texel times glTF's baseColorFactor.
  HWY_INLINE Rgba Albedo(VF u, VF v, const UvFootprint& uv) const {
    if (p.albedo_pairs.level_count > 0 && p.max_anisotropy <= 1) {
      return WithAlbedoFactor(SampleTrilinearVerticalPairs(p.albedo_pairs, u, v, LodOf(p.albedo_pairs, uv)));
    }
    return WithAlbedoFactor(SampleSurfaceTexture(p.albedo, u, v, uv, p.max_anisotropy));
  }
  HWY_INLINE Rgba WithAlbedoFactor(Rgba a) const {
    const DF df;
    if (p.albedo_factor != glm::vec4(1.0f)) {
      a.r = hn::Mul(a.r, hn::Set(df, p.albedo_factor.r)), a.g = hn::Mul(a.g, hn::Set(df, p.albedo_factor.g));
      a.b = hn::Mul(a.b, hn::Set(df, p.albedo_factor.b)), a.a = hn::Mul(a.a, hn::Set(df, p.albedo_factor.a));
    }
    return a;
  }

  // The shading normal in the two frames lighting may happen in.
  struct ShadingNormal {
    Vec3 tangent, world;
  };

  // Normal from the map in whatever space the map is in, in both frames: a tangent-space normal
  // goes to world space by n_world = T n.x + B n.y + N n.z, object and world ones to tangent space
  // by the transposed TBN.
  HWY_INLINE ShadingNormal MappedNormal(const TangentFrame& frame, const UvFootprint& uv, const Vec3& position,
                                        VF u, VF v) const {
    ShadingNormal n;
    if (p.normal_space == NormalSpace::kWorld && p.normal_cube) {
      n.world = CubeNormal(position);
      n.tangent = ToTangent(frame, n.world);
      return n;
    }
    return InBothFrames(frame, p.normal.format == TexelFormat::kRg8
                                   ? DecodeNormalRg(p, SampleRgTrilinear(p.normal, u, v, LodOf(p.normal, uv)))
                                   : DecodeNormal(p, SampleSurfaceTexture(p.normal, u, v, uv, p.max_anisotropy)));
  }

  // A decoded map normal, in the map's space, in both frames.
  HWY_INLINE ShadingNormal InBothFrames(const TangentFrame& frame, const Vec3& decoded) const {
    ShadingNormal n;
    if (p.normal_space == NormalSpace::kTangent) {
      n.tangent = decoded;
      n.world = FromTangent(frame, decoded);
      return n;
    }
    n.world = decoded;
    if (p.normal_space == NormalSpace::kObject) {
      const glm::mat3& m = p.object_to_world;
      n.world = Normalize(Add(Add(Scale(Splat(m[0]), decoded.x), Scale(Splat(m[1]), decoded.y)),
                              Scale(Splat(m[2]), decoded.z)));
    }
    n.tangent = ToTangent(frame, n.world);
    return n;
  }

  // World normal from the cube map in the direction of `position` from the object's origin, trilinear
  // with the LOD of that direction's quad derivatives. Stored as c * 2 - 1 in all three channels.
  HWY_INLINE Vec3 CubeNormal(const Vec3& position) const {
    const DF df;
    const Vec3 d = Normalize(Sub(position, Splat(p.cube_centre)));
    const CubeMapView& cube = *p.normal_cube;
    const Rgba c = SampleCubeTrilinear(cube, d.x, d.y, d.z, CubeLod(cube, d.x, d.y, d.z));
    const VF two = hn::Set(df, 2.0f), one = hn::Set(df, 1.0f);
    return Normalize(Vec3{hn::MulSub(c.r, two, one), hn::MulSub(c.g, two, one), hn::MulSub(c.b, two, one)});
  }

  // Blinn 1978 in tangent space: n = normalize(-s dh/du, -s dh/dv, 1), the height's gradient by
  // central differences one level-0 texel apart, s = height scale * bump strength (UV units).
  HWY_INLINE Vec3 BumpNormal(const UvFootprint& uv) const {
    const DF df;
    const DepthSampler<> depth_at(p, HeightMipsOf(p.height, SelectMips(p.height, LodOf(p.height, uv))));
    const float du = 1.0f / p.height.level_widthf[0], dv = 1.0f / p.height.level_heightf[0];
    const VF u = BoundedCoordinate(uv.u), v = BoundedCoordinate(uv.v);
    // depth = 1 - height: the height gradient is minus the depth gradient.
    const VF dh_du = hn::Mul(hn::Sub(depth_at(hn::Sub(u, hn::Set(df, du)), v),
                                     depth_at(hn::Add(u, hn::Set(df, du)), v)), hn::Set(df, 0.5f / du));
    const VF dh_dv = hn::Mul(hn::Sub(depth_at(u, hn::Sub(v, hn::Set(df, dv))),
                                     depth_at(u, hn::Add(v, hn::Set(df, dv)))), hn::Set(df, 0.5f / dv));
    const VF s = hn::Set(df, -p.height_scale * p.bump_strength);
    return Normalize(Vec3{hn::Mul(s, dh_du), hn::Mul(s, dh_dv), hn::Set(df, 1.0f)});
  }

  // Window depth of the point the search found: hit_depth * scale below the polygon along -view
  // (1 UV unit = 1 world unit, as on the built-in scenes).
  HWY_INLINE VF DepthOfHit(const Fragments& in, const Vec3& position, const Vec3& view, const Vec3& view_t,
                           VF hit_depth) const {
    const DF df;
    const VF t = hn::Div(hn::Mul(hit_depth, hn::Set(df, p.height_scale)), hn::Max(view_t.z, hn::Set(df, kMinViewZ)));
    const Vec3 hit = Sub(position, Scale(view, t));
    const glm::mat4& m = p.view_projection;
    const VF z = hn::MulAdd(hn::Set(df, m[0][2]), hit.x, hn::MulAdd(hn::Set(df, m[1][2]), hit.y,
                 hn::MulAdd(hn::Set(df, m[2][2]), hit.z, hn::Set(df, m[3][2]))));
    const VF w = hn::MulAdd(hn::Set(df, m[0][3]), hit.x, hn::MulAdd(hn::Set(df, m[1][3]), hit.y,
                 hn::MulAdd(hn::Set(df, m[2][3]), hit.z, hn::Set(df, m[3][3]))));
    const VF depth = hn::MulAdd(hn::Div(z, w), hn::Set(df, 0.5f), hn::Set(df, 0.5f));
    return hn::IfThenElse(in.active, depth, in.depth);
  }

  const SurfaceParams& p;
  const bool debug_outputs;
};

#endif  // HWY_TARGET != HWY_SCALAR

}  // namespace HWY_NAMESPACE
}  // namespace knurl
HWY_AFTER_NAMESPACE();

#endif  // include guard
