#include "hydroarc/plant/posture.hpp"

namespace hydroarc {

const PostureParams& PostureOf(const PlantParams& p, Posture posture) {
  return posture == Posture::A ? p.posture_a : p.posture_b;
}

PostureLoad LoadOf(const PlantParams& p, Posture posture) {
  return ComputePostureLoad(p.links, PostureOf(p, posture), p.flexibility);
}

char PostureName(Posture posture) { return posture == Posture::A ? 'A' : 'B'; }

}  // namespace hydroarc
