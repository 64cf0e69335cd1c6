#include "hydroarc/bench/plugins.hpp"

#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "hydroarc/controllers/plugin.hpp"

namespace hydroarc {

namespace {

class CollectingRegistrar final : public PluginRegistrar {
 public:
  void Add(ControllerEntry entry) override { entries.push_back(std::move(entry)); }
  std::vector<ControllerEntry> entries;
};

// Every file loaded, in order: as named, its canonical path (a second load of the same file is
// a no-op) and what it registered.
struct LoadedFile {
  std::string path, canonical;
  std::vector<std::string> names;
};
std::vector<LoadedFile>& Loaded() {
  static std::vector<LoadedFile> files;
  return files;
}

}  // namespace

std::vector<std::string> LoadedPlugins() {
  std::vector<std::string> paths;
  for (const LoadedFile& f : Loaded()) paths.push_back(f.path);
  return paths;
}

std::vector<std::string> LoadPlugin(const std::string& path) {
  auto refuse = [&](const std::string& why) {
    return std::runtime_error(fmt::format("plug-in {}: {}", path, why));
  };
  // A path without a slash would be searched for on the library path: load what was named.
  const std::string name = path.find('/') == std::string::npos ? "./" + path : path;
  std::error_code ec;
  const std::string canonical = std::filesystem::weakly_canonical(name, ec).string();
  for (const LoadedFile& f : Loaded())
    if (!ec && f.canonical == canonical) return f.names;
  void* handle = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* e = dlerror();
    throw refuse(fmt::format("cannot be loaded ({})", e ? e : "unknown reason"));
  }
  using InfoFn = PluginInfo (*)();
  using RegisterFn = void (*)(PluginRegistrar&);
  auto info_fn = reinterpret_cast<InfoFn>(dlsym(handle, "hydroarc_plugin_info"));
  auto register_fn = reinterpret_cast<RegisterFn>(dlsym(handle, "hydroarc_plugin_register"));
  auto fail = [&](const std::string& why) {
    dlclose(handle);  // nothing of it was called but its info: safe to unload
    return refuse(why);
  };
  if (!info_fn || !register_fn)
    throw fail("not a hydroarc plug-in (no hydroarc_plugin_info / hydroarc_plugin_register; use HYDROARC_PLUGIN)");
  const PluginInfo info = info_fn();
  if (std::string(info.version) != HYDROARC_VERSION || std::string(info.interface_digest) != HYDROARC_INTERFACE_DIGEST)
    throw fail(fmt::format("built against hydroarc {} (interface {}), this is hydroarc {} (interface {}): rebuild it "
                           "against this installation",
                           info.version, info.interface_digest, HYDROARC_VERSION, HYDROARC_INTERFACE_DIGEST));
  CollectingRegistrar registrar;
  try {
    register_fn(registrar);
  } catch (const std::exception& e) {
    throw refuse(fmt::format("its registration threw: {}", e.what()));
  } catch (...) {
    throw refuse("its registration threw something that is not a std::exception");
  }
  if (registrar.entries.empty()) throw refuse("registers no controller");
  std::vector<std::string> names;
  for (const ControllerEntry& e : registrar.entries) names.push_back(e.name);
  try {
    RegisterControllers(std::move(registrar.entries));  // all or none
  } catch (const std::exception& e) {  // a refused entry, or a make_table that threw
    throw refuse(e.what());
  }
  Loaded().push_back({path, ec ? std::string() : canonical, names});
  return names;
}

}  // namespace hydroarc
