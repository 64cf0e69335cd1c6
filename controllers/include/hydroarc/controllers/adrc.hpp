#pragma once
// Linear active disturbance rejection control (Gao, "Scaling and bandwidth-parameterization
// based controller tuning", ACC 2003; Han's ADRC linearised) through the valve flow inverse of
// the [model], as industry runs it on valve-controlled cylinders: the inverse (26) turns a
// velocity command v into the flow Q_L* = Kf(q) v, Kf = x'(A1²/V1 + A2²/V2) (FF-PID's ideal
// Kf), so that below the hydraulic mode the joint is q̇ = b0 v + f with b0 = 1 from the
// nominal model and f lumping what the model leaves out (load, leakage, compressibility,
// valve error). An extended state observer of bandwidth ω_o estimates q and f; the control
// is v = q̇_d + ω_c (q_d − q̂) − f̂ / b0. Term by term: controllers/README.md.

#include <span>
#include <string>

#include "hydroarc/controllers/controller.hpp"
#include "hydroarc/controllers/eso.hpp"
#include "hydroarc/plant/actuator_model.hpp"

namespace hydroarc {

struct AdrcParams {
  double controller_bandwidth_rad_s = 10.0;
  double observer_bandwidth_rad_s = 100.0;
  double b0_scale = 1.0;

  template <class V> void visit(V& v) {
    v("controller_bandwidth_rad_s", controller_bandwidth_rad_s, {"rad/s",
      "ω_c: the closed loop's pole (a P on the observer's angle; q̇_d feeds forward)",
      "chosen: hand-set on the nominal rig (20 limit-cycles at 19.5 Hz, by the links' first mode, in Set 4); "
      "Gao 2003: ω_o ≈ 3-10 ω_c", 0, 1e4});
    v("observer_bandwidth_rad_s", observer_bandwidth_rad_s, {"rad/s",
      "ω_o: both error poles of the observer at −ω_o (discrete: exp(−ω_o T)); below π/T",
      "chosen: hand-set on the nominal rig (200 limit-cycles in Set 4)", kPositive, 1e5});
    v("b0_scale", b0_scale, {"-", "b0 = b0_scale · (the model's b0 = 1 after the flow inverse); LADRC's third knob",
      "Gao 2003: b0 from the model (1)", 0.01, 100});
  }
};

/// "key: reason" when a bandwidth is not below the Nyquist rate π/T.
std::string CheckConsistency(const AdrcParams& p, double period_s);

class AdrcController final : public Controller {
 public:
  AdrcController(const AdrcParams& p, const ActuatorModel& model, double command_limit_V, double period_s);
  void Reset(const ControlInput& first) override;
  double Step(const ControlInput& in, ControlLog& log) noexcept override;
  /// The observer's states: adrc_q (q̂) and adrc_f (f̂).
  std::span<const LogChannel> Channels() const override;
  const Eso2& observer() const { return eso_; }

 private:
  AdrcParams p_;
  ActuatorModel m_;
  Eso2 eso_;
  double limit_;
};

}  // namespace hydroarc
