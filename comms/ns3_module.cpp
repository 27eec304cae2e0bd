#include "comms/ns3_module.hpp"

#include <dlfcn.h>
#include <link.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <variant>

namespace wmsim::ns3b {

namespace {

namespace fs = std::filesystem;

const int kAnchor = 0;  // an object of this code, to find the file it was loaded from

// The program or shared object holding this code, symbolic links resolved; empty when unknown.
fs::path own_object() {
  Dl_info info;
  link_map* map = nullptr;
  if (dladdr1(&kAnchor, &info, reinterpret_cast<void**>(&map), RTLD_DL_LINKMAP) == 0 || map == nullptr) return {};
  // The program's own entry has no name (dladdr gives argv[0] there).
  const fs::path file = map->l_name != nullptr && map->l_name[0] != '\0' ? fs::path(map->l_name) : "/proc/self/exe";
  std::error_code ec;
  fs::path real = fs::canonical(file, ec);
  return ec ? fs::path() : real;
}

}  // namespace

std::vector<std::string> module_paths() {
  std::vector<std::string> out;
  const auto add = [&out](const fs::path& p) {
    const std::string s = p.lexically_normal().string();
    if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
  };
  if (const fs::path self = own_object(); !self.empty()) {
    const fs::path dir = self.parent_path();
    add(dir / "../lib/wmsim/libwmsim_ns3.so");
    add(dir / ".." / WMSIM_LIBDIR / "wmsim/libwmsim_ns3.so");
    // The Python module, installed in PREFIX/WMSIM_PYTHON_DIR (empty in a build without Python).
    const std::string d = dir.string(), python = std::string("/") + WMSIM_PYTHON_DIR;
    if (python.size() > 1 && d.size() > python.size() && d.ends_with(python))
      add(fs::path(d.substr(0, d.size() - python.size())) / WMSIM_LIBDIR / "wmsim/libwmsim_ns3.so");
  }
  add(WMSIM_NS3_MODULE);
  return out;
}

const Api& load_module(const std::vector<std::string>& paths) {
  std::string tried;
  for (const std::string& path : paths) {
    tried += (tried.empty() ? "" : "; ") + path + ": ";
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      const char* error = dlerror();
      std::string why = error != nullptr ? error : "dlopen failed";
      if (why.starts_with(path + ": ")) why.erase(0, path.size() + 2);  // named once
      tried += why;
      continue;
    }
    using Entry = const Api* (*)();
    const auto entry = reinterpret_cast<Entry>(dlsym(handle, "wmsim_ns3_api"));
    const Api* api = entry != nullptr ? entry() : nullptr;
    if (api == nullptr) {
      tried += "not a wmsim ns-3 module (no wmsim_ns3_api)";
    } else if (api->version != kApiVersion) {
      tried += "interface version " + std::to_string(api->version) + ", this wmsim needs " +
               std::to_string(kApiVersion) + " (a module of other sources: rebuild or reinstall it)";
    } else if (api->sources == nullptr || std::strcmp(api->sources, WMSIM_NS3_SOURCES) != 0) {
      tried += std::string("built from other sources (") + (api->sources != nullptr ? api->sources : "none") +
               ", this wmsim's " + WMSIM_NS3_SOURCES + "): rebuild or reinstall it";
    } else {
      return *api;
    }
    dlclose(handle);  // refused: it (and ns-3 with it, if it is a real module) is not kept mapped
  }
  throw std::runtime_error(
      "network.model ns3: this wmsim's ns-3 module (libwmsim_ns3.so) could not be loaded; tried " +
      (tried.empty() ? std::string("nothing") : tried) +
      ". Build it (cmake --build BUILD --target wmsim_ns3) or install wmsim again; it needs ns-3's "
      "libraries, libns3-dev 3.37 (scripts/install-deps.sh)");
}

const Api& module() {
  static const std::variant<const Api*, std::string> loaded = []() -> std::variant<const Api*, std::string> {
    try {
      return &load_module(module_paths());
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
  }();
  if (const auto* error = std::get_if<std::string>(&loaded)) throw std::runtime_error(*error);
  return *std::get<const Api*>(loaded);
}

}  // namespace wmsim::ns3b
