#include <cmath>
#include <fmt/format.h>

#include "hydroarc/plant/actuator_model.hpp"
#include "hydroarc/plant/params.hpp"

namespace hydroarc {

std::string CheckConsistency(const PlantParams& p) {
  if (p.cylinder.rod_m >= p.cylinder.bore_m)
    return fmt::format("cylinder.rod_m: rod ({} m) must be narrower than the bore ({} m)",
                       p.cylinder.rod_m, p.cylinder.bore_m);
  if (p.cylinder.x_at_zero_m > p.cylinder.stroke_m)
    return fmt::format("cylinder.x_at_zero_m: {} m lies beyond the stroke ({} m)",
                       p.cylinder.x_at_zero_m, p.cylinder.stroke_m);
  if (p.lines.length_a_m * p.lines.hose_diameter_m <= 0)
    return "lines.length_a_m: the head-side dead volume must be > 0 (V1 = 0 at the retracted end)";
  if (p.fluid.tank_pressure_Pa >= p.fluid.supply_pressure_Pa)
    return "fluid.tank_pressure_Pa: return pressure must be below the supply pressure";
  if (p.fluid.supply_pressure_Pa > p.sensors.pressure_range_Pa)
    return "sensors.pressure_range_Pa: the supply pressure is beyond the transducer range";
  if (p.sampling.delay_s >= p.sampling.period_s)
    return "sampling.delay_s: the delay must be shorter than the period";
  if (p.friction.model != "lugre" && p.friction.model != "static")
    return fmt::format("friction.model: '{}' is not \"lugre\" or \"static\"", p.friction.model);
  if (p.sensors.normal_generator != "ziggurat" && p.sensors.normal_generator != "polar")
    return fmt::format("sensors.normal_generator: '{}' is not \"ziggurat\" or \"polar\"", p.sensors.normal_generator);
  if (p.profile != "rig" && p.profile != "ideal")
    return fmt::format("profile: '{}' is not {}", p.profile, kProfiles);
  if (p.supply.enabled) {
    const double crack = p.fluid.supply_pressure_Pa - p.supply.relief_override_Pa;
    if (!(crack > p.fluid.tank_pressure_Pa))
      return fmt::format("supply.relief_override_Pa: {} Pa leaves the relief cracking at {} Pa, at or below the return pressure",
                         p.supply.relief_override_Pa, crack);
    if (p.supply.accumulator_volume_m3 > 0 && !(p.supply.precharge_Pa < crack))
      return fmt::format("supply.precharge_Pa: the accumulator's precharge ({} Pa) must lie below the relief's cracking "
                         "pressure ({} Pa = fluid.supply_pressure_Pa - supply.relief_override_Pa), else it never takes oil",
                         p.supply.precharge_Pa, crack);
  }
  const ActuatorModel m = ActuatorModel::FromParams(p);
  if (!(m.L0 > 0))
    return "cylinder.x_at_zero_m: the retracted cylinder length would be <= 0 for this mounting";
  // The added effects' own rules, as the built-in effects', when they are on.
  for (const AddedEffect* e : AddedEffects()) {
    const EffectTable* table = p.added.Find(e->key);
    if (!table || !table->Enabled() || !e->check) continue;
    if (std::string reason = e->check(*table); !reason.empty()) return e->key + "." + reason;
  }
  return {};
}

}  // namespace hydroarc
