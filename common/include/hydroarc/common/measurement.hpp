#pragma once
// What a controller receives from the rig's sensors, and nothing of how it is made: the
// plant's Sensors (plant/sensors.hpp, with its generator and its state enum) produce it, a
// controller or a plug-in only reads it. In common/ because both sides of that seam name it
// and neither may include the other's simulation.

namespace hydroarc {

/// One sample of the sensors. Angle in rad; pressures absolute, Pa.
struct Measurement {
  double q_rad = 0;
  double p1_Pa = 0;
  double p2_Pa = 0;
  double ps_Pa = 0;
};

}  // namespace hydroarc
