#pragma once
/// @file labels_ply.h
/// @brief The input mesh with each face coloured by its part (--labels-ply): a PLY that
/// MeshLab, CloudCompare and most viewers show in the parts' colours, and that a script can
/// read the part of each face from.
///
/// The file is binary little-endian PLY: element vertex with double x, y, z (exact); element
/// face with `list uchar int vertex_indices`, `uchar red`, `uchar green`, `uchar blue` (the
/// part's colour) and `int part` (the part's index, as in faces.seg).

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sealdec/mesh.h"
#include "sealdec/render.h"

namespace sealdec {

/// The PLY bytes of `mesh` with face f in part facePart[f], coloured partColours[facePart[f]].
/// @throw Error InvalidArgument when facePart does not have one entry per face, a part has
///        no colour, or a face references a vertex out of range.
std::string encodeLabelsPly(const TriMesh& mesh, std::span<const Index> facePart, std::span<const Rgb> partColours);
/// Writes encodeLabelsPly's bytes.
/// @throw Error as encodeLabelsPly, WriteFailed naming the file.
void writeLabelsPly(const std::filesystem::path& path, const TriMesh& mesh, std::span<const Index> facePart,
                    std::span<const Rgb> partColours);

/// A labelled PLY read back.
struct LabelsPly {
  TriMesh mesh;
  std::vector<Index> facePart;
  std::vector<Rgb> faceColour;
};
/// Reads a file with the layout encodeLabelsPly writes (and no other).
/// @throw Error ParseError naming the file when the layout differs or the data is short.
LabelsPly readLabelsPly(std::string_view data, const std::string& name);

}  // namespace sealdec
