#include "hydroarc/bench/core/oscillation.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include <unsupported/Eigen/FFT>

namespace hydroarc {

namespace {

struct Line {
  bool oscillates = false;
  double frequency_Hz = 0, amplitude_rad = 0;
};

// One window: least-squares line removed, Hann window, the band's strongest line.
Line AnalyseWindow(std::span<const double> x, const OscillationSpec& s, Eigen::FFT<double>& fft,
                   std::vector<double>& buf, std::vector<std::complex<double>>& spectrum) {
  const std::size_t n = x.size();
  const double nd = static_cast<double>(n);
  double mean = 0, slope_num = 0, slope_den = 0;
  for (double v : x) mean += v;
  mean /= nd;
  for (std::size_t i = 0; i < n; ++i) {
    const double c = static_cast<double>(i) - 0.5 * (nd - 1);
    slope_num += c * (x[i] - mean);
    slope_den += c * c;
  }
  const double slope = slope_num / slope_den;
  double window_sq = 0;
  buf.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double w = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * static_cast<double>(i) / nd);
    window_sq += w * w;
    buf[i] = w * (x[i] - mean - slope * (static_cast<double>(i) - 0.5 * (nd - 1)));
  }
  fft.fwd(spectrum, buf);
  const double df = 1.0 / (nd * s.period_s);
  const double f_hi = std::min(s.max_frequency_Hz, 0.45 / s.period_s);
  const auto lo = static_cast<std::size_t>(std::ceil(s.min_frequency_Hz / df));
  const auto hi = std::min(static_cast<std::size_t>(std::floor(f_hi / df)), n / 2);
  if (lo + 4 >= hi) return {};
  double band = 0;
  std::size_t peak = lo;
  for (std::size_t k = lo; k <= hi; ++k) {
    band += std::norm(spectrum[k]);
    if (std::abs(spectrum[k]) > std::abs(spectrum[peak])) peak = k;
  }
  // A line is a local peak; a largest value on the band's lower edge is the slope of a
  // spectrum falling from below the band (the error's slow bumps), not a line.
  if (peak < lo + 2) return {};
  double lobe = 0;
  for (std::size_t k = std::max(peak, lo + 2) - 2; k <= std::min(peak + 2, hi); ++k) lobe += std::norm(spectrum[k]);
  // Parseval: a sinusoid of amplitude A holds Σ(w x)² = A² Σw² / 2 in the window, half of it
  // in the positive frequencies' main lobe, so A = 2 (lobe / (n Σw²))^½ whatever its offset
  // from the bin centre.
  Line l;
  l.frequency_Hz = static_cast<double>(peak) * df;
  l.amplitude_rad = 2 * std::sqrt(lobe / (nd * window_sq));
  l.oscillates = band > 0 && l.amplitude_rad >= s.min_amplitude_rad && lobe / band >= s.min_peak_share;
  return l;
}

}  // namespace

OscillationTracker::OscillationTracker(const OscillationSpec& s, std::size_t samples)
    : spec_(s), skip_(static_cast<std::size_t>(std::lround(s.settle_s / s.period_s))),
      window_(static_cast<std::size_t>(std::lround(s.window_s / s.period_s))) {
  if (window_ >= 16 && samples >= skip_ + window_) windows_ = (samples - skip_) / window_;
}

void OscillationTracker::Update(std::span<const double> e) {
  if (analysed_ >= windows_ || skip_ + (analysed_ + 1) * window_ > e.size()) return;  // no window ended
  Eigen::FFT<double> fft;
  std::vector<double> buffer;
  std::vector<std::complex<double>> spectrum;
  for (; analysed_ < windows_ && skip_ + (analysed_ + 1) * window_ <= e.size(); ++analysed_) {
    const Line l = AnalyseWindow(e.subspan(skip_ + analysed_ * window_, window_), spec_, fft, buffer, spectrum);
    in_a_row_ = l.oscillates ? in_a_row_ + 1 : 0;
    longest_ = std::max(longest_, in_a_row_);
    if (!l.oscillates) continue;
    frequencies_.push_back(l.frequency_Hz);
    amplitude_rad_ = std::max(amplitude_rad_, l.amplitude_rad);
  }
}

bool OscillationTracker::Certain() const {
  return windows_ > 0 && longest_ >= 3 &&
         static_cast<double>(frequencies_.size()) / static_cast<double>(windows_) >= spec_.min_fraction;
}

Oscillation OscillationTracker::Result() const {
  Oscillation out;
  if (frequencies_.empty()) return out;
  std::vector<double> f = frequencies_;
  std::nth_element(f.begin(), f.begin() + static_cast<long>(f.size() / 2), f.end());
  out.frequency_Hz = f[f.size() / 2];
  out.amplitude_rad = amplitude_rad_;
  out.fraction = static_cast<double>(f.size()) / static_cast<double>(windows_);
  out.limit_cycle = Certain();
  return out;
}

Oscillation DetectOscillation(std::span<const double> e, const OscillationSpec& s) {
  OscillationTracker tracker(s, e.size());
  tracker.Update(e);
  return tracker.Result();
}

}  // namespace hydroarc
