#pragma once
/// @file helper_programs.h
/// @brief The programs and modules the library loads from its helper folders: the OpenVDB
/// module and the TetGen worker. Both are looked for along the library search path of the
/// program (or library) sealdec is linked into, then in <libdir>/sealdec; programs linked
/// against the installed package (find_package(sealdec)) find them through their run path,
/// which the package sets.

#include <string>

namespace sealdec {

/// Where sealdec's OpenVDB code lives. The built-in shapes (shapes.h), the voxel repair
/// (surface_repair.h) and the voxel check (verify.h) call OpenVDB through a module of their
/// own, libsealdec_openvdb.so, which is loaded on their first call: a program that
/// decomposes clean meshes never loads OpenVDB, whose loading alone costs about 60 ms.
/// Loads the module if it is not loaded yet and returns the file it was loaded from.
/// Thread-safe.
/// @throw Error(ErrorCode::MissingComponent) when the module cannot be found or is not of
///        this version of sealdec (the message says where it was looked for).
std::string openVdbModulePath();

/// The TetGen worker (sealdec-tetgen) that tetrahedralization runs TetGen in: the first
/// helper folder that holds it, or empty when none does. Debian's TetGen ends its process
/// on some inputs that pass every check made before it (an assertion on nearly degenerate
/// point sets); in the worker that ends the worker, the tetrahedralization tries once more
/// with TetGen's random insertion order, and fails with TetgenFailed when that crashes too.
/// Without a worker TetGen runs in the calling process, one call at a time (its exact
/// predicates keep static state).
std::string tetgenWorkerPath();

}  // namespace sealdec
