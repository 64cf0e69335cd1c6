#pragma once
// The emulated swing joint: rigid body + LuGre friction + single-rod cylinder through the
// mounting triangle + two compressible chambers + a four-way valve with 2nd-order spool.
//
//   J q̈   = x'(q) (F_L + F_stop) - T_friction(q̇, z) + T_gravity(q) + d(t)
//   F_L   = p1 A1 - p2 A2
//   ṗ1    = beta(p1)/V1 (Q1 - Q_leak - A1 x' q̇)
//   ṗ2    = beta(p2)/V2 (Q_leak - Q2 + A2 x' q̇)
//   ẍv    = wv^2 (u/U_max - xv) - 2 zeta wv ẋv
//   ż     = q̇ - sigma0 |q̇| z / g(q̇)                                  (LuGre bristles)
//
// The object holds only constants (parameters and what follows from them); the changing
// state lives in JointState, so one joint can run any number of simulations.

#include <Eigen/Core>

#include "hydroarc/plant/actuator_model.hpp"
#include "hydroarc/plant/params.hpp"
#include "hydroarc/plant/posture.hpp"

namespace hydroarc {

/// State vector indices.
enum StateIndex : int { kQ = 0, kQdot, kP1, kP2, kXv, kXvDot, kZ, kStateSize };
using JointState = Eigen::Matrix<double, kStateSize, 1>;

/// Everything the right-hand side computes on the way, for logging and tests.
struct JointOutputs {
  double travel_m = 0;       ///< piston travel x
  double lever_m_rad = 0;    ///< x'(q)
  double force_N = 0;        ///< F_L
  double endstop_force_N = 0;
  double friction_Nm = 0;
  double q1_m3_s = 0;        ///< flow into the head side
  double q2_m3_s = 0;        ///< flow out of the rod side
  double leak_m3_s = 0;      ///< cross-port leakage head -> rod
  double disturbance_Nm = 0; ///< external + gravity torque
};

class HydraulicJoint {
 public:
  HydraulicJoint(const PlantParams& params, Posture posture);

  const PlantParams& params() const { return params_; }
  /// The plant's own (true) actuator geometry; controllers get theirs from ModelParams.
  const ActuatorModel& geometry() const { return model_; }
  const PostureLoad& load() const { return load_; }
  Posture posture() const { return posture_; }

  /// dx/dt at time t (s) with the valve command u (V, already saturated and quantised).
  JointState Derivative(double t, const JointState& x, double u, JointOutputs* out = nullptr) const;
  /// The same with the angle of x[kQ] given (ActuatorModel::AngleNear spares the sincos).
  JointState Derivative(double t, const JointState& x, double u, const ActuatorModel::Angle& angle,
                        JointOutputs* out = nullptr) const;

  /// An upper bound of the fastest stiff rate (1/s) the state can reach within one period
  /// when the valve is driven towards u: the pressure rate's self-coupling through the
  /// orifices, β/V Σ k a g'(Δp), with every |Δp| lowered by a margin (a chamber can swing by
  /// tens of bar in a period) and V the smallest chamber volume of the stroke (so that no
  /// geometry is needed); the change of the bristles' relaxation rate within a step (the rate
  /// itself is integrated exactly); friction's damping of the speed, |∂q̈/∂q̇|.
  double StiffnessBound(const JointState& x, double u) const;

  /// The bristles' relaxation rate a(v) = -∂ż/∂z = σ0 |v| / g(v) of ż = v - a(v) z at speed
  /// q̇ (rad/s), 1/s; 0 for the static friction model. Stiff at speed (σ0 |v| / F_c: 2.6e3 1/s
  /// at 0.73 rad/s), but linear in z: the sampled plant integrates it exactly.
  double BristleRelaxation(double qdot) const;

  /// The Stribeck curve F_c + (F_s - F_c) exp(-(v/v_s)^2), N m, at speed q̇ (rad/s).
  double SlidingTorque(double qdot) const;

  /// Rest at angle q: centred spool, relaxed bristles, chamber pressures that balance the
  /// static load with the given mean pressure (Pa).
  JointState RestState(double q, double mean_pressure_Pa) const;
  /// The same around the middle of supply and return, where every run starts.
  JointState RestState(double q) const;

  /// Effective bulk modulus beta(p) = beta0 (1 - exp(-p / p_knee)), Pa.
  double BulkModulus(double p) const;

  /// The orifice law of one edge without its gain: g(dp) = dp / (dp^2 + dp_t^2)^(1/4).
  double OrificeRoot(double dp) const;

  /// External torque d(t) from DisturbanceParams, N m.
  double ExternalTorque(double t) const;

 private:
  PlantParams params_;
  Posture posture_;
  ActuatorModel model_;
  PostureLoad load_;
  double edge_gain_ = 0;   ///< m^3/(s sqrt(Pa)) at full opening
  double spool_wn_ = 0;    ///< rad/s
  bool lugre_ = true;      ///< friction model: LuGre, else the regularised static curve
  double inv_inertia_ = 0, inv_command_limit_ = 0, inv_knee_ = 0;  ///< divisions done once
  double beta_over_min_V1_ = 0, beta_over_min_V2_ = 0;              ///< β0 / V_min, Pa/m^3
};

}  // namespace hydroarc
