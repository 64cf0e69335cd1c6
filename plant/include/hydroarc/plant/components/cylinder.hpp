#pragma once
// The cylinder and its chambers: the mounting triangle, the single-rod cylinder, the hoses
// to the valve block, the oil's bulk modulus, the cross-port leakage and the end stops.
//
//   ṗ1 = β(p1)/V1 (Q1 − Q_leak − A1 x' q̇),   ṗ2 = β(p2)/V2 (Q_leak − Q2 + A2 x' q̇)
//   β(p) = β0 (1 − exp(−p / p_knee)),  Q_leak = C_leak (p1 − p2)
//   F_stop: a stiff spring-damper on the piston outside [0, stroke]
//
// Its stiff part: β/V_min times the conductance of what feeds the chamber (valve, leakage).

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hydroarc/common/param.hpp"
#include "hydroarc/plant/components/exp_negative.hpp"

namespace hydroarc {

/// Cylinder mounting triangle: base pivot at distance a from the joint axis, rod eye at
/// distance b; the angle between the two arms is phi = phi0 + q, so
/// x_L(q) = sqrt(a^2 + b^2 - 2ab cos(phi0 + q)) and a positive q extends the cylinder.
struct MountingParams {
  double base_arm_m = 0.40;
  double link_arm_m = 0.055;
  double angle_at_zero_rad = std::numbers::pi / 2;

  template <class V> void visit(V& v) {
    v("base_arm_m", base_arm_m, {"m", "joint axis to cylinder base pivot (a)",
      "chosen: EQUATIONS.md worked example, gives x' = 0.055 m/rad at q = 0", 1e-3, 10});
    v("link_arm_m", link_arm_m, {"m", "joint axis to rod-eye pivot (b)",
      "chosen: EQUATIONS.md worked example", 1e-3, 10});
    v("angle_at_zero_rad", angle_at_zero_rad, {"rad", "angle between the two arms at q = 0",
      "chosen: right angle at mid stroke, the largest lever", 0.1, 3.0});
  }
};

/// Single-rod cylinder. x is the piston travel from the fully retracted end, x in [0, stroke].
struct CylinderParams {
  double bore_m = 0.040;
  double rod_m = 0.022;
  double stroke_m = 0.100;
  double x_at_zero_m = 0.050;
  double leakage_m3_s_Pa = 2e-14;
  double endstop_stiffness_N_m = 2e7;
  double endstop_damping_N_s_m = 2e4;

  template <class V> void visit(V& v) {
    v("bore_m", bore_m, {"m", "piston diameter", "chosen: 40/22 mm makes the ideal Kf ~ 0.0012 (EQUATIONS.md)", 1e-3, 1});
    v("rod_m", rod_m, {"m", "rod diameter", "chosen: 40/22 mm, a standard ISO 6020 pair", 1e-3, 1});
    v("stroke_m", stroke_m, {"m", "cylinder stroke x_max", "chosen: the +-0.7 rad references use 0.070 m of it", 1e-3, 5});
    v("x_at_zero_m", x_at_zero_m, {"m", "piston travel at q = 0", "chosen: mid stroke", 0, 5});
    v("leakage_m3_s_Pa", leakage_m3_s_Pa, {"m^3/(s Pa)", "internal cross-port leakage, Q = C (p1 - p2)",
      "chosen: 0.0012 L/min at 10 bar, a worn but serviceable seal", 0, 1e-9});
    v("endstop_stiffness_N_m", endstop_stiffness_N_m, {"N/m", "end-stop contact stiffness",
      "chosen: steel stop behind an oil cushion", kPositive, 1e10});
    v("endstop_damping_N_s_m", endstop_damping_N_s_m, {"N s/m", "end-stop contact damping",
      "chosen: about critical for the stop", 0, 1e8});
  }
};

/// Hoses between valve block and cylinder (the paper's l1p, l2p and A_p).
struct LineParams {
  double hose_diameter_m = 0.008;
  double length_a_m = 1.0;
  double length_b_m = 1.0;

  template <class V> void visit(V& v) {
    v("hose_diameter_m", hose_diameter_m, {"m", "hose inner diameter", "chosen: 8 mm (DN8), EQUATIONS.md example", 1e-3, 0.1});
    v("length_a_m", length_a_m, {"m", "hose length to the head side (l1p)", "chosen: 1 m", 0, 20});
    v("length_b_m", length_b_m, {"m", "hose length to the rod side (l2p)", "chosen: 1 m", 0, 20});
  }
};

/// Oil and the supply's set point. The effective bulk modulus falls smoothly towards zero
/// absolute pressure, beta(p) = beta0 (1 - exp(-p / p_knee)): released air makes the oil
/// soft, so a chamber cannot be pumped below vacuum (cavitation is modelled, not integrated
/// through). Below p_g the released air is all that is compliant and it follows Boyle's law:
/// a fixed amount of gas, its volume V_g ∝ 1/p, so beta(p) = beta(p_g) (p / p_g)^2. A pulled
/// chamber then holds a gas cavity of the volume it lost (at a pressure that falls as 1/lost
/// volume, never to zero) and refills when the flow turns; the knee law alone kept the
/// cavity in ln p, and a step that reached 0 Pa froze the chamber there (beta(0) = 0).
struct FluidParams {
  double bulk_modulus_Pa = 1.4e9;
  double cavitation_knee_Pa = 2e5;
  double gas_law_pressure_Pa = 1e4;
  double supply_pressure_Pa = 10.0e6;
  double tank_pressure_Pa = 0.3e6;

  template <class V> void visit(V& v) {
    v("bulk_modulus_Pa", bulk_modulus_Pa, {"Pa", "effective bulk modulus beta0 (oil + hoses) at high pressure",
      "chosen: mineral oil 1.6-1.8 GPa softened by hoses; the controller assumes 1.5 GPa (paper)", 1e8, 3e9});
    v("cavitation_knee_Pa", cavitation_knee_Pa, {"Pa", "pressure scale of the air-release softening",
      "chosen: beta within 1% of beta0 above 1 MPa", 1e3, 5e6});
    v("gas_law_pressure_Pa", gas_law_pressure_Pa, {"Pa", "below it the released air alone is compliant, beta = beta(p_g) (p/p_g)^2 (Boyle, isothermal): a cavity that refills",
      "chosen: 0.1 bar abs, far below any pressure of the studies (>= 25 bar), the gas-dominated limit of the oil-air law 1/B_e = alpha/(n p) + (1 - alpha)/B with alpha ~ 1/p (Rabie, Fluid Power Engineering, 2009, eq. 2.57)", 1, 1e5});
    v("supply_pressure_Pa", supply_pressure_Pa, {"Pa", "supply pressure ps (absolute): constant, or with [plant.supply] the pressure the power unit settles at with no demand",
      "chosen: 100 bar, a small power unit", 1e6, 4e7});
    v("tank_pressure_Pa", tank_pressure_Pa, {"Pa", "return pressure pr (absolute)",
      "chosen: 2 bar gauge of return-line back pressure", 1e4, 5e6});
  }
};

/// The oil's effective bulk modulus, Pa, at absolute pressure p (Pa).
class Oil {
 public:
  explicit Oil(const FluidParams& f)
      : beta0_(f.bulk_modulus_Pa),
        inv_knee_(1.0 / f.cavitation_knee_Pa),
        p_gas_(f.gas_law_pressure_Pa),
        beta_gas_(KneeLaw(f.gas_law_pressure_Pa)),
        empty_chamber_(p_gas_ * p_gas_ / beta_gas_),
        watched_below_(8.0 * f.cavitation_knee_Pa) {}
  double BulkModulus(double p) const {
    if (Saturated(p)) return beta0_;
    if (p >= p_gas_) return KneeLaw(p);
    const double r = std::max(p, 0.0) / p_gas_;
    return beta_gas_ * r * r;
  }
  /// Past 38 knees exp(-x) < 2^-54 and 1 - exp(-x) rounds to 1: β(p) is β0 to the last bit.
  bool Saturated(double p) const { return std::max(p, 0.0) * inv_knee_ > 38.0; }
  double beta0() const { return beta0_; }
  /// The lowest pressure a chamber can hold, Pa: there the gas of the Boyle branch fills it
  /// whole (V_g / V = p / β(p) = 1 at p = p_g² / β(p_g)). A step that undershoots is cut here.
  double EmptyChamberPressure() const { return empty_chamber_; }
  /// Below this pressure (8 knees, Pa) the step control watches the change of ln β within a
  /// step; above it |Δ ln β| ≤ |Δp| β'/β < |Δp| / (p_knee (e^8 − 1)) = |Δp| / 6e8 Pa at the
  /// default knee, below 0.2 for any change a step can make.
  double WatchedBelow() const { return watched_below_; }

 private:
  // 1 − e^(−p/p_k) inline (exp_negative.hpp): within 1e-13 of the exact law, where libm's
  // 1 − exp(−p/p_k) erred by 1.1e-16 p_k/p relative near p_g; no call in the chambers' rates.
  double KneeLaw(double p) const { return beta0_ * OneMinusExpNegative(p * inv_knee_); }
  double beta0_, inv_knee_, p_gas_, beta_gas_, empty_chamber_, watched_below_;
};

/// End-stop contact force on the piston, N, at travel x (m) and rate ẋ (m/s); zero inside
/// the stroke, pushing back (never pulling) outside it.
inline double EndStopForce(const CylinderParams& cp, double stroke, double travel, double travel_rate) {
  if (travel < 0.0)
    return std::max(-cp.endstop_stiffness_N_m * travel - cp.endstop_damping_N_s_m * travel_rate, 0.0);
  if (travel > stroke)
    return std::min(-cp.endstop_stiffness_N_m * (travel - stroke) - cp.endstop_damping_N_s_m * travel_rate, 0.0);
  return 0.0;
}

}  // namespace hydroarc
