// Several named meshes in one OBJ, with an MTL of one colour each (sealdec/scene_io.h).

#include <algorithm>
#include <cmath>
#include <map>

#include "io_detail.h"
#include "sealdec/mesh_io.h"
#include "sealdec/scene_io.h"

namespace sealdec {
namespace {

void appendColour(std::string& out, const char* keyword, Rgb c) {
  out += keyword;
  for (std::uint8_t v : {c.r, c.g, c.b}) {
    out += ' ';
    detail::appendDouble(out, v / 255.0);
  }
  out += '\n';
}

/// The lines of a text, each without its line end.
std::vector<std::string_view> lines(std::string_view text) {
  std::vector<std::string_view> out;
  while (!text.empty()) {
    const std::size_t end = std::min(text.find('\n'), text.size());
    out.push_back(text.substr(0, end));
    text.remove_prefix(std::min(end + 1, text.size()));
  }
  return out;
}

/// A line's keyword and the rest, trimmed.
std::pair<std::string_view, std::string_view> statement(std::string_view line) {
  auto trim = [](std::string_view s) {
    while (!s.empty() && detail::isSpace(s.front())) s.remove_prefix(1);
    while (!s.empty() && detail::isSpace(s.back())) s.remove_suffix(1);
    return s;
  };
  line = trim(line);
  std::size_t end = 0;
  while (end < line.size() && !detail::isSpace(line[end])) ++end;
  return {line.substr(0, end), trim(line.substr(end))};
}

/// MTL materials' Kd colours, by name.
std::map<std::string, Rgb, std::less<>> readMtlColours(std::string_view mtl, const std::string& name) {
  std::map<std::string, Rgb, std::less<>> colours;
  std::string current;
  std::size_t lineNumber = 0;
  for (std::string_view line : lines(mtl)) {
    ++lineNumber;
    const auto [keyword, rest] = statement(line);
    if (keyword == "newmtl") {
      current = std::string(rest);
      colours[current] = Rgb{};
    } else if (keyword == "Kd" && !current.empty()) {
      detail::TextCursor in(rest, name, '#');
      in.setLine(lineNumber);
      std::uint8_t c[3];
      for (auto& v : c)
        v = static_cast<std::uint8_t>(std::lround(std::clamp(in.number("a colour value"), 0.0, 1.0) * 255));
      colours[current] = {c[0], c[1], c[2]};
    }
  }
  return colours;
}

}  // namespace

ObjScene encodeObjScene(std::span<const NamedMesh> meshes, const std::string& mtlFileName) {
  ObjScene scene;
  std::string& out = scene.obj;
  out = "# sealdec: one object per mesh, coloured by " + mtlFileName + "\nmtllib " + mtlFileName + "\n";
  std::uint64_t base = 1;
  for (const NamedMesh& m : meshes) {
    if (!m.mesh) throw Error(ErrorCode::InvalidArgument, "cannot write an OBJ: mesh " + m.name + " is missing");
    detail::checkWritable(*m.mesh);
    out += "o " + m.name + "\nusemtl " + m.name + "\n";
    for (const Vec3& p : m.mesh->points) {
      out += "v ";
      detail::appendDouble(out, p.x);
      out += ' ';
      detail::appendDouble(out, p.y);
      out += ' ';
      detail::appendDouble(out, p.z);
      out += '\n';
    }
    for (const Triangle& t : m.mesh->faces) {
      out += 'f';
      for (Index v : t) out += ' ', detail::appendUint(out, base + v);
      out += '\n';
    }
    base += m.mesh->points.size();
    scene.mtl += "newmtl " + m.name + "\n";
    appendColour(scene.mtl, "Ka", m.colour);
    appendColour(scene.mtl, "Kd", m.colour);
    scene.mtl += "Ks 0 0 0\nd 1\nillum 1\n\n";
  }
  return scene;
}

std::vector<ReadNamedMesh> readObjScene(std::string_view obj, std::string_view mtl, const std::string& name) {
  // The geometry as the mesh reader takes it; then which object each of the file's faces is in.
  const ReadResult read = readObj(obj, name);
  const auto colours = readMtlColours(mtl, name);
  std::vector<ReadNamedMesh> objects;
  std::vector<std::string> materials;
  std::vector<Index> objectOfFace;
  for (std::string_view line : lines(obj)) {
    const auto [keyword, rest] = statement(line);
    if (keyword == "o") {
      objects.push_back({std::string(rest), {}, {}});
      materials.emplace_back();
    } else if (keyword == "usemtl" && !objects.empty()) {
      materials.back() = std::string(rest);
    } else if (keyword == "f") {
      if (objects.empty()) {
        objects.push_back({std::filesystem::path(name).stem().string(), {}, {}});
        materials.emplace_back();
      }
      objectOfFace.push_back(static_cast<Index>(objects.size() - 1));
    }
  }
  // Each object's triangles, with the vertices it uses numbered from 0 in file order (a
  // vertex two objects share is copied into each).
  std::vector<std::vector<Index>> trianglesOf(objects.size());
  for (Index t = 0; t < read.mesh.numFaces(); ++t)
    trianglesOf[objectOfFace.at(read.polygonOfTriangle.empty() ? t : read.polygonOfTriangle[t])].push_back(t);
  std::vector<Index> slot(read.mesh.points.size(), kInvalid);
  for (Index o = 0; o < objects.size(); ++o) {
    std::vector<Index> used;
    for (Index t : trianglesOf[o]) used.insert(used.end(), read.mesh.faces[t].begin(), read.mesh.faces[t].end());
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    TriMesh& mesh = objects[o].mesh;
    for (Index v : used) {
      slot[v] = mesh.numVertices();
      mesh.points.push_back(read.mesh.points[v]);
    }
    for (Index t : trianglesOf[o]) {
      const Triangle& f = read.mesh.faces[t];
      mesh.faces.push_back({slot[f[0]], slot[f[1]], slot[f[2]]});
    }
  }
  for (std::size_t o = 0; o < objects.size(); ++o)
    if (const auto found = colours.find(materials[o]); found != colours.end()) objects[o].colour = found->second;
  std::erase_if(objects, [](const ReadNamedMesh& m) { return m.mesh.faces.empty(); });
  return objects;
}

}  // namespace sealdec
