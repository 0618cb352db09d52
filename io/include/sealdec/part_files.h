#pragma once
/// @file part_files.h
/// @brief A decomposition's parts (and their collision hulls) as the files users' tools
/// take: one file per part in any of OBJ, OFF, PLY, STL and glTF binary, or every part in
/// one file (an OBJ with an object per part and an MTL, or a GLB with a node per part).
///
/// What each file holds:
///  - part-NNN.obj / .off: the part's vertices (exact doubles) and triangles.
///  - part-NNN.ply: binary little-endian PLY, double coordinates (exact).
///  - part-NNN.stl: binary STL (32-bit floats: coordinates round, and shared vertices are
///    shared again only by equal coordinates).
///  - part-NNN.glb: a glTF binary holding the one part (sealdec/scene_io.h).
///  - parts.obj + parts.mtl (single file, OBJ): `o part-NNN` and `usemtl part-NNN` per part;
///    the MTL gives each part the colour of the preview (renderPalette, partColourIndices).
///  - parts.glb (single file, glb): one node, mesh and material named part-NNN per part,
///    coloured as in the preview.
///  - hull-NNN.EXT, or hulls.obj + hulls.mtl / hulls.glb: the same for the hulls, named hull-NNN.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sealdec/decompose.h"
#include "sealdec/hulls.h"
#include "sealdec/mesh_io.h"
#include "sealdec/render.h"

namespace sealdec {

enum class PartFormat { Obj, Off, Ply, Stl, Glb };

/// "obj", "off", "ply", "stl", "glb".
const char* toString(PartFormat format);
/// The format of a name as --format takes it ("obj", ...; lower case), or nullopt.
std::optional<PartFormat> partFormatFromName(std::string_view name);

struct PartFileOptions {
  PartFormat format = PartFormat::Obj;
  /// All parts in one file (parts.obj with parts.mtl, or parts.glb), and all hulls in
  /// another: OBJ and glb only.
  bool singleFile = false;
  /// PLY and STL encoding (mesh_io.h): binary by default.
  Encoding encoding = Encoding::Binary;
};

/// "part-007.ply" for part 7 in PLY; "hull-007.ply" for its hull.
std::string partFileName(std::size_t part, PartFormat format);
std::string hullFileName(std::size_t part, PartFormat format);
/// The mesh's name inside a single file: "part-007", "hull-007".
std::string partName(std::size_t part);
std::string hullName(std::size_t part);
/// The single files: "parts.obj" / "parts.glb" (and "parts.mtl"), "hulls.obj" / "hulls.glb".
std::string partsFileName(PartFormat format);
std::string hullsFileName(PartFormat format);

/// Each part's colour: the preview's (renderPalette()[partColourIndices(...)]), so that
/// neighbouring parts differ.
std::vector<Rgb> partColours(const Decomposition& decomposition);

/// One file of an output: its name (no folder) and its bytes.
struct OutputFile {
  std::string name;
  std::string bytes;
};

/// The files of the parts and, when `hulls` is not empty (one per part), of the hulls.
/// @throw Error InvalidArgument for singleFile with a format other than OBJ or glb, or
///        hulls that do not match the parts in number.
std::vector<OutputFile> encodePartFiles(const Decomposition& decomposition, std::span<const ConvexHull> hulls,
                                        const PartFileOptions& options);

/// Writes encodePartFiles' files into `dir`, which must exist (writeDecomposition writes
/// them into its staging folder).
/// @throw Error as encodePartFiles, WriteFailed naming the file that cannot be written.
void writePartFiles(const std::filesystem::path& dir, const Decomposition& decomposition,
                    std::span<const ConvexHull> hulls, const PartFileOptions& options);

/// Which meshes of an output folder to read: the parts, or their collision hulls (--hulls).
enum class OutputMeshes { Parts, Hulls };

/// The parts of an output folder, in part order, whatever format writeDecomposition wrote
/// them in: part-000.EXT, part-001.EXT, ... up to the first missing number (EXT the first
/// of obj, off, ply, stl, glb for which part-000 exists), else the objects of parts.obj (with
/// parts.mtl) or the nodes of parts.glb. With OutputMeshes::Hulls the same for the hulls
/// (hull-NNN.EXT, hulls.obj, hulls.glb).
struct OutputParts {
  std::vector<std::string> names;  ///< the file, or "FILE:NAME" for a part in a single file
  std::vector<TriMesh> meshes;
};
/// @throw Error FileNotFound when DIR holds no part files; ParseError for a file that cannot be read.
OutputParts readOutputParts(const std::filesystem::path& dir, OutputMeshes which = OutputMeshes::Parts);

}  // namespace sealdec
