#pragma once
// The documented, reproducible tuning of every controller family with the same budget:
// an exhaustive grid of the gains its registry entry names (ARC: k1, k2s1, k3s1; PID and
// FF-PID: Kp, Ti, Td; a plug-in: whatever it declares),
// every candidate run on all four sets, cost = Σ_sets (μ + σ + M) (the three statistics the
// paper reports, equally weighted); a diverged run costs +inf. Gains stay fixed across the
// sets, as in the paper. A gain tuned on the nominal plant alone ends at the edge of
// stability, which no rig engineer would ship; so the cost is the worse of the nominal plant
// and the same plant with twice the valve flow gain (a 6 dB gain margin, the same test for
// every controller: it scales every loop's gain alike, model-based or not).
// `hydroarc tune --controller NAME` runs it for any controller that declares a grid.

#include <string>
#include <vector>

#include "hydroarc/bench/core/study_config.hpp"

namespace hydroarc {

inline constexpr double kValveGainMargin = 2.0;

struct TuningCandidate {
  std::vector<double> gains;    ///< one per axis of the grid, in the units of its key
  double cost = 0;              ///< rad, max(cost_nominal, cost_margin)
  double cost_nominal = 0;      ///< rad, Σ_sets (μ + σ + M) on the nominal plant
  double cost_margin = 0;       ///< rad, the same with kValveGainMargin x valve flow (+inf if not run)
  bool diverged = false;
};

struct TuningResult {
  std::string controller;
  std::string table;                  ///< the [controllers.TABLE] the gains belong to
  std::vector<std::string> keys;      ///< the grid's keys, in axis order
  std::vector<TuningCandidate> candidates;  ///< in grid order
  TuningCandidate best;
};

/// The registry entry of a controller that declares a grid; throws std::invalid_argument, naming
/// the tunable ones, otherwise.
const ControllerEntry& TunableController(const std::string& controller);

/// The points of the entry's grid, first axis outermost.
std::vector<std::vector<double>> GridPoints(const ControllerEntry& entry);

/// Every candidate of the controller's grid; throws std::invalid_argument for an unknown
/// controller or one that declares no grid.
TuningResult TuneController(const StudyConfig& config, const std::string& controller, unsigned threads = 0);

/// Sets [controllers.TABLE].KEY = gain for each key, through the config's own field finder.
void SetTuningGains(StudyConfig& config, const std::string& table, const std::vector<std::string>& keys,
                    const std::vector<double>& gains);
/// The config's value of [controllers.TABLE].KEY.
double TuningGain(const StudyConfig& config, const std::string& table, const std::string& key);

/// Writes the best gains of `r` into `config`.
void ApplyTuning(const TuningResult& r, StudyConfig& config);

}  // namespace hydroarc
