#pragma once
// Every number of the emulated plant, with its unit, meaning, source and admissible range.
// `hydroarc config` prints these (TOML), `hydroarc config --markdown` prints the table of
// plant/README.md, and `--config FILE` overrides any subset. All pressures are absolute, Pa.

#include <cstdint>
#include <numbers>
#include <string>

#include "hydroarc/plant/param.hpp"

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
      "chosen: 0.012 L/min at 10 bar, a worn but serviceable seal", 0, 1e-9});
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

/// Oil and supply. The effective bulk modulus falls smoothly to zero towards zero absolute
/// pressure, beta(p) = beta0 (1 - exp(-p / p_knee)): released air makes the oil soft, so a
/// chamber cannot be pumped below vacuum (cavitation is modelled, not integrated through).
struct FluidParams {
  double bulk_modulus_Pa = 1.4e9;
  double cavitation_knee_Pa = 2e5;
  double supply_pressure_Pa = 10.0e6;
  double tank_pressure_Pa = 0.3e6;

  template <class V> void visit(V& v) {
    v("bulk_modulus_Pa", bulk_modulus_Pa, {"Pa", "effective bulk modulus beta0 (oil + hoses) at high pressure",
      "chosen: mineral oil 1.6-1.8 GPa softened by hoses; the controller assumes 1.5 GPa (paper)", 1e8, 3e9});
    v("cavitation_knee_Pa", cavitation_knee_Pa, {"Pa", "pressure scale of the air-release softening",
      "chosen: beta within 1% of beta0 above 1 MPa", 1e3, 5e6});
    v("supply_pressure_Pa", supply_pressure_Pa, {"Pa", "supply pressure ps (absolute)",
      "chosen: 100 bar, a small power unit", 1e6, 4e7});
    v("tank_pressure_Pa", tank_pressure_Pa, {"Pa", "return pressure pr (absolute)",
      "chosen: 2 bar gauge of return-line back pressure", 1e4, 5e6});
  }
};

/// Four-way proportional valve, zero-lapped, four control edges P-A, A-T, P-B, B-T.
/// Q_edge = k_edge * kv * opening * g(dp), g(dp) = dp / (dp^2 + dp_t^2)^(1/4): the orifice law
/// sign(dp) sqrt|dp| away from dp = 0, with finite slope 1/sqrt(dp_t) through it.
struct ValveParams {
  double rated_flow_m3_s = 12.0 / 60000.0;
  double rated_dp_Pa = 35e5;
  double natural_frequency_Hz = 80.0;
  double damping_ratio = 0.8;
  double command_limit_V = 10.0;
  double gain_PA = 1.00;
  double gain_AT = 1.03;
  double gain_PB = 0.97;
  double gain_BT = 1.01;
  double null_leak_opening = 0.002;
  double transition_dp_Pa = 0.5e5;
  int dac_bits = 16;

  template <class V> void visit(V& v) {
    v("rated_flow_m3_s", rated_flow_m3_s, {"m^3/s", "flow per edge at full opening and rated_dp",
      "4WRPEH6 nominal flow 12 L/min (range 4...40 L/min); sine peak needs ~25% opening", 1e-6, 1e-2});
    v("rated_dp_Pa", rated_dp_Pa, {"Pa", "pressure drop per edge of the rated flow", "4WRPEH6 data: 35 bar per edge", 1e4, 1e7});
    v("natural_frequency_Hz", natural_frequency_Hz, {"Hz", "spool 2nd-order natural frequency",
      "chosen: order of the 4WRPEH6 class (-3 dB near 100 Hz at small signal, 0-100% step ~10 ms)", 1, 1000});
    v("damping_ratio", damping_ratio, {"-", "spool damping ratio", "chosen: well damped position loop of the on-board electronics", 0.05, 5});
    v("command_limit_V", command_limit_V, {"V", "command saturation +-U_max", "usual +-10 V of the on-board electronics (EQUATIONS.md)", 0.1, 100});
    v("gain_PA", gain_PA, {"-", "relative gain of edge P-A", "chosen: +-3% edge mismatch of a series valve", 0.5, 1.5});
    v("gain_AT", gain_AT, {"-", "relative gain of edge A-T", "chosen", 0.5, 1.5});
    v("gain_PB", gain_PB, {"-", "relative gain of edge P-B", "chosen", 0.5, 1.5});
    v("gain_BT", gain_BT, {"-", "relative gain of edge B-T", "chosen", 0.5, 1.5});
    v("null_leak_opening", null_leak_opening, {"-", "equivalent opening of each edge at null (leakage)",
      "chosen: ~0.03 L/min per edge at 50 bar, a zero-lapped spool", 0, 0.05});
    v("transition_dp_Pa", transition_dp_Pa, {"Pa", "width dp_t of the smooth orifice transition at dp = 0",
      "chosen: laminar region of a few tenths of a bar", 1e2, 1e6});
    v("dac_bits", dac_bits, {"bit", "resolution of the command D/A over +-U_max", "paper: 16-bit D/A board", 4, 24});
  }
};

/// Friction of the swing joint (bearing + seals, referred to the joint). The Coulomb level
/// comes from the posture (PostureParams); the rest is the same in both postures.
/// "lugre": the LuGre model, with pre-sliding (bristle) compliance and Stribeck breakaway;
/// "static": the regularised static curve (F_c + (F_s - F_c) exp(-(v/v_s)^2)) tanh(v/v_reg)
/// + sigma2 v, the structure the paper's controller and identification assume.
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
    v("stiction_ratio", stiction_ratio, {"-", "breakaway over Coulomb torque F_s/F_c", "chosen: typical seals 1.2-1.5", 1, 5});
    v("stribeck_velocity_rad_s", stribeck_velocity_rad_s, {"rad/s", "Stribeck velocity v_s", "chosen: ~3% of v_max", 1e-5, 1});
    v("bristle_stiffness_Nm_rad", bristle_stiffness_Nm_rad, {"N m/rad", "LuGre sigma0",
      "chosen: pre-sliding F_c/sigma0 = 3e-4 rad (16 um at the rod, typical of seals)", 1e2, 1e8});
    v("bristle_damping_Nms_rad", bristle_damping_Nms_rad, {"N m s/rad", "LuGre sigma1 at standstill",
      "chosen: damping ratio ~0.5 of the bristle mode, sqrt(sigma0 J) = 155", 0, 1e6});
    v("bristle_damping_velocity_rad_s", bristle_damping_velocity_rad_s, {"rad/s",
      "sigma1 decays as exp(-(v/v_d)^2) so it damps pre-sliding only", "chosen (Olsson et al. 1998)", 1e-6, 10});
  }
};

/// The other links of the arm, seen by the swing joint, as rigid bodies at fixed joint angles.
/// Boom (uniform rod, pivot at boom_pivot_radius from the axis, elevation boom_angle), arm
/// (uniform rod, angle relative to the boom) and a tool point mass at the arm's tip.
/// From them: the moment of inertia J about the swing axis, the first moment S = sum m r
/// (horizontal), the tilting moment g S on the swing bearing, the Coulomb torque it adds,
/// and the gravity torque of a slightly tilted axis.
struct LinkParams {
  double turret_inertia_kgm2 = 0.167;
  double boom_mass_kg = 1.6;
  double boom_length_m = 0.40;
  double boom_pivot_radius_m = 0.05;
  double arm_mass_kg = 0.9;
  double arm_length_m = 0.35;
  double tool_mass_kg = 0.25;
  double base_coulomb_Nm = 7.98;
  double bearing_friction_coefficient = 0.12;
  double bearing_journal_radius_m = 0.03;
  double bearing_spacing_m = 0.08;
  double axis_tilt_rad = 0.0;
  double axis_tilt_direction_rad = 0.0;

  template <class V> void visit(V& v) {
    v("turret_inertia_kgm2", turret_inertia_kgm2, {"kg m^2", "turret + boom cylinder about the swing axis",
      "chosen so that Posture B totals the paper's J = 0.8", 0, 1e3});
    v("boom_mass_kg", boom_mass_kg, {"kg", "boom mass (uniform rod)", "chosen: lab-scale arm matching J = 0.8", 0, 1e4});
    v("boom_length_m", boom_length_m, {"m", "boom length", "chosen", 0, 20});
    v("boom_pivot_radius_m", boom_pivot_radius_m, {"m", "boom pivot distance from the swing axis", "chosen", 0, 5});
    v("arm_mass_kg", arm_mass_kg, {"kg", "arm mass (uniform rod)", "chosen", 0, 1e4});
    v("arm_length_m", arm_length_m, {"m", "arm length", "chosen", 0, 20});
    v("tool_mass_kg", tool_mass_kg, {"kg", "wrist + tool point mass at the arm tip", "chosen", 0, 1e4});
    v("base_coulomb_Nm", base_coulomb_Nm, {"N m", "Coulomb torque of seals and unloaded bearing",
      "chosen so that Posture B totals the paper's f = 9", 0, 1e4});
    v("bearing_friction_coefficient", bearing_friction_coefficient, {"-",
      "plain-bearing friction coefficient: tilting moment M gives radial loads M/h on two journals",
      "chosen: bronze bushing, boundary lubrication 0.08-0.15", 0, 1});
    v("bearing_journal_radius_m", bearing_journal_radius_m, {"m", "journal radius r_j", "chosen", 1e-3, 1});
    v("bearing_spacing_m", bearing_spacing_m, {"m", "spacing h of the two journal bearings", "chosen", 1e-3, 5});
    v("axis_tilt_rad", axis_tilt_rad, {"rad", "tilt of the swing axis from vertical",
      "chosen: 0 (levelled base); a tilt adds a gravity torque -g sin(tilt) S sin(q + theta_cm - psi)", 0, 0.5});
    v("axis_tilt_direction_rad", axis_tilt_direction_rad, {"rad", "azimuth psi of the tilt", "chosen", -7, 7});
  }
};

/// A posture: the fixed angles of the other joints while the swing joint moves.
struct PostureParams {
  double boom_angle_rad = 0.0;  ///< boom elevation above horizontal
  double arm_angle_rad = 0.0;   ///< arm angle relative to the boom

  template <class V> void visit(V& v) {
    v("boom_angle_rad", boom_angle_rad, {"rad", "boom elevation above horizontal", "chosen (Figure 3 of the paper)", -3.2, 3.2});
    v("arm_angle_rad", arm_angle_rad, {"rad", "arm angle relative to the boom", "chosen (Figure 3 of the paper)", -3.2, 3.2});
  }
};

/// An optional external torque on the joint, d(t) = bias + step * [t >= t_step] +
/// amplitude sin(2 pi f t), N m, positive in the direction of positive q.
struct DisturbanceParams {
  double bias_Nm = 0.0;
  double step_Nm = 0.0;
  double step_time_s = 0.0;
  double sine_amplitude_Nm = 0.0;
  double sine_frequency_Hz = 0.0;

  template <class V> void visit(V& v) {
    v("bias_Nm", bias_Nm, {"N m", "constant external torque", "default: none", -1e4, 1e4});
    v("step_Nm", step_Nm, {"N m", "step of external torque", "default: none", -1e4, 1e4});
    v("step_time_s", step_time_s, {"s", "time of the step", "default", 0, 1e6});
    v("sine_amplitude_Nm", sine_amplitude_Nm, {"N m", "amplitude of a sinusoidal torque", "default: none", 0, 1e4});
    v("sine_frequency_Hz", sine_frequency_Hz, {"Hz", "frequency of the sinusoidal torque", "default", 0, 500});
  }
};

/// What the controller can measure. Angle: 16-bit encoder counts plus white noise below
/// one count; pressures: 16-bit over [0, range] plus white noise.
struct SensorParams {
  double angle_resolution_rad = 2 * std::numbers::pi / 65536.0;
  double angle_noise_rad = 2e-5;
  double pressure_range_Pa = 25e6;
  int pressure_bits = 16;
  double pressure_noise_Pa = 5e3;
  int seed = 1;

  template <class V> void visit(V& v) {
    v("angle_resolution_rad", angle_resolution_rad, {"rad", "angle quantisation step", "paper: 16-bit, 2 pi / 2^16 = 9.59e-5", 0, 0.1});
    v("angle_noise_rad", angle_noise_rad, {"rad", "angle noise (std. dev.) before quantisation", "chosen: 0.2 count", 0, 0.1});
    v("pressure_range_Pa", pressure_range_Pa, {"Pa", "pressure transducer full scale",
      "chosen: 250 bar (GEFRAN KS range); the paper's '1.5 Pa' would be a 1 bar range, implausible", 1e5, 1e9});
    v("pressure_bits", pressure_bits, {"bit", "pressure A/D resolution", "paper: 16-bit A/D", 4, 24});
    v("pressure_noise_Pa", pressure_noise_Pa, {"Pa", "pressure noise (std. dev.)", "chosen: 0.02% of full scale", 0, 1e6});
    v("seed", seed, {"-", "seed of the sensor-noise generator (a run's noise is fixed by it)", "default", 0, 2147483647});
  }
};

/// The sampled loop and its integration. The RK4 step is the shorter of period/substeps
/// (accuracy) and stiff_step_limit / λ, where λ bounds the fastest stiff rate the plant can
/// reach within the period (the orifices' laminar region near Δp = 0; the bristles' own
/// rate is integrated exactly), so the step shortens itself only where the plant is stiff
/// (plant/README.md).
struct SamplingParams {
  double period_s = 1e-3;
  int substeps = 1;
  double stiff_step_limit = 1.5;
  int max_substeps = 200;
  double delay_s = 2e-4;

  template <class V> void visit(V& v) {
    v("period_s", period_s, {"s", "control period (zero-order hold)", "paper: 1 kHz", 1e-5, 0.1});
    v("substeps", substeps, {"-", "least RK4 steps per period (accuracy)", "measured: see plant/README.md", 1, 1000});
    v("stiff_step_limit", stiff_step_limit, {"-", "largest λh allowed on the stiff terms (RK4 is stable to 2.8)",
      "chosen: about half of RK4's limit", 0.05, 2.5});
    v("max_substeps", max_substeps, {"-", "cap on sub-steps per period", "chosen: far above any need seen", 1, 100000});
    v("delay_s", delay_s, {"s", "input-to-output delay of the controller (A/D + compute), < period",
      "chosen: a cRIO-class loop", 0, 0.1});
  }
};

struct PlantParams {
  MountingParams mounting;
  CylinderParams cylinder;
  LineParams lines;
  FluidParams fluid;
  ValveParams valve;
  FrictionParams friction;
  LinkParams links;
  PostureParams posture_a{1.25, -2.3};  // boom raised, arm folded back: compact
  PostureParams posture_b{0.15, -0.15};  // boom and arm nearly horizontal: extended
  DisturbanceParams disturbance;
  SensorParams sensors;
  SamplingParams sampling;

  template <class V> void visit(V& v) {
    v.section("mounting", mounting);
    v.section("cylinder", cylinder);
    v.section("lines", lines);
    v.section("fluid", fluid);
    v.section("valve", valve);
    v.section("friction", friction);
    v.section("links", links);
    v.section("posture_a", posture_a);
    v.section("posture_b", posture_b);
    v.section("disturbance", disturbance);
    v.section("sensors", sensors);
    v.section("sampling", sampling);
  }
};

/// Relations between fields that the per-field ranges cannot express. Returns an empty
/// string when the set is consistent, else "key: reason".
std::string CheckConsistency(const PlantParams& p);

}  // namespace hydroarc
