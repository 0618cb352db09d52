#pragma once
// The one way a surface is handed to TetGen: its points, and each triangle as a facet of
// one polygon. tetrahedralize() in-process, the worker sealdec-tetgen and the TetGen-alone
// benchmark (tools/bench/tetgen_floor.cpp) all build their input with it.

#include <tetgen.h>

#include <cstddef>
#include <cstdint>

namespace sealdec::detail {

/// Fills `in` with `numPoints` points (x, y, z each) and `numTriangles` triangles (three
/// 0-based corners each). `in` owns the arrays it is given (tetgenio frees them).
inline void setTetgenInput(tetgenio& in, const double* points, std::size_t numPoints, const std::uint32_t* corners,
                           std::size_t numTriangles) {
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(numPoints);
  in.pointlist = new REAL[3 * numPoints];
  for (std::size_t i = 0; i < 3 * numPoints; ++i) in.pointlist[i] = points[i];
  in.numberoffacets = static_cast<int>(numTriangles);
  in.facetlist = new tetgenio::facet[numTriangles];
  for (std::size_t f = 0; f < numTriangles; ++f) {
    tetgenio::facet& facet = in.facetlist[f];
    tetgenio::init(&facet);
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&facet.polygonlist[0]);
    facet.polygonlist[0].numberofvertices = 3;
    facet.polygonlist[0].vertexlist = new int[3];
    for (int c = 0; c < 3; ++c) facet.polygonlist[0].vertexlist[c] = static_cast<int>(corners[3 * f + c]);
  }
}

}  // namespace sealdec::detail
