#pragma once
// NumPy arrays in and out of the library's plain data (sealdec/mesh.h).
//
// In: any object numpy.asarray takes. Vertices of any real or integer dtype, faces and
// labels of any integer dtype, in any memory layout; a native float64 (vertices) or
// int32/uint32 (faces, labels) C-contiguous array is read straight from its buffer, any
// other is converted by NumPy first. Every value is checked (shape, finite coordinates,
// indices in range and not negative, labels within int32), so that a bad array ends in
// Error(InvalidArgument) naming the array, the element and the value, never in a crash.
//
// Out: copies for what the caller owns (read_mesh, shape, segment), and read-only views
// for what a decomposition holds, whose base object keeps the decomposition alive.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <vector>

#include "sealdec/mesh.h"

namespace sealdec::python {

namespace py = pybind11;

/// The mesh of an (n, 3) array of coordinates and an (m, 3) array of vertex indices.
/// Releases the GIL while it copies and checks.
/// @throw Error(InvalidArgument) for a bad array (the message names it and the element).
TriMesh meshFromArrays(const py::object& vertices, const py::object& faces);

/// One int32 label per face of a mesh of `faceCount` faces, from a 1-D integer array.
/// `name` stands for the argument in messages.
std::vector<std::int32_t> labelsFromArray(const py::object& labels, std::size_t faceCount, const char* name);

/// Copies: (n, 3) float64 coordinates, (m, 3) uint32 faces, int32 labels.
py::array_t<double> pointsCopy(const std::vector<Vec3>& points);
py::array_t<std::uint32_t> facesCopy(const std::vector<Triangle>& faces);
py::array_t<std::int32_t> labelsCopy(const std::vector<std::int32_t>& labels);

/// Read-only views on memory that `owner` keeps alive (it becomes the array's base).
py::array pointsView(const std::vector<Vec3>& points, const py::handle& owner);
py::array facesView(const std::vector<Triangle>& faces, const py::handle& owner);
py::array indexView(const std::vector<Index>& values, const py::handle& owner);

}  // namespace sealdec::python
