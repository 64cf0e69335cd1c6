#pragma once
// Shared by the tests: the plant without the rig's effects, for the tests of the paper's base
// physics (chambers, orifices, LuGre, integration); the rig's effects have tests of their own.

#include "hydroarc/plant/params.hpp"

namespace hydroarc {

inline PlantParams IdealPlant() {
  PlantParams p;
  ApplyProfile(p, "ideal");
  return p;
}

}  // namespace hydroarc
