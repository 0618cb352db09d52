// Times sealdec::findSelfIntersections on OFF meshes, optionally after 1-to-4 midpoint
// subdivision. Not built by CMake; build by hand from the repository root:
//   g++ -O3 -DNDEBUG -std=c++20 -Icore/include -Icore/src tools/bench/self_intersect_bench.cpp
//       core/src/check/self_intersect.cpp core/src/check/predicates.cpp core/src/error.cpp -o /tmp/si_bench
//   /tmp/si_bench [--subdivide N] [--repeat R] mesh.off...
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

#include "sealdec/self_intersect.h"

using namespace sealdec;

static bool readOff(const char* path, TriMesh& mesh) {
  std::ifstream in(path);
  if (!in) return false;
  std::string tok;
  auto next = [&](std::string& s) {
    while (in >> s) {
      if (s[0] == '#') {
        std::getline(in, s);
        continue;
      }
      return true;
    }
    return false;
  };
  if (!next(tok) || tok != "OFF") return false;
  std::string a, b, c;
  next(a);
  next(b);
  next(c);
  const long nv = std::stol(a), nf = std::stol(b);
  mesh.points.resize(nv);
  for (auto& p : mesh.points) {
    next(a);
    next(b);
    next(c);
    p = {std::stod(a), std::stod(b), std::stod(c)};
  }
  for (long f = 0; f < nf; ++f) {
    next(a);
    const int k = std::stoi(a);
    std::vector<Index> poly(k);
    for (auto& v : poly) {
      next(a);
      v = static_cast<Index>(std::stoul(a));
    }
    for (int i = 1; i + 1 < k; ++i) mesh.faces.push_back({poly[0], poly[i], poly[i + 1]});
  }
  return true;
}

static TriMesh subdivide(const TriMesh& m) {
  TriMesh out;
  out.points = m.points;
  std::map<std::pair<Index, Index>, Index> mid;
  auto midpoint = [&](Index a, Index b) {
    auto key = std::minmax(a, b);
    auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    const Index id = static_cast<Index>(out.points.size());
    out.points.push_back((m.points[a] + m.points[b]) * 0.5);
    mid.emplace(key, id);
    return id;
  };
  for (const auto& t : m.faces) {
    const Index ab = midpoint(t[0], t[1]), bc = midpoint(t[1], t[2]), ca = midpoint(t[2], t[0]);
    out.faces.push_back({t[0], ab, ca});
    out.faces.push_back({ab, t[1], bc});
    out.faces.push_back({ca, bc, t[2]});
    out.faces.push_back({ab, bc, ca});
  }
  return out;
}

int main(int argc, char** argv) {
  int subdivisions = 0, repeat = 3;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--subdivide")) {
      subdivisions = std::atoi(argv[++i]);
      continue;
    }
    if (!std::strcmp(argv[i], "--repeat")) {
      repeat = std::atoi(argv[++i]);
      continue;
    }
    TriMesh mesh;
    if (!readOff(argv[i], mesh)) {
      std::fprintf(stderr, "cannot read %s\n", argv[i]);
      return 1;
    }
    for (int s = 0; s < subdivisions; ++s) mesh = subdivide(mesh);
    double best = 1e30, bestCpu = 1e30;
    SelfIntersectionReport r;
    for (int k = 0; k < repeat; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const std::clock_t c0 = std::clock();
      r = findSelfIntersections(mesh);
      const std::clock_t c1 = std::clock();
      const auto t1 = std::chrono::steady_clock::now();
      bestCpu = std::min(bestCpu, 1000.0 * double(c1 - c0) / CLOCKS_PER_SEC);
      best = std::min(best, std::chrono::duration<double, std::milli>(t1 - t0).count());
    }
    std::printf("%-40s faces %8u  pairs %6zu  faces-involved %6zu  degenerate %u  %.1f ms wall, %.1f ms cpu\n", argv[i],
                mesh.numFaces(), r.numPairs, r.faces.size(), r.degenerateFaces, best, bestCpu);
    for (std::size_t k = 0; k < r.pairs.size() && k < 8; ++k)
      std::printf("    pair %u %u\n", r.pairs[k][0], r.pairs[k][1]);
  }
  return 0;
}
