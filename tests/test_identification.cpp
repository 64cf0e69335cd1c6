// Identification: recovery on data of the model's own structure, the measured bias on the
// realistic plant, degenerate records, and the record file format.
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "test_util.hpp"

#include "hydroarc/bench/core/files.hpp"
#include "hydroarc/bench/core/identify.hpp"

namespace hydroarc {
namespace {

StudyConfig NoiseFreeModelClass() {
  // Noise-free sensors and the friction structure the regression assumes (static Coulomb +
  // viscous, no Stribeck breakaway, no pre-sliding): the estimators must then be exact.
  StudyConfig c;
  c.plant = IdealPlant();
  c.plant.sensors.angle_noise_rad = 0;
  c.plant.sensors.angle_resolution_rad = 0;
  c.plant.sensors.pressure_noise_Pa = 0;
  c.plant.sensors.pressure_bits = 24;
  c.plant.friction.model = "static";
  c.plant.friction.stiction_ratio = 1.0;
  return c;
}

void ExpectWithin(const Estimate& e, const Estimate& truth, double rel_J, double rel_D, double rel_f) {
  EXPECT_NEAR(e.J, truth.J, rel_J * truth.J) << e.method;
  EXPECT_NEAR(e.D, truth.D, rel_D * truth.D) << e.method;
  EXPECT_NEAR(e.f, truth.f, rel_f * truth.f) << e.method;
}

TEST(Identification, NoiseFreeDataOfTheModelsStructureIsRecoveredWithinHalfAPercent) {
  const IdentificationSummary s = Identify(NoiseFreeModelClass(), std::nullopt);
  ExpectWithin(s.ols, s.truth, 0.005, 0.005, 0.005);
  ExpectWithin(s.ceres, s.truth, 0.005, 0.005, 0.005);
  EXPECT_LT(s.ols.condition_number, 20.0);
}

TEST(Identification, TheRigsRecordGivesJWithinFivePercentAndDfFWithinThree) {
  // The default plant (the rig profile: flexible links, LuGre with memory, hoses, valve
  // imperfections, a sagging supply) through noisy sensors. Measured: J +2.9% (the links' mode
  // at the excitation's top line: J_eff = J1 + J2/(1 - (4.3/21)^2)), D_f -0.2%, f +0.6%,
  // k 3.98 against the hoses' 4.0, x_c 3.7e-4 against the bristles' F_c/σ0 = 3.0e-4.
  const IdentificationSummary s = Identify(StudyConfig{}, std::nullopt);
  for (const Estimate* e : {&s.ols, &s.ceres}) {
    ExpectWithin(*e, s.truth, 0.05, 0.03, 0.03);
    EXPECT_NEAR(e->spring_Nm_rad, StudyConfig{}.plant.hoses.stiffness_Nm_rad, 0.1 * StudyConfig{}.plant.hoses.stiffness_Nm_rad);
    EXPECT_NEAR(e->presliding_rad, 3.0e-4, 1.5e-4) << e->method;
    EXPECT_GT(e->se_J, 0.0);
    EXPECT_GT(e->se_D, 0.0);
  }
}

TEST(Identification, OnTheIdealPlantThePreslidingColumnTakesTheLuGreBiasOutOfJ) {
  // The static s(q̇) sees a LuGre reversal as a jump the bristles spread over ~F_c/σ0: with
  // the paper's columns J comes out 18% low at this band; the Dahl column recovers it.
  StudyConfig c;
  c.plant = IdealPlant();
  const IdentificationSummary s = Identify(c, std::nullopt);
  ExpectWithin(s.ols, s.truth, 0.01, 0.01, 0.01);
  ExpectWithin(s.ceres, s.truth, 0.01, 0.01, 0.01);
  EXPECT_LT(s.paper.J, 0.9 * s.truth.J);
  EXPECT_LT(s.ols.residual_rms_Nm, 0.5 * s.paper.residual_rms_Nm);
}

TEST(Identification, AnExcitationNearTheLinksModeBiasesJ) {
  // The first study's band (top line 13.1 Hz, 0.62 of the links' 21 Hz mode): the joint-side
  // inertia seen there is J1 + J2/(1 - 0.62^2); the default band keeps to a fifth of the mode.
  StudyConfig c;
  c.identification.frequencies_Hz = {0.37, 0.91, 1.9, 7.3, 13.1};
  const IdentificationSummary s = Identify(c, std::nullopt);
  EXPECT_GT(s.ols.J, 1.1 * s.truth.J);
}

TEST(Identification, ThePreslidingColumnTurnsOverWithinItsDistance) {
  // A constant velocity from w = 0: w = 1 - exp(-x/x_c) after sliding x; a reversal then
  // takes it back through zero at x = x_c ln 2 past the turn.
  FilteredRegression reg;
  reg.period_s = 1e-3;
  reg.filter_wn_rad_s = 1e4;  // the filter transparent, to see w itself
  reg.filter_xi = 1.0;
  const double v = 0.01, x_c = 1e-3;  // rad/s, rad
  reg.velocity.assign(2000, v);
  reg.velocity.resize(4000, -v);
  const std::vector<double> w = PreslidingColumn(reg, x_c);
  EXPECT_NEAR(w[99], 1 - std::exp(-v * 100 * reg.period_s / x_c), 2e-3);
  EXPECT_NEAR(w[1999], 1.0, 1e-6);
  const std::size_t zero = 2000 + static_cast<std::size_t>(std::log(2.0) * x_c / (v * reg.period_s));
  EXPECT_NEAR(w[zero], 0.0, 2e-2);
  EXPECT_NEAR(w[3999], -1.0, 1e-6);
}

TEST(Identification, TheOffsetColumnRecoversAConstantDisturbanceThatBiasesThePapersOls) {
  // The paper's regression has no offset: a constant torque during the record goes into D_f
  // and f. The default OLS and Ceres carry D1n (and a spring k q) and recover it, and with it
  // D_f and f; the seed's θ4 = D1n/J carries it to ARC.
  StudyConfig c;
  c.plant = IdealPlant();
  c.plant.disturbance.bias_Nm = 20.0;
  const IdentificationSummary s = Identify(c, std::nullopt);
  for (const Estimate* e : {&s.ols, &s.ceres}) {
    EXPECT_NEAR(e->offset_Nm, 20.0, 0.2) << e->method;
    EXPECT_NEAR(e->spring_Nm_rad, 0.0, 0.3) << e->method;
    ExpectWithin(*e, s.truth, 0.10, 0.02, 0.05);
  }
  EXPECT_GT(std::abs(s.paper.D - s.truth.D), 0.1 * s.truth.D);  // the paper's 3 columns are visibly biased
  EXPECT_DOUBLE_EQ(s.theta0[3], s.ols.offset_Nm / s.ols.J);
  EXPECT_NEAR(s.theta0[3], 20.0 / s.ols.J, 0.01 * 20.0 / s.ols.J);
}

TEST(Identification, SeedFollowsThePapersRecipe) {
  Estimate e;
  e.J = 0.8;
  e.D = 55;
  e.f = 9;
  const auto th = SeedTheta(e, 1.5e9);
  EXPECT_DOUBLE_EQ(th[0], 1.25);
  EXPECT_DOUBLE_EQ(th[1], 68.75);
  EXPECT_DOUBLE_EQ(th[2], 11.25);
  EXPECT_EQ(th[3], 0.0);
  EXPECT_EQ(th[4], 1.5e9);
}

IdentificationRecord Constant(std::size_t n, double q) {
  IdentificationRecord r;
  for (std::size_t k = 0; k < n; ++k) {
    r.t.push_back(1e-3 * static_cast<double>(k));
    r.u.push_back(0);
    r.q.push_back(q);
    r.p1.push_back(4e6);
    r.p2.push_back(5e6);
  }
  return r;
}

std::string ErrorOf(const IdentificationRecord& r) {
  try {
    Identify(StudyConfig{}, r);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return {};
}

TEST(Identification, DegenerateRecordsGiveAClearErrorNotNumbers) {
  EXPECT_NE(ErrorOf(Constant(20000, 0.0)).find("regressor rank-deficient"), std::string::npos);
  EXPECT_NE(ErrorOf(Constant(20000, 0.3)).find("regressor rank-deficient"), std::string::npos);
  EXPECT_NE(ErrorOf(Constant(500, 0.0)).find("record too short"), std::string::npos);
  // Motion with a single frequency cannot separate inertia, viscous and Coulomb terms well,
  // but a pure ramp cannot separate any: constant velocity makes q̈_f vanish.
  IdentificationRecord ramp = Constant(20000, 0.0);
  for (std::size_t k = 0; k < ramp.q.size(); ++k) ramp.q[k] = 0.2 * ramp.t[k] - 0.5;
  EXPECT_NE(ErrorOf(ramp).find("regressor rank-deficient"), std::string::npos);
}

TEST(IdentificationRecordFile, RoundTripsAndRejectsMalformedRows) {
  const IdentificationRecord r = RunExcitation(IdealPlant(), ExcitationParams{});
  const std::string path = testing::TempDir() + "/record.csv";
  WriteRecordCsv(path, r);
  const IdentificationRecord back = ReadRecordCsv(path);
  ASSERT_EQ(back.q.size(), r.q.size());
  EXPECT_NEAR(back.period_s, 1e-3, 1e-12);
  EXPECT_NEAR(back.q[1234], r.q[1234], 1e-9);
  const IdentificationSummary a = Identify(StudyConfig{}, r), b = Identify(StudyConfig{}, back);
  EXPECT_NEAR(a.ols.J, b.ols.J, 1e-4 * a.ols.J);  // the file keeps what the fit needs
  std::ofstream(testing::TempDir() + "/bad.csv") << "t_s,u_V,q_meas_rad,p1_meas_Pa,p2_meas_Pa\n0,0,0,1\n";
  EXPECT_THROW(ReadRecordCsv(testing::TempDir() + "/bad.csv"), std::runtime_error);
}

}  // namespace
}  // namespace hydroarc

namespace hydroarc {
namespace {

// A record that cannot separate the parameters is refused with the reason, and the study
// then starts from the config's θ̂(0): too short; an arm that never moves (ideal, leak-free,
// no excitation: the fit is of noise, J about 4e-3 ± 9e-3) or creeps at one speed on the rig's
// null leakage (J 4e-3 ± 2e-2; with the paper's three columns J < 0): "estimate(s) not
// resolved / not physical".
TEST(Identification, ARecordThatCannotSeparateTheParametersFallsBackToTheConfigsSeed) {
  StudyConfig too_short;
  too_short.identification.duration_s = 1.0;
  StudyConfig at_rest;
  at_rest.plant = IdealPlant();
  at_rest.plant.cylinder.leakage_m3_s_Pa = 0;
  at_rest.plant.valve.null_leak_opening = 0;
  at_rest.identification.amplitudes_V.fill(0.0);
  at_rest.identification.loop_gain_V_rad = 0;
  StudyConfig creeping;
  creeping.identification.amplitudes_V.fill(0.0);
  creeping.identification.loop_gain_V_rad = 0;
  const std::pair<const StudyConfig*, const char*> cases[] = {
      {&too_short, "record too short"}, {&at_rest, "estimate"}, {&creeping, "estimate"}};  // not physical / not resolved
  for (const auto& [config, reason] : cases) {
    const Seed seed = SeedFromIdentification(*config);
    EXPECT_FALSE(seed.identified) << reason;
    EXPECT_NE(seed.refused.find(reason), std::string::npos) << seed.refused;
    EXPECT_EQ(seed.theta0, config->controllers.Get<ArcParams>("arc").theta0) << reason;
  }
  const Seed ok = SeedFromIdentification(StudyConfig{});
  ASSERT_TRUE(ok.identified) << ok.refused;
  EXPECT_EQ(ok.theta0, ok.identified->theta0);
}

}  // namespace
}  // namespace hydroarc
