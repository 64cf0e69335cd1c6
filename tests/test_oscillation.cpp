// The limit-cycle detector on signals whose answer is known: a sustained line is found with
// its frequency and amplitude; tracking error, sensor noise, quantisation hunting and a
// ringing after a start are not limit cycles.
#include <cmath>
#include <numbers>
#include <random>
#include <span>
#include <vector>

#include <gtest/gtest.h>

#include "hydroarc/bench/core/oscillation.hpp"

namespace hydroarc {
namespace {

constexpr double kT = 1e-3;         // s
constexpr double kCount = 9.587e-5;  // rad, the rig's encoder count

// What the encoder and its noise make of e(t) = f(t): noise 2e-5 rad, then quantised.
template <class F>
std::vector<double> Measured(double duration_s, F f, unsigned seed = 3) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 2e-5);
  std::vector<double> e;
  for (double t = 0; t < duration_s; t += kT) e.push_back(kCount * std::round((f(t) + noise(rng)) / kCount));
  return e;
}

OscillationSpec Spec() {
  OscillationSpec s;
  s.min_amplitude_rad = 2 * kCount;
  return s;
}

TEST(Oscillation, ASustainedLineIsALimitCycleWithItsFrequencyAndAmplitude) {
  for (double f : {80.0, 37.3, 12.6}) {  // on a bin and between bins
    const auto e = Measured(12.0, [&](double t) { return 1e-3 * std::sin(2 * std::numbers::pi * f * t); });
    const Oscillation o = DetectOscillation(e, Spec());
    EXPECT_TRUE(o.limit_cycle) << f << " Hz";
    EXPECT_NEAR(o.frequency_Hz, f, 1.0) << f << " Hz";
    EXPECT_NEAR(o.amplitude_rad, 1e-3, 0.1e-3) << f << " Hz";
    EXPECT_DOUBLE_EQ(o.fraction, 1.0) << f << " Hz";
  }
}

TEST(Oscillation, ALineOnTopOfTrackingErrorIsStillFound) {
  const auto e = Measured(12.0, [](double t) {
    return 4e-4 * std::sin(2 * std::numbers::pi * 0.25 * t) + 5e-4 * std::sin(2 * std::numbers::pi * 45 * t);
  });
  const Oscillation o = DetectOscillation(e, Spec());
  EXPECT_TRUE(o.limit_cycle);
  EXPECT_NEAR(o.frequency_Hz, 45, 1.0);
}

TEST(Oscillation, TrackingErrorNoiseAndQuantisationAreNot) {
  // The sine's slow error, much larger than the threshold, with the sensors' noise.
  const auto slow = Measured(12.0, [](double t) { return 2e-3 * std::sin(2 * std::numbers::pi * 0.25 * t); });
  EXPECT_FALSE(DetectOscillation(slow, Spec()).limit_cycle);
  // An arm at rest, one count of hunting and noise: below two counts, the sensor's.
  const auto hunting = Measured(12.0, [](double t) { return 0.6 * kCount * std::sin(2 * std::numbers::pi * 20 * t); });
  EXPECT_FALSE(DetectOscillation(hunting, Spec()).limit_cycle);
  // Broadband error of twice the threshold: no line holds half the band's power.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> wide(0.0, 4e-4);
  std::vector<double> broadband(12000);
  for (double& v : broadband) v = wide(rng);
  EXPECT_FALSE(DetectOscillation(broadband, Spec()).limit_cycle);
}

TEST(Oscillation, ARingingAfterEachStartIsNotSustained) {
  // A 40 Hz mode rung at six starts, decaying in 0.1 s, in windows 0, 1, 3, 4, 6, 7 of the ten
  // (each window 1.024 s from the 1 s settle): more than min_fraction of the windows ring, so
  // only the rule of three windows in a row keeps this from being a cycle.
  const double starts[] = {1.1, 2.224, 4.272, 5.296, 7.344, 8.368};
  const auto e = Measured(12.0, [&](double t) {
    double v = 0;
    for (double t0 : starts)
      if (t >= t0) v += 2e-3 * std::exp(-(t - t0) / 0.1) * std::sin(2 * std::numbers::pi * 40 * (t - t0));
    return v;
  });
  const Oscillation o = DetectOscillation(e, Spec());
  EXPECT_FALSE(o.limit_cycle);
  EXPECT_GE(o.fraction, 0.5);  // the ringing windows are seen, and not taken for a cycle
}

TEST(Oscillation, ARunTooShortToJudgeHoldsNone) {
  const auto e = Measured(1.5, [](double t) { return 1e-3 * std::sin(2 * std::numbers::pi * 80 * t); });
  EXPECT_FALSE(DetectOscillation(e, Spec()).limit_cycle);
}

TEST(Oscillation, TheTrackerIsCertainOnlyWhenNoLaterWindowCanUndoTheVerdict) {
  // A line that starts at 4 s of a 26 s run (a sine set's length): 24 windows, so 6 must
  // oscillate, 3 of them in a row. Fed sample by sample, the tracker is certain at the end of
  // the sixth oscillating window, not before, and its verdict then is the whole run's.
  const auto e = Measured(26.0, [](double t) { return t < 4.0 ? 0.0 : 1e-3 * std::sin(2 * std::numbers::pi * 55 * t); });
  const Oscillation whole = DetectOscillation(e, Spec());
  ASSERT_TRUE(whole.limit_cycle);
  OscillationTracker tracker(Spec(), e.size());
  std::size_t certain_at = 0;
  for (std::size_t n = 1; n <= e.size() && !certain_at; ++n) {
    tracker.Update(std::span(e).first(n));
    if (tracker.Certain()) certain_at = n;
  }
  const std::size_t window = 1024, skip = 1000;
  const std::size_t first_oscillating = (4000 - skip) / window + 1;  // the first window wholly past 4 s
  EXPECT_EQ(certain_at, skip + (first_oscillating + 6) * window);
  EXPECT_TRUE(tracker.Result().limit_cycle);
  EXPECT_EQ(tracker.Result().frequency_Hz, whole.frequency_Hz);
  // Fed whole, the tracker is DetectOscillation, bit for bit, for a cycle and for none.
  for (const auto& signal : {e, Measured(12.0, [](double) { return 0.0; })}) {
    OscillationTracker all(Spec(), signal.size());
    all.Update(signal);
    const Oscillation a = all.Result(), b = DetectOscillation(signal, Spec());
    EXPECT_EQ(a.limit_cycle, b.limit_cycle);
    EXPECT_EQ(a.frequency_Hz, b.frequency_Hz);
    EXPECT_EQ(a.amplitude_rad, b.amplitude_rad);
    EXPECT_EQ(a.fraction, b.fraction);
  }
}

}  // namespace
}  // namespace hydroarc
