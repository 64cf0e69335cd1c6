#pragma once
// The tuning's own spread (`make tune-spread`, bench/configs/tuning_spread.csv): every family
// tuned with several optimiser seeds on the same training plants, budget and objective, each
// seed's gains judged on the same held-out plants. How far a family's held-out result moves
// with the optimiser's luck alone; a ranking difference that luck can undo is a tie.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace hydroarc::reports {

struct TuningSpread {
  std::string controller;
  std::size_t seeds = 0, plants = 0;        ///< optimiser seeds; held-out plants each was judged on
  std::size_t failing_min = 0, failing_max = 0;
  double mu_min = 0, mu_median = 0, mu_max = 0;  ///< the median μ of a seed's runs, rad: over the seeds
  double M_min = 0, M_median = 0, M_max = 0;     ///< the median M, rad
  std::string optimiser_seeds;                   ///< as the file lists them
};

/// The file's rows; empty if it does not exist. Throws std::runtime_error naming the file and
/// line for a malformed one.
std::vector<TuningSpread> ReadTuningSpread(const std::filesystem::path& file);

/// The row of `controller`, if the file has one.
std::optional<TuningSpread> SpreadOf(const std::vector<TuningSpread>& rows, const std::string& controller);

/// Whether tuning luck alone can reorder two families in a ranking by failing plants, then
/// median M: their failing counts' ranges overlap (and are not one and the same count), or
/// their counts are one and the same and their median M's ranges overlap.
bool TuningCanReorder(const TuningSpread& a, const TuningSpread& b);

}  // namespace hydroarc::reports
