#pragma once
// Where sealdec looks for the files it runs or loads beside itself: the OpenVDB module
// (openvdb/openvdb_loader.cpp) and the TetGen worker (tet/tetgen_worker_client.cpp).

#include <string>
#include <vector>

namespace sealdec::detail {

/// The folders of the library search path of the program or shared library that holds
/// sealdec's core (its run path, LD_LIBRARY_PATH, the system folders), in the dynamic
/// loader's order, then the folder the project was configured to install them into
/// (<libdir>/sealdec). sealdec's own programs carry the helpers' folder in their run path
/// (the build folder, or <libdir>/sealdec relative to an installed bin/), and the installed
/// package adds <prefix>/<libdir>/sealdec to every program linked against sealdec::core.
/// The search path is read with dlinfo, so that each folder can be tried by full path:
/// dlopen with a bare name searches the run path of its caller, which is the sanitizer
/// runtime when ASan or TSan intercept it.
std::vector<std::string> helperFolders();

}  // namespace sealdec::detail
