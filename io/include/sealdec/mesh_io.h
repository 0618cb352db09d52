#pragma once
/// @file mesh_io.h
/// @brief Triangle meshes in and out: OFF, OBJ, PLY and STL.
///
/// Readers take a whole file (or an in-memory buffer) and return a TriMesh plus the
/// warnings a person may want to see (polygons split into triangles, statements
/// ignored); the library never prints them. Every failure is a sealdec::Error whose
/// one-line message names the file, and the line for text formats ("a.off:12: ...").
/// Readers never trust a count from a header before checking that the data can hold it,
/// so a corrupt or hostile file ends in ParseError, not in a huge allocation.
///
/// What the readers accept:
///  - OFF: "OFF" (and the C/N/ST-prefixed variants, whose extra per-vertex values are
///    skipped), '#' comments, polygons of any size. Counts on one line; one vertex or
///    face per line, extra values after a face's indices (colours) ignored.
///  - OBJ: v and f statements; face corners "i", "i/t", "i//n", "i/t/n"; negative
///    (relative) indices. vt, vn, g, o, s, usemtl, mtllib and the like are ignored;
///    l, p and unknown statements are ignored with a warning.
///  - PLY: ascii, binary_little_endian and binary_big_endian. x, y, z are taken by name
///    from the "vertex" element in any scalar type; faces from the list property
///    "vertex_indices" (or "vertex_index") of the "face" element, any count/index type.
///    Other properties and elements are skipped.
///  - STL: ASCII and binary. STL stores every triangle's corners separately, so corners
///    with identical coordinates (bit for bit, with -0 equal to +0) are welded into one
///    vertex, numbered in order of first appearance.
/// Polygons with more than three corners are fan-triangulated (v0 v1 v2, v0 v2 v3, ...)
/// with a warning. No faces, fewer than three corners, an index out of range, or a
/// NaN/infinite coordinate is a ParseError. Unreferenced vertices are kept.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sealdec/mesh.h"

namespace sealdec {

enum class MeshFormat { Off, Obj, Ply, Stl };

/// "off", "obj", "ply", "stl".
const char* toString(MeshFormat format);

/// The format named by a path's extension, case-insensitively (".OFF" is OFF), or
/// nullopt for any other extension.
std::optional<MeshFormat> meshFormatFromPath(const std::filesystem::path& path);

/// A mesh and what the reader had to adapt to produce it. Warnings are one line each
/// and start with the file's name.
struct ReadResult {
  TriMesh mesh;
  std::vector<std::string> warnings;
  /// When the file had polygons with more than three corners: per triangle of `mesh`, the
  /// file's face it is part of (faces in file order, from 0). Empty when every face of the
  /// file was a triangle (triangle t is then face t).
  std::vector<Index> polygonOfTriangle;
  Index polygons = 0;  ///< the file's face count when polygonOfTriangle is set, else 0
};

/// Per face of the file, the label of the triangle holding most of its area, given one
/// label per triangle of read.mesh (ties: the first triangle); `labels` itself when every
/// face was a triangle.
std::vector<Index> labelsOfFileFaces(const ReadResult& read, const std::vector<Index>& labels);

/// Labels of the file's faces spread to its triangles (a .seg that numbers the file's
/// faces); `labels` itself when they already number the triangles or there were no
/// polygons.
std::vector<std::int32_t> labelsOfTriangles(const ReadResult& read, const std::vector<std::int32_t>& labels);

/// Reads a mesh in the format given by the path's extension.
/// @throw Error FileNotFound if the file cannot be opened, InvalidArgument if the
///        extension names no supported format, ParseError for malformed content.
ReadResult readMeshWithWarnings(const std::filesystem::path& path);
/// Reads a mesh in an explicit format, whatever the extension.
ReadResult readMeshWithWarnings(const std::filesystem::path& path, MeshFormat format);
/// As readMeshWithWarnings, dropping the warnings.
TriMesh readMesh(const std::filesystem::path& path);
TriMesh readMesh(const std::filesystem::path& path, MeshFormat format);

/// Readers over an in-memory buffer (a whole file's bytes). `name` stands for the file
/// in messages. These are what fuzzers call: any input either returns or throws Error.
ReadResult readOff(std::string_view data, const std::string& name);
ReadResult readObj(std::string_view data, const std::string& name);
ReadResult readPly(std::string_view data, const std::string& name);
ReadResult readStl(std::string_view data, const std::string& name);
ReadResult readMeshFromBuffer(std::string_view data, MeshFormat format, const std::string& name);

/// How PLY and STL files are encoded on write.
enum class Encoding {
  Binary,  ///< PLY binary_little_endian (doubles, exact); STL binary (floats, rounds!)
  Ascii,   ///< text with shortest round-trip doubles, exact for both formats
};

struct WriteOptions {
  /// Encoding of PLY and STL output; OFF and OBJ are always text. Default binary:
  /// a 1M-face PLY is then about a third the size of its text and reads faster.
  Encoding encoding = Encoding::Binary;
};

/// The bytes of a mesh file. Text formats print each coordinate with the shortest
/// digits that read back to the same double, so a write/read round trip is exact
/// (except binary STL, which stores 32-bit floats).
/// @throw Error InvalidArgument if a face references a vertex out of range.
std::string encodeOff(const TriMesh& mesh);
std::string encodeObj(const TriMesh& mesh);
std::string encodePly(const TriMesh& mesh, Encoding encoding = Encoding::Binary);
std::string encodeStl(const TriMesh& mesh, Encoding encoding = Encoding::Binary);
std::string encodeMesh(const TriMesh& mesh, MeshFormat format, const WriteOptions& options = {});

/// Writes a mesh file, in the format of the path's extension or an explicit one.
/// @throw Error WriteFailed naming the file if it cannot be created or written (checked
///        after the final flush and close, so a full disk is reported);
///        InvalidArgument for an unknown extension or a face out of range.
void writeMesh(const std::filesystem::path& path, const TriMesh& mesh, const WriteOptions& options = {});
void writeMesh(const std::filesystem::path& path, const TriMesh& mesh, MeshFormat format,
               const WriteOptions& options = {});
void writeOff(const std::filesystem::path& path, const TriMesh& mesh);
void writeObj(const std::filesystem::path& path, const TriMesh& mesh);
void writePly(const std::filesystem::path& path, const TriMesh& mesh, Encoding encoding = Encoding::Binary);
void writeStl(const std::filesystem::path& path, const TriMesh& mesh, Encoding encoding = Encoding::Binary);

/// The whole content of a file. Shared by the mesh and label readers.
/// @throw Error FileNotFound if it cannot be opened or read.
std::string readFileBytes(const std::filesystem::path& path);
/// Writes bytes to a file, checking the stream after the final flush and close.
/// @throw Error WriteFailed naming the file.
void writeFileBytes(const std::filesystem::path& path, std::string_view bytes);

}  // namespace sealdec
