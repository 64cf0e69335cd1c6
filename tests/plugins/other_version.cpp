// A plug-in built against other hydroarc headers (its info says so): the program must refuse it.
#include "hydroarc/controllers/plugin.hpp"

extern "C" __attribute__((visibility("default"))) hydroarc::PluginInfo hydroarc_plugin_info() {
  return {"0.0.9", "0123456789abcdef"};
}
extern "C" __attribute__((visibility("default"))) void hydroarc_plugin_register(hydroarc::PluginRegistrar&) {}
