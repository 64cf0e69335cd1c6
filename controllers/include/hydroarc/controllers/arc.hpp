#pragma once
// The adaptive robust controller of Xia et al. (2022), Section 3, term by term as in
// ../shared/paper/EQUATIONS.md: backstepping through F_Ld (step 1) and Q_Ld (step 2),
// discontinuous-projection adaptation of θ = [1/J, D_f/J, f/J, D1n/J, βe, βe D21n, βe D22n],
// and the valve inverse (26). DRC is this class with Γ = 0.

#include <array>
#include <cmath>
#include <span>

#include <Eigen/Core>

#include "hydroarc/common/velocity_filter.hpp"
#include "hydroarc/controllers/controller.hpp"
#include "hydroarc/controllers/paper_theta.hpp"
#include "hydroarc/plant/actuator_model.hpp"

namespace hydroarc {

using Theta = Eigen::Matrix<double, 7, 1>;

struct ArcParams {
  double k1 = 160.0;
  double k2s1 = 250.0;
  double k3s1 = 30.0;
  double omega1 = 1.05e7;
  double omega2 = 1.0;
  std::array<double, 7> gamma{2e-9, 2e-5, 2e-6, 4e-6, 0.0, 2.0, 2.0};
  double gamma_scale = 1.0;
  double gamma_mech_scale = 1.0;
  std::array<double, 7> theta0 = kPaperTheta;
  std::array<double, 7> theta_min{0.5, 10.0, 0.0, -50.0, 1.0e9, -3000.0, -3000.0};
  std::array<double, 7> theta_max{5.0, 300.0, 60.0, 50.0, 2.0e9, 3000.0, 3000.0};
  double sign_smoothing_rad_s = 0.03;
  double velocity_filter_wn_rad_s = 300.0;
  double velocity_filter_xi = 0.707;

  template <class V> void visit(V& v) {
    v("k1", k1, {"1/s", "z2 = ż1 + k1 z1", "paper: 80; tuned on the rig: 160 (hydroarc tune --controller arc)", kPositive, 1e5});
    v("k2s1", k2s1, {"1/s", "robust gain of step 1, F_Lds1 = -k2s1 z2 / (θ1min x')", "paper: 60; tuned on the rig: 250", 0, 1e6});
    v("k3s1", k3s1, {"1/s", "robust gain of step 2, Q_Lds1 = -k3s1 z3 / θ5min", "paper: 60; tuned on the rig: 30", 0, 1e6});
    v("omega1", omega1, {"-", "weight ω1 of z2 in V (ω1/ω2 printed as 1.05e7)", "paper: ω1/ω2 = 1.05e7, ω2 = 1", kPositive, 1e15});
    v("omega2", omega2, {"-", "weight ω2 of z3 in V", "paper (ratio only); chosen ω2 = 1", kPositive, 1e15});
    v("gamma", gamma, {"-", "adaptation gains, diag Γ (0: DRC)",
      "paper: diag{2e-9, 2e-5, 2e-6, 4e-6, 0, 2, 2} with the exponent signs read negative", 0, 1e12});
    v("gamma_scale", gamma_scale, {"-", "multiplies every adaptation gain: Γ = gamma_scale diag(gamma)",
      "chosen: 1 (the paper's Γ); one number so that the population tuning can set the adaptation rate", 0, 1e6});
    v("gamma_mech_scale", gamma_mech_scale, {"-", "multiplies Γ1..Γ4 (the rigid body's θ1..θ4) once more: "
      "Γi = gamma_scale gamma_mech_scale gamma_i for i <= 4",
      "chosen: 1 (the paper's Γ); its own axis because the adaptation of θ1..θ4 drives the links' limit cycles "
      "and that of θ6, θ7 does not (controllers/README.md)", 0, 1e6});
    v("theta0", theta0, {"-", "initial θ̂ (replaced by the identified values when available)",
      "paper: [5/4, 275/4, 45/4, 0, 1.5e9, 0, 0]", -kInf, kInf});
    v("theta_min", theta_min, {"-", "projection lower bounds θ_min (θ1min also scales the robust gain of step 1)", "chosen: J <= 2 kg m^2, D_f >= 5, f >= 0, βe >= 1 GPa", -kInf, kInf});
    v("theta_max", theta_max, {"-", "projection upper bounds θ_max", "chosen: J >= 0.2 kg m^2, covers Posture A (θ = [3.5, 193, 30]) with margin", -kInf, kInf});
    v("sign_smoothing_rad_s", sign_smoothing_rad_s, {"rad/s", "s(q̇) = tanh(q̇ / ε)", "chosen: 10x the rms noise of the velocity estimate (3e-3 rad/s), so s(q̇) does not flip on noise at standstill", 1e-6, 10});
    v("velocity_filter_wn_rad_s", velocity_filter_wn_rad_s, {"rad/s", "online differentiator ωn", "paper: 300", 1, 1e5});
    v("velocity_filter_xi", velocity_filter_xi, {"-", "online differentiator ξ", "paper: 0.707", 0.05, 5});
  }
};

/// The adaptation rates the law runs with: Γ = gamma_scale diag(gamma), Γ1..Γ4 times
/// gamma_mech_scale once more (what the report's gains table prints).
Theta AdaptationGains(const ArcParams& p);

/// "key: reason" if θ0 lies outside [θ_min, θ_max] or a bound is inverted or θ1, θ5 bounds
/// are not positive; empty otherwise.
std::string CheckConsistency(const ArcParams& p);

/// F_Ld of step 1, (15), and the two signals it is built from: the one definition of it, for
/// the hot path (T = double, through ComputeVirtualForce) and for differentiation in tests
/// (T = ceres::Jet, through VirtualForceValue), so that what the Jets check is what runs.
/// `theta` is anything indexable by 0..3 (Theta, T[7]); `xp` is the lever x'(q), passed in
/// because the hot path has it from the step's kinematics and a Jet needs it as a function of q.
template <class T> struct VirtualForceTerms {
  T z2;    ///< rad/s, ż1 + k1 z1
  T s;     ///< s(q̇) = tanh(q̇/ε)
  T FLda;  ///< N, the model-compensation part
  T FLds;  ///< N, the robust part
};
template <class T, class ThetaLike>
VirtualForceTerms<T> VirtualForceTermsOf(const ArcParams& p, const ThetaLike& theta, const T& xp, const T& q,
                                         const T& qdot, const T& qd, const T& qd_dot, const T& qd_ddot) {
  using std::tanh;
  const T z1 = q - qd, z1dot = qdot - qd_dot;
  const T z2 = z1dot + p.k1 * z1;
  const T qddeq = qd_ddot - p.k1 * z1dot;
  const T s = tanh(qdot / p.sign_smoothing_rad_s);
  return {z2, s, (theta[1] * qdot + theta[2] * s - theta[3] + qddeq) / (theta[0] * xp),
          -p.k2s1 * z2 / (p.theta_min[0] * xp)};
}

/// Everything F_Ld depends on, and its partial derivatives (closed form, eqs. (15), (20)).
/// Free function so that tests can check it against automatic differentiation.
struct VirtualForce {
  double z2 = 0;                        ///< rad/s
  double s = 0;                         ///< s(q̇) = tanh(q̇/ε)
  double FLda = 0, FLds = 0, FLd = 0;  ///< N
  double dq = 0;                        ///< ∂F_Ld/∂q, N/rad
  double dqdot = 0;                     ///< ∂F_Ld/∂q̇, N s/rad
  double dt = 0;                        ///< ∂F_Ld/∂t, N/s
  Theta dtheta = Theta::Zero();         ///< ∂F_Ld/∂θ̂
};
/// `k` is the actuator's kinematics at q (ActuatorModel::KinematicsAt).
VirtualForce ComputeVirtualForce(const ArcParams& p, const ActuatorModel::Kinematics& k, const Theta& theta,
                                 double q, double qdot, const RefSample& ref);

/// F_Ld as a function of q (through x'(q)), q̇, θ̂ and the reference, for differentiation in
/// tests (T = double or ceres::Jet).
template <class T>
T VirtualForceValue(const ArcParams& p, const ActuatorModel& m, const T* theta, const T& q,
                    const T& qdot, const T& qd, const T& qd_dot, const T& qd_ddot) {
  const VirtualForceTerms<T> f = VirtualForceTermsOf(p, theta, m.Lever(q), q, qdot, qd, qd_dot, qd_ddot);
  return f.FLda + f.FLds;
}

class ArcController final : public Controller {
 public:
  ArcController(const ArcParams& params, const ActuatorModel& model, double period_s);

  void Reset(const ControlInput& first) override;
  double Step(const ControlInput& in, ControlLog& log) noexcept override;

  /// θ̂1..θ̂7, logged as theta1..theta7 (the trace's, the report's and Python's names).
  std::span<const LogChannel> Channels() const override;

  const Theta& theta() const { return theta_; }

 private:
  ArcParams p_;
  ActuatorModel m_;
  double period_;
  VelocityFilter filter_;
  Theta theta_, theta_min_, theta_max_, gamma_;
};

}  // namespace hydroarc
