// A plug-in whose info holds null strings: the program must refuse it, naming its path, and
// not construct a std::string from null.
#include "hydroarc/controllers/plugin.hpp"

extern "C" __attribute__((visibility("default"))) hydroarc::PluginInfo hydroarc_plugin_info() { return {nullptr, nullptr}; }
extern "C" __attribute__((visibility("default"))) void hydroarc_plugin_register(hydroarc::PluginRegistrar&) {}
