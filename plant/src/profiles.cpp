#include "hydroarc/plant/effects.hpp"
#include "hydroarc/plant/params.hpp"

namespace hydroarc {

bool ApplyProfile(PlantParams& p, const std::string& profile) {
  bool rig;
  if (profile == "rig") rig = true;
  else if (profile == "ideal") rig = false;
  else return false;
  p.profile = profile;
  // "ideal" is the plant without the effects a real arm adds to the paper's model.
  for (const PlantEffect& e : PlantEffects()) e.set_on(p, rig && e.in_rig);
  return true;
}

}  // namespace hydroarc
