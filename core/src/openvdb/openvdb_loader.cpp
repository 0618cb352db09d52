// Loads libsealdec_openvdb.so (openvdb_api.h) on first use, from the first of the
// helper folders (helper_folders.h) that holds it.

#include <dlfcn.h>

#include <mutex>
#include <string>
#include <vector>

#include "openvdb/openvdb_api.h"
#include "sealdec/error.h"
#include "sealdec/helper_programs.h"
#include "util/helper_folders.h"

#ifndef SEALDEC_OPENVDB_MODULE_NAME
#error "the build defines SEALDEC_OPENVDB_MODULE_NAME, the module's file name"
#endif
#ifndef SEALDEC_HELPER_INSTALL_DIR
#error "the build defines SEALDEC_HELPER_INSTALL_DIR, the module's installed folder"
#endif

namespace sealdec {
namespace openvdb_module {
namespace {

struct Loaded {
  const Api* api = nullptr;
  std::string path;
};

Loaded load() {
  std::vector<std::string> candidates;
  for (const std::string& folder : detail::helperFolders())
    candidates.push_back(folder + "/" + SEALDEC_OPENVDB_MODULE_NAME);
  std::string failures;
  for (const std::string& candidate : candidates) {
    // Never closed: OpenVDB keeps registries of grid and metadata types for the process.
    void* handle = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      // Most folders of the search path simply do not hold it; say only what else went wrong.
      const char* why = dlerror();
      const std::string reason = why ? why : candidate + ": not loaded";
      if (reason.find("No such file") == std::string::npos) failures += "; " + reason;
      continue;
    }
    using Entry = const Api* (*)();
    const auto entry = reinterpret_cast<Entry>(dlsym(handle, "sealdec_openvdb_api"));
    const Api* table = entry ? entry() : nullptr;
    if (!table || table->version != kApiVersion || table->size != sizeof(Api)) {
      failures += "; " + candidate + ": not this version of sealdec's OpenVDB module";
      continue;
    }
    Loaded loaded;
    loaded.api = table;
    Dl_info info{};
    loaded.path = dladdr(reinterpret_cast<void*>(entry), &info) && info.dli_fname ? info.dli_fname : candidate;
    return loaded;
  }
  throw Error(ErrorCode::MissingComponent, std::string("sealdec's OpenVDB module (") + SEALDEC_OPENVDB_MODULE_NAME +
                                               "), which built-in shapes, voxel repairs and voxel checks need, "
                                               "could not be loaded (looked for it in the program's library "
                                               "search path and in " SEALDEC_HELPER_INSTALL_DIR ")" +
                                               failures);
}

const Loaded& loaded() {
  // Once per process; a failed load throws and is tried again by the next call.
  static std::mutex mutex;
  static Loaded module;
  const std::lock_guard lock(mutex);
  if (!module.api) module = load();
  return module;
}

}  // namespace

const Api& api() { return *loaded().api; }

}  // namespace openvdb_module

std::string openVdbModulePath() { return openvdb_module::loaded().path; }

}  // namespace sealdec
