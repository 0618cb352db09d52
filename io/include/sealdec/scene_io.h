#pragma once
/// @file scene_io.h
/// @brief Several named, coloured meshes in one file: an OBJ with one object per mesh and
/// its MTL, or a glTF 2.0 binary (.glb). What --single-file writes, and readers for both.
///
///  - OBJ: `mtllib FILE`, then per mesh `o NAME`, `usemtl NAME`, its vertices (`v`, the
///    shortest digits that read back exactly) and faces (`f`, 1-based, counting the
///    vertices of the whole file). The MTL has one `newmtl NAME` per mesh with its colour
///    as `Kd` (and `Ka`), `Ks 0 0 0`, `d 1`, `illum 1`.
///  - glTF binary (glTF 2.0, written with tinygltf): one buffer in the BIN chunk; per mesh
///    a node, a mesh of one triangle primitive and a material, all named NAME. Positions
///    are FLOAT VEC3 (so coordinates round to 32 bits) with their accessor's min and max,
///    indices UNSIGNED_INT; each in a buffer view of its own (targets ARRAY_BUFFER and
///    ELEMENT_ARRAY_BUFFER) at a 4-byte aligned offset. The material is
///    pbrMetallicRoughness with the colour as baseColorFactor (converted from sRGB to
///    linear, as the spec wants), metallic 0, roughness 0.8. No normals: viewers then shade
///    the faces flat, as the spec says they must.

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sealdec/mesh.h"
#include "sealdec/render.h"

namespace sealdec {

/// A mesh to write, with its name and colour. `mesh` must outlive the call.
struct NamedMesh {
  std::string name;
  const TriMesh* mesh = nullptr;
  Rgb colour;
};

/// A mesh read back.
struct ReadNamedMesh {
  std::string name;
  TriMesh mesh;  ///< its own vertices only, numbered from 0
  Rgb colour;    ///< from its material (black when it has none)
};

/// The GLB bytes.
/// @throw Error InvalidArgument for a null mesh, a face out of range, or a mesh too large
///        for a glTF file (4 GiB).
std::string encodeGlb(std::span<const NamedMesh> meshes);

/// Reads a GLB with tinygltf's loader: one ReadNamedMesh per node that has a mesh (named
/// after the node, else the mesh), its triangle primitives joined. Node transforms are
/// not applied (sealdec writes none).
/// @throw Error ParseError naming the file for what tinygltf refuses or a primitive that
///        is not indexed triangles with FLOAT positions.
std::vector<ReadNamedMesh> readGlb(std::string_view bytes, const std::string& name);

struct ObjScene {
  std::string obj, mtl;
};

/// The OBJ and MTL text; the OBJ names `mtlFileName` in its mtllib line.
/// @throw Error InvalidArgument for a null mesh or a face out of range.
ObjScene encodeObjScene(std::span<const NamedMesh> meshes, const std::string& mtlFileName);

/// Reads an OBJ's objects (`o` lines; faces before the first go to an object named after
/// the file) and, when `mtl` is not empty, their colours from it (`Kd` of the material
/// each object uses last). Faces may be "i", "i/t", "i//n" or "i/t/n", indices negative.
/// @throw Error ParseError naming the file and line.
std::vector<ReadNamedMesh> readObjScene(std::string_view obj, std::string_view mtl, const std::string& name);

}  // namespace sealdec
