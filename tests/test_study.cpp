// The paper's bounds on the default study, in-process (the CLI check runs in
// reproduce_check): ARC's max |e| < 5e-3 rad in every set, no run diverges, θ̂ in bounds.
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "test_util.hpp"

#include "hydroarc/bench/core/identify.hpp"
#include "hydroarc/bench/core/runner.hpp"
#include "hydroarc/plant/hydraulic_joint.hpp"

namespace hydroarc {
namespace {

class DefaultStudy : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    StudyConfig c;
    SeedControllers(c.controllers, {Identify(c, std::nullopt).theta0});
    config_ = new StudyConfig(c);
    runs_ = new std::vector<RunResult>(RunStudy(c, ControllerNameList(), true));
  }
  static void TearDownTestSuite() {
    delete runs_;
    delete config_;
  }
  static const RunResult& Run(int set, const std::string& controller) {
    for (const auto& r : *runs_)
      if (r.set == set && r.controller == controller) return r;
    throw std::logic_error("missing run");
  }
  static StudyConfig* config_;
  static std::vector<RunResult>* runs_;
};
StudyConfig* DefaultStudy::config_ = nullptr;
std::vector<RunResult>* DefaultStudy::runs_ = nullptr;

TEST_F(DefaultStudy, NoRunDiverges) {
  for (const auto& r : *runs_) EXPECT_FALSE(r.divergence.diverged) << r.set << " " << r.controller << ": " << r.divergence.reason;
}

TEST_F(DefaultStudy, ArcMaxErrorBelowThePapersBoundInEverySet) {
  for (int set = 1; set <= 4; ++set) EXPECT_LT(Run(set, "arc").metrics.max_rad, 5e-3) << "Set " << set;
}

TEST_F(DefaultStudy, ArcThetaStaysInsideItsBounds) {
  const ArcParams& a = config_->controllers.Get<ArcParams>("arc");
  for (int set = 1; set <= 4; ++set) {
    const RunResult& r = Run(set, "arc");
    ASSERT_FALSE(r.trace.empty());
    for (std::size_t k = 0; k < r.trace.size(); ++k)
      for (int i = 0; i < 7; ++i) {
        ASSERT_GE(r.ChannelsAt(k)[i], a.theta_min[i]);
        ASSERT_LE(r.ChannelsAt(k)[i], a.theta_max[i]);
      }
  }
}

TEST_F(DefaultStudy, ParallelStudyEqualsSerialRuns) {
  const RunResult serial = RunClosedLoop(*config_, 3, "arc", false);
  EXPECT_EQ(serial.metrics.mu_rad, Run(3, "arc").metrics.mu_rad);
  EXPECT_EQ(serial.metrics.max_rad, Run(3, "arc").metrics.max_rad);
}

TEST(IdealProfile, ReproducesTheStudyOfThePlantBeforeTheRigBitForBit) {
  // The rig's effects switched off, the old gains: identification, then the 4 x 4 study, must
  // give the metrics.csv of commit aa9da77 (to its printed 7 digits; in fact byte for byte).
  StudyConfig c;  // on the structs' gains, as that commit had them (the programs' defaults came later)
  ApplyOverlay(c, HYDROARC_SOURCE_DIR "/bench/configs/ideal_first_study.toml");
  SeedControllers(c.controllers, {Identify(c, std::nullopt, "paper").theta0});  // that study's seed: the paper's 3 columns
  const auto runs = RunStudy(c, {"arc", "drc", "pid", "ffpid"}, false);
  std::ifstream in(HYDROARC_TEST_DATA "/ideal_profile_metrics.csv");
  std::string line;
  std::getline(in, line);  // header
  for (const RunResult& r : runs) {
    ASSERT_TRUE(std::getline(in, line));
    std::stringstream row(line);
    std::string cell;
    std::vector<std::string> cells;
    while (std::getline(row, cell, ',')) cells.push_back(cell);
    ASSERT_EQ(std::stoi(cells[0]), r.set);
    ASSERT_EQ(cells[3], r.controller);
    EXPECT_EQ(fmt::format("{:.6e}", r.metrics.mu_rad), cells[4]) << line;
    EXPECT_EQ(fmt::format("{:.6e}", r.metrics.max_rad), cells[5]) << line;
    EXPECT_EQ(fmt::format("{:.6e}", r.metrics.sigma_rad), cells[6]) << line;
  }
}

TEST(IdentifiedSeed, HoldsArcUnderAConstantLoadAsWellAsThePapersSeed) {
  // A constant load torque over [-30, 30] N m on the rig: the identified θ̂(0) (the OLS with
  // a constant load and a spring: θ4 = D1n/J seeded) gives ARC a max |e| no worse than 1.25x
  // what the paper's θ̂(0) gives on the same plant, and below 5e-3 rad. (Measured, max over
  // Sets 1-4: 0.93-1.03e-3 rad at every load; the paper's θ̂(0) 0.99-3.1e-3; the paper's
  // three-column seed 3.8e-3 at +30 N m.)
  for (double load : {-30.0, -15.0, 15.0, 30.0}) {
    StudyConfig paper;
    paper.plant.disturbance.bias_Nm = load;
    StudyConfig identified = paper;
    const Seed seed = SeedFromIdentification(identified);
    ASSERT_TRUE(seed.identified) << load << " N m: " << seed.refused;
    SeedControllers(identified.controllers, {seed.theta0});
    double m_identified = 0, m_paper = 0;
    for (int set = 1; set <= 4; ++set) {
      m_identified = std::max(m_identified, RunClosedLoop(identified, set, "arc", false).metrics.max_rad);
      m_paper = std::max(m_paper, RunClosedLoop(paper, set, "arc", false).metrics.max_rad);
    }
    EXPECT_LE(m_identified, 1.25 * m_paper) << load << " N m";
    EXPECT_LT(m_identified, 5e-3) << load << " N m";
  }
}

TEST(Divergence, IsAReportedResultNotACrash) {
  StudyConfig c;
  c.plant = IdealPlant();
  // A load far beyond what the supply can hold (ps A1 x' ~ 690 N m) crushes the rod side.
  // (A PID at Kp = 5000 V/rad once "diverged" here, but only because a cavitated chamber
  // froze at 0 Pa; with the cavity refilling it is a bang-bang limit cycle, M = 3e-2 rad.)
  c.plant.disturbance.bias_Nm = 2000;
  const RunResult r = RunClosedLoop(c, 4, "pid", false);
  EXPECT_TRUE(r.divergence.diverged);
  EXPECT_FALSE(r.divergence.reason.empty());
  EXPECT_GT(r.divergence.time_s, 0.0);
}

TEST(Divergence, ARestTheOilCannotHoldIsReportedAtTheStartWithItsCause) {
  StudyConfig c;  // the rig: its rest at Set 1's start holds the hoses' -4 N m
  EXPECT_EQ(HydraulicJoint(c.plant, Posture::A).RestProblem(HydraulicJoint(c.plant, Posture::A).RestState(-0.7)), "");
  // Hoses 1000 times as stiff: -3000 N m at q0 = -0.7 rad needs p2 beyond 3 ps.
  c.plant.hoses.stiffness_Nm_rad = 3000;
  const RunResult r = RunClosedLoop(c, 1, "pid", false);
  EXPECT_TRUE(r.divergence.diverged);
  EXPECT_EQ(r.divergence.time_s, 0.0);
  EXPECT_NE(r.divergence.reason.find("at rest at q0 = -0.700 rad the cylinder cannot hold the static torque (hoses -3000 "
                                     "N m, gravity 0 N m): it would need p1 = "),
            std::string::npos)
      << r.divergence.reason;
}

}  // namespace
}  // namespace hydroarc
