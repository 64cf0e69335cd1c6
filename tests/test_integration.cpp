// The integration scheme: step-size convergence on a 10 s open-loop trace, and determinism.
#include <cmath>
#include <algorithm>
#include <iostream>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "test_util.hpp"

#include "hydroarc/bench/core/outputs.hpp"
#include "hydroarc/bench/core/runner.hpp"
#include "hydroarc/bench/core/study_config.hpp"

namespace hydroarc {
namespace {

std::vector<double> ExcitationVolts() {
  std::vector<double> u(10001);
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double t = 1e-3 * static_cast<double>(k);
    u[k] = 1.2 * std::sin(2 * M_PI * 0.4 * t) + 0.4 * std::sin(2 * M_PI * 3.1 * t) + (t > 5 && t < 5.02 ? 3.0 : 0.0);
  }
  return u;
}

struct TraceDiff {
  double q_rad = 0, p_Pa = 0;
};

// `fine` halves both what sets the step: the accuracy sub-step and the stiff λh limit.
TraceDiff Compare(int coarse, int fine, const PlantParams& plant = IdealPlant()) {
  PlantParams a = plant, b = plant;
  a.sampling.substeps = coarse;
  b.sampling.substeps = fine;
  b.sampling.stiff_step_limit = a.sampling.stiff_step_limit * coarse / fine;
  const auto volts = ExcitationVolts();
  const OpenLoopResult ra = RunOpenLoop(a, Posture::B, volts, 0.0), rb = RunOpenLoop(b, Posture::B, volts, 0.0);
  EXPECT_FALSE(ra.divergence.diverged) << ra.divergence.reason;
  EXPECT_EQ(ra.rows.size(), rb.rows.size());
  TraceDiff d;
  for (std::size_t k = 0; k < ra.rows.size(); ++k) {
    d.q_rad = std::max(d.q_rad, std::abs(ra.rows[k].x[kQ] - rb.rows[k].x[kQ]));
    d.p_Pa = std::max({d.p_Pa, std::abs(ra.rows[k].x[kP1] - rb.rows[k].x[kP1]),
                       std::abs(ra.rows[k].x[kP2] - rb.rows[k].x[kP2]), std::abs(ra.rows[k].x[kPs] - rb.rows[k].x[kPs])});
  }
  return d;
}

TEST(Integration, HalvingTheDefaultSubStepChangesA10sTraceByLessThanTolerance) {
  // Default: one RK4 step per 1 ms interval where nothing is stiff (h = 1 ms). It must
  // resolve the hydraulic mode (54 Hz in Posture B, 90 Hz in A: ωh ≤ 0.57), the spool (80 Hz)
  // and what the step control adds steps for. The largest differences are at the trace's
  // 3 V pulse (measured 1.3e-6 rad and 2.9 kPa, half of that with no delay: the sample is
  // interpolated inside the interval). Tolerance: 2e-6 rad (2% of an encoder count) and
  // 5 kPa (the pressure noise); the closed loop's metrics move by < 1e-4 (plant/README.md).
  const TraceDiff d = Compare(IdealPlant().sampling.substeps, 2 * IdealPlant().sampling.substeps);
  std::cout << "default vs half the step: " << d.q_rad << " rad, " << d.p_Pa << " Pa\n";
  EXPECT_LT(d.q_rad, 2e-6);
  EXPECT_LT(d.p_Pa, 5e3);
}

TEST(Integration, OnTheRigHalvingTheStepChangesTheTraceByLessThanTolerance) {
  // The same on the rig: the links' modes (21 and 112 Hz in Posture B: ωh ≤ 0.7), the supply
  // with its accumulator, the contact age, the spool's slew clamp and dead band, the ps
  // state (compared too). Measured: 9.2e-6 rad and 7.9 kPa, nearly all from the valve's
  // imperfections (without them 1.7e-6 rad; the flexible links alone 2.4e-6): the dead band
  // max(|xv| − o, 0) and the slew clamp are kinks of the right-hand side, where RK4 loses its
  // order for one step at each crossing. Tolerance 1.2e-5 rad (an eighth of an encoder count)
  // and 10 kPa (twice the pressure noise); and the difference must shrink with the step.
  const PlantParams rig;
  const TraceDiff d = Compare(rig.sampling.substeps, 2 * rig.sampling.substeps, rig);
  const TraceDiff finer = Compare(2 * rig.sampling.substeps, 4 * rig.sampling.substeps, rig);
  std::cout << "rig, default vs half the step: " << d.q_rad << " rad, " << d.p_Pa << " Pa; half vs a quarter: "
            << finer.q_rad << " rad, " << finer.p_Pa << " Pa\n";
  EXPECT_LT(d.q_rad, 1.2e-5);
  EXPECT_LT(d.p_Pa, 1e4);
  EXPECT_LT(finer.q_rad, 0.6 * d.q_rad) << "converging";
}

TEST(Integration, ErrorShrinksWithTheStep) {
  // A convergent scheme: the 5 -> 10 difference is larger than the 10 -> 20 difference.
  const TraceDiff coarse = Compare(5, 10), fine = Compare(10, 20);
  std::cout << "5 vs 10: " << coarse.q_rad << " rad, " << coarse.p_Pa << " Pa; 10 vs 20: " << fine.q_rad << " rad, " << fine.p_Pa << " Pa\n";
  EXPECT_LT(fine.q_rad, coarse.q_rad);
  EXPECT_LT(fine.p_Pa, coarse.p_Pa);
}

TEST(Phi, MatchesTheClosedFormsAndTheirLimits) {
  // Against long-double closed forms where they do not cancel, and φ_k(0) = 1/k!.
  for (double x : {-40.0, -3.0, -0.6, -0.5, -0.49, -0.1, -1e-3, -1e-9, 0.3, 0.7}) {
    const PhiFunctions p = Phi(x);
    const long double X = x, e = std::exp(X);
    if (std::abs(x) >= 0.05) {
      EXPECT_NEAR(p.e, static_cast<double>(e), 1e-15 * e) << x;
      EXPECT_NEAR(p.phi1, static_cast<double>((e - 1) / X), 1e-14) << x;
      EXPECT_NEAR(p.phi2, static_cast<double>((e - 1 - X) / (X * X)), 1e-13) << x;
      EXPECT_NEAR(p.phi3, static_cast<double>((e - 1 - X - X * X / 2) / (X * X * X)), 1e-12) << x;
    } else {  // the series, in long double
      long double phi1 = 0, phi3 = 0, term = 1, fact1 = 1, fact3 = 6;
      for (int j = 0; j < 20; ++j, term *= X, fact1 *= j + 1, fact3 *= j + 3) {
        phi1 += term / fact1;
        phi3 += term / fact3;
      }
      EXPECT_NEAR(p.phi1, static_cast<double>(phi1), 2e-16) << x;
      EXPECT_NEAR(p.phi3, static_cast<double>(phi3), 1e-16) << x;
    }
  }
  const PhiFunctions zero = Phi(0.0);
  EXPECT_EQ(zero.e, 1.0);
  EXPECT_EQ(zero.phi1, 1.0);
  EXPECT_EQ(zero.phi2, 0.5);
  EXPECT_DOUBLE_EQ(zero.phi3, 1.0 / 6.0);
}

TEST(Integration, OneExponentialStepAcrossStiffBristlesMatchesAFineReference) {
  // At speed the bristles relax at a = σ0 |v| / g(v) (2.6e3 1/s at 0.73 rad/s): a 1 ms step
  // has a h = 2.6, at the edge of classical RK4's stability (2.785). The exponential step
  // takes it at any a h; against 100 steps of 10 µs it must keep z within 0.1% of its
  // sliding value. The closed valve locks the moving joint, so the speed falls by 0.04 to
  // 1 rad/s in this millisecond: the step must follow that change to 0.5% (0.14% measured).
  const SampledPlant plant(IdealPlant(), Posture::A);
  const HydraulicJoint& j = plant.joint();
  for (double v : {0.05, 0.73, 3.0}) {
    JointState x = j.RestState(0.0, 5e6);
    x[kQdot] = v;
    x[kZ] = v / j.BristleRelaxation(v);  // steady sliding
    SampledPlant::Stages stages;
    JointState one = x, fine = x;
    plant.Rk4(0.0, 1e-3, 0.0, one, stages);
    for (int i = 0; i < 100; ++i) plant.Rk4(i * 1e-5, 1e-5, 0.0, fine, stages);
    EXPECT_NEAR(one[kZ], fine[kZ], 1e-3 * x[kZ]) << "v = " << v;
    EXPECT_NEAR(one[kQdot], fine[kQdot], 5e-3 * std::abs(fine[kQdot] - v)) << "v = " << v;
  }
}

TEST(Integration, TheInterpolatedBristleFollowsAFineReference) {
  // The sample inside a step takes z through its own exponential, e^(-a0 θh): at speed, with
  // a h = 2.6, the interpolated z 0.8 ms into a 1 ms step must match 80 steps of 10 µs to
  // 0.1% of the sliding deflection (a wrong sign or scale of the exponent misses by far).
  const SampledPlant plant(IdealPlant(), Posture::A);
  const HydraulicJoint& j = plant.joint();
  for (double v : {0.3, 0.73, 3.0}) {
    JointState x = j.RestState(0.0, 5e6);
    x[kQdot] = v;
    x[kZ] = v / j.BristleRelaxation(v);
    SampledPlant::Stages stages;
    JointState end = x, fine = x;
    plant.Rk4(0.0, 1e-3, 0.0, end, stages);
    const JointState sample = SampledPlant::Interpolate(x, 1e-3, stages, 0.8);
    for (int i = 0; i < 80; ++i) plant.Rk4(i * 1e-5, 1e-5, 0.0, fine, stages);
    EXPECT_NEAR(sample[kZ], fine[kZ], 1e-3 * x[kZ]) << "v = " << v;
  }
}

TEST(Integration, TheExponentialStepIsClassicalRk4WithoutBristles) {
  // With the static friction model (no z), the step must be the textbook RK4 bit for bit.
  PlantParams p = IdealPlant();
  p.friction.model = "static";
  const SampledPlant plant(p, Posture::B);
  const HydraulicJoint& j = plant.joint();
  JointState x = j.RestState(0.2, 5e6);
  x[kQdot] = 0.4;
  x[kXv] = 0.1;
  const double h = 2e-4, u = 2.0;
  const JointState k1 = j.Derivative(0, x, u), k2 = j.Derivative(h / 2, x + h / 2 * k1, u),
                   k3 = j.Derivative(h / 2, x + h / 2 * k2, u), k4 = j.Derivative(h, x + h * k3, u);
  const JointState expected = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  SampledPlant::Stages stages;
  JointState y = x;
  plant.Rk4(0, h, u, y, stages);
  for (int i = 0; i < kStateSize; ++i) EXPECT_EQ(y[i], expected[i]) << i;
  // and its continuous extension ends where the step does
  const JointState end = SampledPlant::Interpolate(x, h, stages, 1.0);
  for (int i = 0; i < kStateSize; ++i) EXPECT_NEAR(end[i], y[i], 1e-12 * (std::abs(y[i]) + 1)) << i;
}

TEST(Integration, AViolentAccelerationWithinAPeriodIsIntegratedAgainWithMoreSteps) {
  // A 3 kN m torque step accelerates the joint by ~10 rad/s in a millisecond: the bristles'
  // rate changes by ~4e4 1/s within the interval, far beyond what one step can follow, and
  // the step control, which looks at the interval's start, sees nothing coming. The check at
  // the interval's end must catch it and redo the interval (measured: 6 redos); the state
  // stays finite, the bristles within their sliding deflection, and the speed follows a
  // fine reference (20 steps per period) to 2% (1.1% measured, 5 ms after the step).
  PlantParams p = IdealPlant();
  p.disturbance.step_Nm = 3000.0;
  p.disturbance.step_time_s = 0.0505;
  PlantParams fine_p = p;
  fine_p.sampling.substeps = 20;
  const SampledPlant plant(p, Posture::A), fine(fine_p, Posture::A);
  SampledState s, r;
  s.x = r.x = plant.joint().RestState(0.0, 5e6);
  const double z_limit = 1.01 * plant.joint().params().friction.stiction_ratio * plant.joint().load().coulomb_Nm /
                         plant.joint().params().friction.bristle_stiffness_Nm_rad;
  for (int k = 0; k < 56; ++k) {
    plant.Step(s, 0.0);
    fine.Step(r, 0.0);
    ASSERT_TRUE(s.x.allFinite()) << k;
    ASSERT_LE(std::abs(s.x_at_switch[kZ]), z_limit) << k;
  }
  ASSERT_GT(r.x[kQdot], 2.0);  // it did accelerate
  EXPECT_NEAR(s.x[kQdot], r.x[kQdot], 0.02 * r.x[kQdot]);
}

TEST(Determinism, SameConfigAndSeedSameNumbersBitForBit) {
  const StudyConfig c;
  const RunResult a = RunClosedLoop(c, 4, "arc", true), b = RunClosedLoop(c, 4, "arc", true);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  for (std::size_t k = 0; k < a.trace.size(); ++k) {
    ASSERT_EQ(a.trace[k].q, b.trace[k].q);
    ASSERT_EQ(a.trace[k].u_V, b.trace[k].u_V);
  }
  EXPECT_EQ(a.metrics.mu_rad, b.metrics.mu_rad);
}

TEST(OpenLoopTrace, CarriesTheSupplyPressureStateTheLinksAndTheSpool) {
  // On the rig the supply is a state: a demand beyond the pump's 5 L/min draws ps down along
  // the accumulator's gas law, and the trace must show that, not the set pressure. The
  // flexible links swing apart from the joint; the spool moves at a finite rate.
  const PlantParams rig = StudyConfig{}.plant;
  const OpenLoopResult r = RunOpenLoop(rig, Posture::B, std::vector<double>(300, 8.0), 0.0);
  ASSERT_FALSE(r.divergence.diverged) << r.divergence.reason;
  std::map<std::string, std::vector<double>> col;
  for (const OpenLoopColumn& c : OpenLoopColumns())
    for (const OpenLoopRow& row : r.rows) col[c.name].push_back(c.get(row));
  for (const char* name : {"ps_Pa", "q_link_rad", "q_link_dot_rad_s", "xv", "xv_dot_1_s", "ps_meas_Pa"})
    ASSERT_EQ(col[name].size(), r.rows.size()) << name;
  const double ps_min = *std::min_element(col["ps_Pa"].begin(), col["ps_Pa"].end());
  EXPECT_LT(ps_min, 0.9 * rig.fluid.supply_pressure_Pa);
  double link_apart = 0, spool_rate = 0;
  for (std::size_t k = 0; k < r.rows.size(); ++k) {
    link_apart = std::max(link_apart, std::abs(col["q_link_rad"][k] - col["q_rad"][k]));
    spool_rate = std::max(spool_rate, std::abs(col["xv_dot_1_s"][k]));
  }
  EXPECT_GT(link_apart, 1e-5);
  EXPECT_GT(spool_rate, 1.0);
}

}  // namespace
}  // namespace hydroarc
