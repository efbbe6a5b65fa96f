#include "scenes/scene_file.h"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <iterator>
#include <vector>

#include "rasterizer/image_writer.h"
#include "scenes/shapes.h"
#include "test_support.h"

namespace knurl {
namespace {

using Catch::Matchers::Contains;

// The shipped examples, found from this file's own path: tests/scenes/ -> scenes/examples/.
const std::filesystem::path kExamples =
    std::filesystem::path(__FILE__).parent_path().parent_path().parent_path() / "scenes" /
    "examples";

// A folder private to this test process.
std::filesystem::path TestDir() {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("knurl-scene-test-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = (TestDir() / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// The message LoadSceneFile throws for `text`; fails the test when it loads.
std::string ErrorOf(const std::string& name, const std::string& text) {
  const std::string path = WriteFile(name, text);
  try {
    LoadSceneFile(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  FAIL("scene " << path << " loaded without an error");
  return {};
}

constexpr const char* kCamera = R"("camera": {"eye": [0, 0, 3], "target": [0, 0, 0]})";

void CheckVec(const glm::vec3& actual, const glm::vec3& expected, float tolerance = 1e-6f) {
  INFO("actual (" << actual.x << ", " << actual.y << ", " << actual.z << "), expected ("
                  << expected.x << ", " << expected.y << ", " << expected.z << ")");
  CHECK(glm::length(actual - expected) <= tolerance);
}

}  // namespace

TEST_CASE("every key of a scene file arrives in the Scene", "[scene_file]") {
  // A textured OBJ triangle and a 2x2 image beside the scene file, named relative to it.
  std::filesystem::create_directories(TestDir() / "assets");
  WriteFile("assets/tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n");
  WriteImageRgba8((TestDir() / "assets/grey.png").string(), 2, 2, std::vector<uint8_t>(16, 128));
  const std::string path = WriteFile("all-keys.json", R"({
    "name": "all keys",
    "description": "round trip",
    "resolution": [320, 200],
    "background": [0.1, 0.2, 0.3],
    "technique": "relief",
    "camera": {"eye": [1, 2, 3], "target": [0, 0.5, 0], "up": [0, 0, 2], "fov": 40, "near": 0.1, "far": 50},
    "light": {"direction": [0, 2, 0], "color": [1, 0.9, 0.8], "ambient": 0.2, "specular": 0.5, "shininess": 64},
    "materials": {
      "stones": {
        "albedo": {"procedural": "cobblestone", "size": 64, "seed": 3, "stones_per_side": 4},
        "normal": {"procedural": "cobblestone", "size": 64, "seed": 3, "stones_per_side": 4},
        "height": {"procedural": "cobblestone", "size": 64, "seed": 3, "stones_per_side": 4},
        "normal_space": "object", "normal_green": "down", "normal_format": "rg", "height_convention": "depth",
        "height_scale": 0.05, "height_bias": -0.01, "bump_strength": 2, "min_layers": 4, "max_layers": 64,
        "refine_steps": 3, "self_shadow": "soft", "shadow_softness": 8, "discard_outside_uv": true,
        "depth_out": true
      }
    },
    "objects": [
      {"name": "ball", "shape": {"type": "sphere", "radius": 0.5, "segments": 12, "rings": 6, "uv_repeat": [2, 1]},
       "transform": {"translate": [1, 0, 0], "rotate": [{"axis": [0, 1, 0], "degrees": 90},
                                                       {"axis": [1, 0, 0], "degrees": 90}], "scale": 2},
       "material": "stones", "displacement": {"uniform_level": 8, "max_level": 32, "height_lod": 1, "normals": "surface"}},
      {"name": "tri", "mesh": "assets/tri.obj", "technique": "texture",
       "material": {"albedo": "assets/grey.png", "height": "assets/grey.png"},
       "displacement": {"dice_rate": 2, "height_lod": "micro-edge"}}
    ],
    "animation": {"turntable": {"frame_count": 48, "axis": [0, 0, 3]}}
  })");
  const Scene s = LoadSceneFile(path);
  CHECK(s.name == "all keys");
  CHECK(s.description == "round trip");
  CHECK(s.width == 320);
  CHECK(s.height == 200);
  CHECK(s.clear_color == glm::vec4(0.1f, 0.2f, 0.3f, 1.0f));
  CHECK(s.technique == Technique::kRelief);
  CheckVec(s.camera.eye, {1, 2, 3});
  CheckVec(s.camera.target, {0, 0.5f, 0});
  CheckVec(s.camera.up, {0, 0, 1});  // normalised
  CHECK(s.camera.fov_y_degrees == 40.0f);
  CHECK(s.camera.near_plane == 0.1f);
  CHECK(s.camera.far_plane == 50.0f);
  CheckVec(s.light.direction, {0, 1, 0});
  CheckVec(s.light.color, {1, 0.9f, 0.8f});
  CHECK(s.light.ambient == 0.2f);
  CHECK(s.light.specular == 0.5f);
  CHECK(s.light.shininess == 64.0f);
  CHECK(s.turntable.enabled);
  CHECK(s.turntable.frame_count == 48);
  CheckVec(s.turntable.axis, {0, 0, 1});
  REQUIRE(s.objects.size() == 2);

  const SceneObject& ball = s.objects[0];
  CHECK(ball.name == "ball");
  CHECK(ball.mesh->positions == MakeUvSphere(0.5f, 12, 6, {2, 1}).positions);
  // translate * rotate_x(90) * rotate_y(90) * scale: the rotations apply in the order written.
  glm::mat4 expected = glm::translate(glm::mat4(1.0f), glm::vec3(1, 0, 0));
  expected = glm::rotate(expected, glm::radians(90.0f), glm::vec3(1, 0, 0));
  expected = glm::rotate(expected, glm::radians(90.0f), glm::vec3(0, 1, 0));
  expected = glm::scale(expected, glm::vec3(2.0f));
  for (int c = 0; c < 4; ++c) CheckVec(glm::vec3(ball.model[c]), glm::vec3(expected[c]), 1e-5f);
  CHECK_FALSE(ball.technique.has_value());
  const SurfaceParams& p = ball.material.params;
  CHECK(p.normal_space == NormalSpace::kObject);
  CHECK(p.normal_green_down);
  CHECK(p.normal_two_channel);
  CHECK(ball.material.normal->format == TexelFormat::kRg8);  // only R and G kept in memory
  CHECK(p.height_convention == HeightConvention::kDepth);
  CHECK(p.height_scale == 0.05f);
  CHECK(p.height_bias == -0.01f);
  CHECK(p.bump_strength == 2.0f);
  CHECK(p.min_layers == 4);
  CHECK(p.max_layers == 64);
  CHECK(p.refine_steps == 3);
  CHECK(p.self_shadow == ShadowMode::kSoft);
  CHECK(p.shadow_softness == 8.0f);
  CHECK(p.discard_outside_uv);
  CHECK(p.write_depth);
  REQUIRE(ball.material.height);
  CHECK(ball.material.height->levels[0].width == 64);
  CHECK(ball.material.albedo->name == "cobblestone-albedo");
  CHECK(ball.material.normal->name == "cobblestone-normal");
  CHECK(ball.displacement.uniform);
  CHECK(ball.displacement.uniform_level == 8);
  CHECK(ball.displacement.max_level == 32);
  CHECK(ball.displacement.height_lod == 1.0f);
  CHECK(ball.displacement.normals == DisplacementNormals::kSurface);
  CHECK(ball.displacement.scale == 0.05f);  // the material's height scale

  const SceneObject& tri = s.objects[1];
  CHECK(tri.technique == Technique::kTexture);
  CHECK(tri.mesh->TriangleCount() == 1);
  CHECK(tri.mesh->HasNormals());   // generated: the OBJ has none
  CHECK(tri.mesh->HasTangents());  // MikkTSpace from its uvs
  CHECK(tri.material.albedo->color_space == ColorSpace::kSrgb);
  CHECK(tri.material.height->channels == 1);
  CHECK_FALSE(tri.material.normal);
  CHECK_FALSE(tri.displacement.uniform);
  CHECK(tri.displacement.dice_rate == 2.0f);
  CHECK(tri.displacement.height_lod < 0.0f);  // prefiltered per micro-edge
  CHECK(tri.displacement.normals == DisplacementNormals::kNormalMap);  // the default
  CHECK(tri.material.params.height_bias == -0.04f);  // default: half the default scale, downwards
}

TEST_CASE("the brick-wall example loads as written", "[scene_file]") {
  const Scene s = LoadSceneFile((kExamples / "brick-wall-pom.json").string());
  CHECK(s.name == "brick-wall-pom");
  CHECK(s.technique == Technique::kPom);
  CHECK(s.width == 1280);
  CHECK(s.height == 720);
  CheckVec(s.camera.eye, {-1.1f, 0.35f, 1.0f});
  CheckVec(s.light.direction, glm::normalize(glm::vec3(-0.8f, 0.5f, 0.45f)));
  REQUIRE(s.objects.size() == 1);
  const Material& m = s.objects[0].material;
  CHECK(m.params.self_shadow == ShadowMode::kSoft);
  CHECK(m.params.height_scale == 0.08f);
  // bench-spec's brick set: 1024^2 and shared by the three maps' references.
  REQUIRE(m.height);
  CHECK(m.height->levels[0].width == 1024);
  CHECK(m.height->name == "bench height");
  CHECK_FALSE(s.turntable.enabled);
}

TEST_CASE("every example scene file loads", "[scene_file][assets]") {
  const auto assets = test::AssetsDir();
  // The asset examples name ../shared/assets relative to the checkout (scenes/examples/../../..).
  const std::filesystem::path expected_assets =
      kExamples.parent_path().parent_path().parent_path() / "shared" / "assets";
  const bool assets_here = assets && std::filesystem::exists(expected_assets) &&
                           std::filesystem::equivalent(expected_assets, *assets);
  int loaded = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kExamples)) {
    if (entry.path().extension() != ".json") continue;
    std::ifstream in(entry.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.find("shared/assets") != std::string::npos && !assets_here) {
      WARN(entry.path().filename().string()
           << ": assets not at " << expected_assets.string() << ": skipped");
      continue;
    }
    INFO(entry.path().string());
    const Scene s = LoadSceneFile(entry.path().string());
    CHECK_FALSE(s.objects.empty());
    for (const SceneObject& object : s.objects) CHECK(object.mesh->TriangleCount() > 0);
    ++loaded;
  }
  CHECK(loaded >= 2);
}

TEST_CASE("the cobblestone example has a plain box with its own technique, a turntable and shadows",
          "[scene_file]") {
  const Scene s = LoadSceneFile((kExamples / "cobblestone-floor.json").string());
  REQUIRE(s.objects.size() == 2);
  CHECK(s.technique == Technique::kPom);
  CHECK_FALSE(s.objects[0].technique.has_value());
  CHECK(s.objects[1].technique == Technique::kTexture);
  CheckVec(glm::vec3(s.objects[0].model * glm::vec4(0, 0, 1, 0)), {0, 1, 0},
           1e-6f);  // the floor faces up
  CHECK(s.turntable.enabled);
  CHECK(s.turntable.frame_count == 120);
  CHECK(s.shadows.enabled);  // the box casts its shadow on the floor
  CHECK(s.shadows.map_size == 2048);
  CHECK(s.shadows.filter == 2);
}

TEST_CASE("scene file errors name the file, the key and what was expected", "[scene_file]") {
  SECTION("syntax error: line and column") {
    const std::string e = ErrorOf("syntax.json", "{\n  \"camera\": {\"eye\": [0, 0, 3],}\n}\n");
    CHECK_THAT(e, Contains("syntax.json") && Contains("invalid JSON at line 2, column "));
  }
  SECTION("a number beyond double's range (found by fuzz_scene_file)") {
    const std::string e = ErrorOf("overflow.json", R"({"objects": [{"shape": {"size": -1e309}}]})");
    CHECK(e == "scene '" + (TestDir() / "overflow.json").string() +
                   "': invalid JSON: number overflow parsing '-1e309'");
  }
  SECTION("unknown key") {
    const std::string e =
        ErrorOf("unknown.json",
                std::string("{") + kCamera +
                    R"(, "objects": [{"shape": "quad", "material": {"hieght_scale": 0.1}}]})");
    CHECK_THAT(e, Contains("unknown.json") &&
                      Contains("objects[0].material.hieght_scale: unknown key") &&
                      Contains("height_scale"));
  }
  SECTION("wrong type") {
    const std::string e =
        ErrorOf("type.json", std::string("{") + kCamera +
                                 R"(, "objects": [{"shape": "quad"}, {"shape": "cube"},
                                                      {"shape": "quad", "material": {"height_scale": "0.1"}}]})");
    CHECK_THAT(e, Contains("type.json") &&
                      Contains("objects[2].material.height_scale: expected a number in [0, 1]") &&
                      Contains("got \"0.1\""));
  }
  SECTION("unknown displacement normal source") {
    const std::string e = ErrorOf(
        "normals.json", std::string("{") + kCamera +
                            R"(, "objects": [{"shape": "quad", "displacement": {"normals": "bumpy"}}]})");
    CHECK_THAT(e, Contains("normals.json") && Contains("objects[0].displacement.normals") &&
                      Contains("normal-map") && Contains("surface"));
  }
  SECTION("unknown height mip") {
    const std::string e = ErrorOf(
        "lod.json", std::string("{") + kCamera +
                        R"(, "objects": [{"shape": "quad", "displacement": {"height_lod": "auto"}}]})");
    CHECK_THAT(e, Contains("lod.json") && Contains("objects[0].displacement.height_lod: expected a height mip") &&
                      Contains("micro-edge") && Contains("got \"auto\""));
  }
  SECTION("out of range") {
    const std::string e = ErrorOf(
        "range.json", std::string("{") + kCamera +
                          R"(, "light": {"shininess": 20}, "objects": [{"shape": "quad"}]})");
    CHECK_THAT(e, Contains("range.json") && Contains("light.shininess: expected a power of two") &&
                      Contains("got 20"));
  }
  SECTION("missing required value") {
    const std::string e = ErrorOf(
        "missing.json", R"({"camera": {"target": [0, 0, 0]}, "objects": [{"shape": "quad"}]})");
    CHECK_THAT(e, Contains("missing.json") && Contains("camera.eye: missing, expected [x, y, z]"));
    const std::string no_shape =
        ErrorOf("no-shape.json", std::string("{") + kCamera + R"(, "objects": [{"name": "x"}]})");
    CHECK_THAT(no_shape, Contains("no-shape.json") && Contains("objects[0]: missing a 'shape'"));
  }
  SECTION("bad technique name") {
    const std::string e = ErrorOf(
        "technique.json", std::string("{") + kCamera +
                              R"(, "objects": [{"shape": "quad", "technique": "paralax"}]})");
    CHECK_THAT(e, Contains("technique.json") &&
                      Contains("objects[0].technique: expected a technique (") &&
                      Contains("parallax-limited") && Contains("got \"paralax\""));
  }
  SECTION("duplicate key") {
    const std::string e =
        ErrorOf("twice.json", std::string("{") + kCamera + R"(, "objects": [], "objects": []})");
    CHECK_THAT(e, Contains("twice.json") && Contains("\"objects\" appears twice"));
  }
  SECTION("a missing mesh file keeps the loader's message after the key") {
    const std::string e = ErrorOf(
        "mesh.json", std::string("{") + kCamera + R"(, "objects": [{"mesh": "none.obj"}]})");
    CHECK_THAT(e,
               Contains("mesh.json") && Contains("objects[0].mesh: obj '") && Contains("none.obj"));
  }
  SECTION("an unknown material name lists the known ones") {
    const std::string e = ErrorOf(
        "material.json",
        std::string("{") + kCamera +
            R"(, "materials": {"a": {}, "b": {}}, "objects": [{"shape": "quad", "material": "c"}]})");
    CHECK_THAT(
        e, Contains("objects[0].material: expected the name of a material") && Contains("(a|b)"));
  }
  SECTION("a file that is not there") {
    const std::string path = (TestDir() / "absent.json").string();
    CHECK_THROWS_WITH(LoadSceneFile(path), Contains(path) && Contains("does not exist"));
  }
}

TEST_CASE("a spot light's keys arrive in the Scene and a bad cone names its key", "[scene_file][lights]") {
  const std::string path = WriteFile(
      "spot.json", std::string("{") + kCamera +
                       R"(, "light": {"type": "spot", "position": [0, 4, 0], "target": [3, 0, 0], "intensity": 20,
                                      "range": 9, "inner_cone": 12, "outer_cone": 25},
                            "objects": [{"shape": "quad"}]})");
  const Scene scene = LoadSceneFile(path);
  CHECK(scene.light.type == LightType::kSpot);
  CheckVec(scene.light.position, {0, 4, 0});
  CheckVec(scene.light.spot_axis, glm::vec3(3, -4, 0) / 5.0f);
  CHECK(scene.light.intensity == 20.0f);
  CHECK(scene.light.range == 9.0f);
  CHECK(scene.light.inner_cone_degrees == 12.0f);
  CHECK(scene.light.outer_cone_degrees == 25.0f);
  const std::string e = ErrorOf("cone.json", std::string("{") + kCamera +
                                                 R"(, "light": {"type": "spot", "inner_cone": 40, "outer_cone": 30},
                                                      "objects": [{"shape": "quad"}]})");
  CHECK_THAT(e, Contains("cone.json") && Contains("light.inner_cone: expected inner_cone <= outer_cone"));
  const std::string type = ErrorOf("type.json", std::string("{") + kCamera +
                                                    R"(, "light": {"type": "area"}, "objects": [{"shape": "quad"}]})");
  CHECK_THAT(type, Contains("light.type: expected a light type (directional|point|spot)"));
}

TEST_CASE("the scene option takes names ending in .json as scene files", "[scene_file]") {
  CHECK(IsSceneFilePath("scenes/examples/brick-wall-pom.json"));
  CHECK(IsSceneFilePath("WALL.JSON"));
  CHECK_FALSE(IsSceneFilePath("brick-wall"));
  CHECK_FALSE(IsSceneFilePath("json"));
}

}  // namespace knurl
