#pragma once
// The emulated swing joint: the components of components/*.hpp assembled into one
// right-hand side. Each component owns its parameters, its slice of the state (state.hpp)
// and its part of the stiffness bound; this class only connects them:
//
//   structure  J q̈ = x'(q) (F_L + F_stop) − T_f − T_hose + T_a + T_g + d   (or the two-mass form)
//   cylinder   F_L = p1 A1 − p2 A2,  ṗ1, ṗ2 from the valve's flows, the leakage and x' q̇
//   valve      Q1, Q2, Q_P from the spool xv and the pressures; ẍv from the command
//   supply     ṗs from the pump, the relief, the accumulator and Q_P (or ps constant)
//   friction   T_f, ż, θ̇ (LuGre with memory, or the static curve)
//   added      T_a, the sum of the registered effects' torques (added_effect.hpp), if any
//
// The object holds only constants (parameters and what follows from them); the changing
// state lives in JointState, so one joint can run any number of simulations.

#include <memory>
#include <string>
#include <vector>

#include "hydroarc/plant/actuator_model.hpp"
#include "hydroarc/plant/added_effect.hpp"
#include "hydroarc/plant/params.hpp"
#include "hydroarc/plant/posture.hpp"
#include "hydroarc/plant/state.hpp"

namespace hydroarc {

/// Everything the right-hand side computes on the way, for logging and tests.
struct JointOutputs {
  double travel_m = 0;       ///< piston travel x
  double lever_m_rad = 0;    ///< x'(q)
  double force_N = 0;        ///< F_L
  double endstop_force_N = 0;
  double friction_Nm = 0;
  double q1_m3_s = 0;        ///< flow into the head side
  double q2_m3_s = 0;        ///< flow out of the rod side
  double supply_m3_s = 0;    ///< flow drawn from the valve's P port
  double leak_m3_s = 0;      ///< cross-port leakage head -> rod
  double hose_Nm = 0;        ///< the hoses' torque on the joint (opposing positive q when positive)
  double twist_Nm = 0;       ///< the structure's torque between joint and links
  double disturbance_Nm = 0; ///< external + gravity torque
  double added_Nm = 0;       ///< the added effects' torque on the joint (towards positive q when positive)
};

class HydraulicJoint {
 public:
  HydraulicJoint(const PlantParams& params, Posture posture);

  const PlantParams& params() const { return params_; }
  /// The plant's own (true) actuator geometry; controllers get theirs from ModelParams.
  const ActuatorModel& geometry() const { return model_; }
  const PostureLoad& load() const { return load_; }
  Posture posture() const { return posture_; }
  const Valve& valve() const { return valve_; }
  const Friction& friction() const { return friction_; }
  const Supply& supply() const { return supply_; }
  const Oil& oil() const { return oil_; }
  bool flexible() const { return flexible_; }

  /// dx/dt at time t (s) with the valve command u (V, after the D/A and the hysteresis).
  JointState Derivative(double t, const JointState& x, double u, JointOutputs* out = nullptr) const;
  /// The same with the angle of x[kQ] given (ActuatorModel::AngleNear spares the sincos).
  JointState Derivative(double t, const JointState& x, double u, const ActuatorModel::Angle& angle,
                        JointOutputs* out = nullptr) const;

  /// An upper bound of the fastest stiff rate (1/s) the state can reach within one period
  /// when the valve is driven towards u: the largest of the components' parts — the chambers'
  /// self-coupling through the orifices, β/V Σ k a g'(Δp), with every |Δp| lowered by a margin
  /// (a chamber can swing by tens of bar in a period) and V the smallest chamber volume of
  /// the stroke; the supply's, (relief + P edges)/C; friction's (the change of the bristles'
  /// relaxation within a step, its damping of the speed, the age's relaxation).
  double StiffnessBound(const JointState& x, double u) const;
  /// The same in two parts: `estimated`, the orifices', the supply's and the relaxations'
  /// (bounds with margins of their own); `damping`, friction's damping of the speed, a
  /// rigorous bound of a real, decaying rate, which the step may take closer to RK4's limit.
  struct StiffnessSplit {
    double estimated = 0, damping = 0;  ///< 1/s
  };
  StiffnessSplit StiffnessParts(const JointState& x, double u) const;

  /// The bristles' relaxation rate a = -∂ż/∂z (1/s) at the state x (speed and contact age);
  /// linear in z, integrated exactly by the sampled plant.
  double BristleRelaxation(const JointState& x) const { return friction_.BristleRelaxation(x[kQdot], x[kAge]); }
  /// The same at speed q̇ (rad/s) and contact age (s).
  double BristleRelaxation(double qdot, double age = 0) const { return friction_.BristleRelaxation(qdot, age); }

  /// Rest at angle q: centred spool, relaxed bristles, the supply at its set pressure, the
  /// contact aged by the rest before the run, the links untwisted by all but gravity, and
  /// chamber pressures with the given mean (Pa) that balance the static torques (hoses,
  /// gravity, the added effects' at q̇ = 0 and t = 0).
  JointState RestState(double q, double mean_pressure_Pa) const;
  /// The same around the middle of supply and return, where every run starts.
  JointState RestState(double q) const;
  /// Empty when the oil can hold `rest` (a RestState): both chamber pressures above 0 Pa and
  /// at most 3 ps, the range a run is healthy in. Else why not, with the static torques it
  /// was asked to hold (a spring or a load beyond what the cylinder's areas take at these
  /// pressures): a run that starts there is reported as diverged at t = 0 with this reason.
  std::string RestProblem(const JointState& rest) const;
  /// Pa, the highest chamber pressure of a healthy run, 3 ps (the runner's health check and
  /// RestProblem): beyond it the emulation has left what a relief-protected rig can show.
  double PressureLimit() const { return 3.0 * ps_set_; }

  /// Effective bulk modulus beta(p) = beta0 (1 - exp(-p / p_knee)), Pa.
  double BulkModulus(double p) const { return oil_.BulkModulus(p); }
  /// The orifice law of one edge without its gain: g(dp) = dp / (dp^2 + dp_t^2)^(1/4).
  double OrificeRoot(double dp) const { return valve_.OrificeRoot(dp); }
  /// External torque d(t) from DisturbanceParams, N m.
  double ExternalTorque(double t) const;
  /// The hoses' torque at q (rad), N m (opposing positive q when positive; 0 when off).
  double HoseTorque(double q) const { return hoses_on_ ? hose_k_ * (q - params_.hoses.neutral_angle_rad) : 0.0; }
  /// The enabled added effects' torque at time t (s), angle q (rad) and speed q̇ (rad/s), N m
  /// (towards positive q when positive; 0 when there are none).
  double AddedTorque(double t, double q, double qdot) const;
  /// Whether any added effect is on (without one, the right-hand side is the built-in one).
  bool has_added_effects() const { return has_added_; }
  /// Gravity's torque on the links (tilted axis) at the links' angle, N m.
  double GravityTorque(double q_link) const;
  /// The same from the cylinder's angle at the joint's angle q (what the right-hand side
  /// has): no sine per evaluation, within 8 ulp of the amplitude of GravityTorque(q_link).
  double GravityTorque(double q_link, const ActuatorModel::Angle& joint) const;

  /// Whether the piston's travel at q (rad) lies within [0, stroke]: the same answer as
  /// testing geometry().Travel(q), which it computes only near either end (a cosine and a
  /// root per period spared in the runner's health check).
  bool WithinStroke(double q) const;

  /// The stiffness holding the joint at rest at q (N m/rad): the oil column,
  /// β0 (A1²/V1 + A2²/V2) x'², plus the seals' pre-sliding σ0 (LuGre) and the added effects'
  /// springs (JointTerm::RestStiffness). The hoses' 4 N m/rad are left out (below 1e-4 of it).
  double RestStiffness(double q) const;
  /// The lowest modes at rest at q (Hz): the structure on the rest stiffness.
  Modes ModesAtRest(double q) const { return StructuralModes(load_, RestStiffness(q), flexible_); }

 private:
  void SurelyInsideStroke();  ///< sets surely_inside_lo_, _hi_

  PlantParams params_;
  Posture posture_;
  ActuatorModel model_;
  PostureLoad load_;
  Oil oil_;
  Valve valve_;
  Supply supply_;
  Friction friction_;
  bool flexible_, hoses_on_;
  bool has_added_ = false;  ///< !terms_.empty(), beside the other switches the right-hand side reads
  double hose_k_;
  double ps_set_, pt_;
  double inv_inertia_;                        ///< 1/J (rigid) or 1/J1 (flexible, the joint side)
  double inv_link_inertia_ = 0;               ///< 1/J2
  double beta_over_min_V1_ = 0, beta_over_min_V2_ = 0;  ///< β0 / V_min, Pa/m^3
  double gravity_moment_Nm_ = 0;  ///< −g sin(tilt) m r: the tilted axis's torque per sin(q − direction)
  double downhill_cos_ = 1, downhill_sin_ = 0;  ///< cos, sin of φ0 + the tilt's direction: the cylinder's angle turned to it
  std::vector<std::shared_ptr<const JointTerm>> terms_;  ///< the enabled added effects'
  /// rad: strictly between them the travel is surely inside the stroke (empty if unknown)
  double surely_inside_lo_ = 0, surely_inside_hi_ = 0;
};

}  // namespace hydroarc
