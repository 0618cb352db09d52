// Writes the page the browser test opens: a built-in shape, decomposed, written as an
// output folder, and that folder's viewer page (what `sealdec view` writes).
//   sealdec_view_page WORKDIR  ->  WORKDIR/parts/..., WORKDIR/view.html

#include <cstdio>
#include <filesystem>

#include "sealdec/decompose.h"
#include "sealdec/decomposition_io.h"
#include "sealdec/error.h"
#include "sealdec/html_view.h"
#include "sealdec/shapes.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s WORKDIR\n", argv[0]);
    return 2;
  }
  try {
    const std::filesystem::path work = argv[1];
    std::filesystem::create_directories(work);
    const sealdec::Shape shape = sealdec::makeShape("ant", {.resolution = 48});
    const sealdec::Decomposition d = sealdec::decompose(shape.mesh, sealdec::overSegment(shape, 4));
    sealdec::RunInfo info;
    info.input = "ant (built-in)";
    sealdec::writeDecomposition(work / "parts", d, info);
    sealdec::writeDecompositionView(work / "parts", work / "view.html");
    std::printf("%zu parts -> %s\n", d.parts.size(), (work / "view.html").string().c_str());
  } catch (const sealdec::Error& e) {
    std::fprintf(stderr, "sealdec_view_page: %s\n", e.what());
    return 1;
  }
  return 0;
}
