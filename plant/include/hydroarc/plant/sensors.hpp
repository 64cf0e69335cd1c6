#pragma once
// What the controller sees: quantised, noisy measurements, drawn from a seeded generator
// that belongs to the run (no global state), so a run is reproduced from its seed.

#include <concepts>
#include <numbers>
#include <random>
#include <string>

#include "hydroarc/common/measurement.hpp"
#include "hydroarc/common/param.hpp"
#include "hydroarc/plant/sensor_params.hpp"
#include "hydroarc/plant/state.hpp"
#include "hydroarc/plant/ziggurat.hpp"

namespace hydroarc {

class Sensors {
 public:
  explicit Sensors(const SensorParams& params, unsigned seed_offset = 0);
  template <class T> requires std::floating_point<T> Sensors(const SensorParams&, T) = delete;  // not a seed

  /// Sample the sensors at the true state x (the supply pressure is x[kPs]). Advances the
  /// generator.
  Measurement Sample(const JointState& x);

  /// Quantise a value to a step, as an A/D or an encoder does (round to nearest).
  static double Quantise(double value, double step);

  double pressure_step() const { return pressure_step_; }

 private:
  double NoisyPressure(double p);
  double UnitNormal() { return polar_ ? unit_normal_(rng_) : ziggurat_(rng_); }

  SensorParams params_;
  double pressure_step_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> unit_normal_{0.0, 1.0};
  ZigguratNormal ziggurat_;
  bool polar_;
};

}  // namespace hydroarc
