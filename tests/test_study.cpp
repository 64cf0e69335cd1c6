// The paper's bounds on the default study, in-process (the CLI check runs in
// reproduce_check): ARC's max |e| < 5e-3 rad in every set, no run diverges, θ̂ in bounds.
#include <gtest/gtest.h>

#include "test_util.hpp"

#include "hydroarc/bench/identify.hpp"
#include "hydroarc/bench/runner.hpp"

namespace hydroarc {
namespace {

class DefaultStudy : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    StudyConfig c;
    c.controllers.arc.theta0 = Identify(c, std::nullopt).theta0;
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
  const ArcParams& a = config_->controllers.arc;
  for (int set = 1; set <= 4; ++set)
    for (const auto& row : Run(set, "arc").trace)
      for (int i = 0; i < 7; ++i) {
        ASSERT_GE(row.theta[i], a.theta_min[i]);
        ASSERT_LE(row.theta[i], a.theta_max[i]);
      }
}

TEST_F(DefaultStudy, ParallelStudyEqualsSerialRuns) {
  const RunResult serial = RunClosedLoop(*config_, 3, "arc", false);
  EXPECT_EQ(serial.metrics.mu_rad, Run(3, "arc").metrics.mu_rad);
  EXPECT_EQ(serial.metrics.max_rad, Run(3, "arc").metrics.max_rad);
}

TEST(Divergence, IsAReportedResultNotACrash) {
  StudyConfig c;
  c.plant = IdealPlant();  // (on the rig the spool's slew limit bounds this loop to a limit cycle)
  c.controllers.pid.kp_V_rad = 5000;  // far beyond the hydraulic mode: the loop goes unstable
  const RunResult r = RunClosedLoop(c, 4, "pid", false);
  EXPECT_TRUE(r.divergence.diverged);
  EXPECT_FALSE(r.divergence.reason.empty());
  EXPECT_GT(r.divergence.time_s, 0.0);
}

}  // namespace
}  // namespace hydroarc
