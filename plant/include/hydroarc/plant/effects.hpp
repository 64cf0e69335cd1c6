#pragma once
// The rig's switchable effects: what a real arm adds to the paper's model, each a [plant.KEY]
// table with an `enabled` switch. This list is the one place the profiles ("rig", "ideal"),
// the report's profile note and its plant table read them from: the built-in effects of
// plant/src/effects.cpp, then every effect registered with RegisterAddedEffect
// (added_effect.hpp). An effect with a switch that is not listed fails test
// PlantEffects.EverySwitchOfThePlantIsListed.

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "hydroarc/plant/params.hpp"

namespace hydroarc {

struct PlantEffect {
  std::string_view key;       ///< its table, [plant.KEY]
  std::string_view name;      ///< in the report's profile note: "flexible links"
  std::string_view quantity;  ///< the report's plant-table row
  std::string_view unit;      ///< of that row's value ("" where mixed)
  std::function<bool(const PlantParams&)> is_on;   ///< its switch, read
  std::function<void(PlantParams&, bool)> set_on;  ///< and set, on or off
  bool in_rig = false;                             ///< on in the "rig" profile; every effect is off in "ideal"
  /// The row's value: the effect's parameters when on, what stands in for it when off.
  std::function<std::string(const PlantParams&)> summary;
};

/// Every effect, in the order the report lists them: the built-in ones, then the registered
/// ones in the order of registration. The strings point into the registry, never destroyed.
std::vector<PlantEffect> PlantEffects();

}  // namespace hydroarc
