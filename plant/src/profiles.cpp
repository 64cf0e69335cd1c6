#include "hydroarc/plant/params.hpp"

namespace hydroarc {

bool ApplyProfile(PlantParams& p, const std::string& profile) {
  bool on;
  if (profile == "rig") on = true;
  else if (profile == "ideal") on = false;
  else return false;
  p.profile = profile;
  // The effects a real arm adds to the paper's model; "ideal" is the plant without them.
  for (bool* effect : {&p.valve_imperfections.enabled, &p.supply.enabled, &p.friction_memory.enabled,
                       &p.flexibility.enabled, &p.hoses.enabled})
    *effect = on;
  return true;
}

}  // namespace hydroarc
