// The claims' ties: a difference inside the seed-only noise floor is a tie, not a win, and
// every comparison is listed; without a noise floor the comparisons are strict.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "hydroarc/reports/claims.hpp"
#include "hydroarc/reports/noise_floor.hpp"

namespace hydroarc::reports {
namespace {

namespace fs = std::filesystem;

// A study's metrics in memory: every controller's μ, M, σ in every set, PID's and FF-PID's
// σ and μ set apart by `gap` (relative).
StudyData Study(double gap) {
  StudyData s;
  s.controllers = {"arc", "drc", "pid", "ffpid"};
  for (int set = 1; set <= 4; ++set)
    for (const auto& c : s.controllers) {
      const double base = c == "arc" ? 1e-4 : c == "drc" ? 3e-4 : c == "pid" ? 2e-4 * (1 + gap) : 2e-4;
      s.metrics.push_back({set, "p2p", "A", c, "ok", base * (set == 4 ? 1.2 : 1.0), 10 * base, base, base, 0});
    }
  return s;
}

// Sixteen seeds whose spread is `rel` of the value, for every set and controller.
NoiseFloor Floor(double rel) {
  const fs::path p = fs::temp_directory_path() / "hydroarc_test_noise_floor.csv";
  {
    std::ofstream os(p);
    os << "seed,set,controller,mu_rad,max_rad,sigma_rad\n";
    for (int seed = 1; seed <= 16; ++seed)
      for (int set = 1; set <= 4; ++set)
        for (const char* c : {"arc", "drc", "pid", "ffpid"}) {
          const double v = 1e-4 * (1 + rel * (seed % 2 ? 1 : -1));
          os << seed << "," << set << "," << c << "," << v << "," << v << "," << v << "\n";
        }
  }
  NoiseFloor nf = NoiseFloor::Read(p);
  fs::remove(p);
  return nf;
}

const Claim& Find(const std::vector<Claim>& claims, const std::string& id) {
  for (const Claim& c : claims)
    if (c.id == id) return c;
  throw std::logic_error("no claim " + id);
}

TEST(NoiseFloor, MeasuresTheSeedsSpreadAndTiesWhatLiesInsideIt) {
  const NoiseFloor nf = Floor(0.02);
  EXPECT_EQ(nf.seeds(), 16u);
  EXPECT_NEAR(nf.Relative(1, "pid", Metric::kMu), 0.02 * std::sqrt(16.0 / 15.0), 1e-9);
  // sd 2% of each value: a difference within 2·√2·2% ≈ 5.7% is a tie.
  EXPECT_EQ(nf.Compare(1, "pid", 1.05e-4, "ffpid", 1e-4, Metric::kMu), 0);
  EXPECT_EQ(nf.Compare(1, "pid", 1.10e-4, "ffpid", 1e-4, Metric::kMu), 1);
  EXPECT_EQ(nf.Compare(1, "pid", 0.90e-4, "ffpid", 1e-4, Metric::kMu), -1);
  EXPECT_EQ(NoiseFloor().Compare(1, "pid", 1.0000001e-4, "ffpid", 1e-4, Metric::kMu), 1);  // none: strict
}

TEST(NoiseFloor, RefusesAFileThatIsNotOne) {
  const fs::path p = fs::temp_directory_path() / "hydroarc_test_bad_noise_floor.csv";
  std::ofstream(p) << "seed,set,controller,mu_rad,max_rad,sigma_rad\n1,1,arc,nan,1,1\n";
  EXPECT_THROW(NoiseFloor::Read(p), std::runtime_error);
  std::ofstream(p) << "set,controller\n";
  EXPECT_THROW(NoiseFloor::Read(p), std::runtime_error);
  fs::remove(p);
}

TEST(Claims, ADifferenceInsideTheNoiseFloorIsATieNotAWin) {
  // FF-PID's μ below PID's by 3%: strictly it improves on PID (4b passes); with a 2% seed
  // spread the difference is noise, and 4b is a tie.
  const StudyData s = Study(0.03);
  EXPECT_EQ(Find(EvaluateMetricClaims(s), "4b").outcome, Outcome::kPass);
  const Claim tied = Find(EvaluateMetricClaims(s, Floor(0.02)), "4b");
  EXPECT_EQ(tied.outcome, Outcome::kTie);
  EXPECT_FALSE(tied.pass);
  EXPECT_EQ(tied.measured, "smaller in 0, tied in 4, larger in 0 of 4 sets");
  // Far apart (30%), it passes again with the same noise floor.
  EXPECT_EQ(Find(EvaluateMetricClaims(Study(0.3), Floor(0.02)), "4b").outcome, Outcome::kPass);
}

TEST(Claims, Claim3ListsEveryLossAndTieGroupedNoneCut) {
  const Claim c = Find(EvaluateMetricClaims(Study(0.0)), "3");
  // ARC (1e-4) beats DRC, PID and FF-PID in μ and σ; its M (1e-3) too: 36 wins.
  EXPECT_EQ(c.outcome, Outcome::kPass);
  StudyData s = Study(0.0);
  for (MetricsRow& m : s.metrics)
    if (m.controller == "arc") m.max = 1.0;  // ARC's M the worst everywhere: 12 losses
  const Claim lost = Find(EvaluateMetricClaims(s), "3");
  EXPECT_EQ(lost.outcome, Outcome::kFail);
  EXPECT_NE(lost.measured.find("24 wins, 0 ties, 12 losses of 36"), std::string::npos) << lost.measured;
  for (const char* who : {"M vs drc in Sets 1, 2, 3, 4", "M vs ffpid in Sets 1, 2, 3, 4", "M vs pid in Sets 1, 2, 3, 4"})
    EXPECT_NE(lost.measured.find(who), std::string::npos) << who << " not in: " << lost.measured;
}

}  // namespace
}  // namespace hydroarc::reports
