#pragma once
// A sweep over a population of plants as the reports see it: plants.csv (what each plant
// drew) and runs.csv (every controller on every set of every plant), read back, and what
// they say across the population: quantiles of μ and M, divergence rates, each claim's pass
// rate with a 95% Wilson interval, which drawn parameter drives each controller's M
// (Spearman), the worst plant of each controller. Nothing here knows how a run was simulated.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "hydroarc/reports/noise_floor.hpp"
#include "hydroarc/reports/report.hpp"

namespace hydroarc::reports {

/// One row of runs.csv, compact (~56 bytes: a sweep's summary holds every run's metrics).
struct SweepRun {
  std::uint64_t plant = 0;
  int set = 0;
  std::uint32_t controller = 0;  ///< index into SweepData::controllers
  bool ok = true;                ///< false: diverged (runs.csv has the reason)
  bool limit_cycle = false;      ///< a sustained oscillation of e (bench/core/oscillation.hpp)
  float oscillation_Hz = 0, oscillation_amp_rad = 0;
  double mu = 0, max = 0, sigma = 0, rms = 0, mean_e = 0;
};

struct SweepData {
  std::filesystem::path dir;
  std::vector<std::string> parameters;       ///< the drawn keys, in plants.csv's order
  std::vector<std::uint64_t> plants;         ///< plant ids, in file order
  std::vector<std::vector<double>> drawn;    ///< drawn[i][j]: plant i's value of parameter j
  std::vector<std::string> identification;   ///< per plant: "ok", "refused" or "invalid" (a draw its checks refused: not run)
  std::vector<SweepRun> runs;                ///< plant-major, then set, then controller
  std::map<std::size_t, std::string> reasons;  ///< index into runs -> why it diverged (diverged runs only)
  std::vector<std::string> controllers;      ///< in first-appearance order
  ControllerLabels labels;                   ///< from DIR/controllers.csv
  bool Valid(std::size_t i) const { return identification[i] != "invalid"; }
};

/// Reads DIR/plants.csv and DIR/runs.csv, streamed row by row into numbers; throws
/// std::runtime_error naming file and line.
SweepData ReadSweep(const std::filesystem::path& dir);

struct Quantiles {
  double p05 = 0, p25 = 0, p50 = 0, p75 = 0, p95 = 0;
};
struct SweepCell {  ///< one controller on one set, over the plants
  std::string controller;
  int set = 0;
  std::size_t runs = 0, diverged = 0;
  std::size_t limit_cycles = 0;  ///< runs that did not diverge but never settled
  std::size_t above_bound = 0;   ///< runs with M > 5e-3 rad or diverged: the tail
  double above_lo = 0, above_hi = 0;  ///< its 95% Wilson interval, as a fraction of the runs
  Quantiles mu, max;  ///< over the runs that did not diverge
};
struct ClaimRate {
  std::string id, text;
  std::size_t passed = 0, tied = 0, plants = 0;  ///< tied: no comparison against, one inside the noise floor
  double lo = 0, hi = 0;  ///< 95% Wilson interval of the pass rate
};
/// The paper's bound over the plants, per controller: a plant fails if a run diverged or its
/// M exceeds 5e-3 rad in any of the four sets.
struct BoundRate {
  std::string controller;
  /// plants: those with at least one run of this controller (a claim's rate counts only the
  /// plants with every run, so the two may differ on a sweep with missing rows).
  std::size_t plants = 0, failing = 0;
  double upper99 = 0;                ///< one-sided 99% Clopper-Pearson bound of the failure rate
  std::vector<std::uint64_t> failing_plants;  ///< all of them, in plant order
  /// Over all of the controller's runs, the four sets pooled (a diverged run as +∞): the median
  /// μ and M and the 95th percentile of M (rad), and the runs that hold a limit cycle.
  double mu_p50 = 0, max_p50 = 0, max_p95 = 0;
  std::size_t limit_cycles = 0;
};
struct Sensitivity {
  std::string controller, parameter;
  double rho = 0;  ///< Spearman rank correlation of the drawn value with M (max over the sets)
};
struct WorstPlant {
  std::string controller;
  std::uint64_t plant = 0;
  int set = 0;
  double max = 0;
  std::string status;  ///< "ok", or "diverged: " and runs.csv's reason
};
/// One of a controller's worst plants, with its drawn values.
struct TailPlant {
  std::string controller;
  std::size_t plant_index = 0;  ///< into SweepData::plants
  double max = 0;               ///< M, max over the sets (inf: diverged)
  bool limit_cycle = false;
};
/// How far one drawn parameter moves a controller's M: the median M (max over the sets; a
/// diverged plant counts as +∞) of the plants in the top fifth of its drawn values against
/// that of the bottom fifth (issue 37's measure of how much a ranking is the dead band's).
struct FifthsRatio {
  std::string controller, parameter;
  std::size_t plants_per_fifth = 0;
  double bottom_M = 0, top_M = 0;  ///< rad
  double ratio() const { return top_M / bottom_M; }
};
/// The drawn key of the spool's overlap, whose fifths every sweep summary reports when drawn.
inline constexpr const char* kOverlapParameter = "plant.valve_imperfections.overlap";

struct SweepSummary {
  std::size_t plants = 0;
  std::size_t invalid = 0;                  ///< drawn plants the config's checks refused (not run)
  std::vector<SweepCell> cells;             ///< controller-major, then set
  std::vector<ClaimRate> claims;            ///< the claims metrics decide (EvaluateMetricClaims)
  std::vector<BoundRate> bound;             ///< per controller: M <= 5e-3 rad in all four sets
  std::vector<Sensitivity> sensitivities;   ///< per controller, by |ρ| descending
  std::vector<WorstPlant> worst;            ///< per controller
  std::vector<TailPlant> tail;              ///< per controller, its three worst plants, worst first
  std::vector<FifthsRatio> overlap_fifths;  ///< per controller, if the overlap was drawn (kOverlapParameter)
};

/// `noise`: the claims' ties (the default study's relative spreads, applied to each plant's
/// values); empty, as in `hydroarc sweep`'s own claims.csv, every comparison is strict.
SweepSummary Summarise(const SweepData& data, const NoiseFloor& noise = {});

/// Linear-interpolation quantile (type 7) of `v`, q in [0, 1]; `v` is sorted in place.
double Quantile(std::vector<double>& v, double q);
/// Spearman's ρ with average ranks for ties (+inf ranks last); 0 if either side is constant,
/// NaN if either holds a NaN.
double Spearman(const std::vector<double>& x, const std::vector<double>& y);
/// The |ρ| above which Spearman's ρ over n plants differs from 0 at two-sided level `alpha`,
/// Bonferroni-corrected over `tests` parameters (the large-sample null distribution of ρ: normal with sd 1/√(n−1)).
double SpearmanThreshold(std::size_t n, double alpha = 0.05, std::size_t tests = 1);
/// The 95% Wilson score interval of `passed` of `n`.
std::pair<double, double> Wilson(std::size_t passed, std::size_t n);

/// The one-sided upper confidence bound of a failure rate with k failures in n trials
/// (Clopper & Pearson 1934): the p at which P(X ≤ k | n, p) = 1 − confidence. 0 of 90 at 99%:
/// 5.0%; 0 of 500: 0.92%. k = n gives 1.
double ClopperPearsonUpper(std::size_t k, std::size_t n, double confidence = 0.99);

/// summary.csv, claims.csv, sensitivities.csv and (if the overlap was drawn) overlap_fifths.csv
/// of a sweep directory, written atomically.
void WriteSweepSummary(const SweepSummary& s, const std::filesystem::path& dir);

/// The report's "Across N plants" section, with its figures (M per controller and set as box
/// plots, the claims' pass rates, the sensitivities) drawn into `figures_dir`.
/// `replay` is the command prefix that replays one run, e.g. "hydroarc run --sweep results/sweep".
std::string SweepSection(const SweepData& data, const SweepSummary& s, const std::filesystem::path& figures_dir,
                         const std::string& replay);

}  // namespace hydroarc::reports
