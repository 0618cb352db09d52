#include "convert.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>

#include "sealdec/error.h"

namespace sealdec::python {
namespace {

Error invalid(const std::string& message) { return Error(ErrorCode::InvalidArgument, message); }

/// numpy.asarray(obj), with NumPy's own complaint (a ragged list, say) in the message.
py::array asArray(const py::object& obj, const char* name) {
  if (obj.is_none()) throw invalid(std::string(name) + " is None; expected an array");
  try {
    return py::module_::import("numpy").attr("asarray")(obj);
  } catch (py::error_already_set& e) {
    throw invalid(std::string(name) + " cannot be read as an array: " + e.what());
  }
}

std::string shapeText(const py::array& a) {
  std::string text = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) text += (d ? ", " : "") + std::to_string(a.shape(d));
  return text + (a.ndim() == 1 ? ",)" : ")");
}

std::string dtypeText(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

void requireTable(const py::array& a, const char* name, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw invalid(std::string(name) + " must be " + what + "; got an array of shape " + shapeText(a));
}

void requireIntegers(const py::array& a, const char* name, const char* what) {
  const char kind = a.dtype().kind();
  if (kind == 'i' || kind == 'u') return;
  std::string message = std::string(name) + " must hold " + what + "; got dtype " + dtypeText(a);
  if (kind == 'f') message += " (whole numbers convert with .astype(numpy.int64))";
  throw invalid(message);
}

/// Whether `a` is exactly T (native byte order) and C-contiguous, i.e. readable in place.
template <class T>
bool readableInPlace(const py::array& a) {
  return py::array_t<T, py::array::c_style>::check_(a);
}

/// `a` as a C-contiguous array of T, converted by NumPy when it is not one already.
template <class T>
py::array_t<T, py::array::c_style> contiguousAs(const py::array& a) {
  if (readableInPlace<T>(a)) return py::reinterpret_borrow<py::array_t<T, py::array::c_style>>(a);
  auto converted = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!converted) throw py::error_already_set();
  return converted;
}

template <class T>
T load(const unsigned char* bytes, std::size_t i) {
  T value;  // memcpy: a buffer NumPy made from raw bytes need not be aligned
  std::memcpy(&value, bytes + i * sizeof(T), sizeof(T));
  return value;
}

template <class T>
void readFaces(const void* data, std::size_t faceCount, std::size_t vertexCount, std::vector<Triangle>& faces) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  faces.resize(faceCount);
  for (std::size_t i = 0; i < faceCount; ++i)
    for (int k = 0; k < 3; ++k) {
      const T v = load<T>(bytes, 3 * i + static_cast<std::size_t>(k));
      auto at = [&] { return "faces[" + std::to_string(i) + ", " + std::to_string(k) + "] = " + std::to_string(v); };
      if constexpr (std::is_signed_v<T>)
        if (v < 0) throw invalid(at() + " is negative: vertex indices count from 0 (negative indices are not taken)");
      if (static_cast<std::uint64_t>(v) >= vertexCount)
        throw invalid(at() + " is out of range: there are " + std::to_string(vertexCount) + " vertices (indices 0 to " +
                      std::to_string(vertexCount) + " - 1)");
      faces[i][k] = static_cast<Index>(v);
    }
}

template <class T>
void readLabels(const void* data, std::size_t count, const char* name, std::vector<std::int32_t>& labels) {
  const auto* bytes = static_cast<const unsigned char*>(data);
  labels.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const T v = load<T>(bytes, i);
    const bool below = std::is_signed_v<T> && static_cast<std::int64_t>(v) < std::numeric_limits<std::int32_t>::min();
    if (below || (v > 0 && static_cast<std::uint64_t>(v) > std::numeric_limits<std::int32_t>::max()))
      throw invalid(std::string(name) + "[" + std::to_string(i) + "] = " + std::to_string(v) +
                    " does not fit a 32-bit label");
    labels[i] = static_cast<std::int32_t>(v);
  }
}

std::string pointText(const Vec3& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.17g, %.17g, %.17g)", p.x, p.y, p.z);
  return text;
}

/// An int32/uint32 array read in place, any other integer type through int64 or uint64.
template <class Read>
void dispatchIntegers(const py::array& a, Read&& read) {
  if (readableInPlace<std::int32_t>(a)) return read(static_cast<const std::int32_t*>(a.data()), a);
  if (readableInPlace<std::uint32_t>(a)) return read(static_cast<const std::uint32_t*>(a.data()), a);
  if (a.dtype().kind() == 'u') {
    const auto converted = contiguousAs<std::uint64_t>(a);
    return read(converted.data(), converted);
  }
  const auto converted = contiguousAs<std::int64_t>(a);
  read(converted.data(), converted);
}

}  // namespace

TriMesh meshFromArrays(const py::object& verticesObject, const py::object& facesObject) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(Triangle) == 3 * sizeof(Index));
  const py::array vertices = asArray(verticesObject, "vertices");
  requireTable(vertices, "vertices", "an (n, 3) array of coordinates");
  const char kind = vertices.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw invalid("vertices must hold real numbers; got dtype " + dtypeText(vertices));
  const py::array faces = asArray(facesObject, "faces");
  requireTable(faces, "faces", "an (m, 3) array of vertex indices");
  requireIntegers(faces, "faces", "integer vertex indices");
  const auto n = static_cast<std::size_t>(vertices.shape(0)), m = static_cast<std::size_t>(faces.shape(0));
  if (n > kInvalid || m > kInvalid) throw invalid("the mesh has more vertices or faces than 32-bit indices can number");

  const auto coordinates = contiguousAs<double>(vertices);
  TriMesh mesh;
  dispatchIntegers(faces, [&](const auto* data, const py::array&) {
    using T = std::remove_cv_t<std::remove_pointer_t<decltype(data)>>;
    const py::gil_scoped_release release;
    mesh.points.resize(n);
    if (n) std::memcpy(static_cast<void*>(mesh.points.data()), coordinates.data(), n * sizeof(Vec3));
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& p = mesh.points[i];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw invalid("vertices[" + std::to_string(i) + "] = " + pointText(p) +
                      " is not finite: coordinates must be real numbers");
    }
    readFaces<T>(data, m, n, mesh.faces);
  });
  return mesh;
}

std::vector<std::int32_t> labelsFromArray(const py::object& object, std::size_t faceCount, const char* name) {
  const py::array labels = asArray(object, name);
  if (labels.ndim() != 1)
    throw invalid(std::string(name) + " must be a 1-D array, one label per face; got an array of shape " +
                  shapeText(labels));
  requireIntegers(labels, name, "integer labels");
  const auto count = static_cast<std::size_t>(labels.shape(0));
  if (count != faceCount)
    throw invalid(std::string(name) + " has " + std::to_string(count) + " labels but the mesh has " +
                  std::to_string(faceCount) + " faces");
  std::vector<std::int32_t> result;
  dispatchIntegers(labels, [&](const auto* data, const py::array&) {
    using T = std::remove_cv_t<std::remove_pointer_t<decltype(data)>>;
    const py::gil_scoped_release release;
    readLabels<T>(data, count, name, result);
  });
  return result;
}

py::array_t<double> pointsCopy(const std::vector<Vec3>& points) {
  py::array_t<double> a({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  if (!points.empty())
    std::memcpy(a.mutable_data(), static_cast<const void*>(points.data()), points.size() * sizeof(Vec3));
  return a;
}

py::array_t<std::uint32_t> facesCopy(const std::vector<Triangle>& faces) {
  py::array_t<std::uint32_t> a({static_cast<py::ssize_t>(faces.size()), py::ssize_t{3}});
  if (!faces.empty()) std::memcpy(a.mutable_data(), faces.data(), faces.size() * sizeof(Triangle));
  return a;
}

py::array_t<std::int32_t> labelsCopy(const std::vector<std::int32_t>& labels) {
  py::array_t<std::int32_t> a(static_cast<py::ssize_t>(labels.size()));
  if (!labels.empty()) std::memcpy(a.mutable_data(), labels.data(), labels.size() * sizeof(std::int32_t));
  return a;
}

namespace {

/// A read-only view of `rows` rows of `columns` T at `data`, its base `owner`.
template <class T>
py::array view(const T* data, std::size_t rows, py::ssize_t columns, const py::handle& owner) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(rows)}, strides{static_cast<py::ssize_t>(sizeof(T))};
  if (columns) {
    shape.push_back(columns);
    strides = {static_cast<py::ssize_t>(columns * sizeof(T)), static_cast<py::ssize_t>(sizeof(T))};
  }
  // An empty vector has no storage to point at; NumPy then gets an array of its own.
  py::array a =
      rows ? py::array(py::dtype::of<T>(), shape, strides, data, owner) : py::array(py::dtype::of<T>(), shape);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

}  // namespace

py::array pointsView(const std::vector<Vec3>& points, const py::handle& owner) {
  return view(points.empty() ? nullptr : &points[0].x, points.size(), 3, owner);
}

py::array facesView(const std::vector<Triangle>& faces, const py::handle& owner) {
  return view(faces.empty() ? nullptr : faces[0].data(), faces.size(), 3, owner);
}

py::array indexView(const std::vector<Index>& values, const py::handle& owner) {
  return view(values.data(), values.size(), 0, owner);
}

}  // namespace sealdec::python
