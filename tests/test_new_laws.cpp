// The three laws beside the paper's (issue 24), each by a property that fails when the law is
// wrong: the ESO-backstepping's disturbance estimate converges to a load torque put on the
// plant; the ADRC's observer poles sit where its bandwidth puts them; the pressure feedback
// damps the hydraulic mode that the same PI without it leaves ringing. And the configs that
// cannot work (an observer above the Nyquist rate, a negative gain, a pressure filter faster
// than the sampling can represent) are refused with the key and the reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "test_util.hpp"
#include "config_error_of.hpp"

#include "hydroarc/bench/core/config_io.hpp"
#include "hydroarc/bench/core/runner.hpp"
#include "hydroarc/bench/core/study_config.hpp"
#include "hydroarc/controllers/adrc.hpp"
#include "hydroarc/controllers/eso_backstepping.hpp"
#include "hydroarc/controllers/pressure_feedback.hpp"
#include "hydroarc/trajectories/trajectory.hpp"

namespace hydroarc {
namespace {

// Coefficients of det(zI − A) for a 2x2 or 3x3 A, highest power first (leading 1 left out).
std::vector<double> CharPoly(const Eigen::Matrix2d& A) { return {-A.trace(), A.determinant()}; }
std::vector<double> CharPoly(const Eigen::Matrix3d& A) {
  const double m2 = A(0, 0) * A(1, 1) - A(0, 1) * A(1, 0) + A(0, 0) * A(2, 2) - A(0, 2) * A(2, 0) +
                    A(1, 1) * A(2, 2) - A(1, 2) * A(2, 1);
  return {-A.trace(), m2, -A.determinant()};
}

TEST(Adrc, ObserverBandwidthPlacesBothObserverPolesAtMinusOmegaO) {
  // Documented: the error dynamics (I − LC)Φ of the discrete ESO have every eigenvalue at
  // β = exp(−ω_o T), i.e. s = ln(β)/T = −ω_o. Checked on the characteristic polynomial
  // (z − β)² (exact to rounding) and on the eigenvalues mapped back to s.
  const ActuatorModel model = ActuatorModel::FromModel(ModelParams{});
  for (const double omega_o : {30.0, 150.0, 900.0}) {
    AdrcParams p;
    p.observer_bandwidth_rad_s = omega_o;
    const double T = 1e-3, beta = std::exp(-omega_o * T);
    const AdrcController c(p, model, 10.0, T);
    const Eigen::Matrix2d A = c.observer().ErrorMatrix();
    const std::vector<double> poly = CharPoly(A);
    EXPECT_NEAR(poly[0], -2 * beta, 1e-12) << omega_o;
    EXPECT_NEAR(poly[1], beta * beta, 1e-12) << omega_o;
    const Eigen::Vector2cd ev = A.eigenvalues();
    for (int i = 0; i < 2; ++i) {
      const std::complex<double> s = std::log(ev[i]) / T;
      EXPECT_NEAR(s.real(), -omega_o, 2e-3 * omega_o + 0.5) << omega_o;  // a double root: ~sqrt(eps) apart
      EXPECT_NEAR(s.imag(), 0.0, 2e-3 * omega_o + 0.5) << omega_o;
    }
  }
  // The third-order observer of the ESO-backstepping: (z − β)³.
  const double T = 1e-3, omega_o = 200, beta = std::exp(-omega_o * T);
  const std::vector<double> poly = CharPoly(Eso3(omega_o, T).ErrorMatrix());
  EXPECT_NEAR(poly[0], -3 * beta, 1e-12);
  EXPECT_NEAR(poly[1], 3 * beta * beta, 1e-12);
  EXPECT_NEAR(poly[2], -beta * beta * beta, 1e-12);
}

TEST(Adrc, ObserverConvergesToAConstantVelocityDisturbanceAtItsPoles) {
  // y' = v + f with f = 0.2 rad/s and v = 0: the estimate f̂ reaches f, and its error after k
  // samples is of the size of k β^(k−1) (a double pole), not slower.
  const double T = 1e-3, omega_o = 200, f = 0.2;
  Eso2 eso(omega_o, T);
  eso.Reset(0.0);
  double y = 0;
  for (int k = 1; k <= 100; ++k) {
    eso.Predict(0.0);
    y += f * T;
    eso.Correct(y);
  }
  const double beta = std::exp(-omega_o * T);
  EXPECT_NEAR(eso.f(), f, f * 100 * std::pow(beta, 99) * 2);
  EXPECT_NEAR(eso.f(), f, 0.02 * f);
}

// q_d = 0 held for a while: the reference of a test that loads the joint at rest.
class HoldAtZero final : public Trajectory {
 public:
  explicit HoldAtZero(double duration_s) : duration_s_(duration_s) {}
  RefSample Evaluate(double) const override { return {}; }
  double duration() const override { return duration_s_; }
  std::string name() const override { return "hold"; }

 private:
  double duration_s_;
};

// The runner's closed loop holding q_d = 0 in Posture B, with whatever torque the config's
// disturbance puts on the joint; every sample traced (the law's log channels with it).
RunResult Hold(const StudyConfig& c, Controller& ctrl, double duration_s) {
  RunResult r = RunClosedLoopOn(c, Posture::B, HoldAtZero(duration_s), 0, "hold", ctrl, true);
  EXPECT_FALSE(r.divergence.diverged) << r.divergence.reason;
  return r;
}

double MeanOf(const RunResult& r, double from, double to, int channel) {
  double sum = 0;
  int n = 0;
  for (std::size_t k = 0; k < r.trace.size(); ++k)
    if (r.trace[k].t >= from && r.trace[k].t < to) sum += r.ChannelsAt(k)[static_cast<std::size_t>(channel)], ++n;
  return sum / n;
}

TEST(EsoBackstepping, VirtualForceDerivativeIsTheCentralDifferenceAlongTheModel) {
  // Along a motion on which the model holds (q̇ = x̂2, q̈ = (x'/J) F_L − (D_f/J) x̂2 + d̂, d̂
  // constant), F_Ld's computable derivative is its total time derivative: checked against a
  // central difference of F_Ld(t). A wrong sign of the lever term or a missing k-term fails.
  const EsoBacksteppingParams p;
  const ActuatorModel m = ActuatorModel::FromParams(PlantParams{});
  const auto ref = MakeP2P({});
  const double d = 3.0;  // rad/s^2
  // The joint a little off the reference, with its own wobble: q(t) = q_d(t) + 2e-3 sin(7t) rad.
  struct Motion {
    double q, qdot, qddot;
  };
  auto motion = [&](double t) {
    const RefSample r = ref->Evaluate(t);
    return Motion{r.q + 2e-3 * std::sin(7 * t), r.qd + 14e-3 * std::cos(7 * t), r.qdd - 98e-3 * std::sin(7 * t)};
  };
  auto force_at = [&](double t) {
    const Motion x = motion(t);
    const ActuatorModel::Kinematics kin = m.KinematicsAt(x.q);
    const double FL = (x.qddot + p.viscous_1_s * x.qdot - d) * p.inertia_kg_m2 / kin.lever;  // N
    return ComputeEsoVirtualForce(p, kin, x.q, x.qdot, d, FL, ref->Evaluate(t));
  };
  const double h = 1e-5;  // s
  for (double t : {0.7, 1.5, 2.2, 3.1}) {
    const double numeric = (force_at(t + h).FLd - force_at(t - h).FLd) / (2 * h);
    const double analytic = force_at(t).FLd_dot;
    EXPECT_NEAR(analytic, numeric, 1e-5 * std::abs(analytic) + 1.0) << "t = " << t << " s";
  }
}

TEST(EsoBackstepping, DisturbanceEstimateConvergesToAConstantLoadTorque) {
  // 200 N m stepped onto the joint at 1 s while the law holds q_d = 0. At rest the lumped
  // disturbance is the torque the cylinder balances less the viscous term, so J d̂ must rise
  // by the step (less what static friction holds: the breakaway, ~12 N m, is inside 10%).
  StudyConfig c;
  c.plant = IdealPlant();
  c.plant.disturbance.step_Nm = 200.0;
  c.plant.disturbance.step_time_s = 1.0;
  const ActuatorModel model = ActuatorModel::FromModel(c.model);
  EsoBacksteppingController ctrl(EsoBacksteppingParams{}, model, c.model.command_limit_V, c.plant.sampling.period_s);
  const RunResult r = Hold(c, ctrl, 2.5);
  const int torque = 3;  // eso_torque
  ASSERT_EQ(ctrl.Channels()[torque].name, "eso_torque");
  const double before = MeanOf(r, 0.8, 1.0, torque);
  const double after = MeanOf(r, 1.3, 1.5, torque), late = MeanOf(r, 2.3, 2.5, torque);
  EXPECT_NEAR(after - before, 200.0, 20.0) << "within 0.3 s of the step";
  EXPECT_NEAR(late - before, 200.0, 20.0);
  // And the law holds the angle against it: the error returns to the encoder's scale.
  double worst_late = 0;
  for (const TraceRow& row : r.trace)
    if (row.t > 2.0) worst_late = std::max(worst_late, std::abs(row.q_meas));
  EXPECT_LT(worst_late, 1e-3);
}

// The load force's overshoot past its new level after a torque step: the hydraulic mode's
// ringing, (peak − final) / (final − before), of the true chamber pressures (the trace's
// p1, p2; the sensors' noise would only raise the peak).
double ForceOvershoot(const StudyConfig& c, const PressureFeedbackParams& p) {
  const ActuatorModel model = ActuatorModel::FromModel(c.model);
  PressureFeedbackController ctrl(p, model, c.model.command_limit_V, c.plant.sampling.period_s);
  const RunResult r = Hold(c, ctrl, 1.5);
  auto force = [&](std::size_t k) { return r.trace[k].p1 * model.A1 - r.trace[k].p2 * model.A2; };
  double before = 0, final = 0, peak = -1e300;
  int nb = 0, nf = 0;
  for (std::size_t k = 0; k < r.trace.size(); ++k) {
    const double t = r.trace[k].t;
    if (t >= 0.4 && t < 0.5) before += force(k), ++nb;
    if (t >= 1.3) final += force(k), ++nf;
    if (t >= 0.5 && t < 0.8) peak = std::max(peak, force(k));
  }
  before /= nb;
  final /= nf;
  return (peak - final) / (final - before);
}

TEST(PressureFeedback, DampsTheHydraulicModeThatTheSamePiLeavesRinging) {
  // A −100 N m step (the cylinder must push) on the rigid joint: with K_p = 0 the load force
  // overshoots by the lightly damped hydraulic mode; the pressure feedback must cut it.
  StudyConfig c;
  c.plant = IdealPlant();
  c.plant.disturbance.step_Nm = -100.0;
  c.plant.disturbance.step_time_s = 0.5;
  PressureFeedbackParams with;
  PressureFeedbackParams without = with;
  without.pressure_gain_m2_s_Pa = 0;
  const double o_with = ForceOvershoot(c, with), o_without = ForceOvershoot(c, without);
  RecordProperty("overshoot_with", std::to_string(o_with));
  RecordProperty("overshoot_without", std::to_string(o_without));
  std::printf("load-force overshoot: %.3f without, %.3f with pressure feedback\n", o_without, o_with);
  EXPECT_GT(o_without, 0.2);
  EXPECT_LT(o_with, 0.6 * o_without);
}

TEST(NewLaws, ConfigsThatCannotWorkAreRefusedWithKeyAndReason) {
  // Above the Nyquist rate π/T = 3141.6 rad/s at the default 1 kHz.
  EXPECT_NE(ErrorOf("[controllers.adrc]\nobserver_bandwidth_rad_s = 4000\n")
                .find("my.toml: key 'controllers.adrc.observer_bandwidth_rad_s': 4000 rad/s is not below the Nyquist rate"),
            std::string::npos)
      << ErrorOf("[controllers.adrc]\nobserver_bandwidth_rad_s = 4000\n");
  EXPECT_NE(ErrorOf("[controllers.esobs]\nobserver_bandwidth_rad_s = 3200\n")
                .find("key 'controllers.esobs.observer_bandwidth_rad_s': 3200 rad/s is not below the Nyquist rate"),
            std::string::npos);
  // The same bandwidth is fine at 10 kHz: the check reads the config's period.
  EXPECT_EQ(ErrorOf("[plant.sampling]\nperiod_s = 1e-4\ndelay_s = 5e-5\n[controllers.adrc]\nobserver_bandwidth_rad_s = 4000\n"), "");
  // Negative gains: outside their ranges.
  EXPECT_NE(ErrorOf("[controllers.esobs]\nk1 = -1\n").find("key 'controllers.esobs.k1': -1"), std::string::npos);
  EXPECT_NE(ErrorOf("[controllers.adrc]\ncontroller_bandwidth_rad_s = -5\n").find("key 'controllers.adrc.controller_bandwidth_rad_s': -5"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[controllers.pfpi]\npressure_gain_m2_s_Pa = -1e-10\n").find("key 'controllers.pfpi.pressure_gain_m2_s_Pa'"),
            std::string::npos);
  // A pressure filter whose time constant is shorter than the period, or with no corner at all.
  EXPECT_NE(ErrorOf("[controllers.pfpi]\npressure_corner_rad_s = 2000\n")
                .find("key 'controllers.pfpi.pressure_corner_rad_s': the high-pass's time constant"),
            std::string::npos);
  EXPECT_NE(ErrorOf("[controllers.pfpi]\npressure_corner_rad_s = 0\n").find("key 'controllers.pfpi.pressure_corner_rad_s'"),
            std::string::npos);
  EXPECT_EQ(ErrorOf(""), "");
}

}  // namespace
}  // namespace hydroarc
