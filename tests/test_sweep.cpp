// The sweep: what the ranges file accepts and refuses, that plant k is a function of (S, k)
// alone (threads, shards, order), that a merge gives an unsharded run's bytes, that a replay
// gives the row's metrics, and the statistics of the summary.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include <gtest/gtest.h>

#include "hydroarc/bench/core/config_io.hpp"
#include "hydroarc/bench/core/files.hpp"
#include "hydroarc/bench/population/sweep.hpp"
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

TEST(SweepRanges, RefusesBoundsWhoseDrawsAreNotFinite) {
  // Inside the admissible [0, 1e-9] and > 0, but max / min overflows: every draw but u = 0 was inf.
  EXPECT_EQ(RefusalOf("[plant.cylinder.leakage_m3_s_Pa]\ndistribution = \"log-uniform\"\nmin = 5e-324\nmax = 1e-12\n"
                      "source = \"s\"\n"),
            "r.toml: key 'plant.cylinder.leakage_m3_s_Pa': [5e-324, 1e-12] draws non-finite values (5e-324, inf: max / "
            "min overflows); narrow the bounds");
  EXPECT_EQ(RefusalOf("[plant.cylinder.leakage_m3_s_Pa]\ndistribution = \"log-uniform\"\nmin = 1e-300\nmax = 1e-12\n"
                      "source = \"s\"\n"),
            "accepted");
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
  const fs::path root = fs::path(testing::TempDir()) / "hydroarc_test_sweep";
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
  const fs::path root = fs::path(testing::TempDir()) / "hydroarc_test_sweep_invalid";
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

// The ranges of a sweep whose every draw the config refuses: a control period below the
// controller's delay (2e-4 s), which the check names by the delay's key.
const char* kEveryDrawRefused =
    "[plant.sampling.period_s]\ndistribution = \"uniform\"\nmin = 2.0e-5\nmax = 1.0e-4\nsource = \"test\"\n";

SweepSpec SmallSweepOf(const std::string& ranges, std::uint64_t seed, std::size_t plants) {
  StudyConfig base;
  base.identification.duration_s = 12;
  base.trajectories.sine.periods = 2;
  return MakeSweepSpec(base, ranges, "r.toml", seed, plants);
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

TEST(Sweep, ASweepThatRanNoValidPlantFailsWithTheCausesAndLeavesNothing) {
  const fs::path root = fs::path(testing::TempDir()) / "hydroarc_test_sweep_none_valid";
  fs::remove_all(root);
  const SweepSpec spec = SmallSweepOf(kEveryDrawRefused, 1, 2);
  const std::string e = ErrorOf([&] { RunSweep(spec, {2, {}, false}, root / "whole"); });
  EXPECT_EQ(e, "sweep: no valid plant among 2: 2 refused: plant.sampling.delay_s (2); the first: plant 0 of the sweep: "
               "key 'plant.sampling.delay_s': the delay must be shorter than the period");
  EXPECT_FALSE(fs::exists(root / "whole"));
  // Into a directory that exists: none of this sweep's files stay (the other file does).
  fs::create_directories(root / "kept");
  { std::ofstream(root / "kept" / "notes.txt") << "mine\n"; }
  EXPECT_THROW(RunSweep(spec, {2, {}, false}, root / "kept"), std::runtime_error);
  EXPECT_EQ(std::distance(fs::directory_iterator(root / "kept"), fs::directory_iterator()), 1);
  // The parts may hold no valid plant (a part's plants may be few); their merge may not.
  RunSweep(spec, {1, {0, 2}, false}, root / "p0");
  RunSweep(spec, {1, {1, 2}, false}, root / "p1");
  EXPECT_EQ(ErrorOf([&] { MergeSweeps({root / "p0", root / "p1"}, root / "merged"); })
                .rfind("sweep-merge: no valid plant among 2: 2 refused: plant.sampling.delay_s (2)", 0),
            0u);
  EXPECT_FALSE(fs::exists(root / "merged"));
  fs::remove_all(root);
}

// Rewrites one file of a copy of the parts.
void Edit(const fs::path& file, const std::function<std::string(std::string)>& change) {
  const std::string text = ReadTextFile(file);
  std::ofstream(file, std::ios::trunc) << change(text);
}

std::string ReplaceFirst(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? text : text.replace(at, from.size(), to);
}

// root/a and root/b copied afresh to root/bad.
void CopyParts(const fs::path& root) {
  fs::remove_all(root / "bad");
  fs::create_directories(root / "bad");
  for (const char* p : {"a", "b"}) fs::copy(root / p, root / "bad" / p);
}

TEST(Sweep, AMergeChecksEachPartAgainstItsManifestAndLeavesNothingWhenRefused) {
  const fs::path root = fs::path(testing::TempDir()) / "hydroarc_test_sweep_merge_checks";
  fs::remove_all(root);
  const SweepSpec spec = SmallSweep(7, 3);
  // Directory names that sort against the shards' order: the merge goes by the recorded index.
  RunSweep(spec, {2, {0, 2}, false}, root / "b");  // plant 0
  RunSweep(spec, {2, {1, 2}, false}, root / "a");  // plants 1, 2
  MergeSweeps({root / "a", root / "b"}, root / "good");
  {
    const reports::SweepData d = reports::ReadSweep(root / "good");
    ASSERT_EQ(d.plants.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(d.plants[k], k);
  }
  const std::string runs = ReadTextFile(root / "a" / "runs.csv");
  const std::string second_row = runs.substr(runs.find('\n') + 1, runs.find('\n', runs.find('\n') + 1) - runs.find('\n'));
  struct Case {
    const char* name;
    const char* file;
    std::function<std::string(std::string)> change;
    const char* reason;
  };
  const Case cases[] = {
      {"empty runs", "runs.csv", [](std::string) { return std::string(); }, "the header is not the sweep's"},
      {"header only", "runs.csv", [](std::string t) { return t.substr(0, t.find('\n') + 1); }, "has 0 runs"},
      {"cut", "runs.csv", [](std::string t) { return t.substr(0, t.size() - 9); }, "the file was cut"},
      {"cut at a line", "runs.csv", [](std::string t) { return t.substr(0, t.rfind('\n', t.size() - 2) + 1); },
       "runs, its 2 valid plants"},
      {"moved to another plant", "runs.csv", [](std::string t) { return ReplaceFirst(t, "\n1,1,", "\n2,1,"); },
       "line 2: expected plant 1, set 1"},
      {"set 7", "runs.csv", [](std::string t) { return ReplaceFirst(t, "\n1,1,", "\n1,7,"); }, "expected plant 1, set 1"},
      {"unknown controller", "runs.csv", [](std::string t) { return ReplaceFirst(t, ",arc,", ",zzz,"); }, "controller arc"},
      {"duplicated row", "runs.csv", [&](std::string t) { return ReplaceFirst(t, second_row, second_row + second_row); },
       "runs, its 2 valid plants"},
      {"edited number", "runs.csv", [](std::string t) { return ReplaceFirst(t, "e-0", "e-1"); },
       "the file was changed after the sweep wrote it"},
      {"edited plant", "plants.csv", [](std::string t) { return ReplaceFirst(t, "\n1,", "\n2,"); }, "expected plant 1"},
      {"edited controllers", "controllers.csv", [](std::string t) { return t + "\n"; }, "controllers.csv: FNV-1a"},
  };
  for (const Case& c : cases) {
    CopyParts(root);
    Edit(root / "bad" / "a" / c.file, c.change);
    const std::string e = ErrorOf([&] { MergeSweeps({root / "bad" / "a", root / "bad" / "b"}, root / "bad" / "out"); });
    EXPECT_NE(e.find(c.reason), std::string::npos) << c.name << ": " << e;
    EXPECT_FALSE(fs::exists(root / "bad" / "out")) << c.name;
    EXPECT_EQ(std::distance(fs::directory_iterator(root / "bad"), fs::directory_iterator()), 2) << c.name;
  }
  // Shard files swapped: each part's rows are not its recorded plants.
  CopyParts(root);
  fs::copy_file(root / "a" / "shard.toml", root / "bad" / "b" / "shard.toml", fs::copy_options::overwrite_existing);
  fs::copy_file(root / "b" / "shard.toml", root / "bad" / "a" / "shard.toml", fs::copy_options::overwrite_existing);
  EXPECT_NE(ErrorOf([&] { MergeSweeps({root / "bad" / "a", root / "bad" / "b"}, root / "bad" / "out"); })
                .find("plants.csv has 2 plants, shard 0 of 2 has 1"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(root / "bad" / "out"));
  // A refused merge into an existing --out leaves it as it was; one that succeeds replaces
  // its own files and keeps the others (hydroarc_mpi's --out holds the parts).
  fs::create_directories(root / "out");
  { std::ofstream(root / "out" / "notes.txt") << "mine\n"; }
  { std::ofstream(root / "out" / "shard.toml") << "stale\n"; }
  EXPECT_THROW(MergeSweeps({root / "bad" / "a", root / "bad" / "b"}, root / "out"), std::runtime_error);
  EXPECT_EQ(std::distance(fs::directory_iterator(root / "out"), fs::directory_iterator()), 2);
  EXPECT_EQ(std::distance(fs::directory_iterator(root), fs::directory_iterator()), 5);  // a, b, good, bad, out
  MergeSweeps({root / "a", root / "b"}, root / "out");
  EXPECT_EQ(Slurp(root / "out" / "runs.csv"), Slurp(root / "good" / "runs.csv"));
  EXPECT_EQ(Slurp(root / "out" / "notes.txt"), "mine\n");
  EXPECT_FALSE(fs::exists(root / "out" / "shard.toml"));

  // Every key of sweep.toml a replay uses is under its digest: an edit of any is refused,
  // naming the key 'digest', before a plant is run.
  const std::string sweep_toml = Slurp(root / "good" / "sweep.toml");
  const std::vector<std::pair<std::string, std::string>> edits = {
      {"plugins = []", "plugins = [\"build/libmine.so\"]\nplugin_digests_was = []"},
      {"plugin_digests = []", "plugin_digests = [\"0123456789abcdef\"]"},
      {"controllers = [\"arc\"", "controllers = [\"drc\", \"arc\""},
      {"built = \"", "built = \"x"},
      {"seed = ", "seed = 1"},
  };
  for (const auto& [from, to] : edits) {
    Edit(root / "good" / "sweep.toml", [&](std::string) { return ReplaceFirst(sweep_toml, from, to); });
    const std::string e = ErrorOf([&] { ReplaySweepRun(root / "good", 0, 1, "arc", false); });
    EXPECT_NE(e.find("sweep.toml: key '"), std::string::npos) << to << ": " << e;
    EXPECT_TRUE(e.find("key 'digest'") != std::string::npos || e.find("key 'plugin_digests'") != std::string::npos)
        << to << ": " << e;
  }
  Edit(root / "good" / "sweep.toml", [&](std::string) { return ReplaceFirst(sweep_toml, "controllers = [\"arc\"", "controllers = [\"nosuch\", \"arc\""); });
  EXPECT_NE(ErrorOf([&] { ReplaySweepRun(root / "good", 0, 1, "arc", false); }).find("'nosuch' is not a registered controller"),
            std::string::npos);
  fs::remove_all(root);
}

TEST(Sweep, AReplayWithAnotherBuildOfItsPluginIsRefusedWithBothDigests) {
  // A genuine sweep.toml (its digest over the plug-in's path and FNV-1a) replayed where that
  // plug-in is not loaded: refused with the sweep's digest and what is loaded here.
  const fs::path root = fs::path(testing::TempDir()) / "hydroarc_test_sweep_plugin_build";
  fs::remove_all(root);
  SweepSpec spec = SmallSweep(3, 1);
  spec.plugins = {"build/libmine.so"};
  spec.plugin_digests = {"0123456789abcdef"};
  spec.digest = SweepDigest(spec);
  RunSweep(spec, {1, {}, false}, root);
  EXPECT_EQ(ErrorOf([&] { ReplaySweepRun(root, 0, 1, "arc", false); }),
            (root / "sweep.toml").string() +
                ": the sweep ran plug-in build/libmine.so with FNV-1a 0123456789abcdef; loaded here: no plug-in: another "
                "build of a plug-in gives other numbers than the sweep's rows (replay with the file the sweep ran)");
  fs::remove_all(root);
}

TEST(Sweep, AWorstPlantThatDivergedSaysWhy) {
  const fs::path root = fs::path(testing::TempDir()) / "hydroarc_test_sweep_diverged";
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

// Ten plants drawn with overlaps 0..9 (out of order in the file), one controller whose M is 1e-3
// rad on the two smallest, 3e-3 on the two largest and 2e-3 between: 3× from fifth to fifth.
reports::SweepData FifthsSweep() {
  reports::SweepData d;
  d.parameters = {"plant.supply.pressure", reports::kOverlapParameter};
  d.controllers = {"pid"};
  for (std::uint64_t k = 0; k < 10; ++k) {
    const double overlap = static_cast<double>((k * 7) % 10);  // a permutation of 0..9
    d.plants.push_back(k);
    d.drawn.push_back({1.0, overlap});
    d.identification.push_back("ok");
    for (int set = 1; set <= 4; ++set) {
      reports::SweepRun r;
      r.plant = k, r.set = set;
      r.max = overlap < 2 ? 1e-3 : overlap >= 8 ? 3e-3 : 2e-3;
      r.max *= set == 2 ? 1.0 : 0.5;  // the plant's M is its worst set's
      d.runs.push_back(r);
    }
  }
  return d;
}

TEST(SweepStatistics, OverlapFifthsCompareTheMediansOfTheTopAndBottomFifthOfDrawnOverlaps) {
  reports::SweepData d = FifthsSweep();
  reports::SweepSummary s = reports::Summarise(d);
  ASSERT_EQ(s.overlap_fifths.size(), 1u);
  EXPECT_EQ(s.overlap_fifths[0].plants_per_fifth, 2u);
  EXPECT_DOUBLE_EQ(s.overlap_fifths[0].bottom_M, 1e-3);
  EXPECT_DOUBLE_EQ(s.overlap_fifths[0].top_M, 3e-3);
  EXPECT_DOUBLE_EQ(s.overlap_fifths[0].ratio(), 3.0);
  // A diverged plant in the top fifth counts as +inf: the median of {3e-3, inf} is inf.
  for (reports::SweepRun& r : d.runs)
    if (d.drawn[r.plant][1] == 9 && r.set == 3) r.ok = false;
  s = reports::Summarise(d);
  EXPECT_TRUE(std::isinf(s.overlap_fifths[0].top_M));
  // An invalid draw (never run) takes no part: with plant "overlap 0" invalid, 9 plants remain,
  // a fifth is one plant, the bottom one "overlap 1" (the invalid one would count as M = 0).
  d = FifthsSweep();
  for (std::size_t i = 0; i < d.plants.size(); ++i)
    if (d.drawn[i][1] == 0) d.identification[i] = "invalid";
  std::erase_if(d.runs, [&](const reports::SweepRun& r) { return d.drawn[r.plant][1] == 0; });
  s = reports::Summarise(d);
  EXPECT_EQ(s.overlap_fifths[0].plants_per_fifth, 1u);
  EXPECT_DOUBLE_EQ(s.overlap_fifths[0].bottom_M, 1e-3);
  // Without the overlap drawn, nothing.
  d = FifthsSweep();
  d.parameters[1] = "plant.valve.natural_frequency_Hz";
  EXPECT_TRUE(reports::Summarise(d).overlap_fifths.empty());
}

}  // namespace
}  // namespace hydroarc
