#include "scenes/loaders/gltf_loader.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <limits>
#include <map>
#include <stdexcept>

namespace knurl {
namespace {

// An accessor without a buffer view is all zeros (plus sparse overrides), so nothing bounds its
// count but this: a corrupt count must be an error, not an exhausted memory.
constexpr size_t kMaxUnbackedAccessorCount = size_t{1} << 24;
constexpr size_t kMaxByteStride = 252;  // glTF 2.0, bufferView.byteStride maximum

const char* ComponentTypeName(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return "BYTE";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return "UNSIGNED_BYTE";
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return "SHORT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return "UNSIGNED_SHORT";
    case TINYGLTF_COMPONENT_TYPE_INT:
      return "INT";
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return "UNSIGNED_INT";
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return "FLOAT";
    case TINYGLTF_COMPONENT_TYPE_DOUBLE:
      return "DOUBLE";
    default:
      return "unknown";
  }
}

const char* TypeName(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
    default:
      return "unknown";
  }
}

size_t ComponentSize(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;  // INT and DOUBLE are not glTF 2.0 accessor types
  }
}

// One component at `p`, as glTF defines its value; `normalized` maps integers to [0, 1] or [-1, 1].
double DecodeComponent(const unsigned char* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      int8_t v;
      std::memcpy(&v, p, 1);
      return normalized ? std::max(v / 127.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return normalized ? p[0] / 255.0 : p[0];
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      int16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? std::max(v / 32767.0, -1.0) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      return normalized ? v / 65535.0 : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

// Percent-decoding of a URI path (RFC 3986 section 2.1).
std::string PercentDecode(const std::string& uri) {
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size() &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
      out.push_back(static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(uri[i]);
    }
  }
  return out;
}

// tinygltf ends every message it collects with a newline: they become one line, "; "-separated.
std::string OneLine(const std::string& messages) {
  std::string line;
  size_t start = 0;
  while (start < messages.size()) {
    size_t end = messages.find_first_of("\r\n", start);
    if (end == std::string::npos) end = messages.size();
    if (end > start) line += (line.empty() ? "" : "; ") + messages.substr(start, end - start);
    start = end + 1;
  }
  return line;
}

bool StartsWithGlbMagic(const std::string& path, const std::string& where) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(where + "cannot open the file");
  char magic[4] = {};
  file.read(magic, 4);
  return file.gcount() == 4 && std::memcmp(magic, "glTF", 4) == 0;
}

// Reads accessors after checking every index, size and bound they involve. `where` is the file's
// "gltf 'path': " prefix; `role` says what the accessor is for ("NORMAL of mesh 0 primitive 1").
class AccessorReader {
 public:
  AccessorReader(const tinygltf::Model& model, std::string where)
      : model_(model), where_(std::move(where)) {}

  // The accessor as count * components values, each converted to T.
  template <typename T>
  std::vector<T> Read(int accessor_index, const std::string& role, int expected_type,
                      std::initializer_list<int> allowed_component_types,
                      bool normalized_integers) {
    const std::string at =
        where_ + "accessor " + std::to_string(accessor_index) + " (" + role + "): ";
    if (accessor_index < 0 || static_cast<size_t>(accessor_index) >= model_.accessors.size()) {
      throw std::runtime_error(where_ + role + " uses accessor " + std::to_string(accessor_index) +
                               " but the file has " + std::to_string(model_.accessors.size()));
    }
    const tinygltf::Accessor& accessor = model_.accessors[accessor_index];
    if (accessor.type != expected_type) {
      throw std::runtime_error(at + "type " + TypeName(accessor.type) + ", expected " +
                               TypeName(expected_type));
    }
    bool allowed = false;
    std::string expected;
    for (int type : allowed_component_types) {
      allowed |= accessor.componentType == type;
      expected += (expected.empty() ? "" : " or ") + std::string(ComponentTypeName(type));
    }
    if (!allowed) {
      throw std::runtime_error(at + "component type " + std::to_string(accessor.componentType) +
                               " (" + ComponentTypeName(accessor.componentType) + "), expected " +
                               expected);
    }
    const bool is_float = accessor.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
    if (!is_float && accessor.normalized != normalized_integers) {
      throw std::runtime_error(
          at + ComponentTypeName(accessor.componentType) +
          (normalized_integers ? " must be normalized" : " must not be normalized"));
    }
    if (accessor.count == 0) throw std::runtime_error(at + "count is 0");
    const size_t components = static_cast<size_t>(tinygltf::GetNumComponentsInType(expected_type));
    const size_t element_size = components * ComponentSize(accessor.componentType);

    std::vector<T> values;
    if (accessor.bufferView < 0) {
      if (accessor.count > kMaxUnbackedAccessorCount) {
        throw std::runtime_error(at + "count " + std::to_string(accessor.count) +
                                 " without a buffer view is implausible");
      }
      values.assign(accessor.count * components, T{0});
    } else {
      const auto [data, stride] =
          ElementRange(accessor.bufferView, accessor.byteOffset, accessor.count, element_size, at);
      values.resize(accessor.count * components);
      for (size_t i = 0; i < accessor.count; ++i) {
        Decode(data + i * stride, accessor.componentType, accessor.normalized, components,
               &values[i * components]);
      }
    }
    if (accessor.sparse.isSparse) ApplySparse(accessor, components, element_size, at, values);
    return values;
  }

 private:
  template <typename T>
  static void Decode(const unsigned char* element, int component_type, bool normalized,
                     size_t components, T* out) {
    const size_t size = ComponentSize(component_type);
    for (size_t c = 0; c < components; ++c) {
      out[c] = static_cast<T>(DecodeComponent(element + c * size, component_type, normalized));
    }
  }

  // Start and stride of `count` elements of `element_size` bytes at `offset` in buffer view `view`,
  // after checking that they lie inside the view and the view inside its buffer.
  std::pair<const unsigned char*, size_t> ElementRange(int view_index, size_t offset, size_t count,
                                                       size_t element_size, const std::string& at,
                                                       bool tightly_packed = false) const {
    if (view_index < 0 || static_cast<size_t>(view_index) >= model_.bufferViews.size()) {
      throw std::runtime_error(at + "buffer view " + std::to_string(view_index) +
                               " does not exist (the file has " +
                               std::to_string(model_.bufferViews.size()) + ")");
    }
    const tinygltf::BufferView& view = model_.bufferViews[view_index];
    const std::string view_at = at + "buffer view " + std::to_string(view_index) + ": ";
    if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model_.buffers.size()) {
      throw std::runtime_error(view_at + "buffer " + std::to_string(view.buffer) +
                               " does not exist (the file has " +
                               std::to_string(model_.buffers.size()) + ")");
    }
    const size_t buffer_size = model_.buffers[view.buffer].data.size();
    if (view.byteOffset > buffer_size || view.byteLength > buffer_size - view.byteOffset) {
      throw std::runtime_error(view_at + "bytes " + std::to_string(view.byteOffset) + " to " +
                               std::to_string(view.byteOffset + view.byteLength) +
                               " lie outside buffer " + std::to_string(view.buffer) + " of " +
                               std::to_string(buffer_size) + " bytes" +
                               (buffer_size == 0 ? " (missing buffer?)" : ""));
    }
    size_t stride = element_size;
    if (!tightly_packed && view.byteStride != 0) {
      if (view.byteStride < element_size || view.byteStride > kMaxByteStride) {
        throw std::runtime_error(view_at + "byte stride " + std::to_string(view.byteStride) +
                                 " is not in [" + std::to_string(element_size) + ", " +
                                 std::to_string(kMaxByteStride) + "]");
      }
      stride = view.byteStride;
    }
    // count <= byteLength first, so that (count - 1) * stride cannot overflow.
    if (offset > view.byteLength || count > view.byteLength ||
        (count - 1) * stride + element_size > view.byteLength - offset) {
      throw std::runtime_error(at + std::to_string(count) + " elements of " +
                               std::to_string(element_size) + " bytes, stride " +
                               std::to_string(stride) + ", at offset " + std::to_string(offset) +
                               " reach past the end of buffer view " + std::to_string(view_index) +
                               " (" + std::to_string(view.byteLength) + " bytes)");
    }
    return {model_.buffers[view.buffer].data.data() + view.byteOffset + offset, stride};
  }

  template <typename T>
  void ApplySparse(const tinygltf::Accessor& accessor, size_t components, size_t element_size,
                   const std::string& at, std::vector<T>& values) const {
    const auto& sparse = accessor.sparse;
    const std::string sparse_at = at + "sparse: ";
    if (sparse.count <= 0 || static_cast<size_t>(sparse.count) > accessor.count) {
      throw std::runtime_error(sparse_at + "count " + std::to_string(sparse.count) +
                               " is not in [1, " + std::to_string(accessor.count) + "]");
    }
    const int index_type = sparse.indices.componentType;
    if (index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
        index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        index_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) {
      throw std::runtime_error(sparse_at + "index component type " + std::to_string(index_type) +
                               " (" + ComponentTypeName(index_type) +
                               "), expected an unsigned type");
    }
    if (sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0) {
      throw std::runtime_error(sparse_at + "negative byte offset");
    }
    const size_t count = static_cast<size_t>(sparse.count);
    const auto [index_data, index_stride] =
        ElementRange(sparse.indices.bufferView, static_cast<size_t>(sparse.indices.byteOffset),
                     count, ComponentSize(index_type), sparse_at + "indices: ", true);
    const auto [value_data, value_stride] =
        ElementRange(sparse.values.bufferView, static_cast<size_t>(sparse.values.byteOffset), count,
                     element_size, sparse_at + "values: ", true);
    for (size_t i = 0; i < count; ++i) {
      const double target = DecodeComponent(index_data + i * index_stride, index_type, false);
      if (target >= static_cast<double>(accessor.count)) {
        throw std::runtime_error(
            sparse_at + "index " + std::to_string(static_cast<uint64_t>(target)) +
            " is past the accessor's " + std::to_string(accessor.count) + " elements");
      }
      Decode(value_data + i * value_stride, accessor.componentType, accessor.normalized, components,
             &values[static_cast<size_t>(target) * components]);
    }
  }

  const tinygltf::Model& model_;
  std::string where_;
};

glm::dmat4 LocalMatrix(const tinygltf::Node& node, const std::string& at) {
  auto check = [&](const std::vector<double>& v, size_t size, const char* what) {
    if (!v.empty() && v.size() != size) {
      throw std::runtime_error(at + what + " has " + std::to_string(v.size()) +
                               " numbers, expected " + std::to_string(size));
    }
    for (double x : v) {
      if (!std::isfinite(x)) throw std::runtime_error(at + what + " is not finite");
    }
  };
  check(node.matrix, 16, "matrix");
  check(node.translation, 3, "translation");
  check(node.rotation, 4, "rotation");
  check(node.scale, 3, "scale");
  if (!node.matrix.empty()) return glm::make_mat4(node.matrix.data());  // column-major, like glTF
  glm::dmat4 m(1.0);
  if (!node.translation.empty()) {
    m = glm::translate(m,
                       glm::dvec3(node.translation[0], node.translation[1], node.translation[2]));
  }
  if (!node.rotation.empty()) {
    // glTF stores (x, y, z, w); glm's constructor takes w first.
    glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
    if (!(glm::length(q) > 0.0)) throw std::runtime_error(at + "rotation is a zero quaternion");
    m *= glm::mat4_cast(glm::normalize(q));
  }
  if (!node.scale.empty()) {
    m = glm::scale(m, glm::dvec3(node.scale[0], node.scale[1], node.scale[2]));
  }
  return m;
}

struct NodeInstance {
  int node;
  glm::dmat4 world;
};

// Nodes with a mesh in the scene drawn, with their world matrices, in depth-first order.
std::vector<NodeInstance> SceneNodes(const tinygltf::Model& model, const std::string& where) {
  const size_t node_count = model.nodes.size();
  auto check_node = [&](int node, const std::string& referrer) {
    if (node < 0 || static_cast<size_t>(node) >= node_count) {
      throw std::runtime_error(where + referrer + " refers to node " + std::to_string(node) +
                               " but the file has " + std::to_string(node_count));
    }
  };
  std::vector<int> roots;
  if (!model.scenes.empty()) {
    int scene = model.defaultScene;
    if (scene >= 0 && static_cast<size_t>(scene) >= model.scenes.size()) {
      throw std::runtime_error(where + "default scene " + std::to_string(scene) +
                               " does not exist (the file has " +
                               std::to_string(model.scenes.size()) + ")");
    }
    if (scene < 0) scene = 0;
    roots = model.scenes[scene].nodes;
    for (int root : roots) check_node(root, "scene " + std::to_string(scene));
  } else {
    std::vector<bool> is_child(node_count, false);
    for (size_t n = 0; n < node_count; ++n) {
      for (int child : model.nodes[n].children) {
        check_node(child, "node " + std::to_string(n));
        is_child[child] = true;
      }
    }
    for (size_t n = 0; n < node_count; ++n) {
      if (!is_child[n]) roots.push_back(static_cast<int>(n));
    }
  }

  std::vector<NodeInstance> instances;
  std::vector<bool> visited(node_count, false);
  // Nodes still to visit, each with its parent's world matrix. Explicit, so that a deep hierarchy
  // cannot overflow the call stack.
  std::vector<NodeInstance> to_visit;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it)
    to_visit.push_back({*it, glm::dmat4(1.0)});
  while (!to_visit.empty()) {
    const auto [index, parent_world] = to_visit.back();
    to_visit.pop_back();
    const std::string at = where + "node " + std::to_string(index) + ": ";
    if (visited[index]) {
      throw std::runtime_error(at + "reached twice (glTF nodes must form disjoint trees)");
    }
    visited[index] = true;
    const tinygltf::Node& node = model.nodes[index];
    const glm::dmat4 world = parent_world * LocalMatrix(node, at);
    if (node.mesh >= 0) instances.push_back({index, world});
    for (auto child = node.children.rbegin(); child != node.children.rend(); ++child) {
      check_node(*child, "node " + std::to_string(index));
      to_visit.push_back({*child, world});
    }
  }
  return instances;
}

// Triangle corner indices of a primitive, from its index accessor or 0..n-1, as lists.
std::vector<uint32_t> TriangleIndices(AccessorReader& reader, const tinygltf::Primitive& primitive,
                                      size_t vertex_count, const std::string& role,
                                      const std::string& at) {
  std::vector<uint32_t> corners;
  if (primitive.indices >= 0) {
    corners = reader.Read<uint32_t>(
        primitive.indices, "indices of " + role, TINYGLTF_TYPE_SCALAR,
        {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
         TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT},
        false);
    for (size_t i = 0; i < corners.size(); ++i) {
      if (corners[i] >= vertex_count) {
        throw std::runtime_error(at + "index " + std::to_string(i) + " is " +
                                 std::to_string(corners[i]) + " but there are " +
                                 std::to_string(vertex_count) + " vertices");
      }
    }
  } else {
    corners.resize(vertex_count);
    for (uint32_t i = 0; i < vertex_count; ++i) corners[i] = i;
  }
  const int mode = primitive.mode < 0 ? TINYGLTF_MODE_TRIANGLES : primitive.mode;
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    if (corners.size() % 3 != 0) {
      throw std::runtime_error(at + std::to_string(corners.size()) +
                               " triangle-list indices is not a multiple of 3");
    }
    return corners;
  }
  if (mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
    throw std::runtime_error(at + "primitive mode " + std::to_string(mode) +
                             " is not supported (points and lines cannot be shaded as triangles)");
  }
  if (corners.size() < 3) {
    throw std::runtime_error(at + std::to_string(corners.size()) + " indices make no triangle");
  }
  std::vector<uint32_t> list;
  list.reserve(3 * (corners.size() - 2));
  for (size_t i = 0; i + 2 < corners.size(); ++i) {
    if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      // glTF 2.0 section 3.7.2.1: triangle i is {p_i, p_(i+1+i%2), p_(i+2-i%2)}.
      list.insert(list.end(), {corners[i], corners[i + 1 + i % 2], corners[i + 2 - i % 2]});
    } else {
      list.insert(list.end(),
                  {corners[i + 1], corners[i + 2], corners[0]});  // fan: {p_(i+1), p_(i+2), p_0}
    }
  }
  return list;
}

void CheckFinite(const std::vector<float>& values, float limit, const std::string& at) {
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i]) || std::abs(values[i]) > limit) {
      throw std::runtime_error(at + "value " + std::to_string(i) + " (" +
                               std::to_string(values[i]) + ") is " +
                               (std::isfinite(values[i]) ? "beyond +-1e7" : "not finite"));
    }
  }
}

class SceneBuilder {
 public:
  SceneBuilder(const tinygltf::Model& model, const std::string& path)
      : model_(model),
        path_(path),
        where_("gltf '" + path + "': "),
        file_name_(std::filesystem::path(path).filename().string()),
        reader_(model, where_) {}

  GltfScene Build() {
    if (!model_.extensionsRequired.empty()) {
      throw std::runtime_error(where_ + "requires extension " + model_.extensionsRequired[0] +
                               ", which knurl does not support");
    }
    for (const NodeInstance& instance : SceneNodes(model_, where_)) AddNode(instance);
    if (scene_.meshes.empty())
      throw std::runtime_error(where_ + "the scene has no triangle meshes");
    return std::move(scene_);
  }

 private:
  void AddNode(const NodeInstance& instance) {
    const int mesh_index = model_.nodes[instance.node].mesh;
    if (static_cast<size_t>(mesh_index) >= model_.meshes.size()) {
      throw std::runtime_error(where_ + "node " + std::to_string(instance.node) +
                               " refers to mesh " + std::to_string(mesh_index) +
                               " but the file has " + std::to_string(model_.meshes.size()));
    }
    const glm::dmat3 linear(instance.world);
    const double det = glm::determinant(linear);
    if (!std::isfinite(det)) {
      throw std::runtime_error(where_ + "node " + std::to_string(instance.node) +
                               ": world matrix is not finite");
    }
    if (det == 0.0) return;  // a hidden object: it has no surface to draw
    const tinygltf::Mesh& mesh = model_.meshes[mesh_index];
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
      const std::string role =
          "mesh " + std::to_string(mesh_index) + " primitive " + std::to_string(p);
      Mesh out = LoadPrimitive(mesh.primitives[p], role, instance.world, det);
      out.name = file_name_ + "/" +
                 (mesh.name.empty() ? "mesh " + std::to_string(mesh_index) : mesh.name) +
                 "/primitive " + std::to_string(p) + " (node " + std::to_string(instance.node) +
                 ")";
      scene_.meshes.push_back(std::move(out));
      scene_.materials.push_back(MaterialRefs(mesh.primitives[p].material, role));
    }
  }

  Mesh LoadPrimitive(const tinygltf::Primitive& primitive, const std::string& role,
                     const glm::dmat4& world, double det) {
    const std::string at = where_ + role + ": ";
    auto attribute = [&](const char* name) {
      const auto it = primitive.attributes.find(name);
      return it == primitive.attributes.end() ? -1 : it->second;
    };
    auto attribute_at = [&](const char* name) {
      return where_ + "accessor " + std::to_string(attribute(name)) + " (" + name + " of " + role +
             "): ";
    };
    auto read_floats = [&](const char* name, int type, bool allow_normalized_integers) {
      const std::string of = std::string(name) + " of " + role;
      if (allow_normalized_integers) {
        return reader_.Read<float>(
            attribute(name), of, type,
            {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
             TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT},
            true);
      }
      return reader_.Read<float>(attribute(name), of, type, {TINYGLTF_COMPONENT_TYPE_FLOAT}, false);
    };

    if (attribute("POSITION") < 0) throw std::runtime_error(at + "no POSITION attribute");
    const std::vector<float> positions = read_floats("POSITION", TINYGLTF_TYPE_VEC3, false);
    CheckFinite(positions, kMaxGltfCoordinate, attribute_at("POSITION"));
    const size_t vertex_count = positions.size() / 3;
    if (vertex_count > std::numeric_limits<uint32_t>::max()) {
      throw std::runtime_error(at + "more vertices than 32-bit indices can address");
    }
    auto check_count = [&](const std::vector<float>& values, size_t components, const char* name) {
      if (values.size() != vertex_count * components) {
        throw std::runtime_error(attribute_at(name) + std::to_string(values.size() / components) +
                                 " elements but POSITION has " + std::to_string(vertex_count));
      }
    };

    Mesh mesh;
    const glm::dmat3 linear(world);
    const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(linear));
    const glm::dvec3 translation(world[3]);
    mesh.positions.resize(vertex_count);
    for (size_t v = 0; v < vertex_count; ++v) {
      const glm::dvec3 p =
          linear * glm::dvec3(positions[3 * v], positions[3 * v + 1], positions[3 * v + 2]) +
          translation;
      for (int c = 0; c < 3; ++c) {
        if (!(std::abs(p[c]) <= kMaxGltfCoordinate)) {
          throw std::runtime_error(at + "vertex " + std::to_string(v) +
                                   " is beyond +-1e7 (or not finite) after its node transform");
        }
      }
      mesh.positions[v] = glm::vec3(p);
    }

    if (attribute("NORMAL") >= 0) {
      const std::vector<float> normals = read_floats("NORMAL", TINYGLTF_TYPE_VEC3, false);
      check_count(normals, 3, "NORMAL");
      CheckFinite(normals, kMaxGltfCoordinate, attribute_at("NORMAL"));
      mesh.normals.resize(vertex_count);
      for (size_t v = 0; v < vertex_count; ++v) {
        const glm::dvec3 n =
            normal_matrix * glm::dvec3(normals[3 * v], normals[3 * v + 1], normals[3 * v + 2]);
        const double length = glm::length(n);
        if (!(length > 0.0) || !std::isfinite(length)) {
          throw std::runtime_error(attribute_at("NORMAL") + "normal " + std::to_string(v) +
                                   " is zero");
        }
        mesh.normals[v] = glm::vec3(n / length);
      }
      if (attribute("TANGENT") >= 0) {
        const std::vector<float> tangents = read_floats("TANGENT", TINYGLTF_TYPE_VEC4, false);
        check_count(tangents, 4, "TANGENT");
        CheckFinite(tangents, kMaxGltfCoordinate, attribute_at("TANGENT"));
        mesh.tangents.resize(vertex_count);
        const float mirror = det < 0.0 ? -1.0f : 1.0f;
        for (size_t v = 0; v < vertex_count; ++v) {
          const glm::dvec3 t =
              linear * glm::dvec3(tangents[4 * v], tangents[4 * v + 1], tangents[4 * v + 2]);
          const double length = glm::length(t);
          const float w = tangents[4 * v + 3];
          if (!(length > 0.0) || !std::isfinite(length) || w == 0.0f) {
            throw std::runtime_error(attribute_at("TANGENT") + "tangent " + std::to_string(v) +
                                     (w == 0.0f ? " has w = 0, expected +-1" : " is zero"));
          }
          mesh.tangents[v] = glm::vec4(glm::vec3(t / length), (w > 0.0f ? 1.0f : -1.0f) * mirror);
        }
      }
    }

    if (attribute("TEXCOORD_0") >= 0) {
      const std::vector<float> uvs = read_floats("TEXCOORD_0", TINYGLTF_TYPE_VEC2, true);
      check_count(uvs, 2, "TEXCOORD_0");
      CheckFinite(uvs, kMaxGltfCoordinate, attribute_at("TEXCOORD_0"));
      mesh.uvs.resize(vertex_count);
      for (size_t v = 0; v < vertex_count; ++v) {
        mesh.uvs[v] = glm::vec2(uvs[2 * v], 1.0f - uvs[2 * v + 1]);  // glTF's v = 0 is the top row
      }
    }

    mesh.indices = TriangleIndices(reader_, primitive, vertex_count, role, at);
    if (det < 0.0) {
      // glTF 2.0 section 3.7.2.1: a negative determinant makes the front faces clockwise.
      for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
      }
    }
    if (mesh.indices.empty()) throw std::runtime_error(at + "no triangles");
    return mesh;
  }

  GltfMaterialRefs MaterialRefs(int material_index, const std::string& role) {
    GltfMaterialRefs refs;
    if (material_index < 0) return refs;
    if (static_cast<size_t>(material_index) >= model_.materials.size()) {
      throw std::runtime_error(where_ + role + " uses material " + std::to_string(material_index) +
                               " but the file has " + std::to_string(model_.materials.size()));
    }
    const tinygltf::Material& material = model_.materials[material_index];
    const std::string at = where_ + "material " + std::to_string(material_index) + ": ";
    refs.name = material.name;
    const std::vector<double>& factor = material.pbrMetallicRoughness.baseColorFactor;
    if (factor.size() != 4) {
      throw std::runtime_error(at + "baseColorFactor has " + std::to_string(factor.size()) +
                               " numbers, expected 4");
    }
    for (int c = 0; c < 4; ++c) {
      if (!std::isfinite(factor[c])) throw std::runtime_error(at + "baseColorFactor is not finite");
      refs.base_color_factor[c] = static_cast<float>(factor[c]);
    }
    const tinygltf::TextureInfo& base_color = material.pbrMetallicRoughness.baseColorTexture;
    if (base_color.index >= 0) {
      refs.base_color_image =
          ImageOfTexture(base_color.index, base_color.texCoord, at + "baseColorTexture: ");
    }
    const tinygltf::NormalTextureInfo& normal = material.normalTexture;
    if (normal.index >= 0) {
      refs.normal_image = ImageOfTexture(normal.index, normal.texCoord, at + "normalTexture: ");
      if (!std::isfinite(normal.scale))
        throw std::runtime_error(at + "normalTexture scale is not finite");
      refs.normal_scale = static_cast<float>(normal.scale);
    }
    return refs;
  }

  // Index in scene_.images of the image texture `texture_index` samples, adding it on first use.
  int ImageOfTexture(int texture_index, int tex_coord, const std::string& at) {
    if (tex_coord != 0) {
      throw std::runtime_error(at + "uses TEXCOORD_" + std::to_string(tex_coord) +
                               "; only TEXCOORD_0 is loaded");
    }
    if (texture_index < 0 || static_cast<size_t>(texture_index) >= model_.textures.size()) {
      throw std::runtime_error(at + "texture " + std::to_string(texture_index) +
                               " does not exist (the file has " +
                               std::to_string(model_.textures.size()) + ")");
    }
    const int source = model_.textures[texture_index].source;
    if (source < 0 || static_cast<size_t>(source) >= model_.images.size()) {
      throw std::runtime_error(at + "texture " + std::to_string(texture_index) + " has image " +
                               std::to_string(source) + ", which does not exist");
    }
    if (const auto it = image_slot_.find(source); it != image_slot_.end()) return it->second;
    scene_.images.push_back(ConvertImage(source));
    return image_slot_[source] = static_cast<int>(scene_.images.size() - 1);
  }

  GltfImage ConvertImage(int image_index) const {
    const tinygltf::Image& image = model_.images[image_index];
    const std::string at =
        where_ + "image " + std::to_string(image_index) +
        (image.uri.empty() || image.uri.rfind("data:", 0) == 0 ? "" : " '" + image.uri + "'") +
        ": ";
    GltfImage out;
    const bool external =
        image.bufferView < 0 && !image.uri.empty() && image.uri.rfind("data:", 0) != 0;
    if (external) {
      out.path = (std::filesystem::path(path_).parent_path() / PercentDecode(image.uri))
                     .lexically_normal()
                     .string();
    }
    out.mime_type = image.mimeType;
    if (image.image.empty() || image.width <= 0 || image.height <= 0) {
      throw std::runtime_error(at + (external ? "file missing or not decodable" : "not decodable"));
    }
    // tinygltf has stb_image expand every image to RGBA (a grey one arrives as g, g, g, 255).
    if (image.component != 4 || (image.bits != 8 && image.bits != 16)) {
      throw std::runtime_error(at + std::to_string(image.component) + " channels of " +
                               std::to_string(image.bits) + " bits, expected RGBA of 8 or 16");
    }
    const size_t width = static_cast<size_t>(image.width);
    const size_t height = static_cast<size_t>(image.height);
    const size_t bytes = static_cast<size_t>(image.bits / 8);
    if (image.image.size() != width * height * 4 * bytes) {
      throw std::runtime_error(at + "decoded size does not match " + std::to_string(width) + "x" +
                               std::to_string(height));
    }
    out.pixels.width = image.width;
    out.pixels.height = image.height;
    out.pixels.texels.resize(width * height);
    auto channel = [&](size_t texel, size_t c) -> uint32_t {
      const unsigned char* p = &image.image[(texel * 4 + c) * bytes];
      if (bytes == 1) return p[0];
      uint16_t v;
      std::memcpy(&v, p, 2);
      return (uint32_t{v} * 255 + 32767) / 65535;  // nearest 8-bit value
    };
    for (size_t y = 0; y < height; ++y) {
      for (size_t x = 0; x < width; ++x) {
        const size_t texel = y * width + x;
        // Bottom row first.
        out.pixels.texels[(height - 1 - y) * width + x] =
            PackRgba8(channel(texel, 0), channel(texel, 1), channel(texel, 2), channel(texel, 3));
      }
    }
    return out;
  }

  const tinygltf::Model& model_;
  std::string path_;
  std::string where_;
  std::string file_name_;
  AccessorReader reader_;
  GltfScene scene_;
  std::map<int, int> image_slot_;  // glTF image index -> index in scene_.images
};

}  // namespace

GltfScene LoadGltf(const std::string& path) {
  const std::string where = "gltf '" + path + "': ";
  const bool binary = StartsWithGlbMagic(path, where);
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string error, warning;
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &error, &warning, path)
                         : loader.LoadASCIIFromFile(&model, &error, &warning, path);
  if (!ok) {
    const std::string reason = OneLine(error);
    throw std::runtime_error(where + (reason.empty() ? "tinygltf could not parse the file" : reason));
  }
  return SceneBuilder(model, path).Build();
}

}  // namespace knurl
