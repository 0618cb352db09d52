// glTF 2.0 binary (.glb) out and in, with tinygltf (Debian's libtinygltf-dev, whose shared
// library holds the implementation): see sealdec/scene_io.h for what is written.

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "sealdec/error.h"
#include "sealdec/scene_io.h"

namespace sealdec {
namespace {

/// glTF's colour factors are linear; the palette is sRGB.
double linearFromSrgb(std::uint8_t c) {
  const double s = c / 255.0;
  return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4);
}
std::uint8_t srgbFromLinear(double l) {
  const double s = l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1 / 2.4) - 0.055;
  return static_cast<std::uint8_t>(std::lround(std::clamp(s, 0.0, 1.0) * 255));
}

template <class T>
void appendBytes(std::vector<unsigned char>& buffer, const T& value) {
  const auto* p = reinterpret_cast<const unsigned char*>(&value);
  buffer.insert(buffer.end(), p, p + sizeof value);
}

int addView(tinygltf::Model& model, std::size_t offset, std::size_t length, int target) {
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = offset;
  view.byteLength = length;
  view.target = target;
  model.bufferViews.push_back(view);
  return static_cast<int>(model.bufferViews.size() - 1);
}

/// Appends one mesh's positions and indices to the buffer, with their views and accessors;
/// returns the accessors (positions, indices).
std::pair<int, int> addGeometry(tinygltf::Model& model, const TriMesh& mesh) {
  std::vector<unsigned char>& buffer = model.buffers[0].data;
  // Every item is 4 bytes, so every view starts 4-byte aligned.
  const std::size_t positionsAt = buffer.size();
  std::vector<double> lo(3, std::numeric_limits<double>::infinity()), hi(3, -std::numeric_limits<double>::infinity());
  for (const Vec3& p : mesh.points)
    for (int k = 0; k < 3; ++k) {
      const float f = static_cast<float>(p[k]);
      appendBytes(buffer, f);
      // min and max of the stored floats, as the spec requires.
      lo[k] = std::min(lo[k], double{f});
      hi[k] = std::max(hi[k], double{f});
    }
  const int positionView = addView(model, positionsAt, buffer.size() - positionsAt, TINYGLTF_TARGET_ARRAY_BUFFER);
  const std::size_t indicesAt = buffer.size();
  for (const Triangle& t : mesh.faces)
    for (Index v : t) appendBytes(buffer, std::uint32_t{v});
  const int indexView = addView(model, indicesAt, buffer.size() - indicesAt, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);

  tinygltf::Accessor positions;
  positions.bufferView = positionView;
  positions.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  positions.type = TINYGLTF_TYPE_VEC3;
  positions.count = mesh.points.size();
  positions.minValues = lo;
  positions.maxValues = hi;
  model.accessors.push_back(positions);
  tinygltf::Accessor indices;
  indices.bufferView = indexView;
  indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  indices.type = TINYGLTF_TYPE_SCALAR;
  indices.count = 3 * mesh.faces.size();
  model.accessors.push_back(indices);
  const int first = static_cast<int>(model.accessors.size() - 2);
  return {first, first + 1};
}

}  // namespace

std::string encodeGlb(std::span<const NamedMesh> meshes) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "sealdec";
  model.buffers.emplace_back();
  std::size_t bytes = 0;
  for (const NamedMesh& m : meshes) {
    if (!m.mesh) throw Error(ErrorCode::InvalidArgument, "cannot write a glTF file: mesh " + m.name + " is missing");
    for (const Triangle& t : m.mesh->faces)
      for (Index v : t)
        if (v >= m.mesh->points.size())
          throw Error(ErrorCode::InvalidArgument,
                      "cannot write a glTF file: a face of " + m.name + " references a vertex out of range");
    bytes += 12 * m.mesh->points.size() + 12 * m.mesh->faces.size();
  }
  // The GLB header's lengths are 32-bit.
  if (bytes > std::numeric_limits<std::uint32_t>::max() - (std::size_t{1} << 24))
    throw Error(ErrorCode::InvalidArgument, "cannot write a glTF file: the meshes need more than 4 GiB");
  model.buffers[0].data.reserve(bytes);
  tinygltf::Scene scene;
  scene.name = "sealdec";
  for (const NamedMesh& m : meshes) {
    const auto [positions, indices] = addGeometry(model, *m.mesh);
    tinygltf::Material material;
    material.name = m.name;
    material.pbrMetallicRoughness.baseColorFactor = {linearFromSrgb(m.colour.r), linearFromSrgb(m.colour.g),
                                                     linearFromSrgb(m.colour.b), 1.0};
    material.pbrMetallicRoughness.metallicFactor = 0;
    material.pbrMetallicRoughness.roughnessFactor = 0.8;
    model.materials.push_back(material);
    tinygltf::Primitive primitive;
    primitive.attributes["POSITION"] = positions;
    primitive.indices = indices;
    primitive.material = static_cast<int>(model.materials.size() - 1);
    primitive.mode = TINYGLTF_MODE_TRIANGLES;
    tinygltf::Mesh mesh;
    mesh.name = m.name;
    mesh.primitives.push_back(primitive);
    model.meshes.push_back(mesh);
    tinygltf::Node node;
    node.name = m.name;
    node.mesh = static_cast<int>(model.meshes.size() - 1);
    model.nodes.push_back(node);
    scene.nodes.push_back(static_cast<int>(model.nodes.size() - 1));
  }
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/false, /*writeBinary=*/true))
    throw Error(ErrorCode::WriteFailed, "cannot encode the glTF file");
  return std::move(out).str();
}

namespace {

/// The accessor's elements as `count` × `components` values of type T, checked against its
/// buffer view and buffer.
template <class T>
std::vector<T> accessorValues(const tinygltf::Model& model, int index, int componentType, int type,
                              const std::string& name) {
  auto fail = [&](const std::string& why) { throw Error(ErrorCode::ParseError, name + ": " + why); };
  if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size()) fail("an accessor index out of range");
  const tinygltf::Accessor& a = model.accessors[static_cast<std::size_t>(index)];
  if (a.componentType != componentType || a.type != type) fail("an accessor of an unexpected type");
  if (a.bufferView < 0 || static_cast<std::size_t>(a.bufferView) >= model.bufferViews.size())
    fail("a sparse or viewless accessor");
  const tinygltf::BufferView& view = model.bufferViews[static_cast<std::size_t>(a.bufferView)];
  const std::size_t components = type == TINYGLTF_TYPE_VEC3 ? 3 : 1;
  const std::size_t stride = view.byteStride ? view.byteStride : components * sizeof(T);
  if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size())
    fail("a buffer index out of range");
  const std::vector<unsigned char>& data = model.buffers[static_cast<std::size_t>(view.buffer)].data;
  if (a.count > data.size()) fail("an accessor counts more elements than its buffer has bytes");
  const std::size_t begin = view.byteOffset + a.byteOffset;
  if (a.count > 0 && (begin + (a.count - 1) * stride + components * sizeof(T) > view.byteOffset + view.byteLength ||
                      view.byteOffset + view.byteLength > data.size()))
    fail("an accessor reaches past its buffer");
  std::vector<T> values(a.count * components);
  for (std::size_t i = 0; i < a.count; ++i)
    std::memcpy(&values[i * components], data.data() + begin + i * stride, components * sizeof(T));
  return values;
}

/// The indices of a primitive, whatever their integer type.
std::vector<std::uint32_t> primitiveIndices(const tinygltf::Model& model, int index, const std::string& name) {
  if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size())
    throw Error(ErrorCode::ParseError, name + ": a primitive without indices");
  switch (model.accessors[static_cast<std::size_t>(index)].componentType) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return accessorValues<std::uint32_t>(model, index, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                                           name);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      const auto v = accessorValues<std::uint16_t>(model, index, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                                   TINYGLTF_TYPE_SCALAR, name);
      return {v.begin(), v.end()};
    }
    default:
      throw Error(ErrorCode::ParseError, name + ": indices of an unsupported type");
  }
}

/// Adds a triangle primitive's geometry to `mesh`.
void addPrimitive(const tinygltf::Model& model, const tinygltf::Primitive& primitive, TriMesh& mesh,
                  const std::string& name) {
  if (primitive.mode != TINYGLTF_MODE_TRIANGLES)
    throw Error(ErrorCode::ParseError, name + ": a primitive that is not triangles");
  const auto position = primitive.attributes.find("POSITION");
  if (position == primitive.attributes.end())
    throw Error(ErrorCode::ParseError, name + ": a primitive without positions");
  const std::vector<float> xyz =
      accessorValues<float>(model, position->second, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, name);
  const std::vector<std::uint32_t> indices = primitiveIndices(model, primitive.indices, name);
  if (indices.size() % 3 != 0)
    throw Error(ErrorCode::ParseError, name + ": an index count that is not a multiple of 3");
  const Index offset = mesh.numVertices();
  const std::size_t vertices = xyz.size() / 3;
  for (std::size_t i = 0; i < xyz.size(); i += 3) mesh.points.push_back({xyz[i], xyz[i + 1], xyz[i + 2]});
  for (std::size_t i = 0; i < indices.size(); i += 3) {
    for (int k = 0; k < 3; ++k)
      if (indices[i + k] >= vertices) throw Error(ErrorCode::ParseError, name + ": an index out of range");
    mesh.faces.push_back({indices[i] + offset, indices[i + 1] + offset, indices[i + 2] + offset});
  }
}

}  // namespace

std::vector<ReadNamedMesh> readGlb(std::string_view bytes, const std::string& name) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string error, warning;
  if (!loader.LoadBinaryFromMemory(&model, &error, &warning, reinterpret_cast<const unsigned char*>(bytes.data()),
                                   static_cast<unsigned int>(bytes.size())))
    throw Error(ErrorCode::ParseError,
                name + ": " + (error.empty() ? "not a glTF binary" : error.substr(0, error.find('\n'))));
  std::vector<ReadNamedMesh> out;
  for (const tinygltf::Node& node : model.nodes) {
    if (node.mesh < 0) continue;
    if (static_cast<std::size_t>(node.mesh) >= model.meshes.size())
      throw Error(ErrorCode::ParseError, name + ": a node's mesh is out of range");
    const tinygltf::Mesh& mesh = model.meshes[static_cast<std::size_t>(node.mesh)];
    ReadNamedMesh read;
    read.name = node.name.empty() ? mesh.name : node.name;
    for (const tinygltf::Primitive& primitive : mesh.primitives) {
      addPrimitive(model, primitive, read.mesh, name);
      if (primitive.material >= 0 && static_cast<std::size_t>(primitive.material) < model.materials.size()) {
        const std::vector<double>& c =
            model.materials[static_cast<std::size_t>(primitive.material)].pbrMetallicRoughness.baseColorFactor;
        if (c.size() >= 3) read.colour = {srgbFromLinear(c[0]), srgbFromLinear(c[1]), srgbFromLinear(c[2])};
      }
    }
    out.push_back(std::move(read));
  }
  return out;
}

}  // namespace sealdec
