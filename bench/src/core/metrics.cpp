#include "hydroarc/bench/core/metrics.hpp"

#include <algorithm>
#include <cmath>

namespace hydroarc {

Metrics ComputeMetrics(std::span<const double> e) {
  Metrics m;
  if (e.empty()) return m;
  const double n = static_cast<double>(e.size());
  double sum_abs = 0, sum = 0, sum_sq = 0;
  for (double v : e) {
    sum_abs += std::abs(v);
    sum += v;
    sum_sq += v * v;
    m.max_rad = std::max(m.max_rad, std::abs(v));
  }
  m.mu_rad = sum_abs / n;
  m.mean_e_rad = sum / n;
  m.rms_rad = std::sqrt(sum_sq / n);
  double dev_paper = 0, dev_e = 0;
  for (double v : e) {
    dev_paper += (v - m.mu_rad) * (v - m.mu_rad);
    dev_e += (v - m.mean_e_rad) * (v - m.mean_e_rad);
  }
  m.sigma_rad = std::sqrt(dev_paper / n);
  m.sigma_e_rad = std::sqrt(dev_e / n);
  return m;
}

}  // namespace hydroarc
