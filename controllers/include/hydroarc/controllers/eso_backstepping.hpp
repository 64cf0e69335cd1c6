#pragma once
// ESO-based output-feedback backstepping (after Yao, Jiao & Ma, "Extended-state-observer-based
// output feedback nonlinear robust control of hydraulic systems with backstepping", IEEE Trans.
// Ind. Electron. 61(11), 2014). A third-order extended state observer on the joint's
// mechanics, q̈ = (x'/J) F_L − (D_f/J) q̇ + d, estimates q̇ and the lumped disturbance d from
// the measured angle, with the measured load force F_L = p1 A1 − p2 A2 as its known input;
// backstepping through F_L and the pressure dynamics Ḟ_L = βe (Q_L − A) + δ then compensates d,
// with a second-order ESO on the measured F_L for the matched disturbance δ (leakage, valve
// error). The ESO replaces the paper's differentiator of q. Term by term: controllers/README.md.

#include <span>
#include <string>

#include "hydroarc/controllers/controller.hpp"
#include "hydroarc/controllers/eso.hpp"
#include "hydroarc/controllers/paper_theta.hpp"
#include "hydroarc/plant/actuator_model.hpp"

namespace hydroarc {

struct EsoBacksteppingParams {
  double k1 = 80.0;
  double k2 = 200.0;
  double k3 = 100.0;
  double observer_bandwidth_rad_s = 150.0;
  // The nominal model (ARC's θ̂(0) before the identification: paper_theta.hpp); the registry's
  // seeding hook replaces all three with the identified θ, as it does ARC's θ̂(0).
  double inertia_kg_m2 = 1.0 / kPaperTheta[0];
  double viscous_1_s = kPaperTheta[1];
  double bulk_modulus_Pa = kPaperTheta[4];

  template <class V> void visit(V& v) {
    v("k1", k1, {"1/s", "position error gain: virtual velocity α1 = q̇_d − k1 z1",
      "chosen: hand-set on the nominal rig, Sets 1-4 (Yao et al. 2014 tune theirs on their rig)", 0, 1e4});
    v("k2", k2, {"1/s", "velocity error gain of the virtual force, F_Ld ∋ −(J/x') k2 z2",
      "chosen: hand-set (100 limit-cycles at 23 Hz, by the links' first mode, in Posture B)", 0, 1e5});
    v("k3", k3, {"1/s", "force error gain of the flow command, Q_Ld ∋ −k3 z3 / βe", "chosen: hand-set", 0, 1e5});
    v("observer_bandwidth_rad_s", observer_bandwidth_rad_s, {"rad/s",
      "bandwidth ω_o of both observers: their error poles at −ω_o (discrete: exp(−ω_o T)); below π/T",
      "chosen: hand-set (300 cycles in Posture A, 75 doubles M)", kPositive, 1e5});
    v("inertia_kg_m2", inertia_kg_m2, {"kg m^2", "nominal J (b = x'/J of the observer and the virtual force)",
      "paper: identified J = 0.8; replaced by the identification's 1/θ1 when available", kPositive, 1e3});
    v("viscous_1_s", viscous_1_s, {"1/s", "nominal D_f/J, the known part of the friction (the rest is in d)",
      "paper: 275/4 = 68.75; replaced by the identification's θ2 when available", 0, 1e4});
    v("bulk_modulus_Pa", bulk_modulus_Pa, {"Pa", "nominal βe of the pressure step",
      "paper: 1.5 GPa; replaced by the identification's θ5 (the [model]'s bulk_modulus_Pa) when available", 1e8, 3e9});
  }
};

/// Step 1 of the law: the virtual velocity α1 = q̇_d − k1 z1, z2 = x̂2 − α1, the virtual force
/// F_Ld (N) that would make the mechanics follow, and its computable time derivative (N/s),
/// along q̇ = x̂2, q̈ = (x'/J) F_L − (D_f/J) x̂2 + d̂ and ḋ = 0. Public for the derivative's test.
struct EsoVirtualForce {
  double alpha1 = 0;   ///< rad/s
  double z2 = 0;       ///< rad/s
  double FLd = 0;      ///< N
  double FLd_dot = 0;  ///< N/s
};
EsoVirtualForce ComputeEsoVirtualForce(const EsoBacksteppingParams& p, const ActuatorModel::Kinematics& kin,
                                       double q, double x2, double d, double FL, const RefSample& r);

/// "key: reason" when the observer's bandwidth is not below the Nyquist rate π/T.
std::string CheckConsistency(const EsoBacksteppingParams& p, double period_s);

class EsoBacksteppingController final : public Controller {
 public:
  EsoBacksteppingController(const EsoBacksteppingParams& p, const ActuatorModel& model, double command_limit_V,
                            double period_s);
  void Reset(const ControlInput& first) override;
  double Step(const ControlInput& in, ControlLog& log) noexcept override;
  /// The observers' states: eso_q, eso_qdot, eso_d, the torque J d̂ (eso_torque) and the matched
  /// disturbance as a flow, δ̂/βe (eso_flow).
  std::span<const LogChannel> Channels() const override;

 private:
  EsoBacksteppingParams p_;
  ActuatorModel m_;
  Eso3 eso_;         ///< the mechanics: [q, q̇, d]
  Eso2 force_eso_;   ///< the pressure dynamics: [F_L, δ]
  double limit_;
};

}  // namespace hydroarc
