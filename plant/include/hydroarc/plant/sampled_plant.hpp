#pragma once
// The plant as a sampled system: what happens between two controller samples.
// The command is saturated to +-U_max and quantised by the D/A, held (zero-order hold) and
// reaches the valve after the loop's input-to-output delay d, where the spool's drive takes
// it through its hysteresis (a play operator: exact once per period, since the command is
// constant in between). The joint is integrated by
// RK4 (the bristles' stiff relaxation integrated exactly) from one instant the valve's
// command changes (t_k + d) to the next (t_k+1 + d), so no step straddles a jump of the
// right-hand side; the sample at t_k+1, which falls inside that interval, is read from
// RK4's continuous extension (third order, from the four stages already computed: no extra
// evaluation). Each interval is cut into equal steps: as few as accuracy allows
// (SamplingParams::substeps), more where a stiffness bound asks for them.

#include <array>

#include "hydroarc/plant/hydraulic_joint.hpp"

namespace hydroarc {

/// The state of one run of the sampled plant. Set `x` (and `t`, `u_applied` if not zero)
/// before the first Step; Step keeps the rest.
struct SampledState {
  JointState x = JointState::Zero();  ///< the joint at the sample time t (what sensors see)
  double t = 0;                       ///< s, time of the next sample
  double u_applied = 0;               ///< V, command at the valve at t (after D/A)
  double u_drive = 0;                 ///< V, what the spool's drive follows (after the hysteresis)

  /// Where the integration stands: the joint at t + delay, the instant the next command
  /// reaches the valve. Computed from x by the first Step; not to be set by hand.
  JointState x_at_switch = JointState::Zero();
  bool switch_ready = false;
  long rk4_steps = 0;  ///< RK4 steps taken so far (redone intervals included): the cost
};

/// e^x and the φ-functions of exponential integrators, φ1 = (e^x - 1)/x,
/// φ2 = (e^x - 1 - x)/x², φ3 = (e^x - 1 - x - x²/2)/x³, accurate also near x = 0.
struct PhiFunctions {
  double e = 1, phi1 = 1, phi2 = 0.5, phi3 = 1.0 / 6.0;
};
PhiFunctions Phi(double x);

class SampledPlant {
 public:
  SampledPlant(const PlantParams& params, Posture posture);

  const HydraulicJoint& joint() const { return joint_; }
  double period() const { return period_; }

  /// The command as the valve receives it: saturated and quantised to the D/A's step.
  double DacOutput(double u_volts) const;

  /// Advance one period from s.t to s.t + period with the new command u (V). The previous
  /// command stays at the valve until s.t + delay.
  void Step(SampledState& s, double u_volts) const;

  /// What one RK4 step leaves for its continuous extension: the four stage derivatives and
  /// the bristles' relaxation rate (1/s) it integrated exactly.
  struct Stages {
    std::array<JointState, 4> k;
    double bristle_relaxation = 0;
  };

  /// One RK4 step of length h (s) with the command held at u (V): classical RK4, except that
  /// the bristles' stiff linear relaxation is integrated exactly (exponential time
  /// differencing, ETDRK4). `s` receives the stages.
  void Rk4(double t, double h, double u, JointState& x, Stages& s) const;

  /// The state at t0 + θh, 0 ≤ θ ≤ 1, inside the RK4 step that left x0 with stages s:
  /// RK4's third-order continuous extension (Hairer, Nørsett & Wanner, Solving ODEs I, II.6);
  /// z carries the same weighted integral through its exponential.
  static JointState Interpolate(const JointState& x0, double h, const Stages& s, double theta);

  /// Sub-steps for an interval of `length` (s) from state x with the command going to u:
  /// enough for accuracy (period/substeps) and for λh ≤ stiff_step_limit.
  int SubSteps(double length, const JointState& x, double u) const;

 private:
  /// What one pass over an interval saw: the bristles' relaxation rate (1/s) at the start,
  /// as the first step took it, and the largest λh of a chamber's compliance in a step
  /// (kUnresolved where a step left a pressure at the floor).
  struct Pass {
    double first_relaxation = 0;
    double cavitation = 0;
  };
  static constexpr double kUnresolved = 1e300;
  /// λh of a chamber's compliance over a step that took its pressure from p_start to p_end
  /// (Pa): |Δ ln β|; 0 where both are far above cavitation.
  double CavitationRate(double p_start, double p_end) const;
  /// Integrate `length` seconds from t with u held, in n equal RK4 steps. If 0 < sample_at
  /// ≤ length, `sample` receives the state sample_at seconds in.
  Pass Integrate(double t, double length, int n, double u, JointState& x, double sample_at,
                 JointState* sample) const;
  /// The same with n chosen by SubSteps, redone with more steps where the pass shows a
  /// stiffness beyond the bound (the bristles' change of rate, a chamber's cavitation).
  /// Returns the steps taken.
  int IntegrateChecked(double t, double length, double u, JointState& x, double sample_at,
                        JointState* sample) const;

  HydraulicJoint joint_;
  double period_;
  double delay_;
  double accuracy_step_;     ///< s, period / substeps
  double stiff_step_limit_;  ///< largest λh on the stiff terms
  int max_substeps_;
  double dac_step_;
};

}  // namespace hydroarc
