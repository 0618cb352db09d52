// TetGen behind a checked door: the input is validated by the caller (TetGen crashes the
// process on input it rejects), TetGen runs in a worker process of its own where there is
// one (an input it still crashes on ends the worker, and calls need no lock) and in this
// process, serialized, where there is not (its exact predicates keep static state), and
// its output is verified to have exactly the input as its surface.

#include <tetgen.h>

#include <algorithm>
#include <mutex>
#include <sstream>

#include "sealdec/error.h"
#include "tet/tet_mesh.h"
#include "tet/tetgen_input.h"
#include "tet/tetgen_run.h"

namespace sealdec {

std::string tetgenSwitches(const TetOptions& options) {
  std::ostringstream s;
  s.precision(17);
  s << "pYzQn";
  if (options.quality > 0) s << 'q' << options.quality;
  if (options.maxVolume > 0) s << 'a' << options.maxVolume;
  return s.str();
}

namespace {

/// TetGen's exactinit() sets file-static error bounds from each input's bounding box, so
/// two concurrent calls would race on them. One lock for the process.
std::mutex& tetgenMutex() {
  static std::mutex mutex;
  return mutex;
}

const char* tetgenErrorText(int code) {
  switch (code) {
    case 1:
      return "out of memory";
    case 2:
      return "internal error";
    case 3:
      return "the surface self-intersects";
    case 4:
      return "a feature is too small for TetGen's tolerance";
    case 5:
      return "two facets are too close to each other";
    case 10:
      return "input error";
    default:
      return "unknown error";
  }
}

}  // namespace

[[noreturn]] void tetgenThrew(int code) {
  throw Error(ErrorCode::TetgenFailed, std::string("TetGen failed: ") + tetgenErrorText(code));
}

TetGenOutput tetgenInProcess(const TriMesh& surface, const std::string& switches) {
  tetgenio in, out;
  detail::setTetgenInput(in, reinterpret_cast<const double*>(surface.points.data()), surface.points.size(),
                         reinterpret_cast<const std::uint32_t*>(surface.faces.data()), surface.faces.size());
  std::vector<char> switchBuffer(switches.begin(), switches.end());
  switchBuffer.push_back('\0');
  {
    std::lock_guard<std::mutex> lock(tetgenMutex());
    try {
      ::tetrahedralize(switchBuffer.data(), &in, &out);
    } catch (int code) {
      tetgenThrew(code);
    }
  }
  TetGenOutput result;
  result.corners = out.numberofcorners;
  result.points.resize(static_cast<std::size_t>(std::max(out.numberofpoints, 0)));
  for (std::size_t i = 0; i < result.points.size(); ++i)
    result.points[i] = {out.pointlist[3 * i], out.pointlist[3 * i + 1], out.pointlist[3 * i + 2]};
  const std::size_t nt = static_cast<std::size_t>(std::max(out.numberoftetrahedra, 0));
  if (nt > 0 && result.corners > 0) {
    result.tets.assign(out.tetrahedronlist, out.tetrahedronlist + nt * static_cast<std::size_t>(result.corners));
    result.neighbours.assign(out.neighborlist, out.neighborlist + 4 * nt);
  }
  return result;
}

PendingTetMesh::PendingTetMesh(const TriMesh& surface, const TetOptions& options) : surface_(surface) {
  if (options.quality < 0 || options.maxVolume < 0)
    throw Error(ErrorCode::InvalidArgument, "tet quality and maximum volume must not be negative");
  job_ = std::make_unique<TetgenJob>(surface, tetgenSwitches(options));
}

PendingTetMesh::~PendingTetMesh() = default;

bool PendingTetMesh::inWorker() const { return job_ && job_->inWorker(); }

TetMesh tetrahedralize(const TriMesh& surface, const TetOptions& options, const std::atomic<bool>* cancel) {
  return PendingTetMesh(surface, options).finish(cancel);
}

TetMesh PendingTetMesh::finish(const std::atomic<bool>* cancel) {
  if (!job_) throw Error(ErrorCode::Internal, "the tet mesh was finished already");
  const TriMesh& surface = surface_;
  TetGenOutput out = job_->finish(cancel);
  job_.reset();
  if (out.numTets() == 0 || out.corners != 4)
    throw Error(ErrorCode::TetgenFailed, "TetGen produced no tetrahedra (is the surface closed?)");
  if (out.points.size() < surface.points.size())
    throw Error(ErrorCode::BoundaryMismatch, "TetGen dropped input points");

  TetMesh mesh;
  mesh.inputPoints = surface.numVertices();
  mesh.points = std::move(out.points);
  for (Index i = 0; i < mesh.inputPoints; ++i)
    if (!(mesh.points[i] == surface.points[i])) throw Error(ErrorCode::BoundaryMismatch, "TetGen moved an input point");

  const std::size_t nt = out.numTets();
  mesh.tets.resize(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    Tet& tet = mesh.tets[t];
    for (int c = 0; c < 4; ++c) tet[c] = static_cast<Index>(out.tets[4 * t + c]);
    if (mesh.volume(static_cast<Index>(t)) < 0) std::swap(tet[2], tet[3]);
  }
  // TetGen's neighbour list does not say which face each neighbour is across; find it as
  // the face missing the one vertex the neighbour does not share.
  mesh.neighbours.assign(4 * nt, kInvalid);
  for (std::size_t t = 0; t < nt; ++t) {
    const Tet& tet = mesh.tets[t];
    for (int c = 0; c < 4; ++c) {
      const int n = out.neighbours[4 * t + c];
      if (n < 0) continue;
      const Tet& other = mesh.tets[static_cast<std::size_t>(n)];
      int opposite = -1, shared = 0;
      for (int k = 0; k < 4; ++k) {
        if (std::find(other.begin(), other.end(), tet[k]) != other.end())
          ++shared;
        else
          opposite = k;
      }
      if (shared != 3 || opposite < 0) throw Error(ErrorCode::Internal, "TetGen's neighbour list is inconsistent");
      mesh.neighbours[4 * t + opposite] = static_cast<Index>(n);
    }
  }
  removeCavityTets(surface, mesh);
  mapSurfaceFaces(surface, mesh);
  return mesh;
}

}  // namespace sealdec
