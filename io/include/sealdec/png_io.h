#pragma once
/// @file png_io.h
/// @brief PNG images out (libpng), and pictures of a decomposition's output folder.
///
/// The encoding is fixed (8-bit RGB, no interlace, zlib level 6, adaptive filters, no
/// time or text chunks), so the same image gives the same bytes on every run.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sealdec/decompose.h"
#include "sealdec/mesh.h"
#include "sealdec/part_files.h"
#include "sealdec/render.h"

namespace sealdec {

/// The bytes of a PNG file holding the image.
/// @throw Error InvalidArgument for an empty image or a pixel buffer of the wrong size.
std::string encodePng(const Image& image);
/// Writes a PNG file. @throw Error WriteFailed naming the file.
void writePng(const std::filesystem::path& path, const Image& image);

/// The part meshes of an output folder: DIR/part-000.obj, part-001.obj, … up to the
/// first missing number, or the parts in another format (readOutputParts, part_files.h).
/// @throw Error FileNotFound when DIR has no part files; ParseError for a bad one.
std::vector<TriMesh> readPartMeshes(const std::filesystem::path& dir);

/// Renders an output folder's parts (renderParts), or with OutputMeshes::Hulls their hulls
/// in the parts' colours. With `input`, they move away from the input's solid centroid;
/// without, from the parts' own volume-weighted centroid.
/// @throw Error as readOutputParts; ParseError when hulls and parts differ in number.
RenderResult renderDecompositionFolder(const std::filesystem::path& dir, const RenderOptions& options = {},
                                       const TriMesh* input = nullptr, OutputMeshes which = OutputMeshes::Parts);

/// The picture `decompose --preview` writes: the iso, front, top and side views of the
/// parts, exploded by 0.5, 1200×900.
RenderOptions previewRenderOptions();

/// Writes DIR/preview.png for a decomposition just written to DIR (previewRenderOptions).
/// Returns the path written. @throw Error WriteFailed.
std::filesystem::path writeDecompositionPreview(const std::filesystem::path& dir, const Decomposition& decomposition,
                                                const TriMesh& input);

}  // namespace sealdec
