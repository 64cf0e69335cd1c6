#pragma once
// Every number of the emulated plant, with its unit, meaning, source and admissible range.
// Each component's parameters live beside its physics in components/*.hpp; this file adds
// the disturbance, the sampling and the whole PlantParams with its profiles.
// `hydroarc config` prints these (TOML), `hydroarc config --markdown` prints the table of
// plant/README.md, and `--config FILE` overrides any subset. All pressures are absolute, Pa.

#include <cstdint>
#include <numbers>
#include <string>

#include "hydroarc/plant/added_effect.hpp"
#include "hydroarc/plant/components/cylinder.hpp"
#include "hydroarc/plant/components/friction.hpp"
#include "hydroarc/plant/components/structure.hpp"
#include "hydroarc/plant/components/supply.hpp"
#include "hydroarc/plant/components/valve.hpp"
#include "hydroarc/common/param.hpp"
#include "hydroarc/plant/sensor_params.hpp"

namespace hydroarc {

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

/// Profiles: "rig" (the default: every effect a real arm adds, on) and "ideal" (those
/// effects off: the plant of the first study). A profile sets the `enabled` switches; a
/// config may then change any of them.
inline constexpr const char* kProfiles = "\"rig\" or \"ideal\"";

struct PlantParams {
  std::string profile = "rig";
  MountingParams mounting;
  CylinderParams cylinder;
  LineParams lines;
  FluidParams fluid;
  ValveParams valve;
  FrictionParams friction;
  FrictionMemoryParams friction_memory;
  SpoolImperfectionParams valve_imperfections;
  SupplyParams supply;
  LinkParams links;
  FlexibilityParams flexibility;
  HoseParams hoses;
  PostureParams posture_a{1.25, -2.3};  // boom raised, arm folded back: compact
  PostureParams posture_b{0.15, -0.15};  // boom and arm nearly horizontal: extended
  DisturbanceParams disturbance;
  SensorParams sensors;
  SamplingParams sampling;
  AddedEffectTables added;  ///< the registered effects' tables (added_effect.hpp), [plant.KEY] each

  template <class V> void visit(V& v) {
    v("profile", profile, {"-", "preset of the effects' switches: \"rig\" (all on) or \"ideal\" (all off)",
      "chosen: rig (plant/README.md, calibration)", 0, 0});
    v.section("mounting", mounting);
    v.section("cylinder", cylinder);
    v.section("lines", lines);
    v.section("fluid", fluid);
    v.section("valve", valve);
    v.section("valve_imperfections", valve_imperfections);
    v.section("supply", supply);
    v.section("friction", friction);
    v.section("friction_memory", friction_memory);
    v.section("links", links);
    v.section("flexibility", flexibility);
    v.section("hoses", hoses);
    v.section("posture_a", posture_a);
    v.section("posture_b", posture_b);
    v.section("disturbance", disturbance);
    v.section("sensors", sensors);
    v.section("sampling", sampling);
    added.visit(v);
  }
};

/// Sets the effects' switches of `profile` ("rig" or "ideal"); false for an unknown name.
bool ApplyProfile(PlantParams& p, const std::string& profile);

/// Relations between fields that the per-field ranges cannot express. Returns an empty
/// string when the set is consistent, else "key: reason".
std::string CheckConsistency(const PlantParams& p);

}  // namespace hydroarc
