#include "hydroarc/plant/hydraulic_joint.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hydroarc {

namespace {
constexpr double kGravity = 9.81;  // m/s^2

// Chamber volumes, kept positive past the end stops (where the stop force acts first).
struct Volumes {
  double V1, V2;
};
Volumes ClampedVolumes(const ActuatorModel& m, const ActuatorModel::Kinematics& k) {
  return {std::max(k.V1, 0.1 * m.Vh1 + 1e-9), std::max(k.V2, 1e-9)};
}
}  // namespace

HydraulicJoint::HydraulicJoint(const PlantParams& params, Posture posture)
    : params_(params),
      posture_(posture),
      model_(ActuatorModel::FromParams(params)),
      load_(ComputePostureLoad(params.links, PostureOf(params, posture))),
      edge_gain_(params.valve.rated_flow_m3_s / std::sqrt(params.valve.rated_dp_Pa)),
      spool_wn_(2 * std::numbers::pi * params.valve.natural_frequency_Hz),
      lugre_(params.friction.model != "static"),
      inv_inertia_(1.0 / load_.inertia_kgm2),
      inv_command_limit_(1.0 / params.valve.command_limit_V),
      inv_knee_(1.0 / params.fluid.cavitation_knee_Pa) {
  // The smallest volumes the stroke allows (each chamber at its own end): β/V at its largest.
  beta_over_min_V1_ = params.fluid.bulk_modulus_Pa / model_.Vh1;
  beta_over_min_V2_ = params.fluid.bulk_modulus_Pa / (model_.Vh2 - model_.A2 * model_.stroke);
}

double HydraulicJoint::BulkModulus(double p) const {
  return params_.fluid.bulk_modulus_Pa * (1.0 - std::exp(-std::max(p, 0.0) * inv_knee_));
}

namespace {
// exp(-x^2) below 2e-16 for |x| > 6: skipped, the result is the same to the last bit.
double Gauss(double x) { return std::abs(x) > 6.0 ? 0.0 : std::exp(-x * x); }
}  // namespace

double HydraulicJoint::SlidingTorque(double qdot) const {
  const double Fc = load_.coulomb_Nm;
  const FrictionParams& fr = params_.friction;
  return Fc + (fr.stiction_ratio * Fc - Fc) * Gauss(qdot / fr.stribeck_velocity_rad_s);
}

double HydraulicJoint::BristleRelaxation(double qdot) const {
  if (!lugre_ || load_.coulomb_Nm <= 0) return 0.0;
  return params_.friction.bristle_stiffness_Nm_rad * std::abs(qdot) / SlidingTorque(qdot);
}

double HydraulicJoint::OrificeRoot(double dp) const {
  const double t = params_.valve.transition_dp_Pa;
  return dp / std::sqrt(std::sqrt(dp * dp + t * t));
}

double HydraulicJoint::ExternalTorque(double t) const {
  const DisturbanceParams& d = params_.disturbance;
  double torque = d.bias_Nm;
  if (t >= d.step_time_s) torque += d.step_Nm;
  if (d.sine_amplitude_Nm != 0.0)
    torque += d.sine_amplitude_Nm * std::sin(2 * std::numbers::pi * d.sine_frequency_Hz * t);
  return torque;
}

JointState HydraulicJoint::Derivative(double t, const JointState& x, double u, JointOutputs* out) const {
  return Derivative(t, x, u, model_.AngleAt(x[kQ]), out);
}

JointState HydraulicJoint::Derivative(double t, const JointState& x, double u, const ActuatorModel::Angle& angle,
                                      JointOutputs* out) const {
  const double q = x[kQ], qd = x[kQdot], p1 = x[kP1], p2 = x[kP2];
  const ActuatorModel& m = model_;
  const ValveParams& vp = params_.valve;
  const FluidParams& fp = params_.fluid;
  const FrictionParams& fr = params_.friction;

  // Kinematics.
  const ActuatorModel::Kinematics kin = m.KinematicsAt(angle);
  const double travel = kin.travel;
  const double lever = kin.lever;
  const double travel_rate = lever * qd;
  const auto [V1, V2] = ClampedVolumes(m, kin);

  // Valve: the spool travel is limited by its stops to |xv| <= 1. Each edge's metering notch
  // opens with the spool on its side (with that edge's gain); the radial clearance leaks the
  // same on all four edges, so a centred spool is a symmetric null.
  const double xv = std::clamp(x[kXv], -1.0, 1.0);
  const double on = std::max(xv, 0.0), off = std::max(-xv, 0.0), leak = vp.null_leak_opening;
  const double ps = fp.supply_pressure_Pa, pt = fp.tank_pressure_Pa;
  const double q_pa = edge_gain_ * (vp.gain_PA * on + leak) * OrificeRoot(ps - p1);
  const double q_at = edge_gain_ * (vp.gain_AT * off + leak) * OrificeRoot(p1 - pt);
  const double q_pb = edge_gain_ * (vp.gain_PB * off + leak) * OrificeRoot(ps - p2);
  const double q_bt = edge_gain_ * (vp.gain_BT * on + leak) * OrificeRoot(p2 - pt);
  const double Q1 = q_pa - q_at;
  const double Q2 = q_bt - q_pb;
  const double q_leak = params_.cylinder.leakage_m3_s_Pa * (p1 - p2);

  // Forces on the piston: hydraulic and, outside [0, stroke], the end-stop contact.
  const double F_L = p1 * m.A1 - p2 * m.A2;
  const CylinderParams& cp = params_.cylinder;
  double F_stop = 0.0;
  if (travel < 0.0)
    F_stop = std::max(-cp.endstop_stiffness_N_m * travel - cp.endstop_damping_N_s_m * travel_rate, 0.0);
  else if (travel > m.stroke)
    F_stop = std::min(-cp.endstop_stiffness_N_m * (travel - m.stroke) -
                          cp.endstop_damping_N_s_m * travel_rate, 0.0);

  // Friction: the sliding torque of the Stribeck curve, then LuGre or the static model.
  const double sliding = SlidingTorque(qd);  // N m; g(v) = sliding / sigma0
  const double z = x[kZ];
  double zdot = 0.0, T_fric = 0.0;
  if (lugre_) {
    // Without dry friction (F_c = 0) there are no bristles to deflect: LuGre is viscous only.
    zdot = load_.coulomb_Nm > 0.0 ? qd - std::abs(qd) * z * fr.bristle_stiffness_Nm_rad / sliding : 0.0;
    const double vd = qd / fr.bristle_damping_velocity_rad_s;
    T_fric = fr.bristle_stiffness_Nm_rad * z + fr.bristle_damping_Nms_rad * Gauss(vd) * zdot +
             fr.viscous_Nms_rad * qd;
  } else {
    T_fric = sliding * std::tanh(qd / fr.static_regularisation_rad_s) +
             fr.viscous_Nms_rad * qd;
  }

  // Gravity torque of a tilted axis on the links' centre of mass (at azimuth q) and the
  // external disturbance.
  const LinkParams& lp = params_.links;
  const double T_grav = lp.axis_tilt_rad == 0.0 ? 0.0
                                                : -kGravity * std::sin(lp.axis_tilt_rad) * load_.first_moment_kgm *
                                                      std::sin(q - lp.axis_tilt_direction_rad);
  const double T_ext = ExternalTorque(t) + T_grav;

  JointState dx;
  dx[kQ] = qd;
  dx[kQdot] = (lever * (F_L + F_stop) - T_fric + T_ext) * inv_inertia_;
  dx[kP1] = BulkModulus(p1) / V1 * (Q1 - q_leak - m.A1 * travel_rate);
  dx[kP2] = BulkModulus(p2) / V2 * (q_leak - Q2 + m.A2 * travel_rate);
  dx[kXv] = x[kXvDot];
  dx[kXvDot] = spool_wn_ * spool_wn_ * (u * inv_command_limit_ - x[kXv]) -
               2.0 * vp.damping_ratio * spool_wn_ * x[kXvDot];
  dx[kZ] = zdot;

  if (out) {
    out->travel_m = travel;
    out->lever_m_rad = lever;
    out->force_N = F_L;
    out->endstop_force_N = F_stop;
    out->friction_Nm = T_fric;
    out->q1_m3_s = Q1;
    out->q2_m3_s = Q2;
    out->leak_m3_s = q_leak;
    out->disturbance_Nm = T_ext;
  }
  return dx;
}

double HydraulicJoint::StiffnessBound(const JointState& x, double u) const {
  constexpr double kPressureMargin_Pa = 20e5;
  const ValveParams& vp = params_.valve;
  const FluidParams& fp = params_.fluid;
  const double t2 = vp.transition_dp_Pa * vp.transition_dp_Pa;
  // d g / d dp = (dp^2/2 + t^2) / (dp^2 + t^2)^(5/4), largest at dp = 0.
  auto slope = [&](double dp) {
    const double d = std::max(std::abs(dp) - kPressureMargin_Pa, 0.0);
    const double s2 = d * d + t2;
    return (0.5 * d * d + t2) / (s2 * std::sqrt(std::sqrt(s2)));
  };
  const double gain = std::max({vp.gain_PA, vp.gain_AT, vp.gain_PB, vp.gain_BT});
  const double opening =
      gain * std::min(std::max(std::abs(x[kXv]), std::abs(u) * inv_command_limit_), 1.0) + vp.null_leak_opening;
  const double ps = fp.supply_pressure_Pa, pt = fp.tank_pressure_Pa;
  const double leak = params_.cylinder.leakage_m3_s_Pa;
  const double lambda1 = beta_over_min_V1_ * (edge_gain_ * opening * (slope(ps - x[kP1]) + slope(x[kP1] - pt)) + leak);
  const double lambda2 = beta_over_min_V2_ * (edge_gain_ * opening * (slope(ps - x[kP2]) + slope(x[kP2] - pt)) + leak);
  // The bristles' own rate a(v) is integrated exactly (SampledPlant::Rk4); what RK4 sees is
  // its change within a step, |a(v) - a(v0)| <= σ0 |Δv| / F_c (the end of each interval is
  // checked). Friction also damps the speed, |∂q̈/∂q̇|: LuGre's σ1 ż through
  // |∂ż/∂v| <= 1 + F_s/F_c (the bristle at most F_s/σ0 against the motion) plus σ2; the
  // static model's tanh, F_s / v_reg + σ2 at v = 0.
  constexpr double kSpeedChange_rad_s = 0.05;
  const FrictionParams& fr = params_.friction;
  const double Fc = load_.coulomb_Nm, Fs = fr.stiction_ratio * Fc;
  double lambda_f = 0.0;
  if (!lugre_)
    lambda_f = (Fs / fr.static_regularisation_rad_s + fr.viscous_Nms_rad) * inv_inertia_;
  else if (Fc > 0)
    lambda_f = std::max(fr.bristle_stiffness_Nm_rad * kSpeedChange_rad_s / Fc,
                        (fr.bristle_damping_Nms_rad * (1.0 + fr.stiction_ratio) + fr.viscous_Nms_rad) * inv_inertia_);
  return std::max({lambda1, lambda2, lambda_f});
}

JointState HydraulicJoint::RestState(double q) const {
  return RestState(q, 0.5 * (params_.fluid.supply_pressure_Pa + params_.fluid.tank_pressure_Pa));
}

JointState HydraulicJoint::RestState(double q, double mean_pressure_Pa) const {
  // Zero net force at rest (friction holds nothing at exactly zero bristle deflection):
  // p1 A1 = p2 A2 and (p1 + p2)/2 = p_mean.
  const double A1 = model_.A1, A2 = model_.A2;
  JointState x = JointState::Zero();
  x[kQ] = q;
  x[kP2] = 2.0 * mean_pressure_Pa * A1 / (A1 + A2);
  x[kP1] = x[kP2] * A2 / A1;
  return x;
}

}  // namespace hydroarc
