// Scene file reader: JSON text -> checked nlohmann::json -> Scene. A Node is one JSON value with
// the key path that leads to it, so every check can say where it failed; each section of the
// format has one Read* function that lists the keys it accepts.
#include "scenes/scene_file.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <initializer_list>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include "rasterizer/raster_limits.h"
#include "scenes/bench_spec.h"
#include "scenes/loaders/image_loader.h"
#include "scenes/mesh_file.h"
#include "scenes/procedural_materials.h"
#include "scenes/shapes.h"

namespace knurl {
namespace {

using Json = nlohmann::json;

// Upper bounds that only catch typos (a size of 1e9); the renderer itself has no such limits.
constexpr float kMaxExtent = 1e4f;       // shape sizes, translations
constexpr float kMaxUvRepeat = 1e3f;     // texture repeats per shape
constexpr int kMaxShapeSegments = 4096;  // 4096^2 quads is already 33M triangles
constexpr int kMaxProceduralSize = 4096;
constexpr int kMaxFrameCount = 1000000;

std::string FormatNumber(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// A value as an error message shows it: scalars as written, containers by kind.
std::string Describe(const Json& value) {
  switch (value.type()) {
    case Json::value_t::object:
      return "an object";
    case Json::value_t::array:
      return "an array of " + std::to_string(value.size());
    default: {
      std::string text = value.dump();
      constexpr size_t kMaxShown = 40;
      if (text.size() > kMaxShown) text = text.substr(0, kMaxShown - 3) + "...";
      return text;
    }
  }
}

// Appends `name` to a list of choices written "a|b|c".
void AppendChoice(std::string& list, std::string_view name) {
  if (!list.empty()) list += '|';
  list += name;
}

std::string JoinNames(std::initializer_list<const char*> names) {
  std::string out;
  for (const char* name : names) AppendChoice(out, name);
  return out;
}

std::string LowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// What the whole file shares: its name for messages, its folder for relative paths, and the
// procedural textures already generated (albedo, height and normal of one set are made once).
struct Context {
  std::string file;
  std::filesystem::path folder;
  std::map<std::tuple<std::string, int, uint32_t, int, float>, ProceduralMaps> procedural;
};

class Node {
 public:
  Node(const Context& context, const Json& json, std::string path)
      : context_(&context), json_(&json), path_(std::move(path)) {}

  const Json& json() const { return *json_; }
  const std::string& path() const { return path_; }

  [[noreturn]] void Fail(const std::string& message) const {
    throw std::runtime_error("scene '" + context_->file +
                             "': " + (path_.empty() ? "" : path_ + ": ") + message);
  }
  [[noreturn]] void Expected(const std::string& what) const {
    Fail("expected " + what + ", got " + Describe(*json_));
  }

  // An object whose keys are all in `keys`.
  void ExpectObject(std::initializer_list<const char*> keys) const {
    if (!json_->is_object()) Expected("an object");
    for (const auto& item : json_->items()) {
      const bool known =
          std::any_of(keys.begin(), keys.end(), [&](const char* k) { return item.key() == k; });
      if (!known) Child(item.key()).Fail("unknown key, expected one of: " + JoinNames(keys));
    }
  }

  std::optional<Node> Find(const char* key) const {
    const auto it = json_->find(key);
    if (it == json_->end()) return std::nullopt;
    return Child(key);
  }
  Node Required(const char* key, const std::string& what) const {
    if (!json_->contains(key)) Node(*context_, *json_, Join(key)).Fail("missing, expected " + what);
    return Child(key);
  }
  Node Child(const std::string& key) const { return Node(*context_, json_->at(key), Join(key)); }
  Node Element(size_t i) const {
    return Node(*context_, json_->at(i), path_ + "[" + std::to_string(i) + "]");
  }

  size_t ArraySize(size_t min, size_t max, const std::string& of) const {
    const std::string count =
        min == max ? std::to_string(min) : std::to_string(min) + " to " + std::to_string(max);
    if (!json_->is_array() || json_->size() < min || json_->size() > max)
      Expected("an array of " + count + " " + of);
    return json_->size();
  }

  // A number in [lo, hi], or in (lo, hi] when `open_below`.
  float Number(float lo, float hi, bool open_below = false) const {
    std::string range(1, open_below ? '(' : '[');
    range += FormatNumber(lo) + ", " + FormatNumber(hi) + "]";
    if (!json_->is_number()) Expected("a number in " + range);
    const double v = json_->get<double>();
    if (!(open_below ? v > lo : v >= lo) || !(v <= hi)) Expected("a number in " + range);
    return static_cast<float>(v);
  }
  int Integer(int lo, int hi) const {
    const std::string what = "an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
    if (!json_->is_number_integer()) Expected(what);
    const int64_t v = json_->get<int64_t>();
    if (v < lo || v > hi) Expected(what);
    return static_cast<int>(v);
  }
  bool Bool() const {
    if (!json_->is_boolean()) Expected("true or false");
    return json_->get<bool>();
  }
  std::string String() const {
    if (!json_->is_string()) Expected("a string");
    return json_->get<std::string>();
  }
  glm::vec3 Vec3(float lo = -kMaxExtent, float hi = kMaxExtent) const {
    const std::string what =
        "[x, y, z] with numbers in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]";
    if (!json_->is_array() || json_->size() != 3) Expected(what);
    glm::vec3 v;
    for (int i = 0; i < 3; ++i) {
      const Json& c = (*json_)[static_cast<size_t>(i)];
      if (!c.is_number() || !(c.get<double>() >= lo && c.get<double>() <= hi)) Expected(what);
      v[i] = c.get<float>();
    }
    return v;
  }
  glm::vec3 Direction() const {
    const glm::vec3 v = Vec3();
    if (glm::length(v) < 1e-6f) Expected("a direction [x, y, z], not the zero vector");
    return glm::normalize(v);
  }
  template <class T>
  T Choice(const std::string& what,
           std::initializer_list<std::pair<const char*, T>> choices) const {
    std::string names;
    for (const auto& [name, value] : choices) {
      if (json_->is_string() && json_->get<std::string>() == name) return value;
      AppendChoice(names, name);
    }
    Expected(what + " (" + names + ")");
  }
  Technique TechniqueName() const {
    std::string names;
    for (const TechniqueInfo& info : AllTechniques()) AppendChoice(names, info.name);
    const std::optional<Technique> t =
        json_->is_string() ? ParseTechnique(json_->get<std::string>()) : std::nullopt;
    if (!t) Expected("a technique (" + names + ")");
    return *t;
  }

  // A file named by this string value, relative to the scene file's folder.
  std::string FilePath() const {
    const std::filesystem::path p(String());
    if (p.empty()) Expected("a file path");
    return (p.is_absolute() ? p : context_->folder / p).lexically_normal().string();
  }

 private:
  std::string Join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  const Context* context_;
  const Json* json_;
  std::string path_;
};

// Reads `key` of `node` into `out` with `read` when present.
template <class T, class Read>
void ReadIf(const Node& node, const char* key, T& out, Read read) {
  if (const auto child = node.Find(key)) out = read(*child);
}

// ---------------------------------------------------------------------------------------------
// Parsing

Json ParseJson(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error("scene '" + path + "': cannot open the file" +
                             (std::filesystem::exists(path) ? "" : " (it does not exist)"));
  }
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // Duplicate keys: nlohmann keeps the last one silently; a scene file must not say two things.
  std::vector<std::set<std::string>> open_objects;
  const auto check_keys = [&](int, Json::parse_event_t event, Json& parsed) {
    if (event == Json::parse_event_t::object_start) {
      open_objects.emplace_back();
    } else if (event == Json::parse_event_t::object_end) {
      open_objects.pop_back();
    } else if (event == Json::parse_event_t::key &&
               !open_objects.back().insert(parsed.get<std::string>()).second) {
      throw std::runtime_error("scene '" + path + "': key \"" + parsed.get<std::string>() +
                               "\" appears twice in one object");
    }
    return true;
  };
  try {
    return Json::parse(text, check_keys);
  } catch (const Json::parse_error& e) {
    // "[json.exception.parse_error.101] parse error at line 3, column 5: ..." -> "at line 3, ...".
    std::string message = e.what();
    const std::string marker = "parse error ";
    const size_t at = message.find(marker);
    if (at != std::string::npos) message = message.substr(at + marker.size());
    throw std::runtime_error("scene '" + path + "': invalid JSON " + message);
  } catch (const Json::exception& e) {
    // A number beyond double's range is out_of_range, not a parse error:
    // "[json.exception.out_of_range.406] number overflow parsing '1e309'" -> "number overflow ...".
    std::string message = e.what();
    const size_t id_end = message.find("] ");
    if (id_end != std::string::npos) message = message.substr(id_end + 2);
    throw std::runtime_error("scene '" + path + "': invalid JSON: " + message);
  }
}

// ---------------------------------------------------------------------------------------------
// Sections

CameraSettings ReadCamera(const Node& node) {
  node.ExpectObject({"eye", "target", "up", "fov", "near", "far"});
  CameraSettings c;
  c.eye = node.Required("eye", "[x, y, z]").Vec3();
  c.target = node.Required("target", "[x, y, z]").Vec3();
  if (glm::length(c.eye - c.target) < 1e-6f)
    node.Child("target").Expected("a point other than the eye");
  ReadIf(node, "up", c.up, [](const Node& n) { return n.Direction(); });
  if (glm::length(glm::cross(c.up, glm::normalize(c.target - c.eye))) < 1e-4f) {
    node.Child("up").Expected("a direction not parallel to the view direction");
  }
  ReadIf(node, "fov", c.fov_y_degrees, [](const Node& n) { return n.Number(1.0f, 179.0f); });
  ReadIf(node, "near", c.near_plane,
         [](const Node& n) { return n.Number(0.0f, kMaxExtent, true); });
  ReadIf(node, "far", c.far_plane, [](const Node& n) { return n.Number(0.0f, 1e6f, true); });
  if (c.far_plane <= c.near_plane) {
    (node.Find("far") ? node.Child("far") : node.Child("near"))
        .Fail("expected far (" + FormatNumber(c.far_plane) + ") beyond near (" +
              FormatNumber(c.near_plane) + ")");
  }
  return c;
}

Lighting ReadLight(const Node& node) {
  node.ExpectObject({"type", "direction", "position", "target", "intensity", "range", "inner_cone", "outer_cone",
                     "color", "ambient", "specular", "shininess"});
  Lighting light;
  ReadIf(node, "type", light.type, [](const Node& n) {
    return n.Choice<LightType>("a light type", {{"directional", LightType::kDirectional},
                                               {"point", LightType::kPoint},
                                               {"spot", LightType::kSpot}});
  });
  ReadIf(node, "direction", light.direction, [](const Node& n) { return n.Direction(); });
  ReadIf(node, "position", light.position, [](const Node& n) { return n.Vec3(); });
  ReadIf(node, "intensity", light.intensity, [](const Node& n) { return n.Number(0.0f, 1e9f); });
  ReadIf(node, "range", light.range, [](const Node& n) { return n.Number(0.0f, 1e9f); });
  ReadIf(node, "inner_cone", light.inner_cone_degrees, [](const Node& n) { return n.Number(0.0f, 89.0f); });
  ReadIf(node, "outer_cone", light.outer_cone_degrees, [](const Node& n) { return n.Number(0.0f, 89.0f); });
  if (light.inner_cone_degrees > light.outer_cone_degrees) {
    node.Child(node.Find("inner_cone") ? "inner_cone" : "outer_cone").Expected("inner_cone <= outer_cone");
  }
  if (const auto target = node.Find("target")) {
    const glm::vec3 aim = target->Vec3() - light.position;
    if (glm::length(aim) < 1e-6f) target->Expected("a point other than the light's position");
    light.spot_axis = glm::normalize(aim);
  }
  ReadIf(node, "color", light.color, [](const Node& n) { return n.Vec3(0.0f, 100.0f); });
  ReadIf(node, "ambient", light.ambient, [](const Node& n) { return n.Number(0.0f, 1.0f); });
  ReadIf(node, "specular", light.specular, [](const Node& n) { return n.Number(0.0f, 100.0f); });
  ReadIf(node, "shininess", light.shininess, [](const Node& n) {
    // The shader raises n.h to the power by repeated squaring (surface_shading-inl.h).
    const int k = n.Integer(1, 256);
    if ((k & (k - 1)) != 0) n.Expected("a power of two from 1 to 256");
    return static_cast<float>(k);
  });
  return light;
}

enum class MapKind { kAlbedo, kNormal, kHeight };

std::shared_ptr<const Texture> ReadProceduralMap(const Node& node, Context& context, MapKind kind,
                                                 float height_scale) {
  node.ExpectObject({"procedural", "size", "seed", "stones_per_side"});
  const std::string name =
      node.Required("procedural", "brick|cobblestone")
          .Choice<std::string>("a procedural texture",
                               {{"brick", "brick"}, {"cobblestone", "cobblestone"}});
  const bool brick = name == "brick";
  int size = 1024;
  uint32_t seed = 0;
  int stones = brick ? 0 : 8;
  ReadIf(node, "size", size, [&](const Node& n) {
    // Bricks: bench-spec's 4 x 8 bricks and 8-texel noise cells must divide the size, and 256
    // texels keep a brick row (size / 8) taller than its 16-texel mortar and bevels.
    const int s = n.Integer(brick ? 256 : 16, kMaxProceduralSize);
    if (brick && s % 8 != 0)
      n.Expected("a multiple of 8 from 256 to " + std::to_string(kMaxProceduralSize));
    return s;
  });
  ReadIf(node, "seed", seed,
         [](const Node& n) { return static_cast<uint32_t>(n.Integer(0, 1 << 30)); });
  if (const auto n = node.Find("stones_per_side")) {
    if (brick) n->Fail("only cobblestone textures have stones_per_side");
    stones = n->Integer(1, std::max(1, size / 8));  // at least 8 texels across a stone
  }
  const auto key = std::make_tuple(name, size, seed, stones, height_scale);
  auto found = context.procedural.find(key);
  if (found == context.procedural.end()) {
    // bench-spec's own textures, normals baked for its height scale (3.5): already in memory.
    const bool bench_wall = brick && size == bench_spec::kTextureSize && seed == 0 &&
                            height_scale == static_cast<float>(bench_spec::kHeightScale);
    const ProceduralMaps maps = bench_wall ? BenchBrickMaps()
                                : brick    ? BrickMaps(size, seed, height_scale)
                                           : CobblestoneMaps(size, seed, stones, height_scale);
    found = context.procedural.emplace(key, maps).first;
  }
  switch (kind) {
    case MapKind::kAlbedo:
      return found->second.albedo;
    case MapKind::kNormal:
      return found->second.normal;
    case MapKind::kHeight:
      break;
  }
  return found->second.height;
}

std::shared_ptr<const Texture> ReadMap(const Node& node, Context& context, MapKind kind,
                                       float height_scale) {
  if (node.json().is_object()) return ReadProceduralMap(node, context, kind, height_scale);
  if (!node.json().is_string())
    node.Expected("an image file path or {\"procedural\": \"brick\"|\"cobblestone\"}");
  const std::string path = node.FilePath();
  try {
    switch (kind) {
      case MapKind::kAlbedo:
        return std::make_shared<Texture>(LoadTexture(path, ColorSpace::kSrgb, WrapMode::kRepeat));
      case MapKind::kNormal:
        return std::make_shared<Texture>(LoadTexture(path, ColorSpace::kLinear, WrapMode::kRepeat));
      case MapKind::kHeight:
        break;
    }
    return std::make_shared<Texture>(LoadTexture(path, ColorSpace::kLinear, WrapMode::kRepeat, 1));
  } catch (const std::exception& e) {
    node.Fail(e.what());
  }
}

Material ReadMaterial(const Node& node, Context& context) {
  node.ExpectObject({"albedo", "normal", "height", "normal_space", "normal_green", "normal_format",
                     "height_convention", "height_scale", "height_bias", "bump_strength",
                     "min_layers", "max_layers", "refine_steps", "self_shadow", "shadow_softness",
                     "discard_outside_uv", "depth_out"});
  Material m;
  SurfaceParams& p = m.params;
  // The same ranges as the command-line flags (app/scene_options.cpp).
  ReadIf(node, "normal_space", p.normal_space, [](const Node& n) {
    return n.Choice<NormalSpace>("a normal space", {{"tangent", NormalSpace::kTangent},
                                                    {"object", NormalSpace::kObject},
                                                    {"world", NormalSpace::kWorld}});
  });
  ReadIf(node, "normal_green", p.normal_green_down, [](const Node& n) {
    return n.Choice<bool>("a green convention: up = OpenGL, down = DirectX",
                          {{"up", false}, {"down", true}});
  });
  ReadIf(node, "normal_format", p.normal_two_channel, [](const Node& n) {
    return n.Choice<bool>("a normal format", {{"rgb", false}, {"rg", true}});
  });
  ReadIf(node, "height_convention", p.height_convention, [](const Node& n) {
    return n.Choice<HeightConvention>(
        "a height convention: height = bright is high, depth = bright is deep",
        {{"height", HeightConvention::kHeight}, {"depth", HeightConvention::kDepth}});
  });
  ReadIf(node, "height_scale", p.height_scale, [](const Node& n) { return n.Number(0.0f, 1.0f); });
  p.height_bias = -0.5f * p.height_scale;
  ReadIf(node, "height_bias", p.height_bias, [](const Node& n) { return n.Number(-1.0f, 1.0f); });
  ReadIf(node, "bump_strength", p.bump_strength,
         [](const Node& n) { return n.Number(0.0f, 100.0f); });
  ReadIf(node, "min_layers", p.min_layers, [](const Node& n) { return n.Integer(1, 512); });
  ReadIf(node, "max_layers", p.max_layers, [](const Node& n) { return n.Integer(1, 512); });
  if (p.min_layers > p.max_layers) {
    node.Child(node.Find("min_layers") ? "min_layers" : "max_layers")
        .Fail("expected min_layers (" + std::to_string(p.min_layers) + ") at most max_layers (" +
              std::to_string(p.max_layers) + ")");
  }
  ReadIf(node, "refine_steps", p.refine_steps, [](const Node& n) { return n.Integer(0, 32); });
  ReadIf(node, "self_shadow", p.self_shadow, [](const Node& n) {
    return n.Choice<ShadowMode>(
        "a self-shadow mode",
        {{"none", ShadowMode::kNone}, {"hard", ShadowMode::kHard}, {"soft", ShadowMode::kSoft}});
  });
  ReadIf(node, "shadow_softness", p.shadow_softness,
         [](const Node& n) { return n.Number(0.0f, 1000.0f); });
  ReadIf(node, "discard_outside_uv", p.discard_outside_uv, [](const Node& n) { return n.Bool(); });
  ReadIf(node, "depth_out", p.write_depth, [](const Node& n) { return n.Bool(); });
  // Maps last: procedural normal maps are baked for the height scale read above.
  const auto map = [&](const char* key, MapKind kind) {
    const auto n = node.Find(key);
    return n ? ReadMap(*n, context, kind, p.height_scale) : nullptr;
  };
  m.albedo = map("albedo", MapKind::kAlbedo);
  m.normal = map("normal", MapKind::kNormal);
  // "normal_format": "rg" keeps only R and G in memory (2 bytes per texel), image or procedural.
  if (p.normal_two_channel && m.normal) m.normal = std::make_shared<Texture>(ToRg8(*m.normal));
  m.height = map("height", MapKind::kHeight);
  return m;
}

Mesh ReadShape(const Node& node) {
  const bool short_form = node.json().is_string();
  if (!short_form && !node.json().is_object())
    node.Expected("a shape name or {\"type\": NAME, ...}");
  const Node type = short_form ? node : node.Required("type", "a shape name");
  const std::string name =
      type.Choice<std::string>("a shape", {{"quad", "quad"},
                                           {"cube", "cube"},
                                           {"sphere", "sphere"},
                                           {"torus", "torus"},
                                           {"mirrored-quad", "mirrored-quad"}});
  const auto keys = [&](std::initializer_list<const char*> allowed) {
    if (!short_form) node.ExpectObject(allowed);
  };
  const auto number = [&](const char* key, float fallback, float hi = kMaxExtent) {
    const auto n = short_form ? std::nullopt : node.Find(key);
    return n ? n->Number(0.0f, hi, true) : fallback;
  };
  const auto integer = [&](const char* key, int fallback, int lo) {
    const auto n = short_form ? std::nullopt : node.Find(key);
    return n ? n->Integer(lo, kMaxShapeSegments) : fallback;
  };
  const auto repeat2 = [&](glm::vec2 fallback) {
    const auto n = short_form ? std::nullopt : node.Find("uv_repeat");
    if (!n) return fallback;
    n->ArraySize(2, 2, "numbers [u, v] in (0, " + FormatNumber(kMaxUvRepeat) + "]");
    return glm::vec2(n->Element(0).Number(0.0f, kMaxUvRepeat, true),
                     n->Element(1).Number(0.0f, kMaxUvRepeat, true));
  };
  if (name == "quad") {
    keys({"type", "size", "uv_repeat", "cells"});
    return MakeQuad(number("size", 2.0f), number("uv_repeat", 1.0f, kMaxUvRepeat),
                    integer("cells", 1, 1));
  }
  if (name == "cube") {
    keys({"type", "size", "uv_repeat"});
    return MakeCube(number("size", 1.0f), number("uv_repeat", 1.0f, kMaxUvRepeat));
  }
  if (name == "sphere") {
    keys({"type", "radius", "segments", "rings", "uv_repeat"});
    return MakeUvSphere(number("radius", 1.0f), integer("segments", 96, 3), integer("rings", 48, 2),
                        repeat2({4.0f, 2.0f}));
  }
  if (name == "torus") {
    keys({"type", "major_radius", "minor_radius", "segments", "sides", "uv_repeat"});
    const float major = number("major_radius", 1.0f);
    const float minor = number("minor_radius", 0.35f);
    if (minor >= major)
      node.Child("minor_radius").Expected("a minor radius below the major radius");
    return MakeTorus(major, minor, integer("segments", 96, 3), integer("sides", 48, 3),
                     repeat2({4.0f, 1.0f}));
  }
  keys({"type", "size"});
  return MakeMirroredQuad(number("size", 2.0f));
}

// A mesh file's meshes with the textures its own materials bring (scenes/mesh_file.h).
std::vector<FileMesh> ReadMeshFile(const Node& node) {
  const std::string path = node.FilePath();
  if (!IsMeshFilePath(path)) node.Expected("an .obj, .gltf or .glb file");
  try {
    return LoadMeshFile(path);
  } catch (const std::exception& e) {
    node.Fail(e.what());
  }
}

// model = translate * rotate[last] * ... * rotate[0] * scale: scale first, then the rotations in
// the order written, then the translation.
glm::mat4 ReadTransform(const Node& node) {
  node.ExpectObject({"translate", "rotate", "scale"});
  glm::mat4 model(1.0f);
  if (const auto t = node.Find("translate")) model = glm::translate(model, t->Vec3());
  if (const auto r = node.Find("rotate")) {
    const auto rotation = [](const Node& n) {
      n.ExpectObject({"axis", "degrees"});
      const glm::vec3 axis = n.Required("axis", "a direction [x, y, z]").Direction();
      const float degrees = n.Required("degrees", "a number of degrees").Number(-3600.0f, 3600.0f);
      return glm::rotate(glm::mat4(1.0f), glm::radians(degrees), axis);
    };
    glm::mat4 rotate(1.0f);
    if (r->json().is_array()) {
      for (size_t i = 0; i < r->json().size(); ++i) rotate = rotation(r->Element(i)) * rotate;
    } else {
      rotate = rotation(*r);
    }
    model = model * rotate;
  }
  if (const auto s = node.Find("scale")) {
    // Positive only: a mirroring scale would flip the winding and cull the front faces.
    const std::string what = "a positive number or [x, y, z] of positive numbers";
    glm::vec3 scale;
    if (s->json().is_number()) {
      scale = glm::vec3(s->Number(0.0f, kMaxExtent, true));
    } else {
      if (!s->json().is_array() || s->json().size() != 3) s->Expected(what);
      for (int i = 0; i < 3; ++i)
        scale[i] = s->Element(static_cast<size_t>(i)).Number(0.0f, kMaxExtent, true);
    }
    model = glm::scale(model, scale);
  }
  return model;
}

DisplacementSettings ReadDisplacement(const Node& node) {
  node.ExpectObject({"dice_rate", "uniform_level", "max_level", "height_lod", "normals"});
  DisplacementSettings d;
  ReadIf(node, "dice_rate", d.dice_rate, [](const Node& n) { return n.Number(0.25f, 64.0f); });
  if (const auto level = node.Find("uniform_level")) {
    if (node.Find("dice_rate"))
      level->Fail("give either dice_rate (adaptive) or uniform_level, not both");
    d.uniform = true;
    d.uniform_level = level->Integer(1, 64);
  }
  ReadIf(node, "max_level", d.max_level, [](const Node& n) { return n.Integer(1, 64); });
  // A fixed mip, or "micro-edge": each point prefiltered to its micro-edge (DisplacementSettings).
  ReadIf(node, "height_lod", d.height_lod, [](const Node& n) {
    return n.json().is_string() ? n.Choice<float>("a height mip", {{"micro-edge", -1.0f}}) : n.Number(0.0f, 16.0f);
  });
  ReadIf(node, "normals", d.normals, [](const Node& n) {
    return n.Choice<DisplacementNormals>("a displacement normal source",
                                         {{"normal-map", DisplacementNormals::kNormalMap},
                                          {"surface", DisplacementNormals::kSurface}});
  });
  return d;
}

// One entry of "objects": one SceneObject, or one per mesh of a glTF file.
std::vector<SceneObject> ReadObject(const Node& node, Context& context,
                                    const std::map<std::string, Material>& materials) {
  node.ExpectObject(
      {"name", "shape", "mesh", "transform", "material", "technique", "displacement"});
  const auto shape = node.Find("shape");
  const auto mesh = node.Find("mesh");
  if (!shape && !mesh) node.Fail("missing a 'shape' (built-in) or a 'mesh' (.obj/.gltf/.glb file)");
  if (shape && mesh) node.Child("mesh").Fail("give either 'shape' or 'mesh', not both");
  SceneObject base;
  base.name = node.path();
  ReadIf(node, "name", base.name, [](const Node& n) { return n.String(); });
  ReadIf(node, "transform", base.model, [](const Node& n) { return ReadTransform(n); });
  if (const auto m = node.Find("material")) {
    if (m->json().is_string()) {
      const auto found = materials.find(m->String());
      if (found == materials.end()) {
        std::string names;
        for (const auto& [name, unused] : materials) AppendChoice(names, name);
        m->Expected("the name of a material in \"materials\"" +
                    (names.empty() ? " (there are none)" : " (" + names + ")"));
      }
      base.material = found->second;
    } else {
      base.material = ReadMaterial(*m, context);
    }
  }
  if (const auto t = node.Find("technique")) base.technique = t->TechniqueName();
  ReadIf(node, "displacement", base.displacement,
         [](const Node& n) { return ReadDisplacement(n); });
  base.displacement.scale = base.material.params.height_scale;

  std::vector<SceneObject> out;
  if (shape) {
    base.mesh = std::make_shared<Mesh>(ReadShape(*shape));
    out.push_back(std::move(base));
    return out;
  }
  const std::vector<FileMesh> meshes = ReadMeshFile(*mesh);
  for (size_t i = 0; i < meshes.size(); ++i) {
    SceneObject object = base;
    if (meshes.size() > 1) object.name += '/' + std::to_string(i);
    object.mesh = meshes[i].mesh;
    // The file's own textures fill in what the scene's material leaves out.
    if (!object.material.albedo) object.material.albedo = meshes[i].albedo;
    if (!object.material.normal) object.material.normal = meshes[i].normal;
    ApplyFileMaterial(meshes[i], object.material.params);
    out.push_back(std::move(object));
  }
  return out;
}

Turntable ReadAnimation(const Node& node) {
  node.ExpectObject({"turntable"});
  Turntable t;
  if (const auto table = node.Find("turntable")) {
    table->ExpectObject({"frame_count", "axis"});
    t.enabled = true;
    ReadIf(*table, "frame_count", t.frame_count,
           [](const Node& n) { return n.Integer(1, kMaxFrameCount); });
    ReadIf(*table, "axis", t.axis, [](const Node& n) { return n.Direction(); });
  }
  return t;
}

// `true` / `false`, or an object: enabled (default true), map_size, filter.
ShadowSettings ReadShadows(const Node& node) {
  ShadowSettings shadows;
  if (node.json().is_boolean()) {
    shadows.enabled = node.Bool();
    return shadows;
  }
  if (!node.json().is_object()) node.Expected("true, false or an object with enabled, map_size, filter");
  node.ExpectObject({"enabled", "map_size", "filter"});
  shadows.enabled = true;
  ReadIf(node, "enabled", shadows.enabled, [](const Node& n) { return n.Bool(); });
  ReadIf(node, "map_size", shadows.map_size, [](const Node& n) { return n.Integer(64, 8192); });
  ReadIf(node, "filter", shadows.filter, [](const Node& n) { return n.Integer(0, 4); });
  return shadows;
}

Scene ReadScene(const Node& root, Context& context) {
  root.ExpectObject({"name", "description", "resolution", "background", "technique", "camera",
                     "light", "materials", "objects", "animation", "shadows"});
  Scene s;
  s.name = std::filesystem::path(context.file).stem().string();
  s.description = "scene file " + context.file;
  ReadIf(root, "name", s.name, [](const Node& n) { return n.String(); });
  ReadIf(root, "description", s.description, [](const Node& n) { return n.String(); });
  if (const auto r = root.Find("resolution")) {
    r->ArraySize(2, 2, "integers [width, height]");
    s.width = r->Element(0).Integer(1, kMaxViewportSize);
    s.height = r->Element(1).Integer(1, kMaxViewportSize);
  }
  if (const auto b = root.Find("background")) {
    const size_t n = b->ArraySize(3, 4, "numbers [r, g, b] or [r, g, b, a] in [0, 1]");
    for (size_t i = 0; i < n; ++i)
      s.clear_color[static_cast<int>(i)] = b->Element(i).Number(0.0f, 1.0f);
  }
  ReadIf(root, "technique", s.technique, [](const Node& n) { return n.TechniqueName(); });
  s.camera = ReadCamera(root.Required("camera", "an object with eye and target"));
  ReadIf(root, "light", s.light, [](const Node& n) { return ReadLight(n); });

  std::map<std::string, Material> materials;
  if (const auto m = root.Find("materials")) {
    if (!m->json().is_object()) m->Expected("an object of named materials");
    for (const auto& item : m->json().items())
      materials[item.key()] = ReadMaterial(m->Child(item.key()), context);
  }
  const Node objects = root.Required("objects", "an array of objects");
  const size_t count = objects.ArraySize(1, 100000, "objects");
  for (size_t i = 0; i < count; ++i) {
    for (SceneObject& object : ReadObject(objects.Element(i), context, materials)) {
      s.objects.push_back(std::move(object));
    }
  }
  ReadIf(root, "animation", s.turntable, [](const Node& n) { return ReadAnimation(n); });
  ReadIf(root, "shadows", s.shadows, [](const Node& n) { return ReadShadows(n); });
  return s;
}

}  // namespace

bool IsSceneFilePath(std::string_view name) {
  return LowerExtension(std::filesystem::path(name)) == ".json";
}

Scene LoadSceneFile(const std::string& path) {
  Context context{path, std::filesystem::path(path).parent_path(), {}};
  const Json json = ParseJson(path);
  return ReadScene(Node(context, json, ""), context);
}

}  // namespace knurl
