#pragma once
// The actuator as the paper models it, (2)-(5): mounting geometry x_L(q), its lever
// x'(q) = dx_L/dq and x''(q), cylinder areas and chamber volumes, and the nominal valve
// flow law. This is the part the paper calls "computable with precision". Two instances
// exist in every run and they are never the same object: the plant builds one from its own
// (true) parameters, the controllers and the identification one from ModelParams, the
// `[model]` table of a config, which a plant perturbation (tuning margin, sweep) leaves
// alone. Templated on the scalar so that tests (and anyone) can differentiate it with
// ceres::Jet.

#include <cmath>
#include <string>

#include "hydroarc/plant/params.hpp"

namespace hydroarc {

/// What a controller is told about its actuator: the nominal geometry, areas, hose
/// volumes, valve size and supply, as a data sheet and a tape measure give them. Each
/// default is the nominal plant's default (read from the plant's own structs, so the two
/// cannot drift apart), except βe, where the controller keeps the paper's 1.5 GPa. A run
/// never derives it from the plant it simulates.
struct ModelParams {
  double base_arm_m = MountingParams{}.base_arm_m;
  double link_arm_m = MountingParams{}.link_arm_m;
  double angle_at_zero_rad = MountingParams{}.angle_at_zero_rad;
  double bore_m = CylinderParams{}.bore_m;
  double rod_m = CylinderParams{}.rod_m;
  double stroke_m = CylinderParams{}.stroke_m;
  double x_at_zero_m = CylinderParams{}.x_at_zero_m;
  double hose_diameter_m = LineParams{}.hose_diameter_m;
  double length_a_m = LineParams{}.length_a_m;
  double length_b_m = LineParams{}.length_b_m;
  double rated_flow_m3_s = ValveParams{}.rated_flow_m3_s;
  double rated_dp_Pa = ValveParams{}.rated_dp_Pa;
  double command_limit_V = ValveParams{}.command_limit_V;
  double bulk_modulus_Pa = 1.5e9;
  double supply_pressure_Pa = FluidParams{}.supply_pressure_Pa;
  double tank_pressure_Pa = FluidParams{}.tank_pressure_Pa;
  double valve_overlap = SpoolImperfectionParams{}.overlap;
  bool dead_band_inverse = false;
  double dead_band_smoothing_V = 0.02;
  std::string valve_overlap_from = "data_sheet";
  double valve_natural_frequency_Hz = ValveParams{}.natural_frequency_Hz;
  double valve_damping_ratio = ValveParams{}.damping_ratio;

  template <class V> void visit(V& v) {
    v("base_arm_m", base_arm_m, {"m", "nominal a of the mounting triangle", "nominal plant: plant.mounting.base_arm_m", 1e-3, 10});
    v("link_arm_m", link_arm_m, {"m", "nominal b of the mounting triangle", "nominal plant: plant.mounting.link_arm_m", 1e-3, 10});
    v("angle_at_zero_rad", angle_at_zero_rad, {"rad", "nominal angle between the arms at q = 0", "nominal plant", 0.1, 3.0});
    v("bore_m", bore_m, {"m", "nominal piston diameter (A1)", "nominal plant: plant.cylinder.bore_m", 1e-3, 1});
    v("rod_m", rod_m, {"m", "nominal rod diameter (A2)", "nominal plant: plant.cylinder.rod_m", 1e-3, 1});
    v("stroke_m", stroke_m, {"m", "nominal stroke x_max", "nominal plant", 1e-3, 5});
    v("x_at_zero_m", x_at_zero_m, {"m", "nominal piston travel at q = 0", "nominal plant", 0, 5});
    v("hose_diameter_m", hose_diameter_m, {"m", "nominal hose bore (A_p)", "nominal plant: plant.lines.hose_diameter_m", 1e-3, 0.1});
    v("length_a_m", length_a_m, {"m", "nominal hose length l1p", "nominal plant", 0, 20});
    v("length_b_m", length_b_m, {"m", "nominal hose length l2p", "nominal plant", 0, 20});
    v("rated_flow_m3_s", rated_flow_m3_s, {"m^3/s", "the valve's catalogue flow per edge at rated_dp (the inverse (26) divides by it)",
      "nominal plant: plant.valve.rated_flow_m3_s (4WRPEH6, 12 L/min)", 1e-6, 1e-2});
    v("rated_dp_Pa", rated_dp_Pa, {"Pa", "pressure drop per edge of the catalogue flow", "4WRPEH6 data: 35 bar", 1e4, 1e7});
    v("command_limit_V", command_limit_V, {"V", "the valve's command range +-U_max", "nominal plant", 0.1, 100});
    v("bulk_modulus_Pa", bulk_modulus_Pa, {"Pa", "nominal effective bulk modulus βe, seeds θ̂5(0) with the identification (with --no-identify, controllers.arc.theta0 is used as given)",
      "paper: 1.5 GPa (the plant's effective 1.4 GPa includes hose softening the controller does not know)", 1e8, 3e9});
    v("supply_pressure_Pa", supply_pressure_Pa, {"Pa", "nominal supply pressure (absolute); today's controllers use the measured ps instead (ActuatorModel::ps, for one without a ps sensor)",
      "nominal plant", 1e6, 4e7});
    v("tank_pressure_Pa", tank_pressure_Pa, {"Pa", "nominal return pressure pr (absolute), used by the valve inverse",
      "nominal plant", 1e4, 5e6});
    v("valve_overlap", valve_overlap, {"-", "the valve's nominal spool overlap, fraction of the travel per side; the dead-band inverse's o",
      "nominal plant: plant.valve_imperfections.overlap, 0.5%, the middle of a zero-lap spool's tolerance 0-1% (a data sheet says 'zero lap': plant/README.md)", 0, 0.99});
    v("dead_band_inverse", dead_band_inverse, {"-", "every law's command goes through the dead-band inverse u = (1 - o) u_c + o U_max tanh(u_c / δ) (controllers/dead_band.hpp), as a valve amplifier's dead-band jump",
      "chosen: off here (the paper's laws as printed); on in the shipped gains, bench/configs/population_tuned.toml, tuned with it", 0, 1});
    v("dead_band_smoothing_V", dead_band_smoothing_V, {"V", "δ, the width over which the inverse's jump is smoothed",
      "chosen: 0.02 V, 0.2% of U_max: a jump that noise at rest does not toggle", 1e-4, 10});
    v("valve_overlap_from", valve_overlap_from, {"-", "where the inverse's o comes from: \"data_sheet\" (valve_overlap as given) or \"identification\" (the rig's excitation record, identification/valve_overlap.hpp; valve_overlap is then overwritten with the fit and kept where the fit is refused)",
      "chosen: data_sheet here (the paper's laws as printed); identification in the shipped gains, bench/configs/population_tuned.toml (controllers/README.md, \"The identified inverse\")", 0, 0});
    v("valve_natural_frequency_Hz", valve_natural_frequency_Hz, {"Hz", "the spool's nominal second-order bandwidth (data sheet), used by the valve's identification",
      "nominal plant: plant.valve.natural_frequency_Hz", 1, 1000});
    v("valve_damping_ratio", valve_damping_ratio, {"-", "the spool's nominal damping ratio (data sheet)", "nominal plant: plant.valve.damping_ratio", 0.05, 5});
  }
};

/// The plant's parameters as a data sheet would state them: the ModelParams of a controller
/// that knew this plant exactly (tests, and the plant's own geometry).
ModelParams ModelOf(const PlantParams& p);

/// "key: reason" for a model that cannot be built (rod wider than bore...); empty if fine.
std::string CheckConsistency(const ModelParams& m);

struct ActuatorModel {
  double a = 0;       ///< m, base arm of the mounting triangle
  double b = 0;       ///< m, link arm
  double phi0 = 0;    ///< rad, angle between the arms at q = 0
  double L0 = 0;      ///< m, cylinder length x_L at zero piston travel (fully retracted)
  double stroke = 0;  ///< m
  double A1 = 0;      ///< m^2, head-side area
  double A2 = 0;      ///< m^2, rod-side (annulus) area
  double Vh1 = 0;     ///< m^3, head-side dead volume (hose), the paper's Ap l1p
  double Vh2 = 0;     ///< m^3, rod-side volume at zero travel, Ap l2p + x_max A2
  double kv = 0;      ///< m^3/(s V sqrt(Pa)), nominal edge flow gain: Q = kv U sqrt(dp)
  double ps = 0;      ///< Pa, nominal supply pressure
  double pr = 0;      ///< Pa, nominal return pressure

  static ActuatorModel FromModel(const ModelParams& p);
  /// The plant's own (true) actuator: FromModel(ModelOf(p)).
  static ActuatorModel FromParams(const PlantParams& p) { return FromModel(ModelOf(p)); }

  /// x_L(q) = sqrt(a^2 + b^2 - 2 a b cos(phi0 + q)), m.
  template <class T> T CylinderLength(const T& q) const {
    using std::cos, std::sqrt;
    return sqrt(a * a + b * b - 2.0 * a * b * cos(phi0 + q));
  }
  /// x' = dx_L/dq = a b sin(phi0 + q) / x_L, m/rad.
  template <class T> T Lever(const T& q) const {
    using std::sin;
    return a * b * sin(phi0 + q) / CylinderLength(q);
  }
  /// x'' = d^2x_L/dq^2 = (a b cos(phi0 + q) - x'^2) / x_L, m/rad^2.
  template <class T> T LeverDerivative(const T& q) const {
    using std::cos;
    const T xp = Lever(q);
    return (a * b * cos(phi0 + q) - xp * xp) / CylinderLength(q);
  }
  /// Piston travel from the retracted end, m.
  template <class T> T Travel(const T& q) const { return CylinderLength(q) - L0; }
  template <class T> T V1(const T& q) const { return Vh1 + A1 * Travel(q); }
  template <class T> T V2(const T& q) const { return Vh2 - A2 * Travel(q); }

  /// The paper's A/x'q̇ factor: A1^2/V1 + A2^2/V2, m (times x' q̇ it is the flow A of (7)).
  template <class T> T StiffnessFactor(const T& q) const {
    return A1 * A1 / V1(q) + A2 * A2 / V2(q);
  }

  /// Everything that depends on q alone, from one sincos and one square root: what the
  /// templated functions above give one by one (a test checks they agree).
  struct Kinematics {
    double length;     ///< x_L, m
    double lever;      ///< x', m/rad
    double lever_rate; ///< x'', m/rad^2
    double travel;     ///< x, m
    double V1, V2;     ///< m^3
  };
  Kinematics KinematicsAt(double q) const { return KinematicsAt(AngleAt(q)); }
  /// StiffnessFactor(q) from the chambers' volumes at q, in the same operations (same bits).
  double StiffnessFactor(const Kinematics& k) const { return A1 * A1 / k.V1 + A2 * A2 / k.V2; }

  /// The triangle's angle φ0 + q as cos and sin: what the geometry needs of q.
  struct Angle {
    double q;     ///< rad, joint angle
    double c, s;  ///< cos(φ0 + q), sin(φ0 + q)
  };
  Angle AngleAt(double q) const { return {q, std::cos(phi0 + q), std::sin(phi0 + q)}; }
  /// The same at q from a nearby angle, without a sincos: the addition theorem with the
  /// Taylor series of cos and sin of the difference, which is exact to rounding for
  /// |q - near.q| ≤ 0.01 rad (first term left out: 3e-22); farther away, AngleAt(q).
  /// An RK4 step's stages lie within h |q̇| of its start.
  Angle AngleNear(double q, const Angle& near) const {
    const double d = q - near.q, d2 = d * d;
    if (!(std::abs(d) <= 0.01)) return AngleAt(q);
    const double sin_d = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0)));
    const double cos_d = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0)));
    return {q, near.c * cos_d - near.s * sin_d, near.s * cos_d + near.c * sin_d};
  }
  Kinematics KinematicsAt(const Angle& angle) const {
    const double c = angle.c, s = angle.s;
    const double L = std::sqrt(a * a + b * b - 2.0 * a * b * c);
    const double xp = a * b * s / L;
    const double x = L - L0;
    return {L, xp, (a * b * c - xp * xp) / L, x, Vh1 + A1 * x, Vh2 - A2 * x};
  }

  /// The bracket of (5) and (26): Q_L = U * ValveFlowGain(...), m^2/(s V).
  /// The branch of dp is chosen by the sign of the command (or of the wanted flow).
  double ValveFlowGain(const Kinematics& k, double p1, double p2, double ps_meas, bool positive) const;
};

}  // namespace hydroarc
