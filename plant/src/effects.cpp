#include "hydroarc/plant/effects.hpp"

#include <array>

#include <fmt/format.h>

#include "hydroarc/plant/added_effect.hpp"
#include "hydroarc/plant/hydraulic_joint.hpp"
#include "hydroarc/plant/posture.hpp"

namespace hydroarc {

namespace {

template <auto Table> bool IsOn(const PlantParams& p) { return (p.*Table).enabled; }
template <auto Table> void SetOn(PlantParams& p, bool on) { (p.*Table).enabled = on; }

std::string Flexibility(const PlantParams& p) {
  if (!p.flexibility.enabled) return "rigid links";
  const PostureLoad a = LoadOf(p, Posture::A), b = LoadOf(p, Posture::B);
  const Modes ma = HydraulicJoint(p, Posture::A).ModesAtRest(0.0), mb = HydraulicJoint(p, Posture::B).ModesAtRest(0.0);
  return fmt::format("{:.1f} / {:.1f} (J2 = {:.3f} / {:.3f} kg m^2 of J on k = {:.3g} / {:.3g} N m/rad)", ma.first_Hz,
                     mb.first_Hz, a.link_inertia_kgm2, b.link_inertia_kgm2, a.torsion_Nm_rad, b.torsion_Nm_rad);
}

std::string ValveImperfections(const PlantParams& p) {
  const SpoolImperfectionParams& vi = p.valve_imperfections;
  if (!vi.enabled) return "off (ideal spool)";
  return fmt::format("{:.1f}% / {:.2f}% / {:.0f} ms / {:+.1f}%", 100 * vi.overlap, 100 * vi.hysteresis,
                     1e3 * vi.slew_time_s, 100 * vi.null_offset);
}

std::string Supply(const PlantParams& p) {
  const SupplyParams& sp = p.supply;
  if (!sp.enabled) return "off (constant ps)";
  return fmt::format("{:.1f} L/min / {:.1f} bar / {:.2f} L at {:.0f} bar", sp.pump_flow_m3_s * 60000,
                     sp.relief_override_Pa / 1e5, sp.accumulator_volume_m3 * 1e3, sp.precharge_Pa / 1e5);
}

std::string FrictionMemory(const PlantParams& p) {
  const FrictionMemoryParams& fm = p.friction_memory;
  if (!fm.enabled) return fmt::format("off (F_s = {:.2f} F_c always)", p.friction.stiction_ratio);
  return fmt::format("{:.2f} F_c / {:.2f} s / {:.1e} rad", fm.stiction_ratio, fm.ageing_time_s, fm.memory_distance_rad);
}

std::string Hoses(const PlantParams& p) {
  if (!p.hoses.enabled) return "off";
  return fmt::format("{:.1f} N m/rad about {:+.2f} rad", p.hoses.stiffness_Nm_rad, p.hoses.neutral_angle_rad);
}

// The entry of the effect whose parameters are PlantParams::*Table, visited as [plant.key]
// (test PlantEffects.EverySwitchOfThePlantIsListed checks that the two name one table).
template <auto Table>
PlantEffect Effect(std::string_view key, std::string_view name, std::string_view quantity, std::string_view unit,
                   std::string (*summary)(const PlantParams&), bool in_rig = true) {
  return {key, name, quantity, unit, &IsOn<Table>, &SetOn<Table>, in_rig, summary};
}

// Each entry of an added effect reads its own table of PlantParams::added.
PlantEffect Entry(const AddedEffect& a) {
  const std::string_view key = a.key;
  return {a.key, a.name, a.quantity, a.unit, [key](const PlantParams& p) { return p.added.At(key).Enabled(); },
          [key](PlantParams& p, bool on) { p.added.At(key).Enabled() = on; }, a.in_rig,
          [key, &a](const PlantParams& p) { return a.summary(p.added.At(key)); }};
}

// Built on first use: ApplyProfile may run during another file's static initialisation.
const std::array<PlantEffect, 5>& BuiltIn() {
  static const std::array<PlantEffect, 5> kBuiltIn{
      Effect<&PlantParams::flexibility>("flexibility", "flexible links",
          "first structural mode at rest, q = 0, A / B (the links on the foot and their bending; the joint held by oil "
          "and seals)", "Hz", &Flexibility),
      Effect<&PlantParams::valve_imperfections>("valve_imperfections", "spool overlap, hysteresis, slew limit and null offset",
          "spool overlap / hysteresis / 0-100% slew time / null offset", "", &ValveImperfections),
      Effect<&PlantParams::supply>("supply", "pump + relief + accumulator supply",
          "supply: pump / relief override / accumulator V0 at p0", "", &Supply),
      Effect<&PlantParams::friction_memory>("friction_memory", "friction memory",
          "friction memory: F_s after a long rest / ageing time / memory distance", "", &FrictionMemory),
      Effect<&PlantParams::hoses>("hoses", "hose torque", "hose torque: stiffness about the neutral angle", "", &Hoses),
  };
  return kBuiltIn;
}

}  // namespace

namespace detail {
// The tree's added effects (added_effect.hpp): a torque on the joint with a table of its own is
// one RegisterAddedEffect<ItsParams>(...) call here. None yet; tests/test_added_effect.cpp
// registers a toy one the same way from outside the tree.
void RegisterInTreeEffects() {}
}  // namespace detail

std::vector<PlantEffect> PlantEffects() {
  std::vector<PlantEffect> all(BuiltIn().begin(), BuiltIn().end());
  for (const AddedEffect* a : AddedEffects()) all.push_back(Entry(*a));
  return all;
}

}  // namespace hydroarc
