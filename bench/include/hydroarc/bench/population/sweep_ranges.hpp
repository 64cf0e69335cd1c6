#pragma once
// The population of plants a sweep draws from: for each uncertain plant parameter a
// distribution, its bounds and where the range comes from (bench/configs/sweep_ranges.toml).
// Plant k of a sweep with seed S is a function of (S, k) alone: its draws and its sensor-noise
// seed come from one counter-based stream, so no thread, shard or order of work changes it.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "hydroarc/bench/core/study_config.hpp"

namespace hydroarc {

enum class Distribution { kUniform, kLogUniform, kTruncatedNormal };

/// One uncertain parameter: a real-valued `plant.*` key of the config and how it is drawn.
/// Uniform and log-uniform on [min, max]; the truncated normal N(mean, sd) restricted to it.
struct SweepParameter {
  std::string key;  ///< dotted config key, e.g. "plant.valve.natural_frequency_Hz"
  Distribution distribution = Distribution::kUniform;
  double min = 0, max = 0, mean = 0, sd = 0;
  std::string source;  ///< why this range
};

struct SweepRanges {
  std::string file;                     ///< where it was read from ("" for none)
  std::vector<SweepParameter> parameters;  ///< sorted by key
};

/// Reads a ranges file: one table per parameter, named by its config key, with
/// `distribution` ("uniform", "log-uniform", "normal"), `min`, `max`, for "normal" `mean`
/// and `sd`, and `source`. Throws ConfigError naming the file, the key and the reason: an
/// unknown or non-real parameter, an inverted bound, a log-uniform bound <= 0, a range outside
/// the parameter's admissible one, a normal with almost no mass inside its bounds.
SweepRanges ReadSweepRanges(const std::string& path);
SweepRanges ParseSweepRanges(const std::string& toml_text, const std::string& file);

/// The random stream of one quantity of plant k in a sweep with seed S: SplitMix64 started
/// from a hash of (S, k, what). Each parameter has its own stream (`what` = its key), so
/// adding a parameter to the ranges does not move the others' draws.
class PlantStream {
 public:
  PlantStream(std::uint64_t sweep_seed, std::uint64_t plant, std::string_view what);
  std::uint64_t Next();  ///< 64 random bits
  double Uniform();      ///< in [0, 1), 53 bits
  double Normal();       ///< standard normal (Box-Muller, one of the pair)

 private:
  std::uint64_t state_;
};

/// The sensor-noise seed of plant k (plant.sensors.seed), in [0, 2^31).
int PlantNoiseSeed(std::uint64_t sweep_seed, std::uint64_t plant);


/// Plant k: `base` with the drawn values applied (in the ranges' key order) and its own
/// sensor-noise seed. `drawn` receives the values in the same order. Throws ConfigError
/// if the drawn plant is inconsistent (e.g. bounds that let a precharge exceed the relief).
StudyConfig DrawPlant(const StudyConfig& base, const SweepRanges& ranges, std::uint64_t sweep_seed, std::uint64_t plant,
                      std::vector<double>* drawn);

}  // namespace hydroarc
