// Controller properties: the closed-form partial derivatives of F_Ld against automatic
// differentiation, DRC = ARC with Γ = 0, the projection, the valve inverse against the
// plant's own flow law, the differentiator, and the PID's sign and anti-windup.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>

#include "test_util.hpp"

#include "hydroarc/bench/core/runner.hpp"
#include "hydroarc/controllers/arc.hpp"
#include "hydroarc/controllers/pid.hpp"
#include "hydroarc/plant/hydraulic_joint.hpp"

namespace hydroarc {
namespace {

TEST(ArcVirtualForce, ClosedFormPartialsMatchAutomaticDifferentiation) {
  using Jet = ceres::Jet<double, 11>;  // q, q̇, time, θ1..θ7, (spare)
  const ArcParams p;
  const ActuatorModel m = ActuatorModel::FromParams(PlantParams{});
  const Theta th = (Theta() << 1.1, 70.0, 12.0, 0.7, 1.5e9, 10.0, -5.0).finished();
  const auto ref = MakeSine({});
  for (double t : {0.5, 2.3, 5.1, 9.7, 14.2}) {
    const RefSample r = ref->Evaluate(t);
    for (double dq : {-3e-3, 0.0, 2e-3}) {
      for (double dqdot : {-0.05, 0.004, 0.2}) {
        const double q = r.q + dq, qdot = r.qd + dqdot;
        const VirtualForce f = ComputeVirtualForce(p, m.KinematicsAt(q), th, q, qdot, r);
        Jet theta[7];
        for (int i = 0; i < 7; ++i) theta[i] = Jet(th[i], 3 + i);
        // Time enters only through the reference: seed its derivative direction.
        Jet qd(r.q), qdd(r.qd), qddd(r.qdd);
        qd.v[2] = r.qd;
        qdd.v[2] = r.qdd;
        qddd.v[2] = r.qddd;
        const Jet F = VirtualForceValue(p, m, theta, Jet(q, 0), Jet(qdot, 1), qd, qdd, qddd);
        const double tol = 1e-9 * (1 + std::abs(F.a));
        EXPECT_NEAR(f.FLd, F.a, tol);
        EXPECT_NEAR(f.dq, F.v[0], 1e-9 * (1 + std::abs(F.v[0])));
        EXPECT_NEAR(f.dqdot, F.v[1], 1e-9 * (1 + std::abs(F.v[1])));
        EXPECT_NEAR(f.dt, F.v[2], 1e-9 * (1 + std::abs(F.v[2])));
        for (int i = 0; i < 7; ++i) EXPECT_NEAR(f.dtheta[i], F.v[3 + i], 1e-9 * (1 + std::abs(F.v[3 + i]))) << i;
      }
    }
  }
}

TEST(ArcVirtualForce, CentralDifferencesAgreeToo) {
  const ArcParams p;
  const ActuatorModel m = ActuatorModel::FromParams(PlantParams{});
  const Theta th = (Theta() << 1.25, 68.75, 11.25, 0.0, 1.5e9, 0.0, 0.0).finished();
  const auto ref = MakeP2P({});
  const double t = 2.2, h = 1e-6;
  const RefSample r = ref->Evaluate(t), rp = ref->Evaluate(t + h), rm = ref->Evaluate(t - h);
  const double q = r.q + 1e-3, qdot = r.qd - 0.01;
  const VirtualForce f = ComputeVirtualForce(p, m.KinematicsAt(q), th, q, qdot, r);
  auto F = [&](double qq, double qqd, const RefSample& rr) {
    return ComputeVirtualForce(p, m.KinematicsAt(qq), th, qq, qqd, rr).FLd;
  };
  EXPECT_NEAR(f.dq, (F(q + h, qdot, r) - F(q - h, qdot, r)) / (2 * h), 1e-4 * std::abs(f.dq));
  EXPECT_NEAR(f.dqdot, (F(q, qdot + h, r) - F(q, qdot - h, r)) / (2 * h), 1e-4 * std::abs(f.dqdot));
  EXPECT_NEAR(f.dt, (F(q, qdot, rp) - F(q, qdot, rm)) / (2 * h), 1e-4 * std::abs(f.dt) + 1e-3);
}

TEST(Drc, IsArcWithZeroAdaptationGainStepForStep) {
  StudyConfig zero;
  zero.controllers.Get<ArcParams>("arc").gamma.fill(0.0);
  const RunResult drc = RunClosedLoop(StudyConfig{}, 3, "drc", true);
  const RunResult arc0 = RunClosedLoop(zero, 3, "arc", true);
  const RunResult arc = RunClosedLoop(StudyConfig{}, 3, "arc", true);
  ASSERT_EQ(drc.trace.size(), arc0.trace.size());
  bool arc_differs = false;
  for (std::size_t k = 0; k < drc.trace.size(); ++k) {
    ASSERT_EQ(drc.trace[k].u_V, arc0.trace[k].u_V) << "sample " << k;
    arc_differs = arc_differs || arc.trace[k].u_V != drc.trace[k].u_V;
  }
  EXPECT_TRUE(arc_differs);  // adaptation does act
  const auto theta0 = StudyConfig{}.controllers.Get<ArcParams>("arc").theta0;
  const std::span<const double> last = drc.ChannelsAt(drc.trace.size() - 1);
  EXPECT_TRUE(std::equal(theta0.begin(), theta0.end(), last.begin(), last.end()));
}

TEST(ArcGammaScale, ScalesEveryAdaptationGainAndZeroIsDrc) {
  // The population tuning's axis: Γ = gamma_scale diag(gamma), step for step.
  StudyConfig scaled, halved, zero;
  scaled.controllers.Get<ArcParams>("arc").gamma_scale = 0.5;
  for (double& g : halved.controllers.Get<ArcParams>("arc").gamma) g *= 0.5;
  zero.controllers.Get<ArcParams>("arc").gamma_scale = 0.0;
  const RunResult a = RunClosedLoop(scaled, 1, "arc", true);
  const RunResult b = RunClosedLoop(halved, 1, "arc", true);
  const RunResult drc = RunClosedLoop(StudyConfig{}, 1, "drc", true);
  const RunResult arc0 = RunClosedLoop(zero, 1, "arc", true);
  const RunResult arc = RunClosedLoop(StudyConfig{}, 1, "arc", true);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  ASSERT_EQ(drc.trace.size(), arc0.trace.size());
  bool scale_acts = false;
  for (std::size_t k = 0; k < a.trace.size(); ++k) {
    ASSERT_EQ(a.trace[k].u_V, b.trace[k].u_V) << "sample " << k;
    ASSERT_EQ(drc.trace[k].u_V, arc0.trace[k].u_V) << "sample " << k;
    scale_acts = scale_acts || a.trace[k].u_V != arc.trace[k].u_V;
  }
  EXPECT_TRUE(scale_acts);
}

TEST(ArcGammaMechScale, ScalesOnlyTheRigidBodysRatesAndZeroFreezesThem) {
  // The tuning's per-group axis: Γi = gamma_scale gamma_mech_scale gamma_i for θ1..θ4 only.
  // 0.25 is a power of two, so the two ways of forming the product give the same bits.
  StudyConfig scaled, by_hand, frozen;
  scaled.controllers.Get<ArcParams>("arc").gamma_mech_scale = 0.25;
  for (int i = 0; i < 4; ++i) by_hand.controllers.Get<ArcParams>("arc").gamma[i] *= 0.25;
  frozen.controllers.Get<ArcParams>("arc").gamma_mech_scale = 0.0;
  const RunResult a = RunClosedLoop(scaled, 1, "arc", true);
  const RunResult b = RunClosedLoop(by_hand, 1, "arc", true);
  const RunResult f = RunClosedLoop(frozen, 1, "arc", true);
  const RunResult arc = RunClosedLoop(StudyConfig{}, 1, "arc", true);
  ASSERT_EQ(a.trace.size(), b.trace.size());
  bool scale_acts = false;
  for (std::size_t k = 0; k < a.trace.size(); ++k) {
    ASSERT_EQ(a.trace[k].u_V, b.trace[k].u_V) << "sample " << k;
    scale_acts = scale_acts || a.trace[k].u_V != arc.trace[k].u_V;
  }
  EXPECT_TRUE(scale_acts);
  const auto theta0 = frozen.controllers.Get<ArcParams>("arc").theta0;
  const std::span<const double> last = f.ChannelsAt(f.trace.size() - 1);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(last[i], theta0[i]) << "θ" << i + 1;
  EXPECT_NE(last[5], theta0[5]);  // θ̂6 still adapts
}
TEST(ArcProjection, KeepsThetaInsideItsBoundsUnderAggressiveAdaptation) {
  StudyConfig c;
  for (double& g : c.controllers.Get<ArcParams>("arc").gamma) g *= 1e3;
  c.controllers.Get<ArcParams>("arc").gamma[4] = 1e3;  // let θ5 move too
  const RunResult r = RunClosedLoop(c, 4, "arc", true);
  const ArcParams& a = c.controllers.Get<ArcParams>("arc");
  int at_bound = 0;
  for (std::size_t k = 0; k < r.trace.size(); ++k)
    for (int i = 0; i < 7; ++i) {
      const double th = r.ChannelsAt(k)[i];
      ASSERT_GE(th, a.theta_min[i]) << "θ" << i + 1 << " at t = " << r.trace[k].t;
      ASSERT_LE(th, a.theta_max[i]) << "θ" << i + 1 << " at t = " << r.trace[k].t;
      at_bound += th == a.theta_min[i] || th == a.theta_max[i];
    }
  EXPECT_GT(at_bound, 0);  // the projection was exercised
}

TEST(ValveInverse, ReproducesThePlantsFlowForAnIdealValve) {
  // (26) inverts (5); with equal edge gains, no leakage and a settled spool the emulated
  // valve must deliver Q_L = (A1/V1) Q1 + (A2/V2) Q2 equal to the wanted one.
  PlantParams p = IdealPlant();
  p.valve.gain_PA = p.valve.gain_AT = p.valve.gain_PB = p.valve.gain_BT = 1.0;
  p.valve.null_leak_opening = 0;
  p.cylinder.leakage_m3_s_Pa = 0;
  const HydraulicJoint j(p, Posture::B);
  const ActuatorModel& m = j.geometry();
  for (double QLd : {4e-4, -2.5e-4}) {
    JointState x = j.RestState(0.2, 5e6);
    x[kP1] += 4e5;
    const double gain = m.ValveFlowGain(m.KinematicsAt(x[kQ]), x[kP1], x[kP2], p.fluid.supply_pressure_Pa, QLd >= 0);
    const double u = QLd / gain;
    x[kXv] = u / p.valve.command_limit_V;
    JointOutputs out;
    j.Derivative(0.0, x, u, &out);
    const double QL = m.A1 / m.V1(x[kQ]) * out.q1_m3_s + m.A2 / m.V2(x[kQ]) * out.q2_m3_s;
    EXPECT_NEAR(QL, QLd, 1e-4 * std::abs(QLd));
  }
}

TEST(VelocityFilter, TracksARampWithUnitGainAndStartsAtRest) {
  VelocityFilter f(300.0, 0.707, 1e-3);
  f.Reset(0.3);
  EXPECT_NEAR(f.Update(0.3), 0.0, 1e-12);
  double v = 0;
  for (int k = 1; k <= 200; ++k) v = f.Update(0.3 + 0.5 * k * 1e-3);
  EXPECT_NEAR(v, 0.5, 1e-9);
}

// A zero period returned NaN on every sample and a negative bandwidth was accepted: each
// argument that is not positive and finite is refused, naming it.
TEST(VelocityFilter, RefusesArgumentsThatAreNotPositiveAndFinite) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  struct Case {
    double wn, xi, T;
    const char* named;
  };
  for (const Case& c : {Case{300, 0.707, 0.0, "period_s = 0"}, Case{-300, 0.707, 1e-3, "wn_rad_s = -300"},
                        Case{0, 0.707, 1e-3, "wn_rad_s = 0"}, Case{nan, 0.707, 1e-3, "wn_rad_s = nan"},
                        Case{300, 0.0, 1e-3, "xi = 0"}, Case{300, -0.7, 1e-3, "xi = -0.7"},
                        Case{300, inf, 1e-3, "xi = inf"}, Case{300, 0.707, -1e-3, "period_s = -0.001"},
                        Case{1e200, 0.707, 1e-3, "not finite"}}) {
    try {
      VelocityFilter f(c.wn, c.xi, c.T);
      ADD_FAILURE() << "accepted wn " << c.wn << ", xi " << c.xi << ", T " << c.T << "; it returns "
                    << (f.Reset(0.0), f.Update(1e-3));
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.named), std::string::npos) << e.what();
    }
  }
}

TEST(Pid, NegativeFeedbackAndConditionalAntiWindup) {
  PidParams p;
  PidController pid(p, 10.0, 1e-3);
  ControlInput in;
  in.y.q_rad = 0.0;
  pid.Reset(in);
  ControlLog log;
  in.ref.q = 0.001;  // the joint is behind: z1 < 0, the command must be positive
  EXPECT_GT(pid.Step(in, log), 0.0);
  in.ref.q = 1.0;  // a huge error saturates: the integral must stop growing
  for (int k = 0; k < 1000; ++k) pid.Step(in, log);
  in.ref.q = 0.0;  // error gone: without wind-up the command returns at once near zero
  in.y.q_rad = 0.0;
  const double u = pid.Step(in, log);
  EXPECT_LT(std::abs(u), 10.0);
}

}  // namespace
}  // namespace hydroarc

namespace hydroarc {
namespace {

TEST(ArcAdaptation, LearnsAConstantDisturbanceWithTheRightSignAndBeatsDrc) {
  // θ4 = D1n/J: a constant +20 N m on the joint must drive θ̂4 positive (towards 20/J = 25)
  // and let ARC remove the bias that DRC, without adaptation, keeps.
  StudyConfig c;
  c.plant.disturbance.bias_Nm = 20.0;
  const RunResult arc = RunClosedLoop(c, 2, "arc", true);
  const RunResult drc = RunClosedLoop(c, 2, "drc", true);
  ASSERT_FALSE(arc.divergence.diverged);
  EXPECT_GT(arc.ChannelsAt(arc.trace.size() - 1)[3], 5.0);
  EXPECT_LT(arc.metrics.mu_rad, 0.8 * drc.metrics.mu_rad);
  EXPECT_LT(std::abs(arc.metrics.mean_e_rad), std::abs(drc.metrics.mean_e_rad));
}

}  // namespace
}  // namespace hydroarc

namespace hydroarc {
namespace {

TEST(TruthAndModel, TwiceThePlantsValveFlowMovesTheModelBasedControllers) {
  // The controllers' valve inverse divides by the [model]'s rated flow; doubling the plant's
  // alone doubles the loop gain that ARC and FF-PID see. Doubling the model's too (what a
  // model derived from the plant did) cancels: the error barely moves. On the ideal profile,
  // where the two differ by decades (measured: ARC +717% / -2%, FF-PID +152% / -0%).
  StudyConfig nominal;
  nominal.plant = IdealPlant();
  StudyConfig plant_only = nominal, both = nominal;
  plant_only.plant.valve.rated_flow_m3_s *= 2;
  both.plant.valve.rated_flow_m3_s *= 2;
  both.model.rated_flow_m3_s *= 2;
  for (const char* name : {"arc", "ffpid"}) {
    const RunResult a = RunClosedLoop(nominal, 3, name, false);
    const RunResult b = RunClosedLoop(plant_only, 3, name, false);
    const RunResult c = RunClosedLoop(both, 3, name, false);
    ASSERT_FALSE(a.divergence.diverged || b.divergence.diverged || c.divergence.diverged) << name;
    EXPECT_GT(std::abs(b.metrics.mu_rad / a.metrics.mu_rad - 1.0), 0.5) << name << ": the plant alone";
    EXPECT_LT(std::abs(c.metrics.mu_rad / a.metrics.mu_rad - 1.0), 0.05) << name << ": plant and model together";
  }
}

}  // namespace
}  // namespace hydroarc
