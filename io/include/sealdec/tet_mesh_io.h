#pragma once
/// @file tet_mesh_io.h
/// @brief A decomposition's tet mesh (PartTetMesh) for simulation codes: VTK XML unstructured
/// grids (.vtu: ParaView, meshio, VTK) and Gmsh 4.1 ASCII meshes (.msh: Gmsh, FEniCS via
/// meshio, most FE codes).
///
/// Both hold the same mesh: the nodes (shared by the parts along their cuts, so the mesh is
/// conforming), the tets with their part, and the solid's boundary triangles with the part
/// each belongs to.
///  - VTU (ASCII, one piece): Points as Float64; the cells are the tets (VTK_TETRA, 10)
///    followed by the boundary triangles (VTK_TRIANGLE, 5), with cell data "part" (Int32,
///    the part, for a triangle the part holding it) and "boundary" (UInt8: 0 for a tet, 1
///    for a boundary triangle). meshio reads them as a "tetra" and a "triangle" block.
///  - MSH (Gmsh 4.1 ASCII): one volume entity per part (tag p + 1) in the physical group
///    "part-NNN" (dimension 3, tag p + 1), and one surface entity per part (tag p + 1) for
///    the boundary triangles that part holds, all in the physical group "boundary"
///    (dimension 2, tag 1). Node tags are the point's index + 1, element tags run over the
///    tets, then the triangles, from 1. All nodes are listed in one block, on the volume
///    entity of the first part.
///
/// The readers read what the writers write (and the same layout from other writers: ASCII
/// VTU with those arrays, Gmsh 4.1 ASCII with tets and triangles); they are no general
/// readers of either format. Every failure is an Error(ParseError) naming the file.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "sealdec/part_tet_mesh.h"

namespace sealdec {

enum class TetMeshFormat { Vtu, Gmsh };

/// The format named by a path's extension (.vtu, .msh; any case), or nullopt.
std::optional<TetMeshFormat> tetMeshFormatFromPath(const std::filesystem::path& path);

/// The file's bytes. Coordinates print with the shortest digits that read back exactly.
/// @throw Error InvalidArgument when the mesh is inconsistent (array sizes, an index out of range).
std::string encodeVtu(const PartTetMesh& mesh);
std::string encodeGmsh(const PartTetMesh& mesh);

/// Writes the mesh in the format of the path's extension.
/// @throw Error InvalidArgument for another extension or an inconsistent mesh, WriteFailed
///        naming the file when it cannot be written.
void writeTetMesh(const std::filesystem::path& path, const PartTetMesh& mesh);

/// Readers over a whole file's bytes; `name` stands for the file in messages.
PartTetMesh readVtu(std::string_view data, const std::string& name);
PartTetMesh readGmsh(std::string_view data, const std::string& name);
/// Reads a file in the format of its extension.
/// @throw Error FileNotFound, InvalidArgument (extension), ParseError.
PartTetMesh readTetMesh(const std::filesystem::path& path);

}  // namespace sealdec
