#pragma once
// The two postures of the study, and what each does to the swing joint (components/structure.hpp).

#include "hydroarc/plant/params.hpp"

namespace hydroarc {

enum class Posture { A, B };

const PostureParams& PostureOf(const PlantParams& p, Posture posture);
/// ComputePostureLoad for one posture of p (links, posture angles, flexibility).
PostureLoad LoadOf(const PlantParams& p, Posture posture);
char PostureName(Posture posture);

}  // namespace hydroarc
