#include "scenes/loaders/gltf_loader.h"

#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <glm/gtx/string_cast.hpp>
#include <limits>
#include <nlohmann/json.hpp>

#include "scenes/mesh_file.h"
#include "techniques/mikktspace.h"
#include "test_support.h"

namespace knurl {
namespace {

using Catch::Matchers::Contains;
using nlohmann::json;

// 2x2 RGBA PNG: top row red, green; bottom row blue, white with alpha 128.
constexpr unsigned char kPng[] = {
    0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48, 0x44, 0x52,
    0x00, 0x00, 0x00, 0x02, 0x00, 0x00, 0x00, 0x02, 0x08, 0x06, 0x00, 0x00, 0x00, 0x72, 0xb6, 0x0d,
    0x24, 0x00, 0x00, 0x00, 0x13, 0x49, 0x44, 0x41, 0x54, 0x78, 0xda, 0x63, 0xf8, 0xcf, 0xc0, 0xf0,
    0x1f, 0x0c, 0x81, 0x34, 0x08, 0x34, 0x00, 0x00, 0x49, 0x49, 0x09, 0x78, 0x9c, 0x51, 0x17, 0x92,
    0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};

std::filesystem::path TestDir() {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("knurl-gltf-test-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

// A glTF document and its binary buffer, built and then broken by the tests.
struct Gltf {
  json doc;
  std::vector<uint8_t> bin;

  // Appends `bytes` (padded to 4) as a new buffer view; returns its index.
  int AddView(const void* bytes, size_t size) {
    const size_t offset = bin.size();
    bin.resize(offset + size);
    std::memcpy(bin.data() + offset, bytes, size);
    bin.resize((bin.size() + 3) / 4 * 4);
    doc["buffers"][0]["byteLength"] = bin.size();
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", size}});
    return static_cast<int>(doc["bufferViews"].size() - 1);
  }
  int AddAccessor(const void* bytes, size_t size, int component_type, size_t count,
                  const char* type) {
    const int view = AddView(bytes, size);
    doc["accessors"].push_back({{"bufferView", view},
                                {"componentType", component_type},
                                {"count", count},
                                {"type", type}});
    return static_cast<int>(doc["accessors"].size() - 1);
  }
  template <typename T>
  T* Data(int accessor) {  // the accessor's first element in `bin`
    const size_t view = doc["accessors"][accessor]["bufferView"];
    return reinterpret_cast<T*>(bin.data() + doc["bufferViews"][view]["byteOffset"].get<size_t>());
  }
  json& Primitive() { return doc["meshes"][0]["primitives"][0]; }
};

constexpr int kFloat = 5126, kUnsignedShort = 5123, kUnsignedByte = 5121;
enum Accessor { kPositions = 0, kNormals = 1, kTangents = 2, kUvs = 3, kIndices = 4 };

// Unit quad in z = 0: normal +z, tangent +x (w = +1), glTF uvs (v down), two triangles; one
// material whose baseColor and normal textures both show tex.png.
Gltf Quad() {
  Gltf g;
  g.doc = {{"asset", {{"version", "2.0"}}},
           {"scene", 0},
           {"scenes", {{{"nodes", {0}}}}},
           {"nodes", {{{"mesh", 0}}}},
           {"meshes", {{{"name", "quad"}, {"primitives", {{{"material", 0}}}}}}},
           {"materials",
            {{{"name", "painted"},
              {"pbrMetallicRoughness",
               {{"baseColorTexture", {{"index", 0}}}, {"baseColorFactor", {1.0, 0.5, 0.25, 1.0}}}},
              {"normalTexture", {{"index", 1}, {"scale", 0.5}}}}}},
           {"textures", {{{"source", 0}}, {{"source", 0}}}},
           {"images", {{{"uri", "tex.png"}}}},
           {"buffers", {{{"byteLength", 0}}}},
           {"bufferViews", json::array()},
           {"accessors", json::array()}};
  const float positions[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  const float normals[] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  const float tangents[] = {1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1};
  const float uvs[] = {0, 1, 1, 1, 1, 0, 0, 0};  // glTF: v = 0 at the top
  const uint16_t indices[] = {0, 1, 2, 0, 2, 3};
  g.AddAccessor(positions, sizeof(positions), kFloat, 4, "VEC3");
  g.AddAccessor(normals, sizeof(normals), kFloat, 4, "VEC3");
  g.AddAccessor(tangents, sizeof(tangents), kFloat, 4, "VEC4");
  g.AddAccessor(uvs, sizeof(uvs), kFloat, 4, "VEC2");
  g.AddAccessor(indices, sizeof(indices), kUnsignedShort, 6, "SCALAR");
  g.Primitive()["attributes"] = {
      {"POSITION", kPositions}, {"NORMAL", kNormals}, {"TANGENT", kTangents}, {"TEXCOORD_0", kUvs}};
  g.Primitive()["indices"] = kIndices;
  return g;
}

// Writes `name`.gltf, `name`.bin (unless `write_bin` is false) and tex.png; returns the .gltf path.
std::string WriteGltf(const std::string& name, Gltf g, bool write_bin = true) {
  const std::filesystem::path dir = TestDir();
  g.doc["buffers"][0]["uri"] = name + ".bin";
  if (write_bin) {
    std::ofstream(dir / (name + ".bin"), std::ios::binary)
        .write(reinterpret_cast<const char*>(g.bin.data()), g.bin.size());
  }
  std::ofstream(dir / "tex.png", std::ios::binary)
      .write(reinterpret_cast<const char*>(kPng), sizeof(kPng));
  const std::string path = (dir / (name + ".gltf")).string();
  std::ofstream(path) << g.doc.dump(1);
  return path;
}

// The GLB container (glTF 2.0 section 4.4): 12-byte header, JSON chunk, BIN chunk, 4-byte aligned.
std::vector<uint8_t> GlbBytes(const Gltf& g) {
  std::string text = g.doc.dump();
  text.resize((text.size() + 3) / 4 * 4, ' ');
  std::vector<uint8_t> out;
  auto put32 = [&](uint32_t v) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
  };
  const uint32_t total = static_cast<uint32_t>(12 + 8 + text.size() + 8 + g.bin.size());
  put32(0x46546C67u);  // "glTF", little-endian
  put32(2);
  put32(total);
  put32(static_cast<uint32_t>(text.size()));
  put32(0x4E4F534A);  // "JSON"
  out.insert(out.end(), text.begin(), text.end());
  put32(static_cast<uint32_t>(g.bin.size()));
  put32(0x004E4942);  // "BIN\0"
  out.insert(out.end(), g.bin.begin(), g.bin.end());
  return out;
}

std::string WriteFile(const std::string& name, const std::vector<uint8_t>& bytes) {
  const std::string path = (TestDir() / name).string();
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  return path;
}

// The quad with tex.png moved into the buffer, as GLB files carry images.
Gltf QuadWithEmbeddedImage() {
  Gltf g = Quad();
  const int view = g.AddView(kPng, sizeof(kPng));
  g.doc["images"][0] = {{"bufferView", view}, {"mimeType", "image/png"}};
  return g;
}

bool Near(const glm::vec3& a, const glm::vec3& b, float tolerance = 1e-5f) {
  return glm::length(a - b) < tolerance;
}

void CheckQuadImage(const GltfImage& image) {
  REQUIRE(image.pixels.width == 2);
  REQUIRE(image.pixels.height == 2);
  REQUIRE(image.pixels.texels.size() == 4);
  // Row 0 is the image's bottom row (v = 0).
  CHECK(image.pixels.texels[0] == PackRgba8(0, 0, 255, 255));
  CHECK(image.pixels.texels[1] == PackRgba8(255, 255, 255, 128));
  CHECK(image.pixels.texels[2] == PackRgba8(255, 0, 0, 255));
  CHECK(image.pixels.texels[3] == PackRgba8(0, 255, 0, 255));
}

}  // namespace

TEST_CASE("a .gltf quad loads attributes, flips v, and refers to its textures", "[gltf_loader]") {
  const std::string path = WriteGltf("quad", Quad());
  const GltfScene scene = LoadGltf(path);
  REQUIRE(scene.meshes.size() == 1);
  REQUIRE(scene.materials.size() == 1);
  const Mesh& mesh = scene.meshes[0];
  CHECK_THAT(mesh.name, Contains("quad.gltf") && Contains("quad"));
  CHECK(mesh.positions[2] == glm::vec3(1, 1, 0));
  CHECK(mesh.normals[1] == glm::vec3(0, 0, 1));
  CHECK(mesh.tangents[3] == glm::vec4(1, 0, 0, 1));
  CHECK(mesh.uvs[0] == glm::vec2(0, 0));  // glTF (0, 1): bottom-left
  CHECK(mesh.uvs[2] == glm::vec2(1, 1));
  CHECK(mesh.indices == std::vector<uint32_t>{0, 1, 2, 0, 2, 3});
  const GltfMaterialRefs& material = scene.materials[0];
  CHECK(material.name == "painted");
  CHECK(material.base_color_factor == glm::vec4(1.0f, 0.5f, 0.25f, 1.0f));
  CHECK(material.normal_scale == 0.5f);
  REQUIRE(scene.images.size() == 1);  // both textures show one image
  CHECK(material.base_color_image == 0);
  CHECK(material.normal_image == 0);
  CHECK(scene.images[0].path == (TestDir() / "tex.png").string());
  CheckQuadImage(scene.images[0]);
  // LoadMeshFile hands the factors on with the textures (ApplyFileMaterial puts them in a material).
  const std::vector<FileMesh> files = LoadMeshFile(path);
  REQUIRE(files.size() == 1);
  CHECK(files[0].base_color_factor == glm::vec4(1.0f, 0.5f, 0.25f, 1.0f));
  CHECK(files[0].normal_scale == 0.5f);
}

TEST_CASE("a .glb quad with an embedded image loads the same", "[gltf_loader]") {
  const std::string path = WriteFile("quad.glb", GlbBytes(QuadWithEmbeddedImage()));
  const GltfScene scene = LoadGltf(path);
  REQUIRE(scene.meshes.size() == 1);
  CHECK(scene.meshes[0].positions[2] == glm::vec3(1, 1, 0));
  CHECK(scene.meshes[0].uvs[0] == glm::vec2(0, 0));
  REQUIRE(scene.images.size() == 1);
  CHECK(scene.images[0].path.empty());
  CHECK(scene.images[0].mime_type == "image/png");
  CheckQuadImage(scene.images[0]);
}

TEST_CASE(
    "node transforms: positions by the world matrix, normals by its inverse transpose, "
    "tangents by the matrix",
    "[gltf_loader]") {
  Gltf g = Quad();
  // Tilted frame, so that the non-uniform scale shows: N = (1,0,1)/sqrt2, T = (1,0,-1)/sqrt2, B =
  // +y.
  const float s = std::sqrt(0.5f);
  for (int v = 0; v < 4; ++v) {
    float* n = g.Data<float>(kNormals) + 3 * v;
    n[0] = s, n[1] = 0, n[2] = s;
    float* t = g.Data<float>(kTangents) + 4 * v;
    t[0] = s, t[1] = 0, t[2] = -s, t[3] = 1;
  }
  const double c45 = std::sqrt(0.5);
  g.doc["nodes"] = {
      {{"translation", {1, 2, 3}}, {"children", {1}}},
      {{"rotation", {0, 0, c45, c45}}, {"scale", {2, 1, 1}}, {"mesh", 0}},  // 90 degrees about z
      {{"matrix", {-1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}, {"mesh", 0}},  // mirror x
      {{"scale", {0, 0, 0}}, {"mesh", 0}}};  // hidden: skipped
  g.doc["scenes"][0]["nodes"] = {0, 2, 3};
  const GltfScene scene = LoadGltf(WriteGltf("transforms", g));
  REQUIRE(scene.meshes.size() == 2);

  // Node 1, world = T(1,2,3) R_z(90) S(2,1,1), by hand: (1,0,0) -> (2,0,0) -> (0,2,0) -> (1,4,3).
  const Mesh& moved = scene.meshes[0];
  CHECK(Near(moved.positions[0], {1, 2, 3}));
  CHECK(Near(moved.positions[1], {1, 4, 3}));
  CHECK(Near(moved.positions[3], {0, 2, 3}));
  // Inverse transpose of S is diag(1/2, 1, 1): N -> (1/2, 0, 1) -> R -> (0, 1/2, 1), normalised.
  CHECK(Near(moved.normals[0], glm::normalize(glm::vec3(0, 0.5f, 1))));
  // T -> (2, 0, -1) -> R -> (0, 2, -1), normalised; w kept.
  CHECK(Near(glm::vec3(moved.tangents[0]), glm::normalize(glm::vec3(0, 2, -1))));
  CHECK(moved.tangents[0].w == 1.0f);
  CHECK(moved.indices == std::vector<uint32_t>{0, 1, 2, 0, 2, 3});

  // Node 2 mirrors x: the winding reverses and w flips, so the frame still maps to the mirrored
  // one.
  const Mesh& mirrored = scene.meshes[1];
  CHECK(Near(mirrored.positions[1], {-1, 0, 0}));
  CHECK(Near(mirrored.normals[0], glm::normalize(glm::vec3(-1, 0, 1))));
  CHECK(Near(glm::vec3(mirrored.tangents[0]), glm::normalize(glm::vec3(-1, 0, -1))));
  CHECK(mirrored.tangents[0].w == -1.0f);
  CHECK(mirrored.indices == std::vector<uint32_t>{0, 2, 1, 0, 3, 2});

  for (const Mesh* mesh : {&moved, &mirrored}) {
    // The transformed B = w cross(N, T) is the transformed +y, and front faces stay CCW.
    const glm::vec3 b =
        mesh->tangents[0].w * glm::cross(mesh->normals[0], glm::vec3(mesh->tangents[0]));
    const glm::vec3 expected_b = mesh == &moved ? glm::vec3(-1, 0, 0) : glm::vec3(0, 1, 0);
    CHECK(Near(glm::normalize(b), expected_b));
    const uint32_t* t = mesh->indices.data();
    const glm::vec3 face = glm::cross(mesh->positions[t[1]] - mesh->positions[t[0]],
                                      mesh->positions[t[2]] - mesh->positions[t[0]]);
    CHECK(glm::dot(face, glm::vec3(0, 0, 1)) > 0.0f);
  }
}

TEST_CASE("triangle strips and fans become triangle lists", "[gltf_loader]") {
  for (const auto& [mode, order, expected] :
       {std::tuple{5, std::vector<uint16_t>{0, 1, 3, 2}, std::vector<uint32_t>{0, 1, 3, 1, 2, 3}},
        std::tuple{6, std::vector<uint16_t>{0, 1, 2, 3},
                   std::vector<uint32_t>{1, 2, 0, 2, 3, 0}}}) {
    Gltf g = Quad();
    std::memcpy(g.Data<uint16_t>(kIndices), order.data(), 8);
    g.doc["accessors"][kIndices]["count"] = 4;
    g.Primitive()["mode"] = mode;
    const GltfScene scene = LoadGltf(WriteGltf("mode" + std::to_string(mode), g));
    CHECK(scene.meshes[0].indices == expected);
  }
}

TEST_CASE("sparse accessors override their base values", "[gltf_loader]") {
  Gltf g = Quad();
  const uint8_t index = 2;
  const float value[] = {5, 5, 0};
  const int index_view = g.AddView(&index, 1);
  const int value_view = g.AddView(value, sizeof(value));
  g.doc["accessors"][kPositions]["sparse"] = {
      {"count", 1},
      {"indices", {{"bufferView", index_view}, {"componentType", kUnsignedByte}}},
      {"values", {{"bufferView", value_view}}}};
  const Mesh mesh = LoadGltf(WriteGltf("sparse", g)).meshes[0];
  CHECK(mesh.positions[1] == glm::vec3(1, 0, 0));
  CHECK(mesh.positions[2] == glm::vec3(5, 5, 0));
}

TEST_CASE("bad glTF input is one error naming the file and what is wrong", "[gltf_loader]") {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  struct Case {
    const char* name;
    std::function<void(Gltf&)> breakage;
    const char* message;
  };
  const Case cases[] = {
      {"bad_index", [](Gltf& g) { g.Data<uint16_t>(kIndices)[4] = 7; },
       "index 4 is 7 but there are 4 vertices"},
      {"accessor_past_view", [](Gltf& g) { g.doc["accessors"][kPositions]["count"] = 5; },
       "accessor 0 (POSITION of mesh 0 primitive 0): 5 elements of 12 bytes"},
      {"accessor_offset_past_view", [](Gltf& g) { g.doc["accessors"][kUvs]["byteOffset"] = 8; },
       "reach past the end of buffer view 3"},
      {"missing_accessor", [](Gltf& g) { g.Primitive()["attributes"]["NORMAL"] = 42; },
       "NORMAL of mesh 0 primitive 0 uses accessor 42 but the file has 5"},
      {"view_past_buffer", [](Gltf& g) { g.doc["bufferViews"][kNormals]["byteLength"] = 4000; },
       "buffer view 1: bytes 48 to 4048 lie outside buffer 0"},
      {"missing_view", [](Gltf& g) { g.doc["accessors"][kUvs]["bufferView"] = 9; },
       "buffer view 9 does not exist"},
      {"normal_component_type",
       [](Gltf& g) { g.doc["accessors"][kNormals]["componentType"] = kUnsignedShort; },
       "accessor 1 (NORMAL of mesh 0 primitive 0): component type 5123 (UNSIGNED_SHORT), expected "
       "FLOAT"},
      {"index_component_type",
       [](Gltf& g) { g.doc["accessors"][kIndices]["componentType"] = kFloat; },
       "component type 5126 (FLOAT), expected UNSIGNED_BYTE or UNSIGNED_SHORT or UNSIGNED_INT"},
      {"position_type", [](Gltf& g) { g.doc["accessors"][kPositions]["type"] = "VEC2"; },
       "type VEC2, expected VEC3"},
      {"small_stride", [](Gltf& g) { g.doc["bufferViews"][kPositions]["byteStride"] = 4; },
       "byte stride 4 is not in [12, 252]"},
      {"nan_position", [nan](Gltf& g) { g.Data<float>(kPositions)[4] = nan; },
       "value 4 (nan) is not finite"},
      {"huge_position", [](Gltf& g) { g.Data<float>(kPositions)[3] = 1e30f; }, "beyond +-1e7"},
      {"nan_uv", [nan](Gltf& g) { g.Data<float>(kUvs)[1] = nan; },
       "(TEXCOORD_0 of mesh 0 primitive 0)"},
      {"zero_normal", [](Gltf& g) { g.Data<float>(kNormals)[5] = 0; }, "normal 1 is zero"},
      {"tangent_w_zero", [](Gltf& g) { g.Data<float>(kTangents)[7] = 0; }, "tangent 1 has w = 0"},
      {"normal_count", [](Gltf& g) { g.doc["accessors"][kNormals]["count"] = 3; },
       "3 elements but POSITION has 4"},
      {"no_position", [](Gltf& g) { g.Primitive()["attributes"].erase("POSITION"); },
       "no POSITION"},
      {"not_multiple_of_3", [](Gltf& g) { g.doc["accessors"][kIndices]["count"] = 5; },
       "not a multiple of 3"},
      {"lines", [](Gltf& g) { g.Primitive()["mode"] = 1; }, "primitive mode 1 is not supported"},
      {"sparse_index",
       [](Gltf& g) {
         const uint8_t index = 9;
         const float value[] = {0, 0, 0};
         const int iv = g.AddView(&index, 1), vv = g.AddView(value, sizeof(value));
         g.doc["accessors"][kPositions]["sparse"] = {
             {"count", 1},
             {"indices", {{"bufferView", iv}, {"componentType", kUnsignedByte}}},
             {"values", {{"bufferView", vv}}}};
       },
       "sparse: index 9 is past the accessor's 4 elements"},
      {"node_cycle",
       [](Gltf& g) {
         g.doc["nodes"] = {{{"mesh", 0}, {"children", {1}}}, {{"children", {0}}}};
       },
       "reached twice"},
      {"bad_scene_node", [](Gltf& g) { g.doc["scenes"][0]["nodes"] = {7}; }, "refers to node 7"},
      {"bad_mesh", [](Gltf& g) { g.doc["nodes"][0]["mesh"] = 3; }, "node 0 refers to mesh 3"},
      {"bad_texture",
       [](Gltf& g) {
         g.doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["index"] = 9;
       },
       "texture 9 does not exist"},
      {"missing_image", [](Gltf& g) { g.doc["images"][0]["uri"] = "nowhere.png"; },
       "image 0 'nowhere.png': file missing or not decodable"},
      {"texcoord_1", [](Gltf& g) { g.doc["materials"][0]["normalTexture"]["texCoord"] = 1; },
       "normalTexture: uses TEXCOORD_1"},
      {"required_extension",
       [](Gltf& g) {
         g.doc["extensionsUsed"] = {"EXT_knurl_unknown"};
         g.doc["extensionsRequired"] = {"EXT_knurl_unknown"};
       },
       "requires extension EXT_knurl_unknown"},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    Gltf g = Quad();
    c.breakage(g);
    const std::string path = WriteGltf(c.name, g);
    CHECK_THROWS_WITH(LoadGltf(path), Contains("gltf '" + path + "': ") && Contains(c.message));
    // The same breakage inside a GLB.
    const std::string glb = WriteFile(std::string(c.name) + ".glb", GlbBytes(g));
    CHECK_THROWS_WITH(LoadGltf(glb), Contains("gltf '" + glb + "': ") && Contains(c.message));
  }
}

TEST_CASE("truncated, missing and non-glTF files are errors naming the file", "[gltf_loader]") {
  const Gltf g = Quad();
  SECTION("truncated .gltf JSON") {
    const std::string full = g.doc.dump();
    const std::string path = (TestDir() / "truncated.gltf").string();
    std::ofstream(path) << full.substr(0, full.size() / 2);
    CHECK_THROWS_WITH(LoadGltf(path), Contains("gltf '" + path + "': ") && Contains("parse error"));
  }
  SECTION("truncated .glb") {
    std::vector<uint8_t> bytes = GlbBytes(QuadWithEmbeddedImage());
    for (size_t keep : {bytes.size() - 40, size_t{60}, size_t{16}, size_t{6}}) {
      INFO("kept " << keep << " bytes");
      const std::string path = WriteFile("truncated.glb", {bytes.begin(), bytes.begin() + keep});
      CHECK_THROWS_WITH(LoadGltf(path),
                        Contains("gltf '" + path + "': ") &&
                            (Contains("Invalid glTF binary") || Contains("Too short")));
    }
  }
  SECTION("missing .bin buffer") {
    const std::string path = WriteGltf("no_bin", g, /*write_bin=*/false);
    CHECK_THROWS_WITH(LoadGltf(path), Contains("gltf '" + path + "': ") && Contains("no_bin.bin"));
  }
  SECTION("a GLB without its BIN chunk") {
    Gltf no_bin = QuadWithEmbeddedImage();
    no_bin.bin.clear();
    const std::string path = WriteFile("no_bin_chunk.glb", GlbBytes(no_bin));
    CHECK_THROWS_WITH(LoadGltf(path), Contains("gltf '" + path + "': ") && Contains("BIN"));
  }
  SECTION("missing file") {
    CHECK_THROWS_WITH(LoadGltf("/nonexistent/knurl/missing.gltf"),
                      Contains("gltf '/nonexistent/knurl/missing.gltf': cannot open the file"));
  }
  SECTION("not glTF at all") {
    const std::string path = (TestDir() / "text.gltf").string();
    std::ofstream(path) << "solid cube\nfacet normal 0 0 1\n";
    CHECK_THROWS_WITH(LoadGltf(path), Contains("gltf '" + path + "': ") && Contains("parse error"));
  }
}

TEST_CASE("NormalTangentTest loads with normals and uvs but no TANGENT, as .gltf and .glb",
          "[gltf_loader][assets]") {
  const auto assets = test::AssetsDir();
  if (!assets) {
    WARN("assets folder not found: skipped");
    return;
  }
  const std::string dir = *assets + "/NormalTangentTest/";
  const GltfScene text = LoadGltf(dir + "glTF/NormalTangentTest.gltf");
  const GltfScene binary = LoadGltf(dir + "glTF-Binary/NormalTangentTest.glb");
  for (const GltfScene* scene : {&text, &binary}) {
    REQUIRE(scene->meshes.size() == 1);
    const Mesh& mesh = scene->meshes[0];
    CHECK(mesh.VertexCount() == 3983);
    CHECK(mesh.TriangleCount() == 7774);
    CHECK(mesh.normals.size() == mesh.VertexCount());
    CHECK(mesh.uvs.size() == mesh.VertexCount());
    CHECK_FALSE(mesh.HasTangents());
    const GltfMaterialRefs& material = scene->materials[0];
    REQUIRE(material.base_color_image >= 0);
    REQUIRE(material.normal_image >= 0);
    CHECK(material.base_color_image != material.normal_image);
    CHECK(scene->images[material.normal_image].pixels.width == 2048);
    CHECK(scene->images[material.normal_image].pixels.texels.size() == 2048u * 2048u);
  }
  CHECK(text.meshes[0].positions == binary.meshes[0].positions);
  CHECK(text.meshes[0].uvs == binary.meshes[0].uvs);
  CHECK(text.images[text.materials[0].base_color_image].path ==
        dir + "glTF/NormalTangentTest_BaseColor.png");
  CHECK(text.images[text.materials[0].normal_image].path ==
        dir + "glTF/NormalTangentTest_Normal.png");
  CHECK(binary.images[0].path.empty());
  CHECK(binary.images[0].mime_type == "image/png");
  CHECK(text.images[0].pixels.texels == binary.images[0].pixels.texels);

  Mesh mesh = binary.meshes[0];
  ComputeMikkTSpaceTangents(mesh);
  for (const glm::vec4& t : mesh.tangents) CHECK(std::abs(t.w) == 1.0f);
}

TEST_CASE("NormalTangentMirrorTest supplies unit tangents with both w = +1 and w = -1",
          "[gltf_loader][assets]") {
  const auto assets = test::AssetsDir();
  if (!assets) {
    WARN("assets folder not found: skipped");
    return;
  }
  const GltfScene scene =
      LoadGltf(*assets + "/NormalTangentMirrorTest/glTF/NormalTangentMirrorTest.gltf");
  REQUIRE(scene.meshes.size() == 1);
  const Mesh& mesh = scene.meshes[0];
  REQUIRE(mesh.tangents.size() == mesh.VertexCount());
  size_t plus = 0, minus = 0;
  for (size_t v = 0; v < mesh.VertexCount(); ++v) {
    const glm::vec4& t = mesh.tangents[v];
    plus += t.w == 1.0f;
    minus += t.w == -1.0f;
    CHECK(std::abs(glm::length(glm::vec3(t)) - 1.0f) < 1e-5f);
    CHECK(std::abs(glm::dot(glm::vec3(t), mesh.normals[v])) < 1e-3f);
  }
  CHECK(plus + minus == mesh.VertexCount());
  CHECK(plus > 0);
  CHECK(minus > 0);
}

}  // namespace knurl
