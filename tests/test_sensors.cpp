#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "hydroarc/plant/sensors.hpp"
#include "hydroarc/plant/ziggurat.hpp"

namespace hydroarc {
namespace {

TEST(Sensors, AngleQuantisationStepIsTheEncodersResolution) {
  SensorParams p;
  p.angle_noise_rad = 0;
  Sensors s(p);
  const double step = 2 * M_PI / 65536.0;
  ASSERT_NEAR(p.angle_resolution_rad, 9.5874e-5, 1e-9);
  JointState x = JointState::Zero();
  double previous = s.Sample(x).q_rad;
  int changes = 0;
  for (int i = 1; i <= 2000; ++i) {
    x[kQ] = i * 1.3e-6;
    const double q = s.Sample(x).q_rad;
    const double counts = q / step;
    EXPECT_NEAR(counts, std::round(counts), 1e-9);
    EXPECT_LE(std::abs(q - x[kQ]), 0.5 * step + 1e-15);
    if (q != previous) {
      EXPECT_NEAR(q - previous, step, 1e-12);
      ++changes;
    }
    previous = q;
  }
  EXPECT_EQ(changes, static_cast<int>(std::round(2000 * 1.3e-6 / step)));
}

TEST(Sensors, PressureQuantisationAndNoiseLevel) {
  SensorParams p;
  Sensors s(p);
  EXPECT_NEAR(s.pressure_step(), 25e6 / 65536.0, 1e-9);
  JointState x = JointState::Zero();
  x[kP1] = 5e6;
  double sum = 0, sum_sq = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double m = s.Sample(x).p1_Pa;
    EXPECT_NEAR(m / s.pressure_step(), std::round(m / s.pressure_step()), 1e-6);
    sum += m - 5e6;
    sum_sq += (m - 5e6) * (m - 5e6);
  }
  EXPECT_NEAR(sum / n, 0.0, 200.0);
  EXPECT_NEAR(std::sqrt(sum_sq / n), std::hypot(p.pressure_noise_Pa, s.pressure_step() / std::sqrt(12.0)), 150.0);
}

TEST(Ziggurat, DrawsTheStandardNormal) {
  // 10^6 variates: moments, the tails past 2, 3 and the ziggurat's own start R = 3.44 (where
  // the tail algorithm takes over), and Kolmogorov-Smirnov's distance to Φ (its 1% critical
  // value is 1.63/sqrt(n) = 1.6e-3).
  const ZigguratNormal normal;
  std::mt19937_64 engine(42);
  constexpr int n = 1000000;
  std::vector<double> v(n);
  double sum = 0, sum2 = 0, sum4 = 0;
  int beyond2 = 0, beyond3 = 0, beyond_r = 0;
  for (double& x : v) {
    x = normal(engine);
    sum += x, sum2 += x * x, sum4 += x * x * x * x;
    beyond2 += std::abs(x) > 2, beyond3 += std::abs(x) > 3, beyond_r += std::abs(x) > ZigguratNormal::kR;
  }
  EXPECT_NEAR(sum / n, 0.0, 5e-3);        // σ/√n = 1e-3
  EXPECT_NEAR(sum2 / n, 1.0, 5e-3);       // √2/√n = 1.4e-3
  EXPECT_NEAR(sum4 / n, 3.0, 0.05);       // √96/√n = 1e-2
  auto tail = [](double x) { return std::erfc(x / std::numbers::sqrt2); };
  EXPECT_NEAR(beyond2 / double(n), tail(2), 5 * std::sqrt(tail(2) / n));
  EXPECT_NEAR(beyond3 / double(n), tail(3), 5 * std::sqrt(tail(3) / n));
  EXPECT_NEAR(beyond_r / double(n), tail(ZigguratNormal::kR), 5 * std::sqrt(tail(ZigguratNormal::kR) / n));
  std::sort(v.begin(), v.end());
  double ks = 0;
  for (int i = 0; i < n; ++i) {
    const double F = 0.5 * std::erfc(-v[i] / std::numbers::sqrt2);
    ks = std::max({ks, std::abs(F - double(i) / n), std::abs(F - double(i + 1) / n)});
  }
  EXPECT_LT(ks, 1.6e-3);
}

TEST(Sensors, ThePolarGeneratorIsTheStandardLibrarysNormal) {
  SensorParams p;
  p.angle_resolution_rad = 0;  // no quantisation: the noise itself is seen
  p.normal_generator = "polar";
  Sensors s(p, 3);
  std::mt19937_64 rng(static_cast<std::uint64_t>(p.seed) * 0x9E3779B97F4A7C15ULL + 3);
  std::normal_distribution<double> normal;
  const JointState x = JointState::Zero();
  for (int i = 0; i < 10; ++i) {
    const Measurement m = s.Sample(x);
    EXPECT_EQ(m.q_rad, p.angle_noise_rad * normal(rng));
    for (int k = 0; k < 3; ++k) normal(rng);  // the pressures' draws
  }
}

TEST(Sensors, SameSeedSameNumbersOtherSeedOthers) {
  SensorParams p;
  Sensors a(p), b(p), c(p, 1);
  JointState x = JointState::Zero();
  x[kP1] = 3e6;
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const Measurement ma = a.Sample(x), mb = b.Sample(x), mc = c.Sample(x);
    EXPECT_EQ(ma.q_rad, mb.q_rad);
    EXPECT_EQ(ma.p1_Pa, mb.p1_Pa);
    differs = differs || ma.p1_Pa != mc.p1_Pa;
  }
  EXPECT_TRUE(differs);
}

}  // namespace
}  // namespace hydroarc
