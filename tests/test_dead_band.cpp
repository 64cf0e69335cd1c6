// The dead-band inverse (controllers/dead_band.hpp): its formula at and across the edge, its
// inverse of the plant's own dead band, what the runner does with it for every law alike, and
// what a config that cannot work gets.
#include <cmath>
#include <filesystem>
#include <limits>

#include <fmt/format.h>

#include <gtest/gtest.h>

#include "hydroarc/bench/core/config_io.hpp"
#include "hydroarc/bench/core/runner.hpp"
#include "hydroarc/bench/core/study_config.hpp"
#include "hydroarc/bench/population/sweep.hpp"
#include "hydroarc/controllers/arc.hpp"
#include "hydroarc/controllers/dead_band.hpp"
#include "hydroarc/plant/components/valve.hpp"
#include "hydroarc/reports/sweep.hpp"

namespace hydroarc {
namespace {

TEST(DeadBandInverse, IsItsFormulaOddMonotoneAndFiniteWhereItsInputIs) {
  const DeadBandInverse d{0.01, 10.0, 0.02};
  for (double u : {-10.0, -1.0, -0.05, -0.02, -0.001, 0.0, 0.001, 0.02, 0.05, 1.0, 10.0}) {
    EXPECT_DOUBLE_EQ(d(u), 0.99 * u + 0.1 * std::tanh(u / 0.02)) << u;
    EXPECT_DOUBLE_EQ(d(-u), -d(u)) << u;  // both signs alike
  }
  EXPECT_EQ(d(0.0), 0.0);
  // The jump: across the edge (a few δ) the command has moved by o U_max.
  EXPECT_NEAR(d(0.1) - 0.99 * 0.1, 0.1, 1e-4);
  EXPECT_NEAR(d(-0.1) + 0.99 * 0.1, -0.1, 1e-4);
  // Full command stays full command (to tanh(500)), and the slope is positive everywhere.
  EXPECT_NEAR(d(10.0), 10.0, 1e-12);
  for (double u = -0.2; u < 0.2; u += 1e-4) EXPECT_LT(d(u), d(u + 1e-4)) << u;
  EXPECT_NEAR((d(1e-6) - d(-1e-6)) / 2e-6, 0.99 + 0.1 / 0.02, 1e-6);  // the gain about 0: (1 - o) + o U/δ
  // A NaN stays a NaN: the runner refuses a non-finite command, as without the inverse.
  EXPECT_TRUE(std::isnan(d(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_EQ(CheckConsistency(d), "");
  EXPECT_NE(CheckConsistency(DeadBandInverse{1.0, 10.0, 0.02}), "");
  EXPECT_NE(CheckConsistency(DeadBandInverse{-0.01, 10.0, 0.02}), "");
  EXPECT_NE(CheckConsistency(DeadBandInverse{0.01, 10.0, 0.0}), "");
}

TEST(DeadBandInverse, UndoesThePlantsDeadBandWhenItKnowsItsOverlap) {
  // The plant's valve (plant/components/valve.hpp) at rest on its command, spool at r = u/U:
  // beyond a few δ the law's u_c meters the opening |u_c| / U_max, as on a zero-lapped valve.
  ValveParams vp;
  vp.null_leak_opening = 0;
  vp.gain_PA = vp.gain_AT = vp.gain_PB = vp.gain_BT = 1.0;
  SpoolImperfectionParams sp;
  sp.overlap = 0.02;
  const Valve valve(vp, sp);
  const DeadBandInverse d{sp.overlap, vp.command_limit_V, 0.02};
  const double full = valve.Flows(1.0, 50e5, 50e5, 100e5, 1e5).pa;
  for (double u_c : {0.3, 1.0, 4.0, 9.0}) {
    const double opening = valve.Flows(d(u_c) / vp.command_limit_V, 50e5, 50e5, 100e5, 1e5).pa / full;
    EXPECT_NEAR(opening, u_c / vp.command_limit_V, 1e-9) << u_c;
  }
  EXPECT_EQ(valve.Flows(0.5 * sp.overlap, 50e5, 50e5, 100e5, 1e5).pa, 0.0);  // without it: inside the band, nothing
}

// The nominal plant's own overlap (0.5 %), read from the plant so that the cases below stay
// "3× the plant's" and "the plant's" whatever the default.
double PlantsOverlap() { return DefaultStudyConfig().plant.valve_imperfections.overlap; }

// The shipped gains with the inverse set to `nominal_overlap`, whatever the identification finds.
StudyConfig WithInverse(double nominal_overlap) {
  StudyConfig c = DefaultStudyConfig();
  c.model.dead_band_inverse = true;
  c.model.valve_overlap_from = "data_sheet";
  c.model.valve_overlap = nominal_overlap;
  return c;
}

TEST(DeadBandInverse, ActsOnEveryLawsCommandAndKeepsDrcArcWithZeroGamma) {
  const StudyConfig on = WithInverse(PlantsOverlap());
  for (const char* law : {"arc", "pid", "ffpid"}) {
    StudyConfig off = on;
    off.model.dead_band_inverse = false;
    const RunResult with = RunClosedLoop(on, 1, law, true), without = RunClosedLoop(off, 1, law, true);
    EXPECT_NE(with.metrics.mu_rad, without.metrics.mu_rad) << law;
    EXPECT_FALSE(with.divergence.diverged) << law;
  }
  StudyConfig zero = on;
  zero.controllers.Get<ArcParams>("arc").gamma.fill(0.0);
  const RunResult drc = RunClosedLoop(on, 3, "drc", true), arc0 = RunClosedLoop(zero, 3, "arc", true);
  ASSERT_EQ(drc.trace.size(), arc0.trace.size());
  for (std::size_t k = 0; k < drc.trace.size(); ++k) ASSERT_EQ(drc.trace[k].u_V, arc0.trace[k].u_V) << "sample " << k;
}

TEST(DeadBandInverse, ThreeTimesThePlantsOverlapOverCompensatesIntoALimitCycle) {
  // Built to fail: the inverse jumps 3 o U_max where the plant's dead band is o, so at rest each
  // sign change of the command throws the spool 2 o past the band's edge.
  // The same law with the inverse set to the plant's own overlap holds no cycle: the cycle is
  // the mismatch's. PID, with the shipped gains (tuned with the identified inverse): it cycles
  // in Set 2 at 18.6 Hz, M 6.7e-3 rad, as FF-PID and ADRC do; DRC, which cycled in two sets with
  // the gains tuned for the data sheet's inverse, holds (measured 2026-12-25).
  int cycling = 0, matched_cycling = 0;
  for (int set = 1; set <= kNumSets; ++set) {
    const RunResult r = RunClosedLoop(WithInverse(3 * PlantsOverlap()), set, "pid", false);
    cycling += r.oscillation.limit_cycle ? 1 : 0;
    matched_cycling += RunClosedLoop(WithInverse(PlantsOverlap()), set, "pid", false).oscillation.limit_cycle ? 1 : 0;
  }
  EXPECT_GT(cycling, 0);
  EXPECT_EQ(matched_cycling, 0);
}

TEST(DeadBandInverse, TheReportCountsTheLimitCyclesOfAnOverCompensatingInverse) {
  // The same built-to-fail case as a sweep of two plants (the overlap drawn about the nominal
  // plant's), read back as the report reads it: the ranking's "limit-cycling runs" counts them.
  const std::filesystem::path root = std::filesystem::path(testing::TempDir()) / "hydroarc_test_dead_band_sweep";
  std::filesystem::remove_all(root);
  StudyConfig base = WithInverse(3 * PlantsOverlap());
  base.identification.duration_s = 12;
  const std::string ranges = fmt::format(
      "[plant.valve_imperfections.overlap]\ndistribution = \"uniform\"\nmin = {}\nmax = {}\nsource = \"test\"\n",
      0.9 * PlantsOverlap(), 1.1 * PlantsOverlap());
  SweepSpec spec = MakeSweepSpec(base, ranges, "r.toml", 3, 2);
  spec.controllers = {"pid"};
  spec.digest = SweepDigest(spec);
  RunSweep(spec, {2, {}, false}, root);
  const reports::SweepSummary s = reports::Summarise(reports::ReadSweep(root));
  ASSERT_EQ(s.bound.size(), 1u);
  EXPECT_GT(s.bound[0].limit_cycles, 0u);
  std::filesystem::remove_all(root);
}

TEST(DeadBandInverse, AConfigWhereItCannotWorkIsRefusedWithItsKey) {
  StudyConfig c = DefaultStudyConfig();
  c.model.dead_band_inverse = true;
  c.model.valve_overlap_from = "data_sheet";  // (an identified 0 is the identity: test_valve_overlap.cpp)
  c.model.valve_overlap = 0;
  try {
    CheckStudyConfig(c, "test.toml");
    ADD_FAILURE() << "an inverse without a nominal overlap was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("test.toml: key 'model.dead_band_inverse'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hydroarc
