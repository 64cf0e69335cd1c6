// The sweep: what the ranges file accepts and refuses, that plant k is a function of (S, k)
// alone (threads, shards, order), that a merge gives an unsharded run's bytes, that a replay
// gives the row's metrics, and the statistics of the summary.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "hydroarc/bench/config_io.hpp"
#include "hydroarc/bench/files.hpp"
#include "hydroarc/bench/sweep.hpp"
#include "hydroarc/reports/study_data.hpp"
#include "hydroarc/reports/sweep.hpp"

namespace hydroarc {
namespace {

namespace fs = std::filesystem;

std::string RefusalOf(const std::string& toml) {
  try {
    ParseSweepRanges(toml, "r.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(SweepRanges, RefusesNonsenseWithTheFileTheKeyAndTheReason) {
  const std::string ok = "distribution = \"uniform\"\nmin = 50.0\nmax = 100.0\nsource = \"s\"\n";
  EXPECT_EQ(RefusalOf("[plant.valve.natural_frequency_Hz]\n" + ok), "accepted");
  EXPECT_EQ(RefusalOf("[plant.valve.natural_frequency_hz]\n" + ok),
            "r.toml: key 'plant.valve.natural_frequency_hz': no such parameter in the config (see `hydroarc config`)");
  EXPECT_EQ(RefusalOf("[plant.valve.natural_frequency_Hz]\ndistribution = \"uniform\"\nmin = 100.0\nmax = 50.0\nsource = \"s\"\n"),
            "r.toml: key 'plant.valve.natural_frequency_Hz': inverted bounds: min 100 > max 50");
  EXPECT_EQ(RefusalOf("[plant.disturbance.bias_Nm]\ndistribution = \"log-uniform\"\nmin = -1.0\nmax = 5.0\nsource = \"s\"\n"),
            "r.toml: key 'plant.disturbance.bias_Nm': a log-uniform range needs min > 0 (min = -1)");
  EXPECT_NE(RefusalOf("[plant.sensors.pressure_bits]\n" + ok).find("is an integer, not a real number"), std::string::npos);
  EXPECT_NE(RefusalOf("[controllers.arc.k1]\n" + ok).find("only plant parameters are drawn"), std::string::npos);
  EXPECT_NE(RefusalOf("[plant.valve.damping_ratio]\ndistribution = \"uniform\"\nmin = 0.0\nmax = 1.0\nsource = \"s\"\n")
                .find("leaves the parameter's admissible range [0.05, 5]"),
            std::string::npos);
  EXPECT_NE(RefusalOf("[plant.valve.natural_frequency_Hz]\ndistribution = \"normal\"\nmean = 500.0\nsd = 10.0\nmin = 50.0\n"
                      "max = 100.0\nsource = \"s\"\n")
                .find("of its mass in [50, 100]"),
            std::string::npos);
  EXPECT_NE(RefusalOf("[plant.valve.natural_frequency_Hz]\ndistribution = \"gamma\"\nmin = 50.0\nmax = 100.0\nsource = \"s\"\n")
                .find("'gamma' is not uniform, log-uniform or normal"),
            std::string::npos);
  EXPECT_NE(RefusalOf("[plant.valve.natural_frequency_Hz]\ndistribution = \"uniform\"\nmin = 50.0\nmax = 100.0\n")
                .find("'source' is missing"),
            std::string::npos);
  EXPECT_NO_THROW(ParseSweepRanges(DefaultSweepRanges(), "shipped"));
}

TEST(SweepRanges, EachDrawStaysInItsBoundsAndDependsOnlyOnSeedPlantAndKey) {
  const SweepRanges r = ParseSweepRanges(DefaultSweepRanges(), "shipped");
  const StudyConfig base;
  std::vector<double> a, b;
  double log_sum = 0;
  constexpr int kPlants = 400;
  std::size_t fn = 0;
  while (r.parameters[fn].key != "plant.valve.natural_frequency_Hz") ++fn;
  for (int k = 0; k < kPlants; ++k) {
    DrawPlant(base, r, 11, static_cast<std::uint64_t>(k), &a);
    for (std::size_t j = 0; j < a.size(); ++j) {
      EXPECT_GE(a[j], r.parameters[j].min) << r.parameters[j].key;
      EXPECT_LE(a[j], r.parameters[j].max) << r.parameters[j].key;
    }
    log_sum += std::log(a[fn]);
  }
  // log-uniform on [40, 120]: the mean of log f is log sqrt(40 * 120)
  EXPECT_NEAR(log_sum / kPlants, std::log(std::sqrt(40.0 * 120.0)), 0.03);
  // Dropping a parameter moves no other's draw.
  SweepRanges fewer = r;
  fewer.parameters.erase(fewer.parameters.begin());
  DrawPlant(base, r, 11, 5, &a);
  DrawPlant(base, fewer, 11, 5, &b);
  for (std::size_t j = 0; j < b.size(); ++j) EXPECT_EQ(a[j + 1], b[j]);
  EXPECT_NE(DrawPlant(base, r, 11, 5, nullptr).plant.sensors.seed, DrawPlant(base, r, 11, 6, nullptr).plant.sensors.seed);
}

TEST(SweepShard, IsKOfNFromZero) {
  EXPECT_EQ(ParseShard("2/5").index, 2u);
  EXPECT_THROW(ParseShard("5/5"), std::invalid_argument);
  EXPECT_THROW(ParseShard("1-5"), std::invalid_argument);
  EXPECT_THROW(ParseShard("-1/5"), std::invalid_argument);
  // the parts cover every plant once
  std::size_t covered = 0;
  for (std::size_t k = 0; k < 3; ++k) covered += Shard{k, 3}.end(10) - Shard{k, 3}.first(10);
  EXPECT_EQ(covered, 10u);
}

// A small, fast population: the rig with the excitation shortened (the pipeline is the same).
SweepSpec SmallSweep(std::uint64_t seed, std::size_t plants) {
  StudyConfig base;
  base.identification.duration_s = 12;
  base.trajectories.sine.periods = 2;
  return MakeSweepSpec(base, DefaultSweepRanges(), "shipped", seed, plants);
}

std::string Slurp(const fs::path& p) { return ReadTextFile(p); }

TEST(Sweep, ThreadsShardsAndMergeGiveTheBytesOfOneUnshardedRun) {
  const fs::path root = fs::temp_directory_path() / "hydroarc_test_sweep";
  fs::remove_all(root);
  const SweepSpec spec = SmallSweep(3, 5);
  RunSweep(spec, {2, {0, 1}, false}, root / "whole");
  RunSweep(spec, {1, {1, 2}, false, 2}, root / "p1");  // the later part first, one thread, blocks of 2
  RunSweep(spec, {2, {0, 2}, false, 1}, root / "p0");
  MergeSweeps({root / "p1", root / "p0"}, root / "merged");
  for (const char* f : {"plants.csv", "runs.csv", "summary.csv", "claims.csv", "sensitivities.csv", "sweep.toml",
                        "base.toml", "ranges.toml"})
    EXPECT_EQ(Slurp(root / "whole" / f), Slurp(root / "merged" / f)) << f;
  EXPECT_FALSE(fs::exists(root / "merged" / "shard.toml"));

  // A replay gives the row's metrics, bit for bit.
  std::ifstream runs(root / "whole" / "runs.csv");
  std::string line;
  std::getline(runs, line);
  for (int i = 0; i < 23 && std::getline(runs, line);) ++i;  // plant 1, some set and controller
  const auto f = reports::SplitCsv(line);
  const RunResult r = ReplaySweepRun(root / "whole", std::stoul(f[0]), std::stoi(f[1]), f[2], false);
  EXPECT_EQ(r.metrics.mu_rad, std::stod(f[3])) << line;
  EXPECT_EQ(r.metrics.max_rad, std::stod(f[4])) << line;
  EXPECT_EQ(r.metrics.sigma_rad, std::stod(f[5])) << line;

  // Parts of different sweeps, a shard twice, a missing shard: refused, nothing written.
  RunSweep(SmallSweep(4, 5), {2, {0, 2}, false}, root / "other0");
  EXPECT_THROW(MergeSweeps({root / "p1", root / "other0"}, root / "bad"), std::runtime_error);
  EXPECT_THROW(MergeSweeps({root / "p0", root / "p0"}, root / "bad"), std::runtime_error);
  EXPECT_THROW(MergeSweeps({root / "p1"}, root / "bad"), std::runtime_error);
  EXPECT_THROW(MergeSweeps({root / "whole"}, root / "bad"), std::runtime_error);
  EXPECT_FALSE(fs::exists(root / "bad"));
  // An edited directory no longer replays.
  { std::ofstream(root / "whole" / "ranges.toml", std::ios::app) << "\n# edited\n"; }
  EXPECT_THROW(ReplaySweepRun(root / "whole", 0, 1, "arc", false), ConfigError);
  fs::remove_all(root);
}

TEST(Sweep, AnInvalidDrawIsReportedWithItsValuesAndLeftOutOfTheStatistics) {
  // A precharge range that crosses the relief's cracking pressure (9.4 MPa): some plants are
  // refused by the config's checks. They keep their drawn values in plants.csv, are not run,
  // and neither the claims nor the ranks nor the worst plant count them.
  const fs::path root = fs::temp_directory_path() / "hydroarc_test_sweep_invalid";
  fs::remove_all(root);
  StudyConfig base;
  base.identification.duration_s = 12;
  base.trajectories.sine.periods = 2;
  const std::string ranges =
      "[plant.supply.precharge_Pa]\ndistribution = \"uniform\"\nmin = 8.0e6\nmax = 9.8e6\nsource = \"test\"\n"
      "[plant.valve.natural_frequency_Hz]\ndistribution = \"uniform\"\nmin = 60.0\nmax = 100.0\nsource = \"test\"\n";
  RunSweep(MakeSweepSpec(base, ranges, "r.toml", 2, 6), {2, {}, false}, root);
  const reports::SweepData d = reports::ReadSweep(root);
  const reports::SweepSummary s = reports::Summarise(d);
  ASSERT_GT(s.invalid, 0u);
  ASSERT_LT(s.invalid, 6u);
  for (std::size_t i = 0; i < d.plants.size(); ++i) {
    if (d.Valid(i)) continue;
    EXPECT_GT(d.drawn[i][0], 9.4e6);  // the precharge that was refused, not a NaN
    for (const reports::SweepRun& r : d.runs) EXPECT_NE(r.plant, d.plants[i]);
  }
  for (const reports::ClaimRate& c : s.claims) EXPECT_EQ(c.plants, 6 - s.invalid) << c.id;
  for (const reports::Sensitivity& x : s.sensitivities) EXPECT_TRUE(std::isfinite(x.rho)) << x.parameter;
  for (const reports::WorstPlant& w : s.worst) EXPECT_GT(w.max, 0.0);
  fs::remove_all(root);
}

TEST(Sweep, AWorstPlantThatDivergedSaysWhy) {
  const fs::path root = fs::temp_directory_path() / "hydroarc_test_sweep_diverged";
  fs::remove_all(root);
  StudyConfig base;
  base.identification.duration_s = 12;
  base.trajectories.sine.periods = 2;
  base.plant.disturbance.bias_Nm = 2000;  // far beyond what the supply holds: every run diverges
  const std::string ranges =
      "[plant.valve.natural_frequency_Hz]\ndistribution = \"uniform\"\nmin = 60.0\nmax = 100.0\nsource = \"test\"\n";
  RunSweep(MakeSweepSpec(base, ranges, "r.toml", 3, 2), {2, {}, false}, root);
  const reports::SweepData d = reports::ReadSweep(root);
  ASSERT_FALSE(d.reasons.empty());
  for (const auto& [k, why] : d.reasons) {
    EXPECT_FALSE(d.runs[k].ok);
    EXPECT_FALSE(why.empty());
  }
  const reports::SweepSummary s = reports::Summarise(d);
  bool pid_seen = false;
  for (const reports::WorstPlant& w : s.worst) {
    if (w.controller != "pid") continue;
    pid_seen = true;
    EXPECT_EQ(w.status.rfind("diverged: ", 0), 0u) << w.status;
    EXPECT_GT(w.status.size(), 12u) << w.status;  // the reason itself, not only the word
  }
  EXPECT_TRUE(pid_seen);
  fs::remove_all(root);
}

TEST(SweepStatistics, ClopperPearsonBoundsTheFailureRate) {
  // One-sided 99%: 0 of n gives 1 - 0.01^(1/n) exactly; 5 of 500 as scipy's beta.ppf(0.99, 6, 495).
  EXPECT_NEAR(reports::ClopperPearsonUpper(0, 90), 1 - std::pow(0.01, 1.0 / 90), 1e-9);
  EXPECT_NEAR(reports::ClopperPearsonUpper(0, 500), 0.0091681, 1e-6);
  EXPECT_NEAR(reports::ClopperPearsonUpper(5, 500), 0.0260050, 1e-6);
  EXPECT_EQ(reports::ClopperPearsonUpper(3, 3), 1.0);
  EXPECT_LT(reports::ClopperPearsonUpper(1, 100), reports::ClopperPearsonUpper(2, 100));
}

TEST(SweepStatistics, QuantilesWilsonAndSpearman) {
  std::vector<double> v{5, 1, 4, 2, 3};
  EXPECT_DOUBLE_EQ(reports::Quantile(v, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(reports::Quantile(v, 0.25), 2.0);
  EXPECT_DOUBLE_EQ(reports::Quantile(v, 0.95), 4.8);
  // Wilson 95% of 8 of 10: [0.490, 0.943] (Newcombe 1998, Table I's method 3)
  const auto [lo, hi] = reports::Wilson(8, 10);
  EXPECT_NEAR(lo, 0.4902, 1e-4);
  EXPECT_NEAR(hi, 0.9433, 1e-4);
  EXPECT_DOUBLE_EQ(reports::Spearman({1, 2, 3, 4}, {10, 20, 30, 1e9}), 1.0);  // monotone, whatever the scale
  EXPECT_DOUBLE_EQ(reports::Spearman({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0);
  EXPECT_NEAR(reports::Spearman({1, 2, 3, 4}, {1, 1, 2, 2}), 0.8944, 1e-4);  // ties share their mean rank
  EXPECT_DOUBLE_EQ(reports::Spearman({1, 2, 3}, {7, 7, 7}), 0.0);
  EXPECT_TRUE(std::isnan(reports::Spearman({1, std::nan(""), 3}, {1, 2, 3})));
  EXPECT_EQ(reports::Wilson(0, 10).first, 0.0);
  EXPECT_EQ(reports::Wilson(10, 10).second, 1.0);
}

}  // namespace
}  // namespace hydroarc
