// The limit-cycle detector on closed loops whose answer is known: loops driven past their
// margin oscillate (and do not diverge, so "0 diverged" would hide them); the default study's
// gains on the nominal plant do not.
#include <gtest/gtest.h>

#include "hydroarc/bench/core/config_io.hpp"
#include "hydroarc/bench/core/identify.hpp"
#include "hydroarc/bench/core/runner.hpp"

namespace hydroarc {
namespace {

TEST(LimitCycles, NoneOnTheNominalPlantWithThePopulationTunedGains) {
  StudyConfig c;
  ApplyOverlay(c, std::string(HYDROARC_SOURCE_DIR) + "/bench/configs/population_tuned.toml");
  SeedControllers(c.controllers, {Identify(c, std::nullopt).theta0});
  for (const RunResult& r : RunStudy(c, ControllerNameList(), false)) {
    EXPECT_FALSE(r.divergence.diverged) << "Set " << r.set << ", " << r.controller;
    EXPECT_FALSE(r.oscillation.limit_cycle) << "Set " << r.set << ", " << r.controller << ": "
                                            << r.oscillation.frequency_Hz << " Hz, " << r.oscillation.amplitude_rad << " rad";
  }
}

TEST(LimitCycles, APidPastItsGainMarginRingsTheExtendedArmsModeWithoutDiverging) {
  // Kp1 = 300 V/rad, four times the one-plant tuning's: Posture B's first structural mode
  // (21 Hz at rest) is driven into a sustained cycle; Posture A, stiffer, holds.
  StudyConfig c;
  c.controllers.Get<PidParams>("pid").kp_V_rad = 300;
  for (int set : {2, 4}) {
    const RunResult r = RunClosedLoop(c, set, "pid", false);
    EXPECT_FALSE(r.divergence.diverged) << "Set " << set;
    EXPECT_TRUE(r.oscillation.limit_cycle) << "Set " << set;
    EXPECT_GT(r.oscillation.frequency_Hz, 12.0) << "Set " << set;
    EXPECT_LT(r.oscillation.frequency_Hz, 30.0) << "Set " << set;
    EXPECT_GT(r.oscillation.amplitude_rad, 5e-3) << "Set " << set;
  }
  EXPECT_FALSE(RunClosedLoop(c, 1, "pid", false).oscillation.limit_cycle);
}

TEST(LimitCycles, TheRigsOnePlantArcOnTheRigidPlantCyclesInPostureB) {
  // The one-plant gains (160, 250, 30) were tuned on the rig, whose flexible links and valve
  // imperfections damp the loop; on the ideal plant the oil column's mode (~80 Hz) cycles.
  StudyConfig c;
  ASSERT_TRUE(ApplyProfile(c.plant, "ideal"));
  const RunResult b = RunClosedLoop(c, 2, "arc", false);
  EXPECT_FALSE(b.divergence.diverged);
  EXPECT_TRUE(b.oscillation.limit_cycle);
  EXPECT_GT(b.oscillation.frequency_Hz, 60.0);
  EXPECT_LT(b.oscillation.frequency_Hz, 110.0);
}

}  // namespace
}  // namespace hydroarc
