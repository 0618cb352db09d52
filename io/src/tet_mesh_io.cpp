// A decomposition's tet mesh as VTK XML (.vtu, ASCII) and Gmsh 4.1 ASCII (.msh), and readers
// for what they write (sealdec/tet_mesh_io.h).

#include "sealdec/tet_mesh_io.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <unordered_map>

#include "io_detail.h"
#include "sealdec/error.h"
#include "sealdec/mesh_io.h"

namespace sealdec {

using detail::appendDouble;
using detail::appendUint;
using detail::TextCursor;

namespace {

constexpr int kVtkTetra = 10, kVtkTriangle = 5;
constexpr int kGmshTetra = 4, kGmshTriangle = 2;

/// Refuses a mesh whose arrays disagree or whose indices leave `points`: no reader would take its file.
void checkConsistent(const PartTetMesh& m) {
  auto refuse = [](const std::string& why) {
    throw Error(ErrorCode::InvalidArgument, "cannot write the tet mesh: " + why);
  };
  if (m.tetPart.size() != m.tets.size())
    refuse("tetPart has " + std::to_string(m.tetPart.size()) + " entries for " + std::to_string(m.tets.size()) +
           " tets");
  if (m.boundaryPart.size() != m.boundary.size()) refuse("boundaryPart and boundary differ in size");
  const std::size_t n = m.points.size();
  for (const Tet& t : m.tets)
    for (Index v : t)
      if (v >= n) refuse("a tet references point " + std::to_string(v) + " of " + std::to_string(n));
  for (const Triangle& t : m.boundary)
    for (Index v : t)
      if (v >= n) refuse("a boundary face references point " + std::to_string(v) + " of " + std::to_string(n));
}

Index partCount(const PartTetMesh& m) {
  Index parts = 0;
  for (Index p : m.tetPart) parts = std::max(parts, p + 1);
  for (Index p : m.boundaryPart) parts = std::max(parts, p + 1);
  return parts;
}

template <class Cell>
void appendIndices(std::string& out, const Cell& cell, std::uint64_t add) {
  for (std::size_t k = 0; k < cell.size(); ++k) {
    out += k ? " " : "";
    appendUint(out, cell[k] + add);
  }
}

}  // namespace

std::optional<TetMeshFormat> tetMeshFormatFromPath(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".vtu") return TetMeshFormat::Vtu;
  if (ext == ".msh") return TetMeshFormat::Gmsh;
  return std::nullopt;
}

std::string encodeVtu(const PartTetMesh& m) {
  checkConsistent(m);
  const std::size_t cells = m.tets.size() + m.boundary.size();
  std::string out;
  out.reserve(64 * m.points.size() + 40 * cells);
  out +=
      "<?xml version=\"1.0\"?>\n"
      "<!-- sealdec: tets with their part, then the boundary triangles (cell data boundary = 1) -->\n"
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
      "<UnstructuredGrid>\n<Piece NumberOfPoints=\"";
  appendUint(out, m.points.size());
  out += "\" NumberOfCells=\"";
  appendUint(out, cells);
  out += "\">\n<Points>\n<DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const Vec3& p : m.points) detail::appendPointLine(out, p);
  out += "</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const Tet& t : m.tets) appendIndices(out, t, 0), out += '\n';
  for (const Triangle& t : m.boundary) appendIndices(out, t, 0), out += '\n';
  out += "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  std::uint64_t offset = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    offset += c < m.tets.size() ? 4 : 3;
    appendUint(out, offset);
    out += '\n';
  }
  out += "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < cells; ++c) out += c < m.tets.size() ? "10\n" : "5\n";
  out +=
      "</DataArray>\n</Cells>\n<CellData Scalars=\"part\">\n<DataArray type=\"Int32\" Name=\"part\" "
      "format=\"ascii\">\n";
  for (Index p : m.tetPart) appendUint(out, p), out += '\n';
  for (Index p : m.boundaryPart) appendUint(out, p), out += '\n';
  out += "</DataArray>\n<DataArray type=\"UInt8\" Name=\"boundary\" format=\"ascii\">\n";
  for (std::size_t c = 0; c < cells; ++c) out += c < m.tets.size() ? "0\n" : "1\n";
  out += "</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  return out;
}

namespace {

/// A line of counts: "a b c d".
void appendCounts(std::string& out, std::initializer_list<std::uint64_t> values) {
  bool first = true;
  for (std::uint64_t v : values) {
    if (!first) out += ' ';
    appendUint(out, v);
    first = false;
  }
  out += '\n';
}

/// Per part, the bounding box of the nodes of its tets (Gmsh's entities carry one).
std::vector<Box> partBoxes(const PartTetMesh& m, Index parts) {
  std::vector<Box> boxes(parts);
  for (std::size_t t = 0; t < m.tets.size(); ++t)
    for (Index v : m.tets[t]) boxes[m.tetPart[t]].extend(m.points[v]);
  for (std::size_t f = 0; f < m.boundary.size(); ++f)
    for (Index v : m.boundary[f]) boxes[m.boundaryPart[f]].extend(m.points[v]);
  return boxes;
}

void appendEntity(std::string& out, Index tag, const Box& box, Index physical) {
  appendUint(out, tag);
  for (Vec3 corner : {box.lo, box.hi})
    for (int k = 0; k < 3; ++k) out += ' ', appendDouble(out, box.empty() ? 0.0 : corner[k]);
  out += " 1 ";
  appendUint(out, physical);
  out += " 0\n";  // no bounding entities
}

/// Gmsh's element blocks: per part, its elements of one kind, in order.
template <class Cell>
void appendElementBlocks(std::string& out, const std::vector<Cell>& cells, const std::vector<Index>& cellPart,
                         Index parts, int dimension, int type, std::uint64_t& tag) {
  std::vector<std::vector<std::size_t>> byPart(parts);
  for (std::size_t c = 0; c < cells.size(); ++c) byPart[cellPart[c]].push_back(c);
  for (Index p = 0; p < parts; ++p) {
    if (byPart[p].empty()) continue;
    appendCounts(out,
                 {static_cast<std::uint64_t>(dimension), p + 1u, static_cast<std::uint64_t>(type), byPart[p].size()});
    for (std::size_t c : byPart[p]) {
      appendUint(out, tag++);
      out += ' ';
      appendIndices(out, cells[c], 1);
      out += '\n';
    }
  }
}

template <class Cell>
Index nonEmptyParts(const std::vector<Cell>& cells, const std::vector<Index>& cellPart, Index parts) {
  std::vector<std::uint8_t> used(parts, 0);
  for (std::size_t c = 0; c < cells.size(); ++c) used[cellPart[c]] = 1;
  return static_cast<Index>(std::count(used.begin(), used.end(), 1));
}

}  // namespace

std::string encodeGmsh(const PartTetMesh& m) {
  checkConsistent(m);
  const Index parts = partCount(m);
  const std::vector<Box> boxes = partBoxes(m, parts);
  // Gmsh skips sections it does not know, such as $Comments.
  std::string out =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Comments\nwritten by sealdec: a volume and a physical "
      "group part-NNN per part, the boundary triangles in the physical group boundary\n$EndComments\n"
      "$PhysicalNames\n";
  out += std::to_string(parts + 1) + "\n2 1 \"boundary\"\n";
  char name[32];
  for (Index p = 0; p < parts; ++p) {
    std::snprintf(name, sizeof name, "part-%03u", p);
    out += "3 " + std::to_string(p + 1) + " \"" + name + "\"\n";
  }
  out += "$EndPhysicalNames\n$Entities\n";
  std::vector<std::uint8_t> hasFaces(parts, 0), hasTets(parts, 0);
  for (Index p : m.boundaryPart) hasFaces[p] = 1;
  for (Index p : m.tetPart) hasTets[p] = 1;
  appendCounts(out, {0, 0, nonEmptyParts(m.boundary, m.boundaryPart, parts), nonEmptyParts(m.tets, m.tetPart, parts)});
  for (Index p = 0; p < parts; ++p)
    if (hasFaces[p]) appendEntity(out, p + 1, boxes[p], 1);
  for (Index p = 0; p < parts; ++p)
    if (hasTets[p]) appendEntity(out, p + 1, boxes[p], p + 1);
  out += "$EndEntities\n$Nodes\n";
  const std::size_t n = m.points.size();
  // Every node in one block, on the first part's volume.
  const Index firstVolume = static_cast<Index>(std::find(hasTets.begin(), hasTets.end(), 1) - hasTets.begin()) + 1;
  appendCounts(out, {n ? 1u : 0u, n, n ? 1u : 0u, n});
  if (n) {
    appendCounts(out, {3, firstVolume, 0, n});
    for (std::size_t v = 0; v < n; ++v) appendUint(out, v + 1), out += '\n';
    for (const Vec3& p : m.points) detail::appendPointLine(out, p);
  }
  out += "$EndNodes\n$Elements\n";
  const std::size_t elements = m.tets.size() + m.boundary.size();
  const Index blocks = nonEmptyParts(m.tets, m.tetPart, parts) + nonEmptyParts(m.boundary, m.boundaryPart, parts);
  appendCounts(out, {blocks, elements, elements ? 1u : 0u, elements});
  std::uint64_t tag = 1;
  appendElementBlocks(out, m.tets, m.tetPart, parts, 3, kGmshTetra, tag);
  appendElementBlocks(out, m.boundary, m.boundaryPart, parts, 2, kGmshTriangle, tag);
  out += "$EndElements\n";
  return out;
}

void writeTetMesh(const std::filesystem::path& path, const PartTetMesh& mesh) {
  const std::optional<TetMeshFormat> format = tetMeshFormatFromPath(path);
  if (!format) throw Error(ErrorCode::InvalidArgument, path.string() + ": a tet mesh is written as .vtu or .msh");
  writeFileBytes(path, *format == TetMeshFormat::Vtu ? encodeVtu(mesh) : encodeGmsh(mesh));
}

namespace {

/// The value of attribute `name` in the tag text `tag` ("" when absent).
std::string_view attribute(std::string_view tag, std::string_view name) {
  std::string key(" ");
  key.append(name).append("=\"");
  const std::size_t at = tag.find(key);
  if (at == std::string_view::npos) return {};
  const std::size_t begin = at + key.size(), end = tag.find('"', begin);
  return end == std::string_view::npos ? std::string_view{} : tag.substr(begin, end - begin);
}

/// The numbers of the DataArray named `array` of a VTU file.
std::vector<double> vtuArray(std::string_view data, std::string_view array, const std::string& name) {
  for (std::size_t at = data.find("<DataArray"); at != std::string_view::npos; at = data.find("<DataArray", at + 1)) {
    const std::size_t close = data.find('>', at);
    if (close == std::string_view::npos) break;
    const std::string_view tag = data.substr(at, close - at);
    if (attribute(tag, "Name") != array) continue;
    if (attribute(tag, "format") != "ascii")
      detail::fail(name, "DataArray " + std::string(array) + " is not ASCII; only ASCII VTU files are read");
    const std::size_t end = data.find("</DataArray>", close);
    if (end == std::string_view::npos) detail::fail(name, "DataArray " + std::string(array) + " is not closed");
    const std::string_view body = data.substr(close + 1, end - close - 1);
    TextCursor in(body, name, '\0');
    std::vector<double> values;
    while (in.nextToken()) values.push_back(in.number("a number"));
    return values;
  }
  detail::fail(name, "no DataArray named " + std::string(array));
}

Index indexValue(double v, std::size_t limit, const std::string& name, const char* what) {
  if (!(v >= 0 && v < static_cast<double>(limit)) || v != std::floor(v))
    detail::fail(name, std::string(what) + " out of range");
  return static_cast<Index>(v);
}

}  // namespace

PartTetMesh readVtu(std::string_view data, const std::string& name) {
  if (data.find("<VTKFile") == std::string_view::npos || data.find("UnstructuredGrid") == std::string_view::npos)
    detail::fail(name, "not a VTK XML unstructured grid");
  const std::vector<double> xyz = vtuArray(data, "Points", name), connectivity = vtuArray(data, "connectivity", name),
                            offsets = vtuArray(data, "offsets", name), types = vtuArray(data, "types", name),
                            part = vtuArray(data, "part", name);
  if (xyz.size() % 3 != 0) detail::fail(name, "the point coordinates are not triples");
  if (offsets.size() != types.size() || part.size() != types.size())
    detail::fail(name, "the cell arrays differ in length");
  PartTetMesh m;
  for (std::size_t i = 0; i < xyz.size(); i += 3) m.points.push_back({xyz[i], xyz[i + 1], xyz[i + 2]});
  std::size_t begin = 0;
  for (std::size_t c = 0; c < types.size(); ++c) {
    const std::size_t end = indexValue(offsets[c], connectivity.size() + 1, name, "a cell offset");
    const std::size_t corners = end >= begin ? end - begin : 0;
    const int type = static_cast<int>(types[c]);
    if (!((type == kVtkTetra && corners == 4) || (type == kVtkTriangle && corners == 3)))
      detail::fail(name, "cell " + std::to_string(c) + " is neither a tet nor a triangle");
    std::array<Index, 4> v{};
    for (std::size_t k = 0; k < corners; ++k)
      v[k] = indexValue(connectivity[begin + k], m.points.size(), name, "a cell's point");
    const Index p = indexValue(part[c], kInvalid, name, "a part");
    if (type == kVtkTetra) {
      m.tets.push_back(v);
      m.tetPart.push_back(p);
    } else {
      m.boundary.push_back({v[0], v[1], v[2]});
      m.boundaryPart.push_back(p);
    }
    begin = end;
  }
  return m;
}

namespace {

/// Moves past the line "$Name" that starts the section.
void findSection(TextCursor& in, std::string_view section, const std::string& name) {
  while (in.nextToken()) {
    const std::string_view token = in.token();
    if (token == section) return;
    in.skipLine();
  }
  detail::fail(name, "no " + std::string(section) + " section");
}

std::uint64_t count(TextCursor& in, const char* what) {
  const std::int64_t v = in.integer(what);
  if (v < 0) in.fail(std::string("negative ") + what);
  return static_cast<std::uint64_t>(v);
}

/// $Entities: per (dimension, entity tag), the entity's first physical tag (0 if none).
std::unordered_map<std::uint64_t, std::int64_t> readEntities(TextCursor& in) {
  std::unordered_map<std::uint64_t, std::int64_t> physical;
  std::uint64_t counts[4];
  for (auto& c : counts) in.nextToken(), c = count(in, "an entity count");
  for (int dim = 0; dim < 4; ++dim)
    for (std::uint64_t e = 0; e < counts[dim]; ++e) {
      in.nextToken();
      const std::int64_t tag = in.integer("an entity tag");
      for (int k = 0; k < (dim == 0 ? 3 : 6); ++k) in.number("a bounding box coordinate");
      const std::uint64_t tags = count(in, "a physical tag count");
      std::int64_t first = 0;
      for (std::uint64_t k = 0; k < tags; ++k) {
        const std::int64_t t = in.integer("a physical tag");
        if (k == 0) first = t;
      }
      physical[(static_cast<std::uint64_t>(dim) << 60) | static_cast<std::uint64_t>(tag)] = first;
      in.skipLine();  // bounding entities
    }
  return physical;
}

}  // namespace

PartTetMesh readGmsh(std::string_view data, const std::string& name) {
  TextCursor in(data, name, '\0');
  findSection(in, "$MeshFormat", name);
  in.nextToken();
  if (in.token() != "4.1") in.fail("only Gmsh 4.1 meshes are read");
  if (in.integer("the file type") != 0) in.fail("only ASCII Gmsh meshes are read");
  std::unordered_map<std::uint64_t, std::int64_t> physical;
  const bool entities = data.find("$Entities") != std::string_view::npos;
  if (entities) {
    findSection(in, "$Entities", name);
    physical = readEntities(in);
  }
  findSection(in, "$Nodes", name);
  in.nextToken();
  const std::uint64_t nodeBlocks = count(in, "a block count");
  const std::uint64_t nodes = count(in, "a node count");
  in.skipLine();
  PartTetMesh m;
  m.points.reserve(detail::safeReserve(nodes, in.remaining(), 6));
  std::unordered_map<std::int64_t, Index> nodeIndex;
  for (std::uint64_t b = 0; b < nodeBlocks; ++b) {
    in.nextToken();
    in.integer("an entity dimension"), in.integer("an entity tag");
    if (in.integer("the parametric flag") != 0) in.fail("parametric nodes are not read");
    const std::uint64_t n = count(in, "a node count");
    std::vector<std::int64_t> tags;
    for (std::uint64_t k = 0; k < n && in.nextToken(); ++k) tags.push_back(in.integer("a node tag"));
    for (std::int64_t tag : tags) {
      in.nextToken();
      const double x = in.coordinate(), y = in.coordinate(), z = in.coordinate();
      nodeIndex[tag] = static_cast<Index>(m.points.size());
      m.points.push_back({x, y, z});
    }
  }
  findSection(in, "$Elements", name);
  in.nextToken();
  const std::uint64_t blocks = count(in, "a block count");
  in.skipLine();
  for (std::uint64_t b = 0; b < blocks; ++b) {
    in.nextToken();
    const std::int64_t dim = in.integer("an entity dimension"), entity = in.integer("an entity tag");
    const std::int64_t type = in.integer("an element type");
    const std::uint64_t n = count(in, "an element count");
    if (type != kGmshTetra && type != kGmshTriangle)
      in.fail("elements of type " + std::to_string(type) + " are not read");
    // The part: the volume's physical group "part-NNN" has tag NNN + 1; a boundary
    // triangle's surface entity has the tag of its part + 1.
    std::int64_t partTag = entity;
    if (type == kGmshTetra && entities) {
      const auto found = physical.find((static_cast<std::uint64_t>(dim) << 60) | static_cast<std::uint64_t>(entity));
      if (found != physical.end() && found->second > 0) partTag = found->second;
    }
    if (partTag < 1) in.fail("an entity tag below 1");
    const Index part = static_cast<Index>(partTag - 1);
    for (std::uint64_t e = 0; e < n; ++e) {
      in.nextToken();
      in.integer("an element tag");
      std::array<Index, 4> v{};
      for (int k = 0; k < (type == kGmshTetra ? 4 : 3); ++k) {
        const auto found = nodeIndex.find(in.integer("a node tag"));
        if (found == nodeIndex.end()) in.fail("an element names a node that is not listed");
        v[k] = found->second;
      }
      if (type == kGmshTetra) {
        m.tets.push_back(v);
        m.tetPart.push_back(part);
      } else {
        m.boundary.push_back({v[0], v[1], v[2]});
        m.boundaryPart.push_back(part);
      }
    }
  }
  return m;
}

PartTetMesh readTetMesh(const std::filesystem::path& path) {
  const std::optional<TetMeshFormat> format = tetMeshFormatFromPath(path);
  if (!format) throw Error(ErrorCode::InvalidArgument, path.string() + ": a tet mesh is read from .vtu or .msh");
  const std::string bytes = readFileBytes(path);
  return *format == TetMeshFormat::Vtu ? readVtu(bytes, path.string()) : readGmsh(bytes, path.string());
}

}  // namespace sealdec
