// Loads libsealdec_openvdb.so (openvdb_api.h) on first use.
//
// The module is looked for in the library search path of the program or library that
// holds this code (its run path, LD_LIBRARY_PATH, the system folders): sealdec's own
// programs carry the module's folder in their run path (the build folder, or
// <libdir>/sealdec relative to an installed bin/), and the installed package adds
// <prefix>/<libdir>/sealdec to every program linked against sealdec::core. The folder
// the project was configured to install into is tried last, for programs linked by hand
// against an installed copy. The search path is read with dlinfo and every folder tried
// by full path, rather than handing dlopen the bare name: dlopen searches the run path
// of its caller, which is the sanitizer runtime when ASan or TSan intercept it.

#include <dlfcn.h>
#include <link.h>

#include <cstdlib>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "openvdb_api.h"
#include "sealdec/error.h"
#include "sealdec/openvdb_module.h"

#ifndef SEALDEC_OPENVDB_MODULE_NAME
#error "the build defines SEALDEC_OPENVDB_MODULE_NAME, the module's file name"
#endif
#ifndef SEALDEC_OPENVDB_MODULE_INSTALL_DIR
#error "the build defines SEALDEC_OPENVDB_MODULE_INSTALL_DIR, the module's installed folder"
#endif

namespace sealdec {
namespace openvdb_module {
namespace {

struct Loaded {
  const Api* api = nullptr;
  std::string path;
};

/// The folders the dynamic loader searches for the object (program or shared library)
/// this code was linked into, in its order.
std::vector<std::string> searchPath() {
  std::vector<std::string> folders;
  Dl_info info{};
  link_map* self = nullptr;
  static const int anchor = 0;
  if (!dladdr1(&anchor, &info, reinterpret_cast<void**>(&self), RTLD_DL_LINKMAP) || !self) return folders;
  // The program's own link map has an empty name; dlopen(nullptr) is its handle.
  void* handle = dlopen(self->l_name && self->l_name[0] ? self->l_name : nullptr, RTLD_LAZY | RTLD_NOLOAD);
  if (!handle) return folders;
  Dl_serinfo size{};
  if (dlinfo(handle, RTLD_DI_SERINFOSIZE, &size) == 0 && size.dls_size >= sizeof(Dl_serinfo)) {
    const std::unique_ptr<Dl_serinfo, decltype(&std::free)> paths(static_cast<Dl_serinfo*>(std::malloc(size.dls_size)),
                                                                  &std::free);
    if (paths) {
      *paths = size;
      if (dlinfo(handle, RTLD_DI_SERINFOSIZE, paths.get()) == 0 && dlinfo(handle, RTLD_DI_SERINFO, paths.get()) == 0)
        for (unsigned i = 0; i < paths->dls_cnt; ++i) folders.emplace_back(paths->dls_serpath[i].dls_name);
    }
  }
  dlclose(handle);
  return folders;
}

Loaded load() {
  std::vector<std::string> candidates;
  for (const std::string& folder : searchPath())
    candidates.push_back((folder.empty() ? std::string(".") : folder) + "/" + SEALDEC_OPENVDB_MODULE_NAME);
  candidates.push_back(std::string(SEALDEC_OPENVDB_MODULE_INSTALL_DIR) + "/" + SEALDEC_OPENVDB_MODULE_NAME);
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
                                               "search path and in " SEALDEC_OPENVDB_MODULE_INSTALL_DIR ")" +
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
