// A plug-in whose plant effect takes a key the plant has ([plant.hoses]) beside a valid
// controller: the program must refuse it whole, registering neither.
#include <memory>
#include <string>

#include "hydroarc/controllers/plugin.hpp"

namespace {

struct Params {
  bool enabled = false;
  template <class V> void visit(V& v) { v("enabled", enabled, {"-", "a second hoses table", "test"}); }
};

void Register(hydroarc::PluginRegistrar& r) {
  r.Add({.name = "taken_key_law", .label = "never", .description = "must not be registered",
         .make = [](const hydroarc::ControllerContext&) -> std::unique_ptr<hydroarc::Controller> { return nullptr; }});
  r.AddEffect(hydroarc::MakeAddedEffect<Params>(
      {.key = "hoses", .name = "hoses again", .quantity = "hoses again"},
      [](const Params&, const hydroarc::PlantParams&, hydroarc::Posture) { return std::shared_ptr<const hydroarc::JointTerm>(); },
      [](const Params&) { return std::string("-"); }));
}

}  // namespace

HYDROARC_PLUGIN(Register)
