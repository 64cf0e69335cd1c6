// The valve's overlap fitted from the excitation record (identification/valve_overlap.hpp) and
// handed to the dead-band inverse (ApplySeed): exact on a valve of the fit's own structure,
// within its measured bias on the rig over the zero-lap tolerance band, refused where a record
// cannot show both edges, and applied to [model] only where the config asks for it.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "test_util.hpp"

#include "hydroarc/bench/core/identify.hpp"
#include "hydroarc/bench/population/sweep.hpp"
#include "hydroarc/bench/population/sweep_ranges.hpp"

namespace hydroarc {
namespace {

// The rig with its spool's overlap and null offset set.
StudyConfig RigWith(double overlap, double null_offset) {
  StudyConfig c;
  c.plant.valve_imperfections.overlap = overlap;
  c.plant.valve_imperfections.null_offset = null_offset;
  return c;
}

// A valve of the fit's own structure: the spool exactly its nominal second-order model (no
// hysteresis, no slew limit), no null leakage, noise-free sensors, the supply at its nominal
// pressure. The edge gains stay mismatched (the fit has one scale per edge). What is left
// between the two: the orifices' laminar transition (g(Δp) against √Δp), the overlap's
// (1 − o) normalisation of the opening, the arm's compliance: measured (2026-12-25) the
// overlap within 0.06 % of the travel, low, and the null offset within 0.03 %.
StudyConfig ModelStructure(double overlap, double null_offset) {
  StudyConfig c = RigWith(overlap, null_offset);
  c.plant.valve_imperfections.hysteresis = 0;
  c.plant.valve_imperfections.slew_time_s = 1e-4;
  c.plant.valve.null_leak_opening = 0;
  c.plant.supply.enabled = false;
  c.plant.sensors.angle_noise_rad = 0;
  c.plant.sensors.angle_resolution_rad = 0;
  c.plant.sensors.pressure_noise_Pa = 0;
  c.plant.sensors.pressure_bits = 24;
  return c;
}

ValveOverlapEstimate Fit(const StudyConfig& c) {
  return FitValveOverlap(RunExcitation(c.plant, c.identification, Posture::B), c.model, c.identification);
}

TEST(ValveOverlap, AValveOfTheFitsStructureGivesItsOverlapAndNullOffsetToLessThanATenthOfAPercent) {
  for (double o : {0.0, 0.005, 0.01})
    for (double x0 : {-0.003, 0.002}) {
      const ValveOverlapEstimate e = Fit(ModelStructure(o, x0));
      EXPECT_NEAR(e.overlap, o, 8e-4) << "o " << o << ", x0 " << x0;
      EXPECT_NEAR(e.null_offset, x0, 5e-4) << "o " << o << ", x0 " << x0;
    }
}

// Measured (2026-12-25): -0.07 to -0.09 % of the travel over the band, the slope within 2 % of
// one, whatever the null offset: a fixed inverse set to the band's middle errs by up to 0.5 %.
TEST(ValveOverlap, OnTheRigTheOverlapIsFoundToAFifthOfTheToleranceBand) {
  double low = 0, high = 0;
  for (double o : {0.0, 0.005, 0.01})
    for (double x0 : {-0.004, 0.0, 0.004}) {
      const ValveOverlapEstimate e = Fit(RigWith(o, x0));
      EXPECT_NEAR(e.overlap, o, 2e-3) << "o " << o << ", x0 " << x0;
      if (o == 0.0 && x0 == 0.0) low = e.overlap;
      if (o == 0.01 && x0 == 0.0) high = e.overlap;
    }
  EXPECT_NEAR((high - low) / 0.01, 1.0, 0.05) << "the fit's slope over the band";
}

// Over plants drawn as the sweep draws them (every shipped range: βe, the spool's bandwidth and
// damping, the rated flow, leakage, null offset, hysteresis, friction, supply...), none of which
// the fit knows. Measured (2026-12-25, these 40 plants of seed 7, no held-out seed of the
// READMEs): the error's rms 0.14 % of the travel, at most 0.31 %, against 0.27 % and 0.49 % for
// an inverse fixed at the band's middle; the largest errors on the spools furthest from the
// data sheet's 80 Hz, ζ 0.8 (slow ones low, fast, lightly damped ones high).
TEST(ValveOverlap, OnDrawnPlantsTheFitErrsHalfAsMuchAsTheDataSheetsMiddle) {
  const SweepRanges ranges = ParseSweepRanges(DefaultSweepRanges(), "shipped");
  const ModelParams data_sheet;
  double fit_squares = 0, middle_squares = 0, worst = 0;
  constexpr int kPlants = 40;
  for (std::uint64_t k = 0; k < kPlants; ++k) {
    const StudyConfig c = DrawPlant(StudyConfig{}, ranges, 7, k, nullptr);
    const double truth = c.plant.valve_imperfections.overlap;
    const double error = Fit(c).overlap - truth;
    fit_squares += error * error;
    middle_squares += (data_sheet.valve_overlap - truth) * (data_sheet.valve_overlap - truth);
    worst = std::max(worst, std::abs(error));
  }
  const double fit_rms = std::sqrt(fit_squares / kPlants), middle_rms = std::sqrt(middle_squares / kPlants);
  EXPECT_LT(fit_rms, 0.6 * middle_rms) << "fit " << fit_rms << ", the band's middle " << middle_rms;
  EXPECT_LT(worst, 3.5e-3);
}

TEST(ValveOverlap, ARecordThatNeverReversesTheSpoolIsRefused) {
  StudyConfig c = RigWith(0.005, 0.0);
  IdentificationRecord r = RunExcitation(c.plant, c.identification, Posture::B);
  for (double& u : r.u) u = std::abs(u) + 0.1;
  try {
    FitValveOverlap(r, c.model, c.identification);
    FAIL() << "a one-sided record was fitted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("both sides"), std::string::npos) << e.what();
  }
  r.t.resize(100), r.u.resize(100), r.q.resize(100), r.p1.resize(100), r.p2.resize(100);
  try {
    FitValveOverlap(r, c.model, c.identification);
    FAIL() << "a 0.1 s record was fitted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("too short"), std::string::npos) << e.what();
  }
}

TEST(ValveOverlap, OnlyAConfigThatAsksForItHasItsInverseSetByTheFit) {
  StudyConfig c = RigWith(0.009, 0.0);
  c.model.dead_band_inverse = true;
  const Seed seed = SeedFromIdentification(c, std::nullopt, "ols", Fits::kSeedOnly);
  ASSERT_TRUE(seed.identified && seed.identified->valve) << (seed.identified ? seed.identified->valve_refused : seed.refused);
  const double fitted = seed.identified->valve->overlap;
  ASSERT_GT(std::abs(fitted - c.model.valve_overlap), 2e-3) << "the fit must differ from the data sheet's o here";

  StudyConfig data_sheet = c;
  ApplySeed(data_sheet, seed);
  EXPECT_EQ(data_sheet.model.valve_overlap, c.model.valve_overlap);
  EXPECT_EQ(data_sheet.controllers.Get<ArcParams>("arc").theta0, seed.theta0);

  StudyConfig identified = c;
  identified.model.valve_overlap_from = "identification";
  ApplySeed(identified, seed);
  EXPECT_EQ(identified.model.valve_overlap, fitted);
  EXPECT_EQ(identified.controllers.Get<ArcParams>("arc").theta0, seed.theta0);

  Seed refused = seed;
  refused.identified->valve.reset();
  StudyConfig kept = c;
  kept.model.valve_overlap_from = "identification";
  ApplySeed(kept, refused);
  EXPECT_EQ(kept.model.valve_overlap, c.model.valve_overlap) << "a refused fit leaves the data sheet's o";
}

TEST(ValveOverlap, AnUnknownSourceOfTheOverlapIsRefusedNamingTheKey) {
  ModelParams m;
  m.valve_overlap_from = "guess";
  EXPECT_NE(CheckConsistency(m).find("valve_overlap_from"), std::string::npos) << CheckConsistency(m);
  m.valve_overlap_from = "identification";
  EXPECT_EQ(CheckConsistency(m), "");
  // An identified 0 (a spool without a dead band, the fit clamped) is the identity, not an error;
  // the data sheet's 0 with an inverse is (nothing to undo).
  m.dead_band_inverse = true;
  m.valve_overlap = 0;
  EXPECT_EQ(CheckConsistency(m), "");
  m.valve_overlap_from = "data_sheet";
  EXPECT_NE(CheckConsistency(m).find("dead_band_inverse"), std::string::npos);
}

}  // namespace
}  // namespace hydroarc
