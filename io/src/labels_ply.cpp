// The input mesh with its faces coloured by part, as binary PLY (sealdec/labels_ply.h).

#include "sealdec/labels_ply.h"

#include <algorithm>
#include <bit>
#include <cstring>

#include "io_detail.h"
#include "sealdec/error.h"
#include "sealdec/mesh_io.h"

namespace sealdec {
namespace {

constexpr std::string_view kFaceProperties =
    "property list uchar int vertex_indices\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
    "property int part\nend_header\n";

template <class T>
T getLittle(const char* p) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

std::string header(std::size_t vertices, std::size_t faces) {
  std::string out =
      "ply\nformat binary_little_endian 1.0\ncomment written by sealdec: faces coloured by part\n"
      "element vertex ";
  detail::appendUint(out, vertices);
  out += "\nproperty double x\nproperty double y\nproperty double z\nelement face ";
  detail::appendUint(out, faces);
  out += '\n';
  out += kFaceProperties;
  return out;
}

}  // namespace

std::string encodeLabelsPly(const TriMesh& mesh, std::span<const Index> facePart, std::span<const Rgb> partColours) {
  detail::checkWritable(mesh);
  if (facePart.size() != mesh.faces.size())
    throw Error(ErrorCode::InvalidArgument, "cannot write the labelled mesh: " + std::to_string(facePart.size()) +
                                                " labels for " + std::to_string(mesh.faces.size()) + " faces");
  if (mesh.points.size() > static_cast<std::size_t>(INT32_MAX))
    throw Error(ErrorCode::InvalidArgument, "cannot write the labelled mesh: too many vertices for int indices");
  std::string out = header(mesh.points.size(), mesh.faces.size());
  out.reserve(out.size() + 24 * mesh.points.size() + 20 * mesh.faces.size());
  for (const Vec3& p : mesh.points) {
    detail::putLittle(out, p.x);
    detail::putLittle(out, p.y);
    detail::putLittle(out, p.z);
  }
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    if (facePart[f] >= partColours.size())
      throw Error(ErrorCode::InvalidArgument, "cannot write the labelled mesh: face " + std::to_string(f) +
                                                  " is in part " + std::to_string(facePart[f]) +
                                                  ", which has no colour");
    out += static_cast<char>(3);
    for (Index v : mesh.faces[f]) detail::putLittle(out, static_cast<std::int32_t>(v));
    const Rgb c = partColours[facePart[f]];
    out += static_cast<char>(c.r), out += static_cast<char>(c.g), out += static_cast<char>(c.b);
    detail::putLittle(out, static_cast<std::int32_t>(facePart[f]));
  }
  return out;
}

void writeLabelsPly(const std::filesystem::path& path, const TriMesh& mesh, std::span<const Index> facePart,
                    std::span<const Rgb> partColours) {
  writeFileBytes(path, encodeLabelsPly(mesh, facePart, partColours));
}

LabelsPly readLabelsPly(std::string_view data, const std::string& name) {
  // The counts, then a header that must be exactly encodeLabelsPly's.
  auto countAfter = [&](std::string_view key) -> std::uint64_t {
    const std::size_t at = data.find(key);
    if (at == std::string_view::npos) detail::fail(name, "not a labelled PLY: no '" + std::string(key) + "'");
    std::uint64_t n = 0;
    const char* p = data.data() + at + key.size();
    const auto [end, ec] = std::from_chars(p, data.data() + data.size(), n);
    if (ec != std::errc()) detail::fail(name, "not a labelled PLY: a bad count");
    return n;
  };
  const std::uint64_t vertices = countAfter("element vertex "), faces = countAfter("element face ");
  const std::string expected = header(vertices, faces);
  if (data.substr(0, expected.size()) != expected) detail::fail(name, "not a PLY with sealdec's face labels layout");
  const std::string_view body = data.substr(expected.size());
  constexpr std::size_t kVertexBytes = 24, kFaceBytes = 1 + 12 + 3 + 4;
  if (vertices > body.size() / kVertexBytes || faces > (body.size() - vertices * kVertexBytes) / kFaceBytes ||
      body.size() != vertices * kVertexBytes + faces * kFaceBytes)
    detail::fail(name, "the data does not match the header's counts");
  LabelsPly out;
  const char* p = body.data();
  for (std::uint64_t v = 0; v < vertices; ++v, p += kVertexBytes)
    out.mesh.points.push_back({getLittle<double>(p), getLittle<double>(p + 8), getLittle<double>(p + 16)});
  for (std::uint64_t f = 0; f < faces; ++f, p += kFaceBytes) {
    if (static_cast<unsigned char>(p[0]) != 3) detail::fail(name, "face " + std::to_string(f) + " is not a triangle");
    Triangle t;
    for (int k = 0; k < 3; ++k) {
      const std::int32_t v = getLittle<std::int32_t>(p + 1 + 4 * k);
      if (v < 0 || static_cast<std::uint64_t>(v) >= vertices) detail::fail(name, "a face index out of range");
      t[k] = static_cast<Index>(v);
    }
    out.mesh.faces.push_back(t);
    out.faceColour.push_back(
        {static_cast<std::uint8_t>(p[13]), static_cast<std::uint8_t>(p[14]), static_cast<std::uint8_t>(p[15])});
    const std::int32_t part = getLittle<std::int32_t>(p + 16);
    if (part < 0) detail::fail(name, "a negative part");
    out.facePart.push_back(static_cast<Index>(part));
  }
  return out;
}

}  // namespace sealdec
