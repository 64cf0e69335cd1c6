#pragma once
// The paper's tracking-error statistics (Figures 8-10), e = q - q_d over the whole run.
//   μ = Σ|e_i| / n,  M = max |e_i|,  σ = (Σ (e_i - μ)^2 / n)^(1/2)   as printed,
// i.e. σ is taken about the mean *absolute* error μ. (Read literally the paper's σ mixes
// e and |e|; the usual standard deviation of e would be about mean(e). We print the
// paper's; `sigma_e_rad` is the usual one, for a reader who wants it.) RMS = (Σ e_i^2/n)^½.

#include <span>

namespace hydroarc {

struct Metrics {
  double mu_rad = 0;
  double max_rad = 0;
  double sigma_rad = 0;
  double rms_rad = 0;
  double sigma_e_rad = 0;
  double mean_e_rad = 0;  ///< signed mean: the bias
};

Metrics ComputeMetrics(std::span<const double> e);

}  // namespace hydroarc
