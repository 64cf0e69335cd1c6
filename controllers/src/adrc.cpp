#include "hydroarc/controllers/adrc.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <numbers>

namespace hydroarc {

namespace {
constexpr LogChannel kChannels[] = {
    {"adrc_q", "rad", "ESO angle estimate q̂"},
    {"adrc_f", "rad/s", "ESO lumped disturbance f̂ (velocity the flow model misses)"},
};
}  // namespace

std::string CheckConsistency(const AdrcParams& p, double period_s) {
  const double nyquist = std::numbers::pi / period_s;
  if (!(p.observer_bandwidth_rad_s < nyquist))
    return fmt::format("observer_bandwidth_rad_s: {} rad/s is not below the Nyquist rate π/T = {:.1f} rad/s "
                       "of the {} s period", p.observer_bandwidth_rad_s, nyquist, period_s);
  if (!(p.controller_bandwidth_rad_s < nyquist))
    return fmt::format("controller_bandwidth_rad_s: {} rad/s is not below the Nyquist rate π/T = {:.1f} rad/s "
                       "of the {} s period", p.controller_bandwidth_rad_s, nyquist, period_s);
  return {};
}

AdrcController::AdrcController(const AdrcParams& p, const ActuatorModel& model, double command_limit_V,
                               double period_s)
    : p_(p), m_(model), eso_(p.observer_bandwidth_rad_s, period_s), limit_(command_limit_V) {}

std::span<const LogChannel> AdrcController::Channels() const { return kChannels; }

void AdrcController::Reset(const ControlInput& first) { eso_.Reset(first.y.q_rad); }

double AdrcController::Step(const ControlInput& in, ControlLog& log) noexcept {
  const double q = in.y.q_rad;
  eso_.Correct(q);
  const ActuatorModel::Kinematics kin = m_.KinematicsAt(q);
  const double Kf = m_.StiffnessFactor(kin) * kin.lever;  // m^2/rad
  const double b0 = p_.b0_scale;
  const double v0 = in.ref.qd + p_.controller_bandwidth_rad_s * (in.ref.q - eso_.y());  // rad/s
  const double v = (v0 - eso_.f()) / b0;
  const double Q = Kf * v;
  const double gain = m_.ValveFlowGain(kin, in.y.p1_Pa, in.y.p2_Pa, in.y.ps_Pa, Q >= 0);
  const double u = gain > 0 ? Q / gain : 0.0;
  // The observer is told the velocity command the valve can give (the saturated one), so that
  // f̂ does not wind up while the command is at its limit.
  const double u_held = std::clamp(u, -limit_, limit_);
  const double v_held = u == 0.0 ? 0.0 : v * (u_held / u);
  const double f_hat = eso_.f();
  eso_.Predict(b0 * v_held);

  log.u_V = u;
  log.feedforward = Kf * in.ref.qd / b0;
  log.feedback = Q - log.feedforward;
  log.qdot_est = b0 * v_held + f_hat;  // the observer's model velocity ẏ = b0 v + f (it has no q̇ state)
  log.channels[0] = eso_.y();
  log.channels[1] = f_hat;
  return u;
}

}  // namespace hydroarc
