#pragma once
// The paper's comparison controllers (Section 4.2), with z1 = q - q_d:
//   PID:    U    = -Kp1 (z1 + (1/Ti1) ∫z1 dt + Td1 ż1)                       (volts)
//   FF-PID: Q_L* =  Kf q̇_d - Kp2 (z1 + (1/Ti2) ∫z1 dt + Td2 ż1)  -> valve inverse (26)
// The paper prints "+Kp"; with z1 = q - q_d and a valve whose positive command raises q,
// the feedback has to be negative. ż1 uses the same online differentiator as ARC.
// Anti-windup: conditional integration (the integrator holds while the command is
// saturated and the error would drive it further into saturation).

#include "hydroarc/controllers/controller.hpp"
#include "hydroarc/common/velocity_filter.hpp"
#include "hydroarc/plant/actuator_model.hpp"

namespace hydroarc {

struct PidParams {
  double kp_V_rad = 70.0;
  double ti_s = 0.02;
  double td_s = 0.0;
  double velocity_filter_wn_rad_s = 300.0;
  double velocity_filter_xi = 0.707;

  template <class V> void visit(V& v) {
    v("kp_V_rad", kp_V_rad, {"V/rad", "proportional gain Kp1",
      "paper: 0.013 (no plausible valve makes it usable); tuned on the rig: 70 (hydroarc tune --controller pid)", 0, 1e5});
    v("ti_s", ti_s, {"s", "integral time Ti1", "paper: 1.2; tuned on the rig: 0.02", 1e-4, 1e6});
    v("td_s", td_s, {"s", "derivative time Td1", "paper: 0.03; tuned on the rig: 0", 0, 10});
    v("velocity_filter_wn_rad_s", velocity_filter_wn_rad_s, {"rad/s", "differentiator ωn for ż1", "paper: 300", 1, 1e5});
    v("velocity_filter_xi", velocity_filter_xi, {"-", "differentiator ξ", "paper: 0.707", 0.05, 5});
  }
};

struct FfPidParams {
  double kf_m2_rad = 0.0012;
  double kp_m2_s_rad = 0.02;
  double ti_s = 0.02;
  double td_s = 0.0;
  double velocity_filter_wn_rad_s = 300.0;
  double velocity_filter_xi = 0.707;

  template <class V> void visit(V& v) {
    v("kf_m2_rad", kf_m2_rad, {"m^2/rad", "velocity feedforward Kf (ideal: (A1^2/V1 + A2^2/V2) x')", "paper: 0.0012", 0, 1});
    v("kp_m2_s_rad", kp_m2_s_rad, {"m^2/(s rad)", "proportional gain Kp2", "paper: 0.005; tuned on the rig: 0.02 (hydroarc tune --controller ffpid)", 0, 10});
    v("ti_s", ti_s, {"s", "integral time Ti2", "paper: 2.4; tuned on the rig: 0.02", 1e-4, 1e6});
    v("td_s", td_s, {"s", "derivative time Td2", "paper: 0.006; tuned on the rig: 0", 0, 10});
    v("velocity_filter_wn_rad_s", velocity_filter_wn_rad_s, {"rad/s", "differentiator ωn for ż1", "paper: 300", 1, 1e5});
    v("velocity_filter_xi", velocity_filter_xi, {"-", "differentiator ξ", "paper: 0.707", 0.05, 5});
  }
};

/// The PID core shared by both: integral with conditional anti-windup, derivative from the
/// filtered velocity. Returns Kp (z1 + I/Ti + Td ż1).
class PidCore {
 public:
  PidCore(double kp, double ti, double td, double period) : kp_(kp), ti_(ti), td_(td), period_(period) {}
  void Reset() { integral_ = 0; }
  double Output(double z1, double z1dot) const { return kp_ * (z1 + integral_ / ti_ + td_ * z1dot); }
  /// Integrate z1 unless the command is saturated and z1 pushes it further out.
  /// `pushes_out` tells whether integrating z1 moves the command towards its limit.
  void Integrate(double z1, bool saturated, bool pushes_out) {
    if (!(saturated && pushes_out)) integral_ += z1 * period_;
  }

 private:
  double kp_, ti_, td_, period_;
  double integral_ = 0;  ///< rad s
};

class PidController final : public Controller {
 public:
  PidController(const PidParams& p, double command_limit_V, double period_s);
  void Reset(const ControlInput& first) override;
  double Step(const ControlInput& in, ControlLog& log) noexcept override;

 private:
  PidCore pid_;
  VelocityFilter filter_;
  double limit_;
};

class FfPidController final : public Controller {
 public:
  FfPidController(const FfPidParams& p, const ActuatorModel& model, double command_limit_V, double period_s);
  void Reset(const ControlInput& first) override;
  double Step(const ControlInput& in, ControlLog& log) noexcept override;

 private:
  FfPidParams p_;
  ActuatorModel m_;
  PidCore pid_;
  VelocityFilter filter_;
  double limit_;
};

}  // namespace hydroarc
