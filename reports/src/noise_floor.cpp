#include "hydroarc/reports/noise_floor.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <fstream>
#include <set>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "hydroarc/reports/study_data.hpp"

namespace hydroarc::reports {

NoiseFloor NoiseFloor::Read(const std::filesystem::path& csv) {
  std::ifstream is(csv);
  if (!is) throw std::runtime_error(fmt::format("{}: cannot open", csv.string()));
  std::string line;
  std::getline(is, line);
  if (line != "seed,set,controller,mu_rad,max_rad,sigma_rad")
    throw std::runtime_error(fmt::format("{}: not a noise-floor file (header seed,set,controller,mu_rad,max_rad,sigma_rad)",
                                         csv.string()));
  std::map<std::pair<int, std::string>, std::vector<std::array<double, 3>>> samples;
  std::set<std::string> seeds;
  for (int n = 2; std::getline(is, line); ++n) {
    const auto f = SplitCsv(line);
    try {
      if (f.size() != 6) throw std::invalid_argument("fields");
      std::array<double, 3> v{std::stod(f[3]), std::stod(f[4]), std::stod(f[5])};
      for (double x : v)
        if (!std::isfinite(x)) throw std::invalid_argument("finite");
      samples[{std::stoi(f[1]), f[2]}].push_back(v);
      seeds.insert(f[0]);
    } catch (const std::exception&) {
      throw std::runtime_error(fmt::format("{}: line {}: expected seed,set,controller and three finite numbers: '{}'",
                                           csv.string(), n, line));
    }
  }
  NoiseFloor nf;
  nf.seeds_ = seeds.size();
  for (const auto& [key, rows] : samples) {
    Spread s;
    const double n = static_cast<double>(rows.size());
    for (int m = 0; m < 3; ++m) {
      double sum = 0, sq = 0;
      for (const auto& r : rows) sum += r[m];
      s.mean[m] = sum / n;
      for (const auto& r : rows) sq += (r[m] - s.mean[m]) * (r[m] - s.mean[m]);
      s.sd[m] = rows.size() > 1 ? std::sqrt(sq / (n - 1)) : 0.0;
    }
    nf.cells_[key] = s;
  }
  return nf;
}

double NoiseFloor::Relative(int set, const std::string& controller, Metric m) const {
  const auto it = cells_.find({set, controller});
  if (it == cells_.end()) return 0.0;
  const int i = static_cast<int>(m);
  return it->second.mean[i] > 0 ? it->second.sd[i] / it->second.mean[i] : 0.0;
}

namespace {
int Ordered(double a, double sd_a, double b, double sd_b) {
  if (std::abs(a - b) <= 2 * std::hypot(sd_a, sd_b)) return 0;
  return a < b ? -1 : 1;
}
}  // namespace

int NoiseFloor::Compare(int set, const std::string& ca, double a, const std::string& cb, double b, Metric m) const {
  return Ordered(a, Relative(set, ca, m) * std::abs(a), b, Relative(set, cb, m) * std::abs(b));
}

int NoiseFloor::CompareSets(const std::string& c, int set_a, double a, int set_b, double b, Metric m) const {
  return Ordered(a, Relative(set_a, c, m) * std::abs(a), b, Relative(set_b, c, m) * std::abs(b));
}

NoiseFloor::Range NoiseFloor::RelativeRange(Metric m) const {
  if (cells_.empty()) return {};
  Range r{std::numeric_limits<double>::infinity(), 0.0};
  for (const auto& [key, s] : cells_) {
    const double v = Relative(key.first, key.second, m);
    r.smallest = std::min(r.smallest, v);
    r.largest = std::max(r.largest, v);
  }
  return r;
}

}  // namespace hydroarc::reports
