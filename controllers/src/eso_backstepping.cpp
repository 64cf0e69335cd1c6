#include "hydroarc/controllers/eso_backstepping.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <numbers>

namespace hydroarc {

namespace {
constexpr LogChannel kChannels[] = {
    {"eso_q", "rad", "ESO angle estimate"},
    {"eso_qdot", "rad/s", "ESO velocity estimate"},
    {"eso_d", "rad/s^2", "ESO lumped disturbance d̂ (acceleration)"},
    {"eso_torque", "N m", "J d̂: the lumped disturbance as a torque on the joint"},
    {"eso_flow", "m^2/s", "δ̂/βe: the pressure dynamics' lumped disturbance as a flow Q_L"},
};
}  // namespace

std::string CheckConsistency(const EsoBacksteppingParams& p, double period_s) {
  const double nyquist = std::numbers::pi / period_s;
  if (!(p.observer_bandwidth_rad_s < nyquist))
    return fmt::format("observer_bandwidth_rad_s: {} rad/s is not below the Nyquist rate π/T = {:.1f} rad/s "
                       "of the {} s period", p.observer_bandwidth_rad_s, nyquist, period_s);
  return {};
}

EsoVirtualForce ComputeEsoVirtualForce(const EsoBacksteppingParams& p, const ActuatorModel::Kinematics& kin,
                                       double q, double x2, double d, double FL, const RefSample& r) {
  const double xp = kin.lever, c = p.viscous_1_s;
  const double b = xp / p.inertia_kg_m2;  // rad/s^2 per N
  EsoVirtualForce f;
  const double z1 = q - r.q;
  f.alpha1 = r.qd - p.k1 * z1;
  f.z2 = x2 - f.alpha1;
  const double N = r.qdd - p.k1 * (x2 - r.qd) + c * x2 - d - p.k2 * f.z2;  // rad/s^2, the wanted b F_L
  f.FLd = N / b;
  // Its computable derivative: q̈ by the model with the estimated disturbance, ḋ = 0 (what the
  // observer's innovation adds is left to k3, as ARC leaves Ḟ_Ldu to its robust term); 1/b
  // moves with the lever, d(1/x')/dt = −(x''/x'^2) q̇.
  const double a_hat = b * FL - c * x2 + d;
  const double Ndot = r.qddd - p.k1 * (a_hat - r.qdd) + c * a_hat - p.k2 * (a_hat - r.qdd + p.k1 * (x2 - r.qd));
  f.FLd_dot = Ndot / b - f.FLd * (kin.lever_rate / xp) * x2;
  return f;
}

EsoBacksteppingController::EsoBacksteppingController(const EsoBacksteppingParams& p, const ActuatorModel& model,
                                                     double command_limit_V, double period_s)
    : p_(p),
      m_(model),
      eso_(p.observer_bandwidth_rad_s, period_s),
      force_eso_(p.observer_bandwidth_rad_s, period_s),
      limit_(command_limit_V) {}

std::span<const LogChannel> EsoBacksteppingController::Channels() const { return kChannels; }

void EsoBacksteppingController::Reset(const ControlInput& first) {
  eso_.Reset(first.y.q_rad);
  force_eso_.Reset(first.y.p1_Pa * m_.A1 - first.y.p2_Pa * m_.A2);
}

double EsoBacksteppingController::Step(const ControlInput& in, ControlLog& log) noexcept {
  const double q = in.y.q_rad;
  const double FL = in.y.p1_Pa * m_.A1 - in.y.p2_Pa * m_.A2;
  eso_.Correct(q);
  force_eso_.Correct(FL);
  const double x2 = eso_.ydot(), d = eso_.d();
  const ActuatorModel::Kinematics kin = m_.KinematicsAt(q);
  const double xp = kin.lever, J = p_.inertia_kg_m2, c = p_.viscous_1_s;
  const double b = xp / J;  // rad/s^2 per N
  const double beta_e = p_.bulk_modulus_Pa, delta = force_eso_.f();  // δ̂, N/s
  const RefSample& r = in.ref;

  // Step 1: virtual velocity α1 and virtual force F_Ld, from the observer's states.
  const EsoVirtualForce f = ComputeEsoVirtualForce(p_, kin, q, x2, d, FL, r);
  const double alpha1 = f.alpha1, FLd = f.FLd, FLd_dot = f.FLd_dot;
  const double z3 = FL - FLd;

  // Step 2: flow command. A − Kf z2 = Kf α1 (Kf = x'(A1²/V1 + A2²/V2)): the cross-term of
  // V = ½ J z2² + ½ z3² / (βe (A1²/V1 + A2²/V2)), the joint's kinetic and the oil's energy;
  // −δ̂/βe cancels the matched disturbance.
  const double Kf = m_.StiffnessFactor(kin) * xp;
  const double A = Kf * x2;
  const double QLda = Kf * alpha1 + (FLd_dot - delta) / beta_e;
  const double QLds = -p_.k3 * z3 / beta_e;
  const double QLd = QLda + QLds;
  const double gain = m_.ValveFlowGain(kin, in.y.p1_Pa, in.y.p2_Pa, in.y.ps_Pa, QLd >= 0);
  const double u = gain > 0 ? QLd / gain : 0.0;

  // The known inputs over the next period, held: the measured force (mechanics) and the flow
  // the valve gives at the clamped command (pressure dynamics, so δ̂ does not wind up).
  eso_.Predict(b * FL - c * x2);
  force_eso_.Predict(beta_e * (std::clamp(u, -limit_, limit_) * gain - A));

  log.u_V = u;
  log.feedforward = QLda;
  log.feedback = QLds;
  log.qdot_est = x2;
  log.channels[0] = eso_.y();
  log.channels[1] = x2;
  log.channels[2] = d;
  log.channels[3] = J * d;
  log.channels[4] = delta / beta_e;
  return u;
}

}  // namespace hydroarc
