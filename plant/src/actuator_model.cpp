#include "hydroarc/plant/actuator_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace hydroarc {

ModelParams ModelOf(const PlantParams& p) {
  ModelParams m;
  m.base_arm_m = p.mounting.base_arm_m;
  m.link_arm_m = p.mounting.link_arm_m;
  m.angle_at_zero_rad = p.mounting.angle_at_zero_rad;
  m.bore_m = p.cylinder.bore_m;
  m.rod_m = p.cylinder.rod_m;
  m.stroke_m = p.cylinder.stroke_m;
  m.x_at_zero_m = p.cylinder.x_at_zero_m;
  m.hose_diameter_m = p.lines.hose_diameter_m;
  m.length_a_m = p.lines.length_a_m;
  m.length_b_m = p.lines.length_b_m;
  m.rated_flow_m3_s = p.valve.rated_flow_m3_s;
  m.rated_dp_Pa = p.valve.rated_dp_Pa;
  m.command_limit_V = p.valve.command_limit_V;
  m.bulk_modulus_Pa = p.fluid.bulk_modulus_Pa;
  m.supply_pressure_Pa = p.fluid.supply_pressure_Pa;
  m.tank_pressure_Pa = p.fluid.tank_pressure_Pa;
  m.valve_overlap = p.valve_imperfections.enabled ? p.valve_imperfections.overlap : 0.0;
  m.valve_natural_frequency_Hz = p.valve.natural_frequency_Hz;
  m.valve_damping_ratio = p.valve.damping_ratio;
  return m;
}

std::string CheckConsistency(const ModelParams& p) {
  if (p.rod_m >= p.bore_m) return "rod_m: the rod must be narrower than the bore";
  if (p.x_at_zero_m > p.stroke_m) return "x_at_zero_m: the travel at q = 0 lies beyond the stroke";
  if (p.length_a_m <= 0) return "length_a_m: the head-side dead volume must be > 0";
  if (p.tank_pressure_Pa >= p.supply_pressure_Pa) return "tank_pressure_Pa: return pressure must be below supply";
  if (p.valve_overlap_from != "data_sheet" && p.valve_overlap_from != "identification")
    return "valve_overlap_from: '" + p.valve_overlap_from + "' is neither \"data_sheet\" nor \"identification\"";
  // An identified overlap may be 0 (a spool without a dead band: the inverse is then the identity).
  if (p.dead_band_inverse && p.valve_overlap == 0 && p.valve_overlap_from == "data_sheet")
    return "dead_band_inverse: an inverse needs the valve's nominal overlap (valve_overlap is 0: nothing to undo)";
  if (!(ActuatorModel::FromModel(p).L0 > 0))
    return "x_at_zero_m: the retracted cylinder length would be <= 0 for this mounting";
  return {};
}

ActuatorModel ActuatorModel::FromModel(const ModelParams& p) {
  ActuatorModel m;
  m.a = p.base_arm_m;
  m.b = p.link_arm_m;
  m.phi0 = p.angle_at_zero_rad;
  m.L0 = 0.0;
  m.L0 = m.CylinderLength(0.0) - p.x_at_zero_m;
  m.stroke = p.stroke_m;
  const double pi = std::numbers::pi;
  m.A1 = pi / 4 * p.bore_m * p.bore_m;
  m.A2 = m.A1 - pi / 4 * p.rod_m * p.rod_m;
  const double Ap = pi / 4 * p.hose_diameter_m * p.hose_diameter_m;
  m.Vh1 = Ap * p.length_a_m;
  m.Vh2 = Ap * p.length_b_m + m.stroke * m.A2;
  m.kv = p.rated_flow_m3_s / (p.command_limit_V * std::sqrt(p.rated_dp_Pa));
  m.ps = p.supply_pressure_Pa;
  m.pr = p.tank_pressure_Pa;
  return m;
}

double ActuatorModel::ValveFlowGain(const Kinematics& k, double p1, double p2, double ps_meas,
                                    bool positive) const {
  // A negative drop (a chamber above supply, or below tank) has no flow to offer in the
  // wanted direction; clamp it to zero rather than take the root of a negative number.
  const double dp1 = std::max(positive ? ps_meas - p1 : p1 - pr, 0.0);
  const double dp2 = std::max(positive ? p2 - pr : ps_meas - p2, 0.0);
  return kv * (A1 / k.V1 * std::sqrt(dp1) + A2 / k.V2 * std::sqrt(dp2));
}

}  // namespace hydroarc
