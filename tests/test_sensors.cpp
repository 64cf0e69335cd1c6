#include <cmath>

#include <gtest/gtest.h>

#include "hydroarc/plant/sensors.hpp"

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
