#include "hydroarc/plant/sensors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace hydroarc {

Sensors::Sensors(const SensorParams& params, unsigned seed_offset)
    : params_(params),
      pressure_step_(params.pressure_range_Pa / std::ldexp(1.0, params.pressure_bits)),
      rng_(static_cast<std::uint64_t>(params.seed) * 0x9E3779B97F4A7C15ULL + seed_offset),
      polar_(params.normal_generator == "polar") {}

double Sensors::Quantise(double value, double step) {
  return step > 0 ? std::round(value / step) * step : value;
}

double Sensors::NoisyPressure(double p) {
  const double noisy = p + params_.pressure_noise_Pa * UnitNormal();
  return Quantise(std::clamp(noisy, 0.0, params_.pressure_range_Pa), pressure_step_);
}

Measurement Sensors::Sample(const JointState& x) {
  Measurement m;
  m.q_rad = Quantise(x[kQ] + params_.angle_noise_rad * UnitNormal(), params_.angle_resolution_rad);
  m.p1_Pa = NoisyPressure(x[kP1]);
  m.p2_Pa = NoisyPressure(x[kP2]);
  m.ps_Pa = NoisyPressure(x[kPs]);
  return m;
}

}  // namespace hydroarc
