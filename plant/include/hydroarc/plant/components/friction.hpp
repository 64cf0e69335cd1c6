#pragma once
// Friction of the swing joint (bearing and seals, referred to the joint), with memory.
//
//   LuGre (Olsson et al. 1998):  ż = v − σ0 |v| z / F_s*(v),  T_f = σ0 z + σ1 e^{−(v/v_d)²} ż + σ2 v
//   Stribeck curve:              F_s*(v) = F_c + (F_s(θ) − F_c) e^{−(v/v_s)²}
//   static alternative:          T_f = F_s*(v) tanh(v/v_reg) + σ2 v
//   memory (contact age θ, Dieterich's ageing law, Dieterich 1979, Ruina 1983):
//                                θ̇ = 1 − |v − ż| θ / D_c,   F_s(θ) = F_c + (F_s∞ − F_c) θ / (θ + γ)
//   (v − ż is the contact's sliding speed: the bristles' elastic pre-sliding does not renew it;
//   for the static model, v)
//
// At rest θ grows as the dwell time, so breakaway rises from F_c towards F_s∞ = ratio · F_c;
// sliding a few D_c erases it (θ → D_c/|v|). A start after a long rest therefore jerks more
// than a velocity reversal, which rests for milliseconds. Memory off: F_s = F_s∞ always.
// Stiff parts: the bristles' relaxation σ0|v|/F_s* (linear in z, integrated exactly by the
// sampled plant: only its change within a step counts), friction's damping of the speed
// (σ1 (1 + σ0|z|/F_c) + σ2)/J, and the age's relaxation |v − ż|/D_c.

#include <cmath>
#include <string>

#include "hydroarc/common/param.hpp"
#include "hydroarc/plant/components/exp_negative.hpp"

namespace hydroarc {

/// The Coulomb level comes from the posture (PostureLoad); the rest is the same in both.
/// "lugre": the LuGre model, with pre-sliding (bristle) compliance and Stribeck breakaway;
/// "static": the regularised static curve, the structure the paper's controller and
/// identification assume.
struct FrictionParams {
  std::string model = "lugre";
  double static_regularisation_rad_s = 0.03;
  double viscous_Nms_rad = 55.0;
  double stiction_ratio = 1.3;
  double stribeck_velocity_rad_s = 0.01;
  double bristle_stiffness_Nm_rad = 3e4;
  double bristle_damping_Nms_rad = 150.0;
  double bristle_damping_velocity_rad_s = 0.005;

  template <class V> void visit(V& v) {
    v("model", model, {"-", "friction model: \"lugre\" or \"static\"", "chosen: LuGre, a real seal's pre-sliding", 0, 0});
    v("static_regularisation_rad_s", static_regularisation_rad_s, {"rad/s", "v_reg of the static model's tanh(v/v_reg)",
      "chosen: as the controller's ε", 1e-6, 10});
    v("viscous_Nms_rad", viscous_Nms_rad, {"N m s/rad", "viscous coefficient sigma2 = D_f",
      "paper: identified D_f = 55", 0, 1e4});
    v("stiction_ratio", stiction_ratio, {"-", "breakaway over Coulomb torque F_s/F_c (with memory: after a long rest, F_s∞/F_c)",
      "chosen: typical seals 1.2-1.5", 1, 5});
    v("stribeck_velocity_rad_s", stribeck_velocity_rad_s, {"rad/s", "Stribeck velocity v_s", "chosen: ~3% of v_max", 1e-5, 1});
    v("bristle_stiffness_Nm_rad", bristle_stiffness_Nm_rad, {"N m/rad", "LuGre sigma0",
      "chosen: pre-sliding F_c/sigma0 = 3e-4 rad (16 um at the rod, typical of seals)", 1e2, 1e8});
    v("bristle_damping_Nms_rad", bristle_damping_Nms_rad, {"N m s/rad", "LuGre sigma1 at standstill",
      "chosen: damping ratio ~0.5 of the bristle mode, sqrt(sigma0 J) = 155", 0, 1e6});
    v("bristle_damping_velocity_rad_s", bristle_damping_velocity_rad_s, {"rad/s",
      "sigma1 decays as exp(-(v/v_d)^2) so it damps pre-sliding only", "chosen (Olsson et al. 1998)", 1e-6, 10});
  }
};

/// Friction memory: breakaway rising with the time at rest. Off: F_s = stiction_ratio F_c.
struct FrictionMemoryParams {
  bool enabled = true;
  double stiction_ratio = 1.6;
  double ageing_time_s = 0.5;
  double memory_distance_rad = 1e-3;
  double initial_rest_s = 10.0;

  template <class V> void visit(V& v) {
    v("enabled", enabled, {"-", "breakaway rising with dwell time (off: constant friction.stiction_ratio)",
      "rig profile: on; ideal: off", 0, 1});
    v("stiction_ratio", stiction_ratio, {"-", "F_s∞/F_c: breakaway after a long rest (replaces friction.stiction_ratio)",
      "chosen: 1.6; elastomer seals 1.3-2 after hours (Kato et al. 1972; Rabinowicz)", 1, 5});
    v("ageing_time_s", ageing_time_s, {"s", "γ: the dwell time at which half of the rise F_s∞ − F_c is reached",
      "chosen: 0.5 s (seal-friction measurements show most of the rise within 0.1-10 s)", 1e-3, 1e3});
    v("memory_distance_rad", memory_distance_rad, {"rad", "D_c: sliding distance that erases the memory (ageing law)",
      "chosen: 1e-3 rad = 55 um at the rod, about twice the pre-sliding length F_s/σ0 (rate-and-state: D_c of the order of the contact size); at least 1e-4: the age's relaxation, up to 1.6|v|/D_c, is integrated by RK4", 1e-4, 1});
    v("initial_rest_s", initial_rest_s, {"s", "how long the arm rested before a run (contact age at t = 0)",
      "chosen: 10 s", 0, 1e6});
  }
};

class Friction {
 public:
  Friction(const FrictionParams& f, const FrictionMemoryParams& m, double coulomb_Nm);

  bool lugre() const { return lugre_; }
  bool memory() const { return memory_; }
  double coulomb() const { return Fc_; }
  /// Breakaway torque F_s(θ) at contact age θ (s), N m.
  double Breakaway(double age) const { return Fc_ + (Fs_inf_ - Fc_) * StictionShare(age); }
  /// The Stribeck curve F_s*(v), N m, at speed v (rad/s) and age θ (s).
  double SlidingTorque(double v, double age) const {
    return Fc_ + (Fs_inf_ - Fc_) * StictionShare(age) * Gauss(v / f_.stribeck_velocity_rad_s);
  }
  /// a(v) = σ0 |v| / F_s*(v) of ż = v − a z, 1/s; 0 for the static model or without F_c.
  double BristleRelaxation(double v, double age) const {
    if (!lugre_ || Fc_ <= 0) return 0.0;
    return f_.bristle_stiffness_Nm_rad * std::abs(v) / SlidingTorque(v, age);
  }

  struct Result {
    double torque = 0;  ///< N m, opposing positive motion when positive
    double zdot = 0;    ///< rad/s
    double age_dot = 0; ///< s/s
  };
  Result Evaluate(double v, double z, double age) const;

  /// Bounds of the stiff rates (1/s) within a period (s) from speed v (rad/s), bristle
  /// deflection z (rad) and contact age (s), for the inertia 1/J = inv_inertia (1/(kg m²))
  /// friction acts on:
  /// `relaxation`, the change of the bristles' rate and the age's rate; `damping`, friction's
  /// damping of the speed |∂q̈/∂q̇|, a rigorous bound of a real, decaying rate.
  struct StiffRates {
    double relaxation = 0, damping = 0;
  };
  StiffRates StiffnessBound(double v, double z, double age, double inv_inertia, double period_s) const;
  /// Contact age at the start of a run, s.
  double initial_age() const { return memory_ ? m_.initial_rest_s : 0.0; }

  /// exp(-x^2), 0 beyond |x| = 6 (below 2e-16: the same to the last bit). Inline
  /// (exp_negative.hpp, within 2 ulp of libm's): the σ1 and Stribeck weights of every
  /// evaluation at low speed, without a call.
  static double Gauss(double x) { return std::abs(x) > 6.0 ? 0.0 : ExpNegative(x * x); }

 private:
  double StictionShare(double age) const { return memory_ ? age / (age + m_.ageing_time_s) : 1.0; }

  FrictionParams f_;
  FrictionMemoryParams m_;
  double Fc_, Fs_inf_, inv_memory_distance_;
  bool lugre_, memory_;
};

}  // namespace hydroarc
