#include "hydroarc/reports/tuning_spread.hpp"

#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

#include "hydroarc/reports/study_data.hpp"

namespace hydroarc::reports {

std::vector<TuningSpread> ReadTuningSpread(const std::filesystem::path& file) {
  std::vector<TuningSpread> rows;
  std::ifstream is(file);
  if (!is) return rows;
  std::string line;
  std::getline(is, line);
  const std::vector<std::string> header = SplitCsv(line);
  if (header.size() < 12 || header[0] != "controller" || header[10] != "median_M_max_rad")
    throw std::runtime_error(fmt::format("{}: not a tuning-spread file (bench/scripts/tune_spread.py writes it)",
                                         file.string()));
  for (int n = 2; std::getline(is, line); ++n) {
    const std::vector<std::string> f = SplitCsv(line);
    try {
      if (f.size() < 12) throw std::invalid_argument("too few fields");
      TuningSpread s;
      s.controller = f[0];
      s.seeds = std::stoul(f[1]);
      s.plants = std::stoul(f[2]);
      s.failing_min = std::stoul(f[3]);
      s.failing_max = std::stoul(f[4]);
      s.mu_min = std::stod(f[5]), s.mu_median = std::stod(f[6]), s.mu_max = std::stod(f[7]);
      s.M_min = std::stod(f[8]), s.M_median = std::stod(f[9]), s.M_max = std::stod(f[10]);
      s.optimiser_seeds = f[11];
      if (s.failing_min > s.failing_max || !(s.M_min <= s.M_max) || !(s.mu_min <= s.mu_max))
        throw std::invalid_argument("a range with its minimum above its maximum");
      rows.push_back(std::move(s));
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("{}: line {}: {}", file.string(), n, e.what()));
    }
  }
  return rows;
}

std::optional<TuningSpread> SpreadOf(const std::vector<TuningSpread>& rows, const std::string& controller) {
  for (const TuningSpread& s : rows)
    if (s.controller == controller) return s;
  return std::nullopt;
}

bool TuningCanReorder(const TuningSpread& a, const TuningSpread& b) {
  const bool one_count = a.failing_min == a.failing_max && b.failing_min == b.failing_max &&
                         a.failing_min == b.failing_min;
  if (one_count) return a.M_min <= b.M_max && b.M_min <= a.M_max;
  return a.failing_min <= b.failing_max && b.failing_min <= a.failing_max;
}

}  // namespace hydroarc::reports
