#include "hydroarc/plant/hydraulic_joint.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

// {a1 / b1, a2 / b2} in one packed division: each lane rounds as divsd does (the same bits),
// at the cost of one division of the right-hand side's chain instead of two.
std::array<double, 2> Quotients(double a1, double b1, double a2, double b2) {
#if defined(__SSE2__)
  std::array<double, 2> r;
  _mm_storeu_pd(r.data(), _mm_div_pd(_mm_set_pd(a2, a1), _mm_set_pd(b2, b1)));
  return r;
#else
  return {a1 / b1, a2 / b2};
#endif
}
}  // namespace

HydraulicJoint::HydraulicJoint(const PlantParams& params, Posture posture)
    : params_(params),
      posture_(posture),
      model_(ActuatorModel::FromParams(params)),
      load_(LoadOf(params, posture)),
      oil_(params.fluid),
      valve_(params.valve, params.valve_imperfections),
      supply_(params.supply, params.fluid),
      friction_(params.friction, params.friction_memory, load_.coulomb_Nm),
      flexible_(params.flexibility.enabled && load_.link_inertia_kgm2 > 0),
      hoses_on_(params.hoses.enabled),
      hose_k_(params.hoses.stiffness_Nm_rad),
      ps_set_(params.fluid.supply_pressure_Pa),
      pt_(params.fluid.tank_pressure_Pa),
      inv_inertia_(1.0 / (flexible_ ? load_.turret_inertia_kgm2 : load_.inertia_kgm2)) {
  if (flexible_) inv_link_inertia_ = 1.0 / load_.link_inertia_kgm2;
  // The smallest volumes the stroke allows (each chamber at its own end): β/V at its largest.
  beta_over_min_V1_ = params.fluid.bulk_modulus_Pa / model_.Vh1;
  beta_over_min_V2_ = params.fluid.bulk_modulus_Pa / (model_.Vh2 - model_.A2 * model_.stroke);
  // Once, not per right-hand side; the same product in the same order, so the same bits.
  gravity_moment_Nm_ = -kGravity * std::sin(params.links.axis_tilt_rad) * load_.first_moment_kgm;
  const double downhill = model_.phi0 + params.links.axis_tilt_direction_rad;
  downhill_cos_ = std::cos(downhill);
  downhill_sin_ = std::sin(downhill);
  SurelyInsideStroke();
  // The terms are made from the joint's own copy of the parameters.
  for (const AddedEffect* e : AddedEffects()) {
    const EffectTable& table = params_.added.At(e->key);
    if (!table.Enabled()) continue;
    std::shared_ptr<const JointTerm> term = e->make_term(table, params_, posture);
    if (!term) throw std::invalid_argument("added effect '" + e->key + "' made no term");
    terms_.push_back(std::move(term));
  }
  has_added_ = !terms_.empty();
}

double HydraulicJoint::AddedTorque(double t, double q, double qdot) const {
  double torque = 0.0;
  for (const auto& term : terms_) torque += term->Torque(t, q, qdot);
  return torque;
}

void HydraulicJoint::SurelyInsideStroke() {
  // x_L grows with φ0 + q on [0, π], so the angles where the travel is a nanometre inside
  // either end bound an interval on which the travel cannot leave [0, stroke]: the rounding
  // of x_L and of these arccosines is below 1e-15 m of travel, far inside the nanometre.
  const ActuatorModel& m = model_;
  constexpr double kInside_m = 1e-9;
  const auto angle_at_length = [&](double L) {
    return std::acos((m.a * m.a + m.b * m.b - L * L) / (2.0 * m.a * m.b)) - m.phi0;
  };
  const double lo = angle_at_length(m.L0 + kInside_m), hi = angle_at_length(m.L0 + m.stroke - kInside_m);
  if (m.stroke > 2 * kInside_m && lo < hi) {  // not NaN: both lengths within the triangle's reach
    surely_inside_lo_ = lo;
    surely_inside_hi_ = hi;
  }
}

bool HydraulicJoint::WithinStroke(double q) const {
  if (q > surely_inside_lo_ && q < surely_inside_hi_) return true;
  const double travel = model_.Travel(q);
  return travel >= 0.0 && travel <= model_.stroke;
}

double HydraulicJoint::ExternalTorque(double t) const {
  const DisturbanceParams& d = params_.disturbance;
  double torque = d.bias_Nm;
  if (t >= d.step_time_s) torque += d.step_Nm;
  if (d.sine_amplitude_Nm != 0.0)
    torque += d.sine_amplitude_Nm * std::sin(2 * std::numbers::pi * d.sine_frequency_Hz * t);
  return torque;
}

double HydraulicJoint::GravityTorque(double q_link) const {
  // A tilted axis: gravity pulls the links' centre of mass (at azimuth q) downhill.
  const LinkParams& lp = params_.links;
  return lp.axis_tilt_rad == 0.0 ? 0.0 : gravity_moment_Nm_ * std::sin(q_link - lp.axis_tilt_direction_rad);
}

double HydraulicJoint::GravityTorque(double q_link, const ActuatorModel::Angle& joint) const {
  if (params_.links.axis_tilt_rad == 0.0) return 0.0;
  // The right-hand side has (cos, sin)(φ0 + q) of the joint; the links are twisted from it
  // by T/k, within AngleNear's 0.01 rad at the torques of a run (beyond, it takes a sincos),
  // so (cos, sin)(φ0 + q_link) follows without a sine, and the tilt's direction ψ turns it
  // back: sin(q_link − ψ) = sin(φ0 + q_link) cos(φ0 + ψ) − cos(φ0 + q_link) sin(φ0 + ψ).
  // Not the bits of the sine of q_link − ψ: within 8 ulp of 1 (absolute, so of the torque's
  // amplitude m g r sin(tilt)), test Gravity.FromTheJointsAngleItIsTheSineToAFewUlpOfItsAmplitude.
  const ActuatorModel::Angle a = model_.AngleNear(q_link, joint);
  return gravity_moment_Nm_ * (a.s * downhill_cos_ - a.c * downhill_sin_);
}

JointState HydraulicJoint::Derivative(double t, const JointState& x, double u, JointOutputs* out) const {
  return Derivative(t, x, u, model_.AngleAt(x[kQ]), out);
}

JointState HydraulicJoint::Derivative(double t, const JointState& x, double u, const ActuatorModel::Angle& angle,
                                      JointOutputs* out) const {
  const double q = x[kQ], qd = x[kQdot], p1 = x[kP1], p2 = x[kP2];
  const ActuatorModel& m = model_;

  // Cylinder: geometry, volumes, forces on the piston (hydraulic and, outside the stroke,
  // the end-stop contact).
  const ActuatorModel::Kinematics kin = m.KinematicsAt(angle);
  const double lever = kin.lever;
  const double travel_rate = lever * qd;
  const auto [V1, V2] = ClampedVolumes(m, kin);
  const double F_L = p1 * m.A1 - p2 * m.A2;
  const double F_stop = EndStopForce(params_.cylinder, m.stroke, kin.travel, travel_rate);
  const double q_leak = params_.cylinder.leakage_m3_s_Pa * (p1 - p2);

  // Valve and supply.
  const double ps = supply_.enabled() ? x[kPs] : ps_set_;
  const Valve::EdgeFlows flows = valve_.Flows(x[kXv], p1, p2, ps, pt_);
  const double Q1 = flows.Q1(), Q2 = flows.Q2();

  // Friction, hoses, gravity and the external load.
  const Friction::Result fr = friction_.Evaluate(qd, x[kZ], x[kAge]);
  const double T_hose = HoseTorque(q);
  const double T_ext = ExternalTorque(t) + GravityTorque(flexible_ ? x[kQLink] : q, angle);

  JointState dx;
  dx[kQ] = qd;
  double T_twist = 0.0;
  if (flexible_) {  // the links on the structure's spring; the load acts on them
    T_twist = load_.torsion_Nm_rad * (q - x[kQLink]) + load_.torsion_damping_Nms_rad * (qd - x[kQLinkDot]);
    double T_joint = lever * (F_L + F_stop) - fr.torque - T_hose - T_twist;
    if (has_added_) T_joint += AddedTorque(t, q, qd);  // on the joint's side, as the hoses; without one, no + 0
    dx[kQdot] = T_joint * inv_inertia_;
    dx[kQLink] = x[kQLinkDot];
    dx[kQLinkDot] = (T_twist + T_ext) * inv_link_inertia_;
  } else {  // one rigid body; the link states follow the joint's
    double T_joint = lever * (F_L + F_stop) - fr.torque + T_ext - T_hose;
    if (has_added_) T_joint += AddedTorque(t, q, qd);
    dx[kQdot] = T_joint * inv_inertia_;
    dx[kQLink] = x[kQLinkDot];
    dx[kQLinkDot] = dx[kQdot];
  }
  const auto [stiffness1, stiffness2] = Quotients(BulkModulus(p1), V1, BulkModulus(p2), V2);  // β/V, Pa/m^3
  dx[kP1] = stiffness1 * (Q1 - q_leak - m.A1 * travel_rate);
  dx[kP2] = stiffness2 * (q_leak - Q2 + m.A2 * travel_rate);
  dx[kXv] = x[kXvDot];
  dx[kXvDot] = valve_.SpoolAcceleration(u, x[kXv], x[kXvDot]);
  dx[kZ] = fr.zdot;
  dx[kAge] = fr.age_dot;
  dx[kPs] = supply_.enabled() ? supply_.Rate(ps, flows.supply(), oil_) : 0.0;

  if (out) {
    out->travel_m = kin.travel;
    out->lever_m_rad = lever;
    out->force_N = F_L;
    out->endstop_force_N = F_stop;
    out->friction_Nm = fr.torque;
    out->q1_m3_s = Q1;
    out->q2_m3_s = Q2;
    out->supply_m3_s = flows.supply();
    out->leak_m3_s = q_leak;
    out->hose_Nm = T_hose;
    out->twist_Nm = T_twist;
    out->disturbance_Nm = T_ext;
    // Again, for the log only: a local kept across the branches cost ~1% of BM_PlantPeriod.
    out->added_Nm = has_added_ ? AddedTorque(t, q, qd) : 0.0;
  }
  return dx;
}

double HydraulicJoint::StiffnessBound(const JointState& x, double u) const {
  const StiffnessSplit r = StiffnessParts(x, u);
  return std::max(r.estimated, r.damping);
}

HydraulicJoint::StiffnessSplit HydraulicJoint::StiffnessParts(const JointState& x, double u) const {
  constexpr double kPressureMargin_Pa = 20e5;
  const double opening = valve_.OpeningBound(x[kXv], u);
  const double ps = supply_.enabled() ? x[kPs] : ps_set_;
  const double leak = params_.cylinder.leakage_m3_s_Pa;
  const double k = valve_.edge_gain() * opening;
  const std::array<double, 4> slope =
      valve_.OrificeSlopeBounds({ps - x[kP1], x[kP1] - pt_, ps - x[kP2], x[kP2] - pt_}, kPressureMargin_Pa);
  const double supply_1 = slope[0], supply_2 = slope[2];  // the P edges, shared with the supply
  const double lambda1 = beta_over_min_V1_ * (k * (supply_1 + slope[1]) + leak);
  const double lambda2 = beta_over_min_V2_ * (k * (supply_2 + slope[3]) + leak);
  const Friction::StiffRates f =
      friction_.StiffnessBound(x[kQdot], x[kZ], x[kAge], inv_inertia_, params_.sampling.period_s);
  StiffnessSplit r;
  r.estimated = std::max({lambda1, lambda2, f.relaxation});
  if (supply_.enabled())
    r.estimated = std::max(r.estimated, supply_.StiffnessBound(ps, k * (supply_1 + supply_2), oil_));
  // The structure's damper also acts on the joint's speed (c/J1: ~10 1/s on the rig).
  r.damping = f.damping + (flexible_ ? load_.torsion_damping_Nms_rad * inv_inertia_ : 0.0);
  // An added damper acts on the same speed as friction's damping: the rates add. An added
  // spring's frequency is a bound of its own, as the orifices' and the supply's are.
  for (const auto& term : terms_) {
    const JointTerm::Rates added = term->RateBounds(inv_inertia_);
    r.damping += added.damping;
    r.estimated = std::max(r.estimated, added.oscillation);
  }
  return r;
}

JointState HydraulicJoint::RestState(double q) const {
  return RestState(q, 0.5 * (params_.fluid.supply_pressure_Pa + params_.fluid.tank_pressure_Pa));
}

JointState HydraulicJoint::RestState(double q, double mean_pressure_Pa) const {
  // The pressures hold the static torques (friction holds nothing at exactly zero bristle
  // deflection): x' (p1 A1 − p2 A2) = T_hose − T_g − T_a and (p1 + p2)/2 = p_mean.
  const double A1 = model_.A1, A2 = model_.A2;
  // Gravity acts on the links at their own angle q2 = q + T_g(q2)/k (a few fixed-point
  // iterations: T_g/k is far below a radian); rigid links: q2 = q.
  double q_link = q;
  for (int i = 0; flexible_ && i < 4; ++i) q_link = q + GravityTorque(q_link) / load_.torsion_Nm_rad;
  const double T_gravity = GravityTorque(q_link);
  double T_held = HoseTorque(q) - T_gravity;  // what the oil holds, N m
  if (has_added_) T_held -= AddedTorque(0.0, q, 0.0);
  const double F = T_held / model_.Lever(q);
  JointState x = JointState::Zero();
  x[kQ] = q;
  x[kP2] = (2.0 * mean_pressure_Pa * A1 - F) / (A1 + A2);
  x[kP1] = (x[kP2] * A2 + F) / A1;
  x[kAge] = friction_.initial_age();
  x[kPs] = ps_set_;
  x[kQLink] = q_link;  // k (q − q2) = −T_g(q2)
  return x;
}

std::string HydraulicJoint::RestProblem(const JointState& rest) const {
  const double p1 = rest[kP1], p2 = rest[kP2], limit = PressureLimit();
  if (p1 > 0.0 && p2 > 0.0 && p1 <= limit && p2 <= limit) return {};
  const double q = rest[kQ];
  std::string added;
  for (const AddedEffect* e : AddedEffects())
    if (params_.added.At(e->key).Enabled()) added += fmt::format("{}plant.{}", added.empty() ? "" : ", ", e->key);
  return fmt::format("at rest at q0 = {:.3f} rad the cylinder cannot hold the static torque (hoses {:.4g} N m, gravity "
                     "{:.4g} N m{}): it would need p1 = {:.3g} Pa and p2 = {:.3g} Pa, outside (0, 3 ps = {:.3g} Pa]",
                     q, HoseTorque(q), GravityTorque(rest[kQLink]),
                     has_added_ ? fmt::format(", added effects ({}) {:.4g} N m", added, AddedTorque(0.0, q, 0.0)) : "",
                     p1, p2, limit);
}

double HydraulicJoint::RestStiffness(double q) const {
  const double xp = model_.Lever(q);
  const double oil = oil_.beta0() * model_.StiffnessFactor(q) * xp * xp;
  double k = oil + (friction_.lugre() && friction_.coulomb() > 0 ? params_.friction.bristle_stiffness_Nm_rad : 0.0);
  for (const auto& term : terms_) k += term->RestStiffness(q);
  return k;
}

}  // namespace hydroarc
