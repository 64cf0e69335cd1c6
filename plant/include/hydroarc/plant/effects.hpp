#pragma once
// The rig's switchable effects: what a real arm adds to the paper's model, each a [plant.KEY]
// table with an `enabled` switch. This list is the one place the profiles ("rig", "ideal"),
// the report's profile note and its plant table read them from; an effect with a switch that
// is not listed here fails test PlantEffects.EverySwitchOfThePlantIsListed.

#include <span>
#include <string>
#include <string_view>

#include "hydroarc/plant/params.hpp"

namespace hydroarc {

struct PlantEffect {
  std::string_view key;             ///< its table, [plant.KEY]
  std::string_view name;            ///< in the report's profile note: "flexible links"
  std::string_view quantity;        ///< the report's plant-table row
  std::string_view unit;            ///< of that row's value ("" where mixed)
  bool (*is_on)(const PlantParams&);   ///< its switch, read
  void (*set_on)(PlantParams&, bool);  ///< and set, on or off
  bool in_rig;                         ///< on in the "rig" profile; every effect is off in "ideal"
  /// The row's value: the effect's parameters when on, what stands in for it when off.
  std::string (*summary)(const PlantParams&);
};

/// Every effect, in the order the report lists them.
std::span<const PlantEffect> PlantEffects();

}  // namespace hydroarc
