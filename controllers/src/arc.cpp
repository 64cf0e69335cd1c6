#include "hydroarc/controllers/arc.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace hydroarc {

namespace {
Theta ToTheta(const std::array<double, 7>& a) { return Eigen::Map<const Theta>(a.data()); }

constexpr LogChannel kThetaChannels[] = {
    {"theta1", "1/(kg m^2)", "θ̂1 = 1/J"},
    {"theta2", "1/s", "θ̂2 = D_f/J"},
    {"theta3", "rad/s^2", "θ̂3 = f/J"},
    {"theta4", "rad/s^2", "θ̂4 = D1n/J"},
    {"theta5", "Pa", "θ̂5 = βe"},
    {"theta6", "Pa m^3/s", "θ̂6 = βe D21n"},
    {"theta7", "Pa m^3/s", "θ̂7 = βe D22n"},
};
static_assert(std::size(kThetaChannels) == Theta::RowsAtCompileTime && std::size(kThetaChannels) <= kMaxLogChannels);
}  // namespace

std::span<const LogChannel> ArcController::Channels() const { return kThetaChannels; }

std::string CheckConsistency(const ArcParams& p) {
  for (int i = 0; i < 7; ++i) {
    if (!(p.theta_min[i] <= p.theta_max[i]))
      return fmt::format("theta_min[{}]: lower bound {} exceeds upper bound {}", i, p.theta_min[i], p.theta_max[i]);
    if (!(p.theta0[i] >= p.theta_min[i] && p.theta0[i] <= p.theta_max[i]))
      return fmt::format("theta0[{}]: initial estimate {} is outside [{}, {}]", i, p.theta0[i],
                         p.theta_min[i], p.theta_max[i]);
  }
  if (!(p.theta_min[0] > 0)) return "theta_min[0]: θ1 = 1/J must be bounded away from 0";
  if (!(p.theta_min[4] > 0)) return "theta_min[4]: θ5 = βe must be bounded away from 0";
  return {};
}

VirtualForce ComputeVirtualForce(const ArcParams& p, const ActuatorModel::Kinematics& k, const Theta& th,
                                 double q, double qdot, const RefSample& r) {
  const double k1 = p.k1, k2 = p.k2s1, th1min = p.theta_min[0];
  const double xp = k.lever, xpp = k.lever_rate;
  const VirtualForceTerms<double> terms = VirtualForceTermsOf(p, th, xp, q, qdot, r.q, r.qd, r.qdd);
  const double s = terms.s;
  const double ds = (1.0 - s * s) / p.sign_smoothing_rad_s;

  VirtualForce f;
  f.z2 = terms.z2;
  f.s = s;
  f.FLda = terms.FLda;
  f.FLds = terms.FLds;
  f.FLd = f.FLda + f.FLds;
  // Only x'(q), z1 and z2 depend on q; only q̇eq, q̈eq and z2 on t.
  f.dq = -(xpp / xp) * f.FLd - k1 * k2 / (th1min * xp);
  f.dqdot = (th[1] + th[2] * ds - k1) / (th[0] * xp) - k2 / (th1min * xp);
  f.dt = (r.qddd + k1 * r.qdd) / (th[0] * xp) + k2 * (r.qdd + k1 * r.qd) / (th1min * xp);
  f.dtheta << -f.FLda / th[0], qdot / (th[0] * xp), s / (th[0] * xp), -1.0 / (th[0] * xp), 0, 0, 0;
  return f;
}

Theta AdaptationGains(const ArcParams& p) {
  Theta gamma = p.gamma_scale * ToTheta(p.gamma);
  gamma.head<4>() *= p.gamma_mech_scale;
  return gamma;
}

ArcController::ArcController(const ArcParams& params, const ActuatorModel& model, double period_s)
    : p_(params),
      m_(model),
      period_(period_s),
      filter_(params.velocity_filter_wn_rad_s, params.velocity_filter_xi, period_s),
      theta_(ToTheta(params.theta0)),
      theta_min_(ToTheta(params.theta_min)),
      theta_max_(ToTheta(params.theta_max)),
      gamma_(AdaptationGains(params)) {}

void ArcController::Reset(const ControlInput& first) {
  filter_.Reset(first.y.q_rad);
  theta_ = ToTheta(p_.theta0);
}

double ArcController::Step(const ControlInput& in, ControlLog& log) noexcept {
  const double q = in.y.q_rad;
  const double qdot = filter_.Update(q);
  const Theta& th = theta_;
  const ActuatorModel::Kinematics kin = m_.KinematicsAt(q);  // the geometry, once per step
  const double xp = kin.lever;
  const double FL = in.y.p1_Pa * m_.A1 - in.y.p2_Pa * m_.A2;

  // Step 1: virtual force and its computable derivative (20).
  const VirtualForce f = ComputeVirtualForce(p_, kin, th, q, qdot, in.ref);
  const double s = f.s, z2 = f.z2;
  const double qddot_hat = th[0] * xp * FL - th[1] * qdot - th[2] * s + th[3];
  const double FLd_dot_c = f.dq * qdot + f.dqdot * qddot_hat + f.dt;
  const double z3 = FL - f.FLd;

  // Step 2: flow command (21) with the backstepping cross-term Υ_Q.
  const double B = m_.A1 / kin.V1, C = m_.A2 / kin.V2;
  const double A = m_.StiffnessFactor(kin) * xp * qdot;
  const double w12 = p_.omega1 / p_.omega2;
  const double upsilon = th[0] / th[4] * w12 * xp * z2;
  const double QLda = A - th[5] / th[4] * B - th[6] / th[4] * C + FLd_dot_c / th[4] - upsilon;
  const double QLds = -p_.k3s1 * z3 / p_.theta_min[4];
  const double QLd = QLda + QLds;

  // Valve inverse (26) with the measured pressures, branch by the sign of Q_Ld.
  const double gain = m_.ValveFlowGain(kin, in.y.p1_Pa, in.y.p2_Pa, in.y.ps_Pa, QLd >= 0);
  const double u = gain > 0 ? QLd / gain : 0.0;

  // Adaptation (10), (25): θ̂ += T Γ τ, then the projection clamps θ̂ into [θ_min, θ_max].
  Theta phi1, phi2;
  phi1 << xp * f.FLda, -qdot, -s, 1.0, 0, 0, 0;
  phi2 << xp * (w12 * z2 - f.dqdot * FL), f.dqdot * qdot, f.dqdot * s, -f.dqdot, QLda - A, B, C;
  const Theta tau = p_.omega1 * phi1 * z2 + p_.omega2 * phi2 * z3;
  theta_ = (theta_ + period_ * gamma_.cwiseProduct(tau)).cwiseMax(theta_min_).cwiseMin(theta_max_);

  log.u_V = u;
  log.feedforward = QLda;
  log.feedback = QLds;
  log.qdot_est = qdot;
  Eigen::Map<Theta>(log.channels.data()) = theta_;
  return u;
}

}  // namespace hydroarc
