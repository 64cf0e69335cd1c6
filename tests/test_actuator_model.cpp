// The mounting geometry: x'(q) and x''(q) against automatic and numeric differentiation,
// and the sizes EQUATIONS.md derives for the worked example.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "hydroarc/plant/actuator_model.hpp"

namespace hydroarc {
namespace {

TEST(ActuatorModel, LeverMatchesAutomaticDerivativeOfCylinderLength) {
  const ActuatorModel m = ActuatorModel::FromParams(PlantParams{});
  for (double q = -1.0; q <= 1.0; q += 0.05) {
    using Jet = ceres::Jet<double, 1>;
    const Jet L = m.CylinderLength(Jet(q, 0));
    EXPECT_NEAR(m.Lever(q), L.v[0], 1e-14) << "q = " << q;
    const Jet xp = m.Lever(Jet(q, 0));
    EXPECT_NEAR(m.LeverDerivative(q), xp.v[0], 1e-13) << "q = " << q;
  }
}

TEST(ActuatorModel, KinematicsAtAgreesWithTheTemplatedFunctions) {
  const ActuatorModel m = ActuatorModel::FromParams(PlantParams{});
  for (double q = -1.0; q <= 1.0; q += 0.1) {
    const ActuatorModel::Kinematics k = m.KinematicsAt(q);
    EXPECT_NEAR(k.length, m.CylinderLength(q), 1e-15);
    EXPECT_NEAR(k.lever, m.Lever(q), 1e-15);
    EXPECT_NEAR(k.lever_rate, m.LeverDerivative(q), 1e-15);
    EXPECT_NEAR(k.travel, m.Travel(q), 1e-15);
    EXPECT_NEAR(k.V1, m.V1(q), 1e-18);
    EXPECT_NEAR(k.V2, m.V2(q), 1e-18);
    EXPECT_NEAR(m.StiffnessFactor(k), m.StiffnessFactor(q), 1e-12 * m.StiffnessFactor(q));  // m
  }
}

TEST(ActuatorModel, LeverMatchesCentralDifference) {
  const ActuatorModel m = ActuatorModel::FromParams(PlantParams{});
  const double h = 1e-6;
  for (double q = -0.9; q <= 0.9; q += 0.1) {
    const double numeric = (m.CylinderLength(q + h) - m.CylinderLength(q - h)) / (2 * h);
    EXPECT_NEAR(m.Lever(q), numeric, 1e-9);
  }
}

TEST(ActuatorModel, WorkedExampleOfEquationsMd) {
  // 0.40 m and 0.055 m at right angles: x' = 0.046 ... 0.055 ... 0.039 m/rad over +-0.7 rad,
  // ideal feedforward (A1^2/V1 + A2^2/V2) x' ~ 0.0014 ... 0.0012 ... 0.0009 m^2/rad.
  const ActuatorModel m = ActuatorModel::FromParams(PlantParams{});
  EXPECT_NEAR(m.Lever(-0.7), 0.046, 0.0005);
  EXPECT_NEAR(m.Lever(0.0), 0.0545, 0.0005);
  EXPECT_NEAR(m.Lever(0.7), 0.0385, 0.0005);
  EXPECT_NEAR(m.StiffnessFactor(0.0) * m.Lever(0.0), 0.0012, 0.00005);
  EXPECT_NEAR(m.StiffnessFactor(-0.7) * m.Lever(-0.7), 0.0014, 0.0001);
  EXPECT_NEAR(m.StiffnessFactor(0.7) * m.Lever(0.7), 0.0009, 0.0001);
  // A positive angle extends the cylinder, and the +-0.7 rad range stays inside the stroke.
  EXPECT_GT(m.Lever(0.0), 0.0);
  EXPECT_GT(m.Travel(-0.7), 0.0);
  EXPECT_LT(m.Travel(0.7), m.stroke);
  EXPECT_NEAR(m.Travel(0.0), 0.05, 1e-12);
}

TEST(ActuatorModel, VolumesAndAreas) {
  const ActuatorModel m = ActuatorModel::FromParams(PlantParams{});
  EXPECT_NEAR(m.A1, 1.2566e-3, 1e-7);
  EXPECT_NEAR(m.A2, 8.765e-4, 1e-7);
  // Paper: V2 = Vh2 - A2 x with Vh2 = Ap l2p + x_max A2, so V2(x_max) is the hose volume.
  const double Ap = 3.14159265358979 / 4 * 0.008 * 0.008;
  EXPECT_NEAR(m.Vh2 - m.A2 * m.stroke, Ap * 1.0, 1e-12);
  EXPECT_NEAR(m.Vh1, Ap * 1.0, 1e-12);
}

TEST(ActuatorModel, AngleNearIsTheSincosToRounding) {
  // The RK4 stages take cos and sin of the triangle's angle from the step's start by the
  // addition theorem; within its 0.01 rad range it must agree with sincos to a few ulp, and
  // beyond it fall back to sincos itself.
  const ActuatorModel m = ActuatorModel::FromParams(PlantParams{});
  for (double q0 : {-0.9, -0.2, 0.0, 0.45, 1.0}) {
    const ActuatorModel::Angle start = m.AngleAt(q0);
    for (double d : {-0.01, -3e-3, -1e-7, 0.0, 2e-9, 1e-4, 5e-3, 0.01, 0.02, -0.3}) {
      const ActuatorModel::Angle near = m.AngleNear(q0 + d, start), exact = m.AngleAt(q0 + d);
      EXPECT_EQ(near.q, q0 + d);
      EXPECT_NEAR(near.c, exact.c, 4.5e-16) << q0 << " + " << d;
      EXPECT_NEAR(near.s, exact.s, 4.5e-16) << q0 << " + " << d;
      if (std::abs(d) > 0.01) {
        EXPECT_EQ(near.c, exact.c);  // the fallback
      }
    }
  }
}

}  // namespace
}  // namespace hydroarc
