#pragma once
// The noise floor of a comparison: the default study run again with other sensor-noise seeds
// (noise_floor/metrics.csv: seed,set,controller,mu_rad,max_rad,sigma_rad) gives each metric's
// seed-only spread. Two controllers whose difference lies inside it are tied: the sensors'
// noise alone could reorder them. The spread is kept relative (standard deviation / mean over
// the seeds), so that it scales to the other studies' values, which were run with one seed.

#include <filesystem>
#include <map>
#include <string>
#include <utility>

namespace hydroarc::reports {

enum class Metric { kMu = 0, kMax = 1, kSigma = 2 };

class NoiseFloor {
 public:
  /// No noise floor: every comparison is strict.
  NoiseFloor() = default;
  /// Reads the file; throws std::runtime_error naming it and the line.
  static NoiseFloor Read(const std::filesystem::path& csv);

  bool empty() const { return cells_.empty(); }
  std::size_t seeds() const { return seeds_; }
  /// The seed-only relative spread (sd / mean) of a metric; 0 where none was measured.
  double Relative(int set, const std::string& controller, Metric m) const;
  /// -1 when a is smaller than b beyond the noise, +1 when larger, 0 when tied: |a - b| within
  /// twice the standard deviation of the difference, sqrt(sd_a^2 + sd_b^2), each sd the
  /// relative spread times the value.
  int Compare(int set, const std::string& ca, double a, const std::string& cb, double b, Metric m) const;
  /// The same within one controller, across two sets (claim 4a: "worst of all in Set 4").
  int CompareSets(const std::string& controller, int set_a, double a, int set_b, double b, Metric m) const;
  /// The smallest and the largest relative spread of a metric over every set and controller
  /// (each comparison uses its own cells'); {0, 0} when empty.
  struct Range {
    double smallest = 0, largest = 0;
  };
  Range RelativeRange(Metric m) const;

 private:
  struct Spread {
    double mean[3] = {}, sd[3] = {};
  };
  std::map<std::pair<int, std::string>, Spread> cells_;
  std::size_t seeds_ = 0;
};

}  // namespace hydroarc::reports
