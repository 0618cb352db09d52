#pragma once
/// @file openvdb_module.h
/// @brief Where sealdec's OpenVDB code lives. The built-in shapes (shapes.h), the voxel
/// repair (surface_repair.h) and the voxel check (verify.h) call OpenVDB through a module
/// of their own, libsealdec_openvdb.so, which is loaded on their first call: a program that
/// decomposes clean meshes never loads OpenVDB, whose loading alone costs about 60 ms.
/// Programs linked against the installed package (find_package(sealdec)) find the module
/// through their run path, which the package sets.

#include <string>

namespace sealdec {

/// Loads the OpenVDB module if it is not loaded yet and returns the file it was loaded
/// from. Thread-safe.
/// @throw Error(ErrorCode::MissingComponent) when the module cannot be found or is not of
///        this version of sealdec (the message says where it was looked for).
std::string openVdbModulePath();

}  // namespace sealdec
