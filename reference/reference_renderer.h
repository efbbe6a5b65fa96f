// The exact reference image of a scene: every pixel ray-marched against the true displaced height
// field (height_field_march.h) — the surface the `displacement` technique tessellates, base point +
// smooth normal * (height * scale + bias) with the height map's level 0, bilinear — in the camera
// of the rasterized techniques (scene_camera.h: the same pixel centres, near and far planes) and
// with their shading: Blinn-Phong with the scene's light and constants and the albedo at the hit
// uv, but lit with the normal of the true displaced surface (central differences of S(uv) one
// level-0 height texel apart) instead of the normal map, since that normal is what the map
// approximates. Colour is the mean of samples x samples stratified rays per pixel (level-0
// textures: the supersampling is the filter); the AOVs (depth, normal, uv) and the per-pixel uv and
// object index come from the ray through the pixel centre, as the rasterizer evaluates them.
//
// Supported objects: displaced planar patches (one or several per object, traced as their union),
// UV spheres and tori (base_surfaces.h), and objects that the scene draws with `texture` (plain,
// undisplaced meshes such as cobblestone-floor's box, traced as triangles). Anything else — loaded
// curved meshes — is refused with an std::invalid_argument naming the object. No shadow map and no height-field self-shadowing.
#pragma once

#include <functional>
#include <glm/glm.hpp>
#include <vector>

#include "rasterizer/renderer.h"
#include "rasterizer/resolve.h"
#include "scenes/scene.h"

namespace knurl {

struct ReferenceSettings {
  OutputChannel output = OutputChannel::kColor;
  int samples = 3;            // per side: samples^2 rays per pixel, on a regular (stratified) grid
  float step_texels = 0.25f;  // march step: at most this many level-0 height texels of uv motion
  int frame = 0;              // turntable frame
  int width = 0, height = 0;  // 0: the scene's
};

struct ReferenceImage {
  int width = 0, height = 0;
  std::vector<float> rgba;    // 4 floats per pixel, row 0 = top: linear colour or the AOV
  std::vector<glm::vec2> uv;  // the centre ray's exact uv (0 where it misses)
  std::vector<float> depth;   // its window depth (OpenGL: z_ndc / 2 + 1/2), 1 where it misses
  std::vector<int> object;    // index into scene.objects of what it hit, -1 for the background
  std::vector<glm::vec2> object_texels;  // per object: texels per uv unit (height map, else albedo)
};

// Called after each finished row, from one thread at a time, with rows done and total.
using ReferenceProgress = std::function<void(int done, int total)>;

// Throws std::invalid_argument for unsupported objects or settings. Runs on the current oneTBB
// arena (its thread count).
ReferenceImage RenderReference(const Scene& scene, const ReferenceSettings& settings,
                               const ReferenceProgress& progress = {});

// RGBA8 of the image as the rasterizer resolves its frames (resolve.h): UNORM of the linear value,
// or of its sRGB encoding.
std::vector<uint8_t> ReferenceRgba8(const ReferenceImage& image, Encoding8 encoding);

}  // namespace knurl
