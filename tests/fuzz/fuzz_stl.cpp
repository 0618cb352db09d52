// libFuzzer target: the STL reader over arbitrary bytes (see fuzz_targets.h).
#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  sealdec::fuzz::runReader(sealdec::MeshFormat::Stl, std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
