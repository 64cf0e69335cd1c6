// Physics of the emulated joint: each test states the law it checks.
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "test_util.hpp"

#include "hydroarc/plant/sampled_plant.hpp"

namespace hydroarc {
namespace {

PlantParams Quiet() {
  PlantParams p = IdealPlant();
  p.disturbance = {};
  return p;
}

TEST(PostureLoad, PostureBCarriesThePapersIdentifiedValues) {
  const PlantParams p = IdealPlant();
  const PostureLoad b = ComputePostureLoad(p.links, p.posture_b);
  const PostureLoad a = ComputePostureLoad(p.links, p.posture_a);
  EXPECT_NEAR(b.inertia_kgm2, 0.8, 0.01);   // paper: J = 4/5
  EXPECT_NEAR(b.coulomb_Nm, 9.0, 0.05);     // paper: f = 9
  EXPECT_LT(a.inertia_kgm2, b.inertia_kgm2);  // paper: A has the smaller inertia
  EXPECT_LT(a.tilting_moment_Nm, b.tilting_moment_Nm);
}

TEST(Stroke, WithinStrokeAnswersAsTheTravelDoesEverywhereAndAtEitherEnd) {
  // The health check's shortcut (no cosine strictly inside the stroke) must answer what
  // Travel(q) in [0, stroke] answers: on a dense grid of angles, and ulp by ulp about the
  // angles where the travel crosses either end, for mountings whose lever is small at an end.
  for (double angle_at_zero : {std::numbers::pi / 2, 0.45, 2.7}) {
    PlantParams p = Quiet();
    p.mounting.angle_at_zero_rad = angle_at_zero;
    const HydraulicJoint j(p, Posture::B);
    const ActuatorModel& m = j.geometry();
    const auto inside = [&](double q) {
      const double x = m.Travel(q);
      return x >= 0.0 && x <= m.stroke;
    };
    int checked = 0, in = 0;
    for (int i = -200000; i <= 200000; ++i) {
      const double q = std::numbers::pi * i / 200000.0;
      ASSERT_EQ(j.WithinStroke(q), inside(q)) << "φ0 " << angle_at_zero << ", q = " << q;
      ++checked, in += inside(q);
    }
    EXPECT_GT(in, 1000);           // the stroke was crossed by the grid
    EXPECT_LT(in, checked - 1000);
    for (double end : {0.0, m.stroke}) {
      // The angle of this end on the rising branch (φ0 + q in (0, π)), by bisection.
      double lo = -m.phi0, hi = std::numbers::pi - m.phi0;
      for (int k = 0; k < 200; ++k) {
        const double mid = 0.5 * (lo + hi);
        (m.Travel(mid) < end ? lo : hi) = mid;
      }
      double q = lo;
      for (int k = 0; k < 64; ++k) q = std::nextafter(q, -10.0);
      for (int k = 0; k < 128; ++k, q = std::nextafter(q, 10.0))
        ASSERT_EQ(j.WithinStroke(q), inside(q)) << "φ0 " << angle_at_zero << ", end " << end << ", q = " << q;
      for (double d = 1e-12; d < 1e-2; d *= 1.5)
        for (double s : {-d, d}) ASSERT_EQ(j.WithinStroke(lo + s), inside(lo + s)) << lo + s;
    }
  }
}

TEST(Orifice, SquareRootLawAwayFromZeroAndFiniteSlopeThroughIt) {
  const HydraulicJoint j(Quiet(), Posture::B);
  EXPECT_NEAR(j.OrificeRoot(4e6), std::sqrt(4e6), 1e-3 * std::sqrt(4e6));
  EXPECT_NEAR(j.OrificeRoot(-4e6), -std::sqrt(4e6), 1e-3 * std::sqrt(4e6));
  const double dpt = j.params().valve.transition_dp_Pa;
  const double slope0 = (j.OrificeRoot(1.0) - j.OrificeRoot(-1.0)) / 2.0;
  EXPECT_NEAR(slope0, 1.0 / std::sqrt(dpt), 1e-3 / std::sqrt(dpt));
}

TEST(BlockedCylinder, PressureRiseRateIsBetaQOverV) {
  // Spool held at half opening, joint at rest: ṗ1 = β(p1) Q1 / V1 with Q1 from the
  // datasheet law Q = Q_n x_v sqrt(dp / dp_n) of edge P-A.
  PlantParams p = Quiet();
  p.cylinder.leakage_m3_s_Pa = 0;
  p.valve.null_leak_opening = 0;
  const HydraulicJoint j(p, Posture::B);
  JointState x = j.RestState(0.0, 3e6);
  x[kXv] = 0.5;
  const double u_hold = 0.5 * p.valve.command_limit_V;  // keeps the spool where it is
  const JointState dx = j.Derivative(0.0, x, u_hold);
  const double Q1 = p.valve.gain_PA * p.valve.rated_flow_m3_s * 0.5 *
                    std::sqrt((p.fluid.supply_pressure_Pa - x[kP1]) / p.valve.rated_dp_Pa);
  const double V1 = j.geometry().V1(0.0);
  EXPECT_NEAR(dx[kP1], j.BulkModulus(x[kP1]) * Q1 / V1, 1e-4 * std::abs(dx[kP1]));
  const double Q2 = p.valve.gain_BT * p.valve.rated_flow_m3_s * 0.5 *
                    std::sqrt((x[kP2] - p.fluid.tank_pressure_Pa) / p.valve.rated_dp_Pa);
  EXPECT_NEAR(dx[kP2], -j.BulkModulus(x[kP2]) * Q2 / j.geometry().V2(0.0), 1e-4 * std::abs(dx[kP2]));
  EXPECT_DOUBLE_EQ(dx[kXvDot], 0.0);
  EXPECT_GT(dx[kP1], 0.0);
}

TEST(BulkModulus, FallsToZeroAtVacuumAndIsNominalAtWorkingPressure) {
  const HydraulicJoint j(Quiet(), Posture::B);
  const double b0 = j.params().fluid.bulk_modulus_Pa;
  EXPECT_NEAR(j.BulkModulus(5e6), b0, 1e-6 * b0);
  EXPECT_NEAR(j.BulkModulus(1e6), b0, 0.01 * b0);
  EXPECT_DOUBLE_EQ(j.BulkModulus(0.0), 0.0);
  EXPECT_DOUBLE_EQ(j.BulkModulus(-1e5), 0.0);
}

TEST(ZeroCommand, LeakFreeJointStaysPutAndPressuresHold) {
  PlantParams p = Quiet();
  p.cylinder.leakage_m3_s_Pa = 0;
  p.valve.null_leak_opening = 0;
  const SampledPlant plant(p, Posture::B);
  SampledState s;
  s.x = plant.joint().RestState(0.1, 5e6);
  const JointState x0 = s.x;
  for (int k = 0; k < 5000; ++k) plant.Step(s, 0.0);
  EXPECT_NEAR(s.x[kQ], x0[kQ], 1e-9);
  EXPECT_NEAR(s.x[kP1], x0[kP1], 1.0);
  EXPECT_NEAR(s.x[kP2], x0[kP2], 1.0);
}

TEST(ZeroCommand, LeakageSettlesToASteadySlowCreep) {
  // A single-rod cylinder on a zero-lapped valve cannot be in equilibrium at a symmetric
  // null: the leakage balance p1, p2 does not balance the force (A1 != A2), so the joint
  // creeps at the speed the leakage allows. The pressures settle and the creep is steady and
  // far below the references' speeds (< 1% of 0.35 rad/s).
  const SampledPlant plant(Quiet(), Posture::B);
  SampledState s;
  s.x = plant.joint().RestState(0.0, 5.15e6);
  for (int k = 0; k < 8000; ++k) plant.Step(s, 0.0);
  const JointState x8 = s.x;
  for (int k = 0; k < 1000; ++k) plant.Step(s, 0.0);
  const JointState dx = plant.joint().Derivative(s.t, s.x, 0.0);
  EXPECT_LT(std::abs(dx[kP1]), 1e3);  // Pa/s: settled
  EXPECT_LT(std::abs(dx[kP2]), 1e3);
  EXPECT_LT(std::abs(s.x[kQdot]), 3.5e-3);
  EXPECT_NEAR(s.x[kQdot], x8[kQdot], 1e-5);  // steady
}

TEST(StiffnessBound, BoundsTheStiffRatesOfTheRightHandSide) {
  // The step control is only as safe as this bound: it must exceed |∂ṗ1/∂p1| and |∂ṗ2/∂p2|
  // (central differences of the right-hand side) wherever the plant can be, including the
  // orifices' laminar region (a chamber at supply or tank with its edge open). The bristles'
  // rate |∂ż/∂z| is integrated exactly instead: BristleRelaxation must be that rate.
  // (Measured: the bound is 1.6-2.6x the largest pressure rate in the stiff cases.)
  const HydraulicJoint j(Quiet(), Posture::B);
  const double ps = j.params().fluid.supply_pressure_Pa, pt = j.params().fluid.tank_pressure_Pa;
  struct Case {
    double q, qdot, p1, p2, xv, u;
  };
  const Case cases[] = {{0.0, 0.0, 4.2e6, 6.0e6, 0.0, 0.0},    {0.3, 0.7, 3.0e6, 7.5e6, 0.25, 2.5},
                        {0.9, 0.0, ps - 1e3, pt + 1e3, 1.0, 10}, {-0.9, -3.0, pt + 2e3, ps - 5e2, -1.0, -10},
                        {0.1, 3.5, ps, pt, 1.0, 10.0},          {0.0, 1e-3, 5e6, 5e6, 0.001, 0.0},
                        {0.0, 0.012, 5e6, 5e6, 0.001, 0.0}};
  for (const Case& c : cases) {
    JointState x = j.RestState(c.q, 5e6);
    x[kQdot] = c.qdot;
    x[kP1] = c.p1;
    x[kP2] = c.p2;
    x[kXv] = c.xv;
    x[kZ] = 2e-4 * (c.qdot >= 0 ? 1 : -1);
    auto rate = [&](int i) {
      const double h = i == kZ ? 1e-9 : 10.0;
      JointState a = x, b = x;
      a[i] += h;
      b[i] -= h;
      return (j.Derivative(0, a, c.u)[i] - j.Derivative(0, b, c.u)[i]) / (2 * h);
    };
    const double bound = j.StiffnessBound(x, c.u);
    EXPECT_GE(bound, std::abs(rate(kP1))) << "p1 at q = " << c.q;
    EXPECT_GE(bound, std::abs(rate(kP2))) << "p2 at q = " << c.q;
    EXPECT_NEAR(j.BristleRelaxation(c.qdot), -rate(kZ), 1e-6 * std::abs(rate(kZ)) + 1e-9) << "z at v = " << c.qdot;
  }
}

TEST(StiffnessBound, BoundsFrictionsDampingOfTheSpeed) {
  // Friction is stiff in q̇ near standstill: the static model's F tanh(v / v_reg), LuGre's
  // σ1 ż at a velocity reversal (the bristle still bent against the new motion). The bound
  // must exceed |∂q̈/∂q̇| (central differences) over speeds around zero and every bristle
  // deflection up to F_s/σ0, in the lighter posture. (Measured: LuGre's largest rate is
  // 1.2e3 1/s against a bound of 1.4e3; the static model's 1.47e3 equals its bound.)
  for (const char* model : {"static", "lugre"}) {
    PlantParams p = Quiet();
    p.friction.model = model;
    const HydraulicJoint j(p, Posture::A);
    const double z_max = p.friction.stiction_ratio * j.load().coulomb_Nm / p.friction.bristle_stiffness_Nm_rad;
    for (double v = -0.1; v <= 0.1; v += 0.0025) {
      for (double zr : {-1.0, -0.5, 0.0, 0.5, 1.0}) {
        JointState x = j.RestState(0.0, 5e6);
        x[kQdot] = v;
        x[kZ] = zr * z_max;
        JointState a = x, b = x;
        a[kQdot] += 1e-7;
        b[kQdot] -= 1e-7;
        const double rate = std::abs((j.Derivative(0, a, 0.0)[kQdot] - j.Derivative(0, b, 0.0)[kQdot]) / 2e-7);
        EXPECT_GE(j.StiffnessBound(x, 0.0) * (1 + 1e-6), rate) << model << " at v = " << v << ", z = " << zr;
      }
    }
  }
}

TEST(Gravity, ATiltedAxisPullsTheCentreOfMassTowardsTheTiltAzimuth) {
  // T_g = -g sin(tilt) S sin(q - ψ): ψ is the low side; the torque restores q towards it.
  PlantParams p = Quiet();
  p.links.axis_tilt_rad = 0.01;
  p.links.axis_tilt_direction_rad = 0.2;
  const HydraulicJoint j(p, Posture::B);
  const double S = j.load().first_moment_kgm;
  for (double dq : {-0.5, 0.3}) {
    JointState x = j.RestState(0.2 + dq, 5e6);
    JointOutputs out;
    j.Derivative(0.0, x, 0.0, &out);
    EXPECT_LT(out.disturbance_Nm * dq, 0.0) << "restoring";
    EXPECT_NEAR(out.disturbance_Nm, -9.81 * std::sin(0.01) * S * std::sin(dq), 1e-12);
  }
}

TEST(Delay, IsAPureTimeShiftOfTheCommand) {
  // From an exact equilibrium (no leakage, no load), a loop with delay d must give, at the
  // instants t_k + d its commands reach the valve, the states a loop without delay gives at
  // t_k: the delay shifts the command and nothing else.
  PlantParams delayed = Quiet(), direct = Quiet();
  for (PlantParams* p : {&delayed, &direct}) {
    p->cylinder.leakage_m3_s_Pa = 0;
    p->valve.null_leak_opening = 0;
  }
  direct.sampling.delay_s = 0.0;
  ASSERT_GT(delayed.sampling.delay_s, 0.0);
  const SampledPlant a(delayed, Posture::B), b(direct, Posture::B);
  SampledState sa, sb;
  sa.x = sb.x = a.joint().RestState(0.0, 5e6);
  for (int k = 0; k < 300; ++k) {
    const double u = k < 100 ? 5.0 : -2.0 + 0.01 * k;
    a.Step(sa, u);
    b.Step(sb, u);
    for (int i = 0; i < kStateSize; ++i)
      ASSERT_NEAR(sa.x_at_switch[i], sb.x[i], 1e-9 * (std::abs(sb.x[i]) + 1e-6)) << "state " << i << ", period " << k;
  }
  EXPECT_GT(std::abs(sb.x[kQ]), 1e-2);  // it moved
}

TEST(Delay, TheSampleInsideAnIntervalIsRK4sContinuousExtension) {
  // The sample at t_k+1 falls 0.8 ms into the interval the command acts on; it is read from
  // the interpolant, third order. The spool from rest is a linear 2nd-order system with a
  // closed form: the sampled spool is within 2% of it (1.7% measured, the interpolant's
  // error on the transient right after a command step; the integration itself continues
  // from the step's end: the next switch state is within 0.25%, one RK4 step at ωh = 0.5).
  const PlantParams p = Quiet();
  const SampledPlant plant(p, Posture::B);
  SampledState s;
  s.x = plant.joint().RestState(0.0, 5e6);
  plant.Step(s, 5.0);
  const double w = 2 * std::numbers::pi * p.valve.natural_frequency_Hz, zeta = p.valve.damping_ratio;
  const double wd = w * std::sqrt(1 - zeta * zeta);
  auto spool = [&](double t) {
    return 0.5 * (1 - std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t)));
  };
  const double d = p.sampling.delay_s, T = p.sampling.period_s;
  EXPECT_NEAR(s.x[kXv], spool(T - d), 0.02 * spool(T - d));
  EXPECT_NEAR(s.x_at_switch[kXv], spool(T), 5e-3 * spool(T));
}

TEST(Command, PositiveVoltageMovesTheJointPositive) {
  for (Posture posture : {Posture::A, Posture::B}) {
    const SampledPlant plant(Quiet(), posture);
    SampledState s;
    s.x = plant.joint().RestState(0.0, 5.15e6);
    for (int k = 0; k < 500; ++k) plant.Step(s, 1.0);
    EXPECT_GT(s.x[kQ], 0.05);
    EXPECT_GT(s.x[kQdot], 0.2);
    SampledState r;
    r.x = plant.joint().RestState(0.0, 5.15e6);
    for (int k = 0; k < 500; ++k) plant.Step(r, -1.0);
    EXPECT_LT(r.x[kQ], -0.05);
  }
}

TEST(Spool, SettlesAtCommandOverLimitAndSaturatesAtItsStops) {
  const SampledPlant plant(Quiet(), Posture::B);
  SampledState s;
  s.x = plant.joint().RestState(0.0, 5.15e6);
  for (int k = 0; k < 100; ++k) plant.Step(s, 2.5);
  EXPECT_NEAR(s.x[kXv], 0.25, 1e-4);
  EXPECT_DOUBLE_EQ(plant.DacOutput(25.0), 10.0);
  EXPECT_DOUBLE_EQ(plant.DacOutput(-25.0), -10.0);
}

TEST(Friction, SteadySlidingTorqueIsTheStribeckCurve) {
  // LuGre at constant velocity: z -> g(v) sign(v), T = Fc + (Fs - Fc) exp(-(v/vs)^2) + σ2 v.
  const HydraulicJoint j(Quiet(), Posture::B);
  const FrictionParams& f = j.params().friction;
  const double Fc = j.load().coulomb_Nm, Fs = f.stiction_ratio * Fc;
  for (double v : {0.005, 0.02, 0.3}) {
    JointState x = j.RestState(0.0, 5e6);
    x[kQdot] = v;
    x[kZ] = (Fc + (Fs - Fc) * std::exp(-std::pow(v / f.stribeck_velocity_rad_s, 2))) / f.bristle_stiffness_Nm_rad;
    JointOutputs out;
    const JointState dx = j.Derivative(0.0, x, 0.0, &out);
    EXPECT_NEAR(dx[kZ], 0.0, 1e-12);
    EXPECT_NEAR(out.friction_Nm, x[kZ] * f.bristle_stiffness_Nm_rad + f.viscous_Nms_rad * v, 1e-9);
  }
}

TEST(Friction, StandstillHoldsATorqueBelowBreakaway) {
  // Pre-sliding: below the breakaway torque F_s the joint only deflects the bristles. For this
  // to test friction the hydraulics must not hold the load (a closed, leak-free valve on the
  // 40 mm bore holds it by itself: 1.6e-5 rad with F_c = σ2 = 0). So the bore is 2 mm (1 mm
  // rod): the oil column's stiffness β0 (A1²/V1 + A2²/V2) x'² is 1.3 N m/rad, and friction alone
  // holds the torque. T rises as a quarter sine to 0.8 F_s (above F_c) in 2 s, slowly enough
  // for the loading to be quasi-static: LuGre's pre-sliding curve at v → 0, dz/dq =
  // 1 − σ0 z/F_s with σ0 z = T, gives the travel q = −(F_s/σ0) ln(1 − T/F_s), 6.3e-4 rad (6.5
  // encoder counts; measured within 0.02%, asserted 3%). Without dry friction (F_c = 0, σ2
  // kept) the same torque moves the joint 0.21 rad (asserted > 0.1 rad): the first half fails
  // without friction.
  struct Run {
    double q, v, bristle_Nm;
  };
  auto run = [](bool dry_friction) {
    PlantParams p = Quiet();
    p.cylinder.bore_m = 0.002;
    p.cylinder.rod_m = 0.001;
    p.cylinder.leakage_m3_s_Pa = 0;
    p.valve.null_leak_opening = 0;
    if (!dry_friction) {
      p.links.base_coulomb_Nm = 0;
      p.links.bearing_friction_coefficient = 0;
    }
    const double Fc = HydraulicJoint(Quiet(), Posture::B).load().coulomb_Nm;  // with friction
    p.disturbance.sine_amplitude_Nm = 0.8 * p.friction.stiction_ratio * Fc;
    p.disturbance.sine_frequency_Hz = 0.125;  // the peak at t = 2 s
    const SampledPlant plant(p, Posture::B);
    SampledState s;
    s.x = plant.joint().RestState(0.0, 5e6);
    for (int k = 0; k < 2000; ++k) plant.Step(s, 0.0);
    return Run{s.x[kQ], s.x[kQdot], p.friction.bristle_stiffness_Nm_rad * s.x[kZ]};
  };
  const PlantParams p = Quiet();
  const double Fc = HydraulicJoint(p, Posture::B).load().coulomb_Nm;
  const double Fs = p.friction.stiction_ratio * Fc, T = 0.8 * Fs;
  const double presliding = -Fs / p.friction.bristle_stiffness_Nm_rad * std::log(1 - T / Fs);
  const Run held = run(true);
  EXPECT_NEAR(held.q, presliding, 0.03 * presliding);
  EXPECT_NEAR(held.bristle_Nm, T, 0.01 * T);  // the bristles carry the torque
  EXPECT_LT(std::abs(held.v), 1e-4);
  const Run free = run(false);
  EXPECT_GT(free.q, 0.1);  // without dry friction it slides, ~300 pre-sliding lengths
}

TEST(Cavitation, APulledChamberHoldsACavityAndRefillsWhenTheValveTurns) {
  // An external torque far above what the supply can hold pulls the piston out while the
  // valve connects the head side to tank: the head chamber is stretched faster than the
  // return line can refill it and must cavitate, not go below vacuum. When the valve turns
  // to connect it to the supply, it must refill and hold pressure again.
  PlantParams p = Quiet();
  p.disturbance.bias_Nm = 1000.0;
  const SampledPlant plant(p, Posture::B);
  const double floor = plant.joint().oil().EmptyChamberPressure();
  SampledState s;
  s.x = plant.joint().RestState(-0.5, 1e6);
  double p_min = 1e9;
  for (int k = 0; k < 100; ++k) {
    plant.Step(s, -10.0);
    p_min = std::min({p_min, s.x[kP1], s.x[kP2]});
  }
  EXPECT_GT(p_min, floor);  // the exact solution never reaches the floor; nor may the step
  EXPECT_LT(p_min, p.fluid.gas_law_pressure_Pa);  // it did cavitate: the gas branch is exercised
  // The pull drew the piston out by ~0.5 rad (about 34 cm^3 of head-side volume) at ~5 rad/s,
  // far faster than the tank line refills: a cavity of tens of cm^3. With the load gone and
  // the supply connected it refills at the valve's full flow (~330 cm^3/s) before the
  // pressure can rise: still below 1 bar after 50 ms, held again after 150 ms. (A floor that
  // forgot the lost volume would rise at once.)
  p.disturbance.bias_Nm = 0.0;
  const SampledPlant released(p, Posture::B);
  for (int k = 0; k < 50; ++k) released.Step(s, 10.0);
  EXPECT_LT(s.x[kP1], 1e5);
  for (int k = 0; k < 100; ++k) released.Step(s, 10.0);
  EXPECT_GT(s.x[kP1], 10e5);
}

TEST(Oil, TheBoyleBranchMeetsTheKneeLawAndTheEmptyChamberHoldsOnlyGas) {
  // β is continuous at p_g; below it β ∝ p² (a fixed amount of gas, V_g ∝ 1/p), so the gas
  // fraction V_g / V = p / β(p) grows as 1/p and is 1 at the empty-chamber pressure.
  FluidParams f;
  const Oil oil(f);
  const double pg = f.gas_law_pressure_Pa;
  EXPECT_NEAR(oil.BulkModulus(pg * (1 - 1e-12)), oil.BulkModulus(pg), 1e-9 * oil.BulkModulus(pg));
  EXPECT_NEAR(oil.BulkModulus(0.5 * pg), 0.25 * oil.BulkModulus(pg), 1e-12 * oil.BulkModulus(pg));
  const double p_empty = oil.EmptyChamberPressure();
  EXPECT_NEAR(p_empty / oil.BulkModulus(p_empty), 1.0, 1e-12);
  EXPECT_GT(oil.BulkModulus(p_empty), 0.0);  // a chamber at the floor still refills
}

// The burst that froze both chambers at the default step before the Boyle branch (at 0.099 s,
// q = 0.2077 rad, both at exactly 0 Pa for the rest of the run): Posture B, the ideal plant,
// +8 V for 80 ms, 0 V for 20 ms, -8 V for 80 ms, then 0 V, repeated each second with the
// sign alternating so the piston stays inside its stroke.
std::vector<double> Bursts() {
  std::vector<double> u(10000);
  for (std::size_t k = 0; k < u.size(); ++k) {
    const std::size_t m = k % 1000;
    const double sign = (k / 1000) % 2 == 0 ? 1.0 : -1.0;
    u[k] = sign * (m < 80 ? 8.0 : m < 100 ? 0.0 : m < 180 ? -8.0 : 0.0);
  }
  return u;
}

std::vector<JointState> RunBursts(int substeps) {
  PlantParams p = Quiet();
  p.sampling.substeps = substeps;
  const SampledPlant plant(p, Posture::B);
  SampledState s;
  s.x = plant.joint().RestState(0.0);
  std::vector<JointState> x;
  for (double u : Bursts()) {
    plant.Step(s, u);
    x.push_back(s.x);
  }
  return x;
}

TEST(Cavitation, BurstsThatCavitateBothChambersAgreeAtTheDefaultStepAndTwentySubSteps) {
  const std::vector<JointState> coarse = RunBursts(1), fine = RunBursts(20);
  double dq = 0, p_min = 1e9;
  for (std::size_t k = 0; k < coarse.size(); ++k) {
    ASSERT_TRUE(coarse[k].allFinite()) << "k = " << k;
    dq = std::max(dq, std::abs(coarse[k][kQ] - fine[k][kQ]));
    p_min = std::min({p_min, coarse[k][kP1], coarse[k][kP2]});
  }
  EXPECT_LT(p_min, 1e4);  // both bursts pull a chamber into the gas branch
  // The joint moves after the spool's reversal at 0.1 s (it stayed at 0.2077 rad before).
  EXPECT_GT(std::abs(coarse[149][kQ] - coarse[99][kQ]), 1e-2);
  // Measured 2.8e-5 rad (20 against 40 sub-steps: 4.7e-7).
  EXPECT_LT(dq, 1e-4);
}

TEST(EndStop, HoldsTheCylinderNearEitherEndOfItsStroke) {
  // Full opening for 4 s drives the piston into a stop at the valve's top speed; the chamber
  // on the stop side then sits at tank or supply pressure with its edge wide open (the
  // orifice's stiff laminar region): the hardest case for the integrator's step.
  for (Posture posture : {Posture::A, Posture::B}) {
    for (double u : {10.0, -10.0}) {
      const SampledPlant plant(Quiet(), posture);
      SampledState s;
      s.x = plant.joint().RestState(0.0, 5e6);
      for (int k = 0; k < 4000; ++k) plant.Step(s, u);
      ASSERT_TRUE(s.x.allFinite()) << "u = " << u;
      const double travel = plant.joint().geometry().Travel(s.x[kQ]);
      const double end = u > 0 ? plant.joint().geometry().stroke : 0.0;
      EXPECT_NEAR(travel, end, 2e-3) << "u = " << u;
      EXPECT_LT(std::abs(s.x[kQdot]), 1e-2);
      EXPECT_GE(std::min(s.x[kP1], s.x[kP2]), 0.0);
    }
  }
}

// Drops from -4e7 to 4e7 Pa: both signs, zero, the transition, tiny and huge magnitudes.
std::vector<double> Drops() {
  std::vector<double> dp = {0.0, -0.0, 1e-300, -1e-300, 5e4, -5e4, 4e7, -4e7};
  for (int i = -400; i <= 760; ++i) {
    const double m = std::pow(10.0, i / 100.0);
    dp.push_back(m);
    dp.push_back(-m * 1.37);
  }
  return dp;
}

TEST(Valve, PairedRootsAndSlopeBoundsAreTheScalarOnesBitForBit) {
  // The packed square roots and divisions round each lane as the scalar instructions do: the
  // four-at-a-time forms must give the same doubles as the one-at-a-time ones, sign of zero
  // included (one edge's drop in each lane).
  const Valve valve(ValveParams{}, SpoolImperfectionParams{});
  const std::vector<double> dp = Drops();
  for (std::size_t i = 0; i + 3 < dp.size(); ++i) {
    const std::array<double, 4> d = {dp[i], dp[i + 1], dp[i + 2], dp[i + 3]};
    const std::array<double, 4> g = valve.OrificeRoots(d);
    const std::array<double, 4> b = valve.OrificeSlopeBounds(d, 20e5);
    for (int e = 0; e < 4; ++e) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(g[e]), std::bit_cast<std::uint64_t>(valve.OrificeRoot(d[e]))) << d[e];
      ASSERT_EQ(std::bit_cast<std::uint64_t>(b[e]), std::bit_cast<std::uint64_t>(valve.OrificeSlopeBound(d[e], 20e5)))
          << d[e];
    }
  }
}

TEST(ExpNegative, IsWithinTwoUlpOfTheExponential) {
  // e^(-y) over the range the plant asks (the knee to 38 knees, Gauss weights to 36) and the
  // function's own, 0 to 44, against the exponential in long double (64-bit significand).
  double worst = 0;
  for (int i = 0; i <= 2000000; ++i) {
    const double y = 44.0 * i / 2000000.0;
    const long double exact = std::exp(-static_cast<long double>(y));
    worst = std::max(worst, static_cast<double>(std::abs((ExpNegative(y) - exact) / exact)));
  }
  EXPECT_LE(worst, 2 * 0x1p-52) << worst / 0x1p-52 << " ulp";
  EXPECT_EQ(ExpNegative(0.0), 1.0);
  EXPECT_EQ(ExpNegative(50.0), std::exp(-50.0));  // beyond its range: libm's
  EXPECT_TRUE(std::isnan(ExpNegative(std::nan(""))));
}

TEST(ExpNegative, TheKneeLawIsWithin1e13OfExpm1) {
  // 1 - e^(-y) from y = p_g/p_k at its smallest (1 Pa over a 5 MPa knee: 2e-7) to 38 knees,
  // relative to -expm1(-y) in long double; libm's 1 - exp(-y) is shown beside it (its
  // cancellation, 1.1e-16/y, is what the series below ln2/128 removes).
  double worst = 0, worst_libm = 0;
  auto check = [&](double y) {
    const long double exact = -std::expm1(-static_cast<long double>(y));
    worst = std::max(worst, static_cast<double>(std::abs((OneMinusExpNegative(y) - exact) / exact)));
    worst_libm = std::max(worst_libm, static_cast<double>(std::abs(((1.0 - std::exp(-y)) - exact) / exact)));
  };
  for (int i = 0; i <= 200000; ++i) check(2e-7 * std::pow(38.0 / 2e-7, i / 200000.0));
  for (int i = 1; i <= 1000000; ++i) check(38.0 * i / 1000000.0);
  EXPECT_LE(worst, 1e-13);
  EXPECT_GT(worst_libm, 1e-11);  // the formula it replaces, at the smallest ratios
  // Oil's law at the knees the parameters admit (1 kPa to 5 MPa), from p_g to 38 knees.
  for (double knee : {1e3, 2e5, 5e6}) {
    FluidParams f;
    f.cavitation_knee_Pa = knee;
    f.gas_law_pressure_Pa = std::min(1e5, knee);
    const Oil oil(f);
    for (int i = 0; i <= 20000; ++i) {
      const double p = f.gas_law_pressure_Pa * std::pow(38.0 * knee / f.gas_law_pressure_Pa, i / 20000.0);
      const long double exact = f.bulk_modulus_Pa * -std::expm1(-static_cast<long double>(p) / knee);
      ASSERT_LE(std::abs((oil.BulkModulus(p) - exact) / exact), 1e-13) << p << " Pa, knee " << knee;
    }
  }
}

TEST(Gravity, FromTheJointsAngleItIsTheSineToAFewUlpOfItsAmplitude) {
  // The right-hand side turns the cylinder's angle (from the step's start, AngleNear, as RK4's
  // stages have it) by the links' twist and by the tilt's direction instead of taking
  // sin(q_link - ψ): the torque may differ from the sine's by rounding, bounded here against
  // the amplitude g sin(tilt) S, for every direction, angle and twist (twists past 0.01 rad
  // take AngleNear's sincos).
  PlantParams p = Quiet();
  p.links.axis_tilt_rad = 0.05;
  double worst = 0;
  for (double psi : {-7.0, -2.1, 0.0, 0.4, 3.3, 7.0}) {
    p.links.axis_tilt_direction_rad = psi;
    const HydraulicJoint j(p, Posture::B);
    const double amplitude = 9.81 * std::sin(0.05) * std::abs(j.load().first_moment_kgm);
    for (int i = 0; i <= 4000; ++i) {
      const double q = -3.2 + 6.4 * i / 4000.0;
      for (double stage : {0.0, 3e-3, -8e-3}) {
        const ActuatorModel::Angle joint = j.geometry().AngleNear(q, j.geometry().AngleAt(q + stage));
        for (double twist : {0.0, 1e-6, -4e-4, 9e-3, -0.03}) {
          const double fast = j.GravityTorque(q + twist, joint), exact = j.GravityTorque(q + twist);
          worst = std::max(worst, std::abs(fast - exact) / amplitude);
        }
      }
    }
  }
  // Each side rounds an angle of its own: the sine's argument q_link − ψ, the turn's φ0 + ψ,
  // each by up to half an ulp of 8.6 rad (4 ulp of 1) at |ψ| = 7; the rotations add ~1 ulp.
  // Measured: 5.3 ulp.
  EXPECT_LE(worst, 8 * 0x1p-52) << worst / 0x1p-52 << " ulp of the amplitude";
  EXPECT_GT(worst, 0.0);  // not the sine's bits: a trade, measured here
}

}  // namespace
}  // namespace hydroarc
