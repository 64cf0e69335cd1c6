#pragma once
// The structure the swing joint moves: the turret and the other links (boom, arm, tool) at
// the posture's fixed angles, the swing bearing, the links' flexibility and the hoses that
// cross the joint.
//
//   rigid:     J q̈ = x'(F_L + F_stop) − T_f − T_hose + T_a + T_g + d
//   flexible:  J1 q̈ = x'(F_L + F_stop) − T_f − T_hose + T_a − T_s,   J2 q̈2 = T_s + T_g + d,
//              T_s = k (q − q2) + c (q̇ − q̇2)           (two-mass model; the encoder reads q)
//   hoses:     T_hose = k_h (q − q_h)                    (a spring about the hoses' neutral angle)
//   added:     T_a, the added effects' torques (added_effect.hpp), if any
//
// J2 is what swings on the spring (Rayleigh's lumping of the links: the tool and 33/140 of the
// boom's and arm's mass at the reach R), J1 = J − J2 turns with the rod eye; k is the foot's
// torsional stiffness in series with the links' own compliance to a sideways force at the
// tool, by the unit-load method along the boom and the arm, C = ∫ |tip − p(s)|² ds / (EI R²)
// in angle. c gives the structure its damping ratio. Not stiff at a 1 ms step (the coupled
// modes stay below 150 Hz, ωh < 0.95): no part in the stiffness bound but the damper's c/J1;
// accuracy is in plant/README.md.

#include "hydroarc/common/param.hpp"

namespace hydroarc {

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
      "chosen so that Posture B totals the paper's J = 0.8", kPositive, 1e3});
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
      "chosen: 0 (levelled base); a tilt adds a gravity torque -g sin(tilt) S sin(q - psi) on the links", 0, 0.5});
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

/// The links as a second inertia on a torsional spring-damper. Off: one rigid body.
struct FlexibilityParams {
  bool enabled = true;
  double foot_stiffness_Nm_rad = 5.0e4;
  double bending_stiffness_Nm2 = 2.8e3;
  double damping_ratio = 0.03;

  template <class V> void visit(V& v) {
    v("enabled", enabled, {"-", "flexible links: a two-mass model (off: one rigid body)", "rig profile: on; ideal: off", 0, 1});
    v("foot_stiffness_Nm_rad", foot_stiffness_Nm_rad, {"N m/rad", "torsional stiffness of the boom foot, pins and turret about the swing axis",
      "chosen: 5e4 (lab arms 1e4-1e5; with the links: first mode 21 Hz in Posture B, see plant/README.md)", kPositive, 1e9});
    v("bending_stiffness_Nm2", bending_stiffness_Nm2, {"N m^2", "lateral bending stiffness EI of the boom and arm (torsion taken as GJ = EI)",
      "chosen: 2.8e3, a first mode of 21 Hz in Posture B (aluminium tube 40x40x2 mm: 5.1e3; 30x30x2 mm: 2.0e3; range 3e2-3e4)", kPositive, 1e9});
    v("damping_ratio", damping_ratio, {"-", "damping ratio of the structural mode",
      "chosen: 3% (bolted steel/aluminium structures 1-5%)", 0, 1});
  }
};

/// Hoses across the swing joint, a spring about their neutral angle. Off: no hose torque.
struct HoseParams {
  bool enabled = true;
  double stiffness_Nm_rad = 4.0;
  double neutral_angle_rad = 0.3;

  template <class V> void visit(V& v) {
    v("enabled", enabled, {"-", "the hoses' torque on the joint, a position-dependent load no controller models",
      "rig profile: on; ideal: off", 0, 1});
    v("stiffness_Nm_rad", stiffness_Nm_rad, {"N m/rad", "bending stiffness of the hose loop, referred to the joint",
      "chosen: 4 N m/rad (a DN8 loop bent over +-0.7 rad: 1-10 N m/rad)", kPositive, 1e4});
    v("neutral_angle_rad", neutral_angle_rad, {"rad", "joint angle at which the hoses pull nothing",
      "chosen: 0.3 rad (hoses routed for a parked arm, not for mid stroke)", -3.2, 3.2});
  }
};

/// The swing joint's load in one posture, from LinkParams, PostureParams and FlexibilityParams.
struct PostureLoad {
  double inertia_kgm2 = 0;       ///< J about the swing axis (turret + links)
  double turret_inertia_kgm2 = 0;///< J1 = J − J2: what turns with the rod eye
  double link_inertia_kgm2 = 0;  ///< J2: the links' share that swings on the structure's spring
  double first_moment_kgm = 0;   ///< S = sum m_i r_i, horizontal radii
  double tilting_moment_Nm = 0;  ///< g S, carried by the swing bearing
  double coulomb_Nm = 0;         ///< Coulomb friction torque F_c (seals + loaded bearing)
  double reach_m = 0;            ///< R: horizontal radius of the tool
  double torsion_Nm_rad = 0;     ///< k = 1 / (1/k_foot + ∫|tip − p(s)|² ds / (EI R²)): foot and links in series (plant/README.md)
  double torsion_damping_Nms_rad = 0;  ///< c = 2 ζ √(k J1 J2 / (J1 + J2)): ζ of the free-free mode, not of the grounded first mode
};

PostureLoad ComputePostureLoad(const LinkParams& links, const PostureParams& posture,
                               const FlexibilityParams& flex = {});

/// The two modes (Hz, lower first) of the undamped linear two-mass system whose joint side
/// is held to ground by `ground_stiffness_Nm_rad` (the oil column and the seals' pre-sliding
/// at rest) and coupled to the links by the structure's k. Rigid links: {single mode, 0}.
struct Modes {
  double first_Hz = 0, second_Hz = 0;
};
Modes StructuralModes(const PostureLoad& load, double ground_stiffness_Nm_rad, bool flexible);

}  // namespace hydroarc
