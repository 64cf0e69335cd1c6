#pragma once
// Writing a plug-in: a shared library that registers controllers (or plant effects) into a hydroarc program
// (`hydroarc study --plugin libmine.so`, also run, sweep, tune, reproduce, and Python's
// hydroarc.load_plugin). In one source file of the library:
//
//   #include "hydroarc/controllers/plugin.hpp"
//   void RegisterMine(hydroarc::PluginRegistrar& r) {
//     r.Add({.name = "mine", .label = "Mine", .description = "...", .table = "mine",
//            .make_table = hydroarc::DefaultTable<MineParams>,
//            .make = [](const hydroarc::ControllerContext& c) -> std::unique_ptr<hydroarc::Controller> {
//              return std::make_unique<MineController>(c.Params<MineParams>(), c.model, c.period_s);
//            }});
//   }
//   HYDROARC_PLUGIN(RegisterMine)
//
// Register through the registrar, never with RegisterController: the plug-in links its own
// copy of the libraries, whose registry is not the program's. The program refuses a plug-in
// built against other hydroarc headers (the interface digest differs), one that registers a
// name already taken, and one it cannot load, naming the path and the reason.
//
// A plug-in may also add a plant effect (hydroarc/plant/added_effect.hpp), a torque on the
// joint with its own [plant.KEY] table, the same way: made, not registered,
//
//   r.AddEffect(hydroarc::MakeAddedEffect<StrutParams>({.key = "strut", .name = "gas strut", ...},
//               make_term, summary));
//
// The effect's table exists in every config made after the plug-in is loaded (the programs
// load --plugin before they read a config; in Python, call load_plugin first). An effect with
// `.in_rig = true` is on in the default plant of every run of that program, the paper's four
// controllers' included: leave it false unless the rig is meant to change.

#include "hydroarc/controllers/registry.hpp"
#include "hydroarc/plant/added_effect.hpp"
#include "hydroarc/version.hpp"

namespace hydroarc {

/// What a plug-in's registration function gets: Add() hands an entry to the loading program.
class PluginRegistrar {
 public:
  virtual ~PluginRegistrar() = default;
  virtual void Add(ControllerEntry entry) = 0;
  /// A plant effect, made with MakeAddedEffect<P>. Never RegisterAddedEffect: that call compiles
  /// and succeeds, but into the plug-in's own copy of the registry, which the program never reads.
  virtual void AddEffect(AddedEffect effect) = 0;
};

/// The plug-in's identity, checked by the program before anything else is called.
struct PluginInfo {
  const char* version;           ///< HYDROARC_VERSION it was built against
  const char* interface_digest;  ///< HYDROARC_INTERFACE_DIGEST: a digest of the installed headers
};

}  // namespace hydroarc

/// Defines the two entry points the program looks for.
#define HYDROARC_PLUGIN(register_function)                                                   \
  extern "C" __attribute__((visibility("default"))) hydroarc::PluginInfo hydroarc_plugin_info() { \
    return {HYDROARC_VERSION, HYDROARC_INTERFACE_DIGEST};                                    \
  }                                                                                          \
  extern "C" __attribute__((visibility("default"))) void hydroarc_plugin_register(             \
      hydroarc::PluginRegistrar& registrar) {                                                \
    register_function(registrar);                                                            \
  }
