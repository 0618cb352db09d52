#include "util/helper_folders.h"

#include <dlfcn.h>
#include <link.h>

#include <cstdlib>
#include <memory>

#ifndef SEALDEC_HELPER_INSTALL_DIR
#error "the build defines SEALDEC_HELPER_INSTALL_DIR, the helpers' installed folder"
#endif

namespace sealdec::detail {

std::vector<std::string> helperFolders() {
  std::vector<std::string> folders;
  Dl_info info{};
  link_map* self = nullptr;
  static const int anchor = 0;  // an address inside the object that holds this code
  if (dladdr1(&anchor, &info, reinterpret_cast<void**>(&self), RTLD_DL_LINKMAP) && self) {
    // The program's own link map has an empty name; dlopen(nullptr) is its handle.
    void* handle = dlopen(self->l_name && self->l_name[0] ? self->l_name : nullptr, RTLD_LAZY | RTLD_NOLOAD);
    if (handle) {
      Dl_serinfo size{};
      if (dlinfo(handle, RTLD_DI_SERINFOSIZE, &size) == 0 && size.dls_size >= sizeof(Dl_serinfo)) {
        const std::unique_ptr<Dl_serinfo, decltype(&std::free)> paths(
            static_cast<Dl_serinfo*>(std::malloc(size.dls_size)), &std::free);
        if (paths) {
          *paths = size;
          if (dlinfo(handle, RTLD_DI_SERINFOSIZE, paths.get()) == 0 &&
              dlinfo(handle, RTLD_DI_SERINFO, paths.get()) == 0)
            for (unsigned i = 0; i < paths->dls_cnt; ++i) {
              const std::string folder = paths->dls_serpath[i].dls_name;
              folders.push_back(folder.empty() ? std::string(".") : folder);
            }
        }
      }
      dlclose(handle);
    }
  }
  folders.emplace_back(SEALDEC_HELPER_INSTALL_DIR);
  return folders;
}

}  // namespace sealdec::detail
