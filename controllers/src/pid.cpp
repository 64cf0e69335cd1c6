#include "hydroarc/controllers/pid.hpp"

#include <cmath>

namespace hydroarc {

PidController::PidController(const PidParams& p, double limit, double period)
    : pid_(p.kp_V_rad, p.ti_s, p.td_s, period),
      filter_(p.velocity_filter_wn_rad_s, p.velocity_filter_xi, period),
      limit_(limit) {}

void PidController::Reset(const ControlInput& first) {
  pid_.Reset();
  filter_.Reset(first.y.q_rad);
}

double PidController::Step(const ControlInput& in, ControlLog& log) noexcept {
  const double qdot = filter_.Update(in.y.q_rad);
  const double z1 = in.y.q_rad - in.ref.q;
  const double u = -pid_.Output(z1, qdot - in.ref.qd);
  // u = -Kp(...): a positive z1 drives u negative.
  pid_.Integrate(z1, std::abs(u) >= limit_, (z1 > 0) == (u < 0));
  log.u_V = u;
  log.feedforward = 0;
  log.feedback = u;
  log.qdot_est = qdot;
  return u;
}

FfPidController::FfPidController(const FfPidParams& p, const ActuatorModel& model, double limit, double period)
    : p_(p),
      m_(model),
      pid_(p.kp_m2_s_rad, p.ti_s, p.td_s, period),
      filter_(p.velocity_filter_wn_rad_s, p.velocity_filter_xi, period),
      limit_(limit) {}

void FfPidController::Reset(const ControlInput& first) {
  pid_.Reset();
  filter_.Reset(first.y.q_rad);
}

double FfPidController::Step(const ControlInput& in, ControlLog& log) noexcept {
  const double q = in.y.q_rad;
  const double qdot = filter_.Update(q);
  const double z1 = q - in.ref.q;
  const double ff = p_.kf_m2_rad * in.ref.qd;
  const double fb = -pid_.Output(z1, qdot - in.ref.qd);
  const double Q = ff + fb;
  const double gain = m_.ValveFlowGain(m_.KinematicsAt(q), in.y.p1_Pa, in.y.p2_Pa, in.y.ps_Pa, Q >= 0);
  const double u = gain > 0 ? Q / gain : 0.0;
  pid_.Integrate(z1, std::abs(u) >= limit_, (z1 > 0) == (u < 0));
  log.u_V = u;
  log.feedforward = ff;
  log.feedback = fb;
  log.qdot_est = qdot;
  return u;
}

}  // namespace hydroarc
