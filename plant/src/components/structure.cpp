#include "hydroarc/plant/components/structure.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hydroarc {

namespace {
constexpr double kGravity = 9.81;  // m/s^2

// ∫ |tip − p(s)|² ds along a straight segment from `p0` (m, in the arm's vertical plane) in
// the unit direction (ux, uy) over `length` (m), m³: ∫0^L |D0 − s u|² ds with D0 = tip − p0.
double SegmentMoment(double tip_x, double tip_y, double p0_x, double p0_y, double ux, double uy, double length) {
  const double dx = tip_x - p0_x, dy = tip_y - p0_y;
  return length * (dx * dx + dy * dy) - length * length * (dx * ux + dy * uy) + length * length * length / 3.0;
}
}  // namespace

PostureLoad ComputePostureLoad(const LinkParams& l, const PostureParams& p, const FlexibilityParams& flex) {
  // Horizontal radii from the swing axis; each rod adds its own m L^2 cos^2 / 12 about its
  // centre (a slender rod seen from above has its horizontal projection as length).
  const double cb = std::cos(p.boom_angle_rad);
  const double ca = std::cos(p.boom_angle_rad + p.arm_angle_rad);
  const double r_boom = l.boom_pivot_radius_m + 0.5 * l.boom_length_m * cb;
  const double r_elbow = l.boom_pivot_radius_m + l.boom_length_m * cb;
  const double r_arm = r_elbow + 0.5 * l.arm_length_m * ca;
  const double r_tool = r_elbow + l.arm_length_m * ca;

  PostureLoad load;
  load.inertia_kgm2 = l.turret_inertia_kgm2 +
                      l.boom_mass_kg * (r_boom * r_boom + l.boom_length_m * l.boom_length_m * cb * cb / 12) +
                      l.arm_mass_kg * (r_arm * r_arm + l.arm_length_m * l.arm_length_m * ca * ca / 12) +
                      l.tool_mass_kg * r_tool * r_tool;
  // The mode's split (Rayleigh): a uniform cantilever's first mode moves like 33/140 of its
  // mass at the tip, so J2 = m_tool R² + (33/140)(m_boom + m_arm) R² swings on the spring and
  // the rest of J, the turret and the links' inner parts, turns with the rod eye.
  load.reach_m = std::abs(r_tool);
  const double R2 = load.reach_m * load.reach_m;
  const double links = load.inertia_kgm2 - l.turret_inertia_kgm2;
  load.link_inertia_kgm2 = std::min(links, l.tool_mass_kg * R2 + 33.0 / 140.0 * (l.boom_mass_kg + l.arm_mass_kg) * R2);
  load.turret_inertia_kgm2 = load.inertia_kgm2 - load.link_inertia_kgm2;
  load.first_moment_kgm = l.boom_mass_kg * r_boom + l.arm_mass_kg * r_arm + l.tool_mass_kg * r_tool;
  load.tilting_moment_Nm = kGravity * load.first_moment_kgm;
  // Two journal bearings h apart carry the tilting moment as radial loads M/h each; each
  // contributes mu (M/h) r_j of friction torque.
  load.coulomb_Nm = l.base_coulomb_Nm + 2.0 * l.bearing_friction_coefficient *
                                            std::abs(load.tilting_moment_Nm) / l.bearing_spacing_m *
                                            l.bearing_journal_radius_m;
  // The links' compliance to a sideways force F at the tool (unit-load method): a force
  // across the arm's vertical plane loads every section with the moment F |tip − p(s)| (in
  // bending or, where the chain is folded, in torsion; GJ taken as EI), so the tool deflects
  // F ∫ |tip − p|² ds / EI; a torque T about the axis is F = T/R there and turns the tool by
  // δ/R: angle compliance ∫ |tip − p|² ds / (EI R²).
  const double sb = std::sin(p.boom_angle_rad), sa = std::sin(p.boom_angle_rad + p.arm_angle_rad);
  const double elbow_x = l.boom_length_m * cb, elbow_y = l.boom_length_m * sb;
  const double tip_x = elbow_x + l.arm_length_m * ca, tip_y = elbow_y + l.arm_length_m * sa;
  const double moment = SegmentMoment(tip_x, tip_y, 0.0, 0.0, cb, sb, l.boom_length_m) +
                        SegmentMoment(tip_x, tip_y, elbow_x, elbow_y, ca, sa, l.arm_length_m);
  const double bending = R2 > 0 ? moment / (flex.bending_stiffness_Nm2 * R2) : 0.0;
  load.torsion_Nm_rad = 1.0 / (1.0 / flex.foot_stiffness_Nm_rad + bending);
  const double J1 = load.turret_inertia_kgm2, J2 = load.link_inertia_kgm2;
  load.torsion_damping_Nms_rad =
      J2 > 0 ? 2.0 * flex.damping_ratio * std::sqrt(load.torsion_Nm_rad * J1 * J2 / (J1 + J2)) : 0.0;
  return load;
}

Modes StructuralModes(const PostureLoad& load, double kg, bool flexible) {
  const double two_pi = 2 * std::numbers::pi;
  if (!flexible || load.link_inertia_kgm2 <= 0) return {std::sqrt(kg / load.inertia_kgm2) / two_pi, 0.0};
  // det(K − ω² M) = 0 with M = diag(J1, J2), K = [[kg + k, −k], [−k, k]]:
  // J1 J2 ω⁴ − (J1 k + J2 (kg + k)) ω² + kg k = 0.
  const double J1 = load.turret_inertia_kgm2, J2 = load.link_inertia_kgm2, k = load.torsion_Nm_rad;
  const double a = J1 * J2, b = J1 * k + J2 * (kg + k), c = kg * k;
  const double disc = std::sqrt(b * b - 4 * a * c);
  const double w_lo2 = 2 * c / (b + disc), w_hi2 = (b + disc) / (2 * a);  // stable forms
  return {std::sqrt(w_lo2) / two_pi, std::sqrt(w_hi2) / two_pi};
}

}  // namespace hydroarc
