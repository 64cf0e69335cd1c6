// Tuning over a population of plants: the mechanism on a small case (4 training plants, two
// CMA-ES generations): deterministic whatever the threads, the objective as documented, the
// outputs a --config accepts, bad input refused before anything runs.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "hydroarc/bench/core/config_io.hpp"
#include "hydroarc/bench/core/runner.hpp"
#include "hydroarc/bench/core/tuning.hpp"
#include "hydroarc/bench/population/population_tuning.hpp"
#include "hydroarc/plant/params.hpp"

namespace hydroarc {
namespace {

namespace fs = std::filesystem;

StudyConfig Short() {  // the test's plants run short references (the mechanism, not the numbers)
  StudyConfig c;
  c.identification.duration_s = 12;
  c.trajectories.sine.periods = 1;
  return c;
}

PopulationTuningSpec Small(const std::string& controller) {
  PopulationTuningSpec s;
  s.controller = controller;
  s.population = 4;
  s.seed = 5;
  s.budget = MinimumBudget(TunableController(controller).tuning.size());
  return s;
}

TEST(PopulationTuning, IsTheSameWhateverTheThreadsAndFollowsItsObjective) {
  const StudyConfig base = Short();
  const PopulationTuningResult one = TuneOverPopulation(base, Small("pid"), 1, false);
  const PopulationTuningResult two = TuneOverPopulation(base, Small("pid"), 2, false);
  ASSERT_EQ(one.log.size(), MinimumBudget(3));
  ASSERT_EQ(one.log.size(), two.log.size());
  for (std::size_t i = 0; i < one.log.size(); ++i) {
    EXPECT_EQ(one.log[i].gains, two.log[i].gains) << "evaluation " << i + 1;
    EXPECT_EQ(one.log[i].plant_costs, two.log[i].plant_costs) << "evaluation " << i + 1;
  }
  EXPECT_EQ(one.best.gains, two.best.gains);

  // The search starts at the config's own gains, exactly, and stays inside the axes' bounds.
  for (std::size_t i = 0; i < one.keys.size(); ++i)
    EXPECT_EQ(one.log.front().gains[i], TuningGain(base, one.table, one.keys[i])) << one.keys[i];
  for (const PopulationEvaluation& e : one.log)
    for (std::size_t i = 0; i < e.gains.size(); ++i) {
      EXPECT_GE(e.gains[i], one.lower[i]);
      EXPECT_LE(e.gains[i], one.upper[i]);
    }
  // Robust cost = CVaR 0.9 (with 4 plants: the worst one) + the penalty per failing plant.
  for (const PopulationEvaluation& e : one.log) {
    ASSERT_EQ(e.plant_costs.size(), one.plants.size());
    const double worst = *std::max_element(e.plant_costs.begin(), e.plant_costs.end());
    EXPECT_DOUBLE_EQ(e.tail_cost, worst);
    EXPECT_DOUBLE_EQ(e.robust_cost,
                     worst + kFailurePenalty_rad * static_cast<double>(e.failures) / static_cast<double>(one.plants.size()));
  }
  // The best is the lowest robust cost of the log.
  for (const PopulationEvaluation& e : one.log) EXPECT_LE(one.best.robust_cost, e.robust_cost);
}

TEST(PopulationTuning, AFailingPlantCostsTheFixedAmountAndItsRunStopsAtTheBound) {
  StudyConfig c = Short();
  // A full run goes to its end; a run asked to stop beyond a bound stops at the first sample
  // past it, with that sample in its metrics.
  const RunResult full = RunClosedLoop(c, 1, "pid", false);
  EXPECT_LT(full.stopped_at_s, 0);
  EXPECT_GT(full.metrics.max_rad, 1e-4);
  const RunResult stopped = RunClosedLoop(c, 1, "pid", false, 1e-4);
  ASSERT_GE(stopped.stopped_at_s, 0);
  EXPECT_GT(stopped.metrics.max_rad, 1e-4);
  EXPECT_LT(stopped.metrics.max_rad, full.metrics.max_rad);
  EXPECT_FALSE(stopped.divergence.diverged);
  // The nominal PID holds the bound; a tenth of its Kp does not (a slow loop lags the S-curve):
  // that plant costs the fixed amount, not its Σ(μ + σ + M).
  const PlantCost pass = CostOn(c, "pid");
  EXPECT_FALSE(pass.failed);
  EXPECT_LT(pass.cost, kFailedPlantCost_rad);
  SetTuningGains(c, "pid", {"kp_V_rad"}, {7.0});
  EXPECT_GT(RunClosedLoop(c, 1, "pid", false).metrics.max_rad, 5e-3);
  const PlantCost fail = CostOn(c, "pid");
  EXPECT_TRUE(fail.failed);
  EXPECT_EQ(fail.cost, kFailedPlantCost_rad);
}

TEST(PopulationTuning, APlantWhoseRunHoldsALimitCycleFailsEvenBelowTheBound) {
  // DRC with high gains (about round 5's ARC gains) on the ideal plant: Posture B's oil
  // column (75 Hz) cycles at ~1.4e-3 rad, inside the paper's bound in every set. Such a
  // plant fails the objective as one beyond the bound does: every held-out failure of the
  // fifth round's gains was a plant that cycles (controllers/README.md, "Tuning over a
  // population").
  StudyConfig c;
  ASSERT_TRUE(ApplyProfile(c.plant, "ideal"));
  SetTuningGains(c, "arc", {"k1", "k2s1", "k3s1"}, {440.0, 20.0, 70.0});
  const RunResult r = RunClosedLoop(c, 2, "drc", false, 5e-3);
  ASSERT_LT(r.stopped_at_s, 0);
  EXPECT_LT(r.metrics.max_rad, 5e-3);
  EXPECT_TRUE(r.oscillation.limit_cycle);
  for (int set : {1, 3, 4}) EXPECT_LT(RunClosedLoop(c, set, "drc", false).metrics.max_rad, 5e-3) << "Set " << set;
  const PlantCost cycling = CostOn(c, "drc");
  EXPECT_TRUE(cycling.failed);
  EXPECT_EQ(cycling.cost, kFailedPlantCost_rad);
}

TEST(PopulationTuning, WritesGainsAConfigAcceptsTheLogAndTheFigure) {
  const fs::path dir = fs::temp_directory_path() / "hydroarc_test_population_tuning";
  fs::remove_all(dir);
  const PopulationTuningResult r = TuneOverPopulation(Short(), Small("ffpid"), 0, false);
  WritePopulationTuning(r, dir, "hydroarc tune --controller ffpid --population 4");
  for (const char* f : {"gains.toml", "search.csv", "plants.csv", "convergence.png", "convergence.svg"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  StudyConfig c;
  ApplyOverlay(c, (dir / "gains.toml").string());
  for (std::size_t i = 0; i < r.keys.size(); ++i) EXPECT_EQ(TuningGain(c, r.table, r.keys[i]), r.best.gains[i]);
  std::ifstream search(dir / "search.csv");
  std::string line;
  std::size_t rows = 0;
  std::getline(search, line);
  EXPECT_EQ(line.rfind("evaluation,kp_m2_s_rad,ti_s,td_s,robust_cost_rad", 0), 0u) << line;
  while (std::getline(search, line)) ++rows;
  EXPECT_EQ(rows, r.log.size());
  // Rerun, rewrite: the same bytes.
  std::stringstream first;
  first << std::ifstream(dir / "gains.toml").rdbuf();
  const PopulationTuningResult again = TuneOverPopulation(Short(), Small("ffpid"), 1, false);
  EXPECT_EQ(PopulationTuningToml(again, "hydroarc tune --controller ffpid --population 4"), first.str());
  fs::remove_all(dir);
}

TEST(PopulationTuning, SubplexStartsAtTheConfigsGainsAndSpendsTheSameBudget) {
  PopulationTuningSpec s = Small("pid");
  s.method = "sbplx";
  const StudyConfig base = Short();
  const PopulationTuningResult r = TuneOverPopulation(base, s, 0, false);
  EXPECT_EQ(r.log.size(), MinimumBudget(3));  // the same budget as CMA-ES's
  for (std::size_t i = 0; i < r.keys.size(); ++i)
    EXPECT_EQ(r.log.front().gains[i], TuningGain(base, r.table, r.keys[i])) << r.keys[i];
  for (const PopulationEvaluation& e : r.log) EXPECT_LE(r.best.robust_cost, e.robust_cost);
}

TEST(PopulationTuning, RefusesBadInputBeforeRunningAnything) {
  const StudyConfig base = Short();
  PopulationTuningSpec s = Small("arc");
  s.population = 0;
  EXPECT_THROW(CheckPopulationTuning(base, s), std::invalid_argument);
  s = Small("arc");
  s.budget = MinimumBudget(4) - 1;
  EXPECT_THROW(CheckPopulationTuning(base, s), std::invalid_argument);
  s = Small("arc");
  s.method = "annealing";
  EXPECT_THROW(CheckPopulationTuning(base, s), std::invalid_argument);
  s = Small("pid");
  s.controller = "drc";  // it reads ARC's table and declares no axes of its own
  EXPECT_THROW(CheckPopulationTuning(base, s), std::invalid_argument);
  s = Small("arc");
  const fs::path ranges = fs::temp_directory_path() / "hydroarc_test_bad_ranges.toml";
  std::ofstream(ranges) << "[plant.valve.natural_frequency_Hz]\ndistribution = \"uniform\"\nmin = 100.0\nmax = 60.0\n"
                           "source = \"test\"\n";
  s.ranges_path = ranges.string();
  EXPECT_THROW(CheckPopulationTuning(base, s), ConfigError);
  fs::remove(ranges);
}

TEST(PopulationTuning, EveryBuiltInFamilyHasTheSameBudgetAndPlants) {
  // The fairness of the comparison: one procedure for every family. The budget counts whole
  // CMA-ES generations of λ, and λ depends on the number of axes only: a family with another
  // number of axes would get another budget, which this test refuses.
  std::size_t budget = 0;
  for (const char* name : {"arc", "pid", "ffpid", "esobs", "adrc", "pfpi"}) {
    const std::size_t axes = TunableController(name).tuning.size();
    const std::size_t b = kDefaultBudget / CmaesPopulation(axes) * CmaesPopulation(axes);
    if (budget == 0) budget = b;
    EXPECT_EQ(b, budget) << name;
  }
}

TEST(PopulationTuning, TheShippedGainsOfEveryFamilyCameFromTheSamePlantsObjectiveAndBudget) {
  // bench/configs/population_tuned.toml is written by `make tune`: each family's section keeps
  // its run's header. A family tuned on other plants, by another method or with another budget
  // fails here.
  std::ifstream in(std::string(HYDROARC_SOURCE_DIR) + "/bench/configs/population_tuned.toml");
  ASSERT_TRUE(in) << "bench/configs/population_tuned.toml missing (make tune writes it)";
  std::stringstream text;
  text << in.rdbuf();
  const std::string t = text.str();
  const std::string plants = "# training plants: " + std::to_string(kTuningPlants) + " of seed " + std::to_string(kTuningSeed);
  const std::string method = "# method: cmaes, budget: " + std::to_string(kDefaultBudget) + " evaluations";
  for (const char* family : {"arc", "pid", "ffpid", "esobs", "adrc", "pfpi"}) {
    const std::size_t head = t.find(std::string("# ") + family + " gains tuned over a population");
    ASSERT_NE(head, std::string::npos) << family;
    const std::size_t table = t.find(std::string("[controllers.") + family + "]", head);
    ASSERT_NE(table, std::string::npos) << family;
    const std::string header = t.substr(head, table - head);
    EXPECT_NE(header.find(plants), std::string::npos) << family << ": " << header;
    EXPECT_NE(header.find(method), std::string::npos) << family << ": " << header;
  }
  StudyConfig c;  // and a --config accepts it
  ApplyOverlay(c, std::string(HYDROARC_SOURCE_DIR) + "/bench/configs/population_tuned.toml");
}

}  // namespace
}  // namespace hydroarc
