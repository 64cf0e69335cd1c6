// A plug-in that registers a name already taken ("pid"): the program must refuse it.
#include "hydroarc/controllers/plugin.hpp"

namespace {
void Register(hydroarc::PluginRegistrar& r) {
  r.Add({.name = "pid", .label = "PID again", .description = "a second pid",
         .make = [](const hydroarc::ControllerContext&) -> std::unique_ptr<hydroarc::Controller> { return nullptr; }});
}
}  // namespace

HYDROARC_PLUGIN(Register)
