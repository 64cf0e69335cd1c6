// The rig's effects (plant/include/hydroarc/plant/components/*.hpp), one signature each:
// the flexible arm's ring, the spool's dead band, hysteresis and slew limit, the supply's sag,
// the friction's memory and the hoses' spring. Each expected value is derived here from the
// configured parameters and the equations in the headers' comments (not from the function
// the plant uses), with the tolerance and its reason; each test also checks that the `ideal`
// profile does not show the signature. Every test was also run with its effect switched off in
// Rig() (and only that effect) to see it fail: the comment of each says what fails then.
#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "test_util.hpp"

#include "hydroarc/plant/components/supply.hpp"
#include "hydroarc/plant/sampled_plant.hpp"
#include "hydroarc/plant/sensors.hpp"

namespace hydroarc {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kGravity = 9.81;

// The rig as configured, without external torques and with noise-free sensors (the tests
// read the true state anyway).
PlantParams Rig() {
  PlantParams p;
  p.disturbance = {};
  p.sensors.angle_noise_rad = 0;
  p.sensors.pressure_noise_Pa = 0;
  return p;
}

PlantParams Ideal() {
  PlantParams p = IdealPlant();
  p.disturbance = {};
  p.sensors.angle_noise_rad = 0;
  p.sensors.pressure_noise_Pa = 0;
  return p;
}

// ---- Independent derivations (from the headers' comments) ----------------------------------

// The links in one posture (structure.hpp): J, the Rayleigh split J2 = (m_tool + 33/140
// (m_boom + m_arm)) R², J1 = J − J2, the torsion k = 1/(1/k_foot + ∫|tip − p|² ds/(EI R²)), the Coulomb
// torque F_c = base + 2 μ (g S / h) r_j.
struct Links {
  double J, J1, J2, k, R, Fc;
};
Links LinksOf(const PlantParams& p, Posture posture) {
  const LinkParams& l = p.links;
  const PostureParams& a = posture == Posture::A ? p.posture_a : p.posture_b;
  const double cb = std::cos(a.boom_angle_rad), ca = std::cos(a.boom_angle_rad + a.arm_angle_rad);
  const double r_boom = l.boom_pivot_radius_m + 0.5 * l.boom_length_m * cb;
  const double r_elbow = l.boom_pivot_radius_m + l.boom_length_m * cb;
  const double r_arm = r_elbow + 0.5 * l.arm_length_m * ca;
  const double r_tool = r_elbow + l.arm_length_m * ca;
  Links s;
  s.J = l.turret_inertia_kgm2 + l.boom_mass_kg * (r_boom * r_boom + std::pow(l.boom_length_m * cb, 2) / 12) +
        l.arm_mass_kg * (r_arm * r_arm + std::pow(l.arm_length_m * ca, 2) / 12) + l.tool_mass_kg * r_tool * r_tool;
  s.R = std::abs(r_tool);
  s.J2 = (l.tool_mass_kg + 33.0 / 140.0 * (l.boom_mass_kg + l.arm_mass_kg)) * s.R * s.R;
  s.J1 = s.J - s.J2;
  // The links' compliance by the unit-load method, here by quadrature (the plant has it in
  // closed form): ∫ |tip − p(s)|² ds along the boom and the arm in their vertical plane, over
  // EI R² for an angle at the axis.
  const double sb = std::sin(a.boom_angle_rad), sa = std::sin(a.boom_angle_rad + a.arm_angle_rad);
  const double ex = l.boom_length_m * cb, ey = l.boom_length_m * sb;
  const double tx = ex + l.arm_length_m * ca, ty = ey + l.arm_length_m * sa;
  auto along = [&](double x0, double y0, double ux, double uy, double L) {  // midpoint rule, 2000 cells
    double sum = 0;
    for (int i = 0; i < 2000; ++i) {
      const double t = (i + 0.5) * L / 2000;
      sum += (std::pow(tx - x0 - t * ux, 2) + std::pow(ty - y0 - t * uy, 2)) * L / 2000;
    }
    return sum;
  };
  const double moment = along(0, 0, cb, sb, l.boom_length_m) + along(ex, ey, ca, sa, l.arm_length_m);
  s.k = 1.0 / (1.0 / p.flexibility.foot_stiffness_Nm_rad + moment / (p.flexibility.bending_stiffness_Nm2 * s.R * s.R));
  const double S = l.boom_mass_kg * r_boom + l.arm_mass_kg * r_arm + l.tool_mass_kg * r_tool;
  s.Fc = l.base_coulomb_Nm + 2.0 * l.bearing_friction_coefficient * kGravity * S / l.bearing_spacing_m *
                                 l.bearing_journal_radius_m;
  return s;
}

// The cylinder (cylinder.hpp, plant/README.md): x_L(q), the lever x', areas and volumes.
struct Cylinder {
  double A1, A2, V1, V2, lever;
};
Cylinder CylinderAt(const PlantParams& p, double q) {
  const double a = p.mounting.base_arm_m, b = p.mounting.link_arm_m, phi0 = p.mounting.angle_at_zero_rad;
  auto length = [&](double angle) { return std::sqrt(a * a + b * b - 2 * a * b * std::cos(phi0 + angle)); };
  const double travel = length(q) - length(0.0) + p.cylinder.x_at_zero_m;
  const double Ap = kPi / 4 * p.lines.hose_diameter_m * p.lines.hose_diameter_m;
  Cylinder c;
  c.A1 = kPi / 4 * p.cylinder.bore_m * p.cylinder.bore_m;
  c.A2 = c.A1 - kPi / 4 * p.cylinder.rod_m * p.cylinder.rod_m;
  c.V1 = Ap * p.lines.length_a_m + c.A1 * travel;
  c.V2 = Ap * p.lines.length_b_m + c.A2 * (p.cylinder.stroke_m - travel);
  c.lever = a * b * std::sin(phi0 + q) / length(q);
  return c;
}

// The breakaway torque at contact age θ (friction.hpp): F_s(θ) = F_c + (F_s∞ − F_c) θ/(θ + γ).
double BreakawayAt(const PlantParams& p, double Fc, double age) {
  const FrictionMemoryParams& m = p.friction_memory;
  return Fc + (m.stiction_ratio - 1.0) * Fc * age / (age + m.ageing_time_s);
}

// ---- Signal helpers -------------------------------------------------------------------------

// |DTFT| of x (sampled every dt) at f, after removing the best straight line.
double Magnitude(const std::vector<double>& x, double dt, double f) {
  std::complex<double> sum = 0, phase = 1;
  const std::complex<double> turn = std::polar(1.0, -2 * kPi * f * dt);
  for (double v : x) {
    sum += v * phase;
    phase *= turn;
  }
  return std::abs(sum);
}
std::vector<double> Detrended(std::vector<double> x) {
  const double n = static_cast<double>(x.size());
  double st = 0, sx = 0, stt = 0, stx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = static_cast<double>(i);
    st += t, sx += x[i], stt += t * t, stx += t * x[i];
  }
  const double slope = (n * stx - st * sx) / (n * stt - st * st), offset = (sx - slope * st) / n;
  for (std::size_t i = 0; i < x.size(); ++i) x[i] -= offset + slope * static_cast<double>(i);
  return x;
}
// The frequency of the largest peak of the (continuous, i.e. infinitely zero-padded)
// periodogram in [f_lo, f_hi]: a 0.1 Hz grid, then golden-section search to 1e-4 Hz.
double SpectralPeakHz(const std::vector<double>& signal, double dt, double f_lo, double f_hi) {
  const std::vector<double> x = Detrended(signal);
  double best = -1, f_best = f_lo;
  for (double f = f_lo; f <= f_hi; f += 0.1) {
    const double m = Magnitude(x, dt, f);
    if (m > best) best = m, f_best = f;
  }
  double lo = std::max(f_lo, f_best - 0.1), hi = std::min(f_hi, f_best + 0.1);
  const double g = (std::sqrt(5.0) - 1) / 2;
  while (hi - lo > 1e-4) {
    const double c = hi - g * (hi - lo), d = lo + g * (hi - lo);
    if (Magnitude(x, dt, c) > Magnitude(x, dt, d))
      hi = d;
    else
      lo = c;
  }
  return 0.5 * (lo + hi);
}

// Bisection for f(t) = 0 on [a, b] (f(a), f(b) of opposite signs).
template <class F> double Root(F f, double a, double b) {
  const bool rising = f(b) > f(a);
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (a + b);
    ((f(m) > 0) == rising ? b : a) = m;
  }
  return 0.5 * (a + b);
}

// ==== 1. Flexible arm =======================================================================

// A 5 ms torque pulse on the links (DisturbanceParams: bias +T, step −T) sets the arm ringing.
// Prediction: the 2-DOF eigenproblem det(K − ω² M) = 0, M = diag(J1, J2),
// K = [[k_g + k, −k], [−k, k]], with the joint held by the oil column and the seals,
// k_g = β0 (A1²/V1 + A2²/V2) x'² + σ0 at q = 0 (Eigen's generalized solver). It is compared with
// the plant's own HydraulicJoint::ModesAtRest (the same model: 0.1%) and with the spectral peak
// over 1 s after the pulse of the twist q − q_link and of the encoder angle's increments
// q(t_k) − q(t_k−1) (q itself is dominated by the leakage's creep; its increments ring at the
// same frequency). Tolerance 5%, as asked. Measured (predicted A 38.41 Hz, B 21.06 Hz): twist
// A 38.25 (−0.4%), B 20.87 (−0.9%). (With the first parameters of this test, a softer foot and
// the links' bending taken over the reach alone, A 61.57 predicted, 61.58 measured; a
// leak-free valve moved it by +1.4%.) The undamped prediction is off by up to a few %
// for two reasons, both inside the band: the seals' damping at standstill (σ1 + σ2 = 205 N m s/rad
// on J1) raises the damped first mode (A: 63.2 Hz, B: 21.18 Hz as complex eigenvalues); and at
// 0 V the rig's null leakage makes the joint creep (≈1.9e-3 rad/s, plant/README.md), the bristles
// slide at σ0 z ≈ F_s*, and a sliding LuGre contact is no spring (dz/dq = 1 − σ0 z/F_s* ≈ 0):
// without σ0 in k_g the mode is a little lower. The band excludes the alternatives a wrong
// model would give: the links on a free joint and the rigid arm's hydraulic mode, asserted
// below to be > 15% away.
// Fails with flexibility.enabled = false: the twist is identically zero and q rings at the
// hydraulic mode instead.
TEST(FlexibleArm, TheStructuralDamperGivesTheModesTheDampingRatiosTheReadmeStates) {
  // c = 2 ζ √(k J1 J2 / (J1 + J2)) is ζ of the links' free-free mode (the two inertias on the
  // spring alone). With the joint side held by the rest stiffness kg, the two modes share it:
  // the eigenvalues of the linear two-mass system with this damper alone give the first mode
  // 2.2% (A) and 1.5% (B) of critical, the second 0.5% and 0.7% (plant/README.md).
  const PlantParams rig;  // the defaults are the rig
  struct Expect { Posture posture; double first, second; };
  for (const Expect& x : {Expect{Posture::A, 0.022, 0.0048}, Expect{Posture::B, 0.0153, 0.0073}}) {
    const HydraulicJoint j(rig, x.posture);
    const PostureLoad& l = j.load();
    const double kg = j.RestStiffness(0.0), k = l.torsion_Nm_rad, c = l.torsion_damping_Nms_rad;
    const double J1 = l.turret_inertia_kgm2, J2 = l.link_inertia_kgm2;
    Eigen::Matrix4d a = Eigen::Matrix4d::Zero();  // x = [q1, q2, q̇1, q̇2]
    a(0, 2) = a(1, 3) = 1;
    a(2, 0) = -(kg + k) / J1, a(2, 1) = k / J1, a(2, 2) = -c / J1, a(2, 3) = c / J1;
    a(3, 0) = k / J2, a(3, 1) = -k / J2, a(3, 2) = c / J2, a(3, 3) = -c / J2;
    const Eigen::EigenSolver<Eigen::Matrix4d> solver(a);  // named: a temporary's eigenvalues die with it
    std::vector<std::complex<double>> modes;
    for (const std::complex<double>& e : solver.eigenvalues())
      if (e.imag() > 0) modes.push_back(e);
    ASSERT_EQ(modes.size(), 2u);
    std::sort(modes.begin(), modes.end(), [](auto u, auto v) { return std::abs(u) < std::abs(v); });
    EXPECT_NEAR(-modes[0].real() / std::abs(modes[0]), x.first, 5e-4);
    EXPECT_NEAR(-modes[1].real() / std::abs(modes[1]), x.second, 5e-4);
    EXPECT_NEAR(std::abs(modes[0]) / (2 * std::numbers::pi), j.ModesAtRest(0.0).first_Hz, 0.01);
  }
}

TEST(FlexibleArm, ATorquePulseRingsAtTheFirstModeInBothPostures) {
  for (Posture posture : {Posture::A, Posture::B}) {
    SCOPED_TRACE(std::string("posture ") + PostureName(posture));
    const PlantParams rig = Rig();
    const Links L = LinksOf(rig, posture);
    const Cylinder c = CylinderAt(rig, 0.0);
    const double k_ground = rig.fluid.bulk_modulus_Pa * (c.A1 * c.A1 / c.V1 + c.A2 * c.A2 / c.V2) * c.lever * c.lever +
                            rig.friction.bristle_stiffness_Nm_rad;
    Eigen::Matrix2d K, M;
    K << k_ground + L.k, -L.k, -L.k, L.k;
    M << L.J1, 0, 0, L.J2;
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix2d> modes(K, M);
    const double f1 = std::sqrt(modes.eigenvalues().minCoeff()) / (2 * kPi);

    const double f_free = std::sqrt(L.k * L.J / (L.J1 * L.J2)) / (2 * kPi);
    const double f_rigid = std::sqrt(k_ground / L.J) / (2 * kPi);
    ASSERT_GT(std::abs(f_free / f1 - 1), 0.15) << "the test could not tell a held joint from a free one";
    ASSERT_GT(std::abs(f_rigid / f1 - 1), 0.15);

    struct Ring {
      double twist_Hz = 0, q_Hz = 0, max_twist = 0;
    };
    auto ring = [&](PlantParams p) {
      const double pulse_Nm = 2.0;  // small: a twist of ~1e-4 rad, well inside the linear range
      p.disturbance.bias_Nm = pulse_Nm;
      p.disturbance.step_Nm = -pulse_Nm;
      p.disturbance.step_time_s = 5e-3 + p.sampling.delay_s;  // a command instant: no RK4 step straddles it
      const SampledPlant plant(p, posture);
      SampledState s;
      s.x = plant.joint().RestState(0.0);
      std::vector<double> twist, dq;
      double q_before = s.x[kQ];
      for (int k = 0; k < 1010; ++k) {
        plant.Step(s, 0.0);
        const double increment = s.x[kQ] - q_before;
        q_before = s.x[kQ];
        if (k < 10) continue;  // the ring after the pulse, 1 s of it
        twist.push_back(s.x[kQ] - s.x[kQLink]);
        dq.push_back(increment);
      }
      Ring r;
      for (double v : twist) r.max_twist = std::max(r.max_twist, std::abs(v));
      r.twist_Hz = SpectralPeakHz(twist, p.sampling.period_s, 5.0, 200.0);
      r.q_Hz = SpectralPeakHz(dq, p.sampling.period_s, 5.0, 200.0);
      return r;
    };

    const HydraulicJoint joint(rig, posture);
    EXPECT_NEAR(joint.ModesAtRest(0.0).first_Hz, f1, 1e-3 * f1) << "two derivations of the same model";

    const Ring r = ring(rig);
    EXPECT_GT(r.max_twist, 1e-5);
    EXPECT_NEAR(r.twist_Hz, f1, 0.05 * f1) << "twist q - q_link";
    EXPECT_NEAR(r.q_Hz, f1, 0.05 * f1) << "encoder angle q (increments)";

    // Ideal: one rigid body. No twist at all, and q rings at the hydraulic mode, not at the
    // structure's (measured A 88.9 Hz, B 60.3 Hz).
    const Ring ideal = ring(Ideal());
    EXPECT_EQ(ideal.max_twist, 0.0);
    EXPECT_GT(std::abs(ideal.q_Hz / f1 - 1), 0.05) << "ideal q peaks at " << ideal.q_Hz << " Hz";
  }
}

// ==== 2. Valve: overlap, hysteresis, slew limit, null offset ===============================

struct Spool {
  double x = 0, v = 0;
};
// n classical RK4 steps of h with the drive held at u (V): ẍv = Valve::SpoolAcceleration.
void Advance(const Valve& valve, Spool& s, double u, double h, int n) {
  for (int i = 0; i < n; ++i) {
    auto acc = [&](double x, double v) { return valve.SpoolAcceleration(u, x, v); };
    const double a1 = acc(s.x, s.v);
    const double x2 = s.x + 0.5 * h * s.v, v2 = s.v + 0.5 * h * a1, a2 = acc(x2, v2);
    const double x3 = s.x + 0.5 * h * v2, v3 = s.v + 0.5 * h * a2, a3 = acc(x3, v3);
    const double x4 = s.x + h * v3, v4 = s.v + h * a3, a4 = acc(x4, v4);
    s.x += h / 6 * (s.v + 2 * v2 + 2 * v3 + v4);
    s.v += h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
  }
}

// A slow command ramp, up from −0.25 V to +0.25 V and back down, through the D/A and the play
// once per 1 ms period as SampledPlant::Step applies them; the spool integrated from
// Valve::SpoolAcceleration; the metering flow into A from Valve::Flows with the pressures held
// (p1 = p2 halfway between supply and tank, where the null leakage's share of Q1 cancels; the
// metering flow is Q1(xv) − Q1(0), as the overlap meters nothing at xv = 0).
// Expected, with r = u_drive/U + x0 and the play u_drive = u ∓ w U/2 on the way up/down:
//   up:   A-T closes at u = (−o − x0) U + wU/2 = −0.115 V, P-A opens at (o − x0) U + wU/2 = 0.085 V
//   down: P-A closes at (o − x0) U − wU/2 = 0.075 V,       A-T opens at (−o − x0) U − wU/2 = −0.125 V
// so the loop is w U = 10 mV wide on both edges, the dead band 2 o U = 0.2 V on both ramps and
// centred on −x0 U = −20 mV. Tolerance 5% of each (as asked). The D/A is given 24 bits here:
// its 16-bit step, 0.31 mV, is 3% of the 10 mV loop and would use up most of the band. At
// 5 mV/s the spool lags the ramp by 2ζ/ωn · 5 mV/s = 16 µV each way, which widens the
// loop by 0.3% (measured: loop 10.025 mV, +0.25%; dead band and centre exact to 1e-7 V).
// Fails with valve_imperfections.enabled = false: no loop, no dead band, centre at 0.
TEST(Valve, OverlapAndHysteresisShowInTheStaticFlowOfASlowRamp) {
  struct Edges {
    double up_at_closes, up_pa_opens, down_pa_closes, down_at_opens;
  };
  auto ramp = [](PlantParams p) {
    p.valve.dac_bits = 24;
    const SampledPlant plant(p, Posture::B);
    const Valve& valve = plant.joint().valve();
    const double ps = p.fluid.supply_pressure_Pa, pt = p.fluid.tank_pressure_Pa, pm = 0.5 * (ps + pt);
    const double q_null = valve.Flows(0.0, pm, pm, ps, pt).Q1();
    const double threshold = 1e-9 * p.valve.rated_flow_m3_s;
    auto metering = [&](double xv) {
      const double q = valve.Flows(xv, pm, pm, ps, pt).Q1() - q_null;
      return q > threshold ? 1 : q < -threshold ? -1 : 0;
    };
    const double T = p.sampling.period_s, rate = 5e-3, u_end = 0.25;
    Spool spool;
    double u = -u_end, drive = 0;
    auto period = [&] {
      drive = valve.Play(drive, plant.DacOutput(u));
      Advance(valve, spool, drive, T / 4, 4);
      return metering(spool.x);
    };
    for (int k = 0; k < 100; ++k) period();  // settle at the start of the ramp
    Edges e{NAN, NAN, NAN, NAN};
    const int n = static_cast<int>(std::lround(2 * u_end / (rate * T)));
    int previous = period();
    for (int dir : {1, -1}) {
      for (int k = 0; k < n; ++k) {
        const double u_before = u;
        u += dir * rate * T;
        const int now = period();
        const double at = 0.5 * (u_before + u);  // between the two samples
        if (dir > 0 && previous < 0 && now >= 0 && std::isnan(e.up_at_closes)) e.up_at_closes = at;
        if (dir > 0 && previous <= 0 && now > 0 && std::isnan(e.up_pa_opens)) e.up_pa_opens = at;
        if (dir < 0 && previous > 0 && now <= 0 && std::isnan(e.down_pa_closes)) e.down_pa_closes = at;
        if (dir < 0 && previous >= 0 && now < 0 && std::isnan(e.down_at_opens)) e.down_at_opens = at;
        previous = now;
      }
    }
    return e;
  };

  const PlantParams rig = Rig();
  const double U = rig.valve.command_limit_V, w = rig.valve_imperfections.hysteresis * U;
  const double o = rig.valve_imperfections.overlap, x0 = rig.valve_imperfections.null_offset;
  const Edges e = ramp(rig);
  ASSERT_FALSE(std::isnan(e.up_at_closes + e.up_pa_opens + e.down_pa_closes + e.down_at_opens));
  EXPECT_NEAR(e.up_pa_opens - e.down_pa_closes, w, 0.05 * w) << "loop width at P-A";
  EXPECT_NEAR(e.up_at_closes - e.down_at_opens, w, 0.05 * w) << "loop width at A-T";
  EXPECT_NEAR(e.up_pa_opens - e.up_at_closes, 2 * o * U, 0.05 * 2 * o * U) << "dead band, up";
  EXPECT_NEAR(e.down_pa_closes - e.down_at_opens, 2 * o * U, 0.05 * 2 * o * U) << "dead band, down";
  const double centre = 0.25 * (e.up_at_closes + e.up_pa_opens + e.down_pa_closes + e.down_at_opens);
  EXPECT_NEAR(centre, -x0 * U, 0.05 * std::abs(x0 * U)) << "null offset";
  EXPECT_NEAR(e.up_pa_opens, (o - x0) * U + w / 2, 0.05 * w);

  // Ideal: zero-lapped, offset- and hysteresis-free: all four edges meet at 0 V (within the
  // spool's lag and one period of the ramp, 20 µV).
  const Edges i = ramp(Ideal());
  for (double edge : {i.up_at_closes, i.up_pa_opens, i.down_pa_closes, i.down_at_opens})
    EXPECT_NEAR(edge, 0.0, 0.05 * w);
}

// A step of the command from 0 V, the spool from Valve::SpoolAcceleration (RK4, 10 µs).
struct StepResponse {
  double start, t10, t90, t100, peak_speed;
};
StepResponse SpoolStep(const PlantParams& p, double u_V) {
  const SampledPlant plant(p, Posture::B);
  const Valve& valve = plant.joint().valve();
  Spool s;
  Advance(valve, s, 0.0, 1e-4, 1000);  // settle at 0 V (the null offset)
  StepResponse r{s.x, NAN, NAN, NAN, 0};
  const double target = u_V / p.valve.command_limit_V + (p.valve_imperfections.enabled ? p.valve_imperfections.null_offset : 0.0);
  const double x10 = r.start + 0.1 * (target - r.start), x90 = r.start + 0.9 * (target - r.start);
  const double h = 1e-5;
  for (int k = 0; k < 5000; ++k) {
    const double x_before = s.x;
    Advance(valve, s, u_V, h, 1);
    r.peak_speed = std::max(r.peak_speed, s.v);
    auto crossing = [&](double level, double& t) {
      if (std::isnan(t) && x_before < level && s.x >= level) t = h * (k + (level - x_before) / (s.x - x_before));
    };
    crossing(x10, r.t10);
    crossing(x90, r.t90);
    crossing(u_V / p.valve.command_limit_V, r.t100);
  }
  return r;
}

// The linear spool from rest, error e = r − x: e(t) = Δ e^{−ζωt}(cos ωd t + ζω/ωd sin ωd t);
// the time it reaches the fraction f of the step Δ.
double LinearSpoolTime(const PlantParams& p, double fraction) {
  const double w = 2 * kPi * p.valve.natural_frequency_Hz, z = p.valve.damping_ratio, wd = w * std::sqrt(1 - z * z);
  auto reached = [&](double t) {
    return 1 - std::exp(-z * w * t) * (std::cos(wd * t) + z * w / wd * std::sin(wd * t)) - fraction;
  };
  return Root(reached, 0.0, kPi / wd);
}

// (b) Slew limit. A full step, 0 → 10 V: with the drive's error clamped at e_s the spool
// reaches its largest speed V = ωv e_s/(2ζv), which slew_time_s sets to 1/T_slew (full travel
// at that speed). Expected from the header's equations in two pieces: while clamped, ẍ = 2ζω (V − ẋ),
// x = x0 + V (t − τ (1 − e^{−t/τ})), τ = 1/(2ζω); once the error is below e_s = 2ζ V/ω, the linear
// spool's closed form from that state. Asserted: the peak speed is 1/T_slew (1%: the RK4 at
// 10 µs is exact to 1e-6; measured −0.07%) and the 10–90% time is the piecewise closed form's
// (1%; equal to 1e-5). The last part of the travel, where the error is below e_s, is the
// linear spool's approach, slower than the slew: with T_slew = 8 ms a full step reaches 90%
// after about 11 ms and 99% after 13 ms (the 4WRPEH6 class's 10-12 ms).
// A 5% step (0.5 V) is not slew limited: its 10–90% time is the linear 2nd-order spool's
// (1%), the same as the ideal valve's.
// Fails with valve_imperfections.enabled = false: peak speed 213 1/s, full step 10–90% in 4.9 ms.
TEST(Valve, AFullStepIsSlewLimitedAndASmallStepIsNot) {
  const PlantParams rig = Rig();
  const double w = 2 * kPi * rig.valve.natural_frequency_Hz, zeta = rig.valve.damping_ratio;
  const double wd = w * std::sqrt(1 - zeta * zeta), T_slew = rig.valve_imperfections.slew_time_s;
  const double V = 1 / T_slew, tau = 1 / (2 * zeta * w), e_s = 2 * zeta * V / w;

  const StepResponse full = SpoolStep(rig, rig.valve.command_limit_V);
  const double x0 = full.start, r = 1 + rig.valve_imperfections.null_offset;
  EXPECT_NEAR(x0, rig.valve_imperfections.null_offset, 1e-9) << "the spool rests at its null offset";
  auto clamped = [&](double t) { return x0 + V * (t - tau * (1 - std::exp(-t / tau))); };
  const double t1 = Root([&](double t) { return clamped(t) - (r - e_s); }, 0.0, 2 * T_slew);
  const double speed1 = V * (1 - std::exp(-t1 / tau));
  auto linear = [&](double s) {  // x after the clamp releases, s = t − t1
    const double B = (-speed1 + zeta * w * e_s) / wd;
    return r - std::exp(-zeta * w * s) * (e_s * std::cos(wd * s) + B * std::sin(wd * s));
  };
  auto x_at = [&](double t) { return t < t1 ? clamped(t) : linear(t - t1); };
  const double t10 = Root([&](double t) { return x_at(t) - (x0 + 0.1 * (r - x0)); }, 0.0, t1);
  const double t90 = Root([&](double t) { return x_at(t) - (x0 + 0.9 * (r - x0)); }, t1, t1 + kPi / wd);
  EXPECT_NEAR(full.peak_speed, V, 0.01 * V);
  EXPECT_NEAR(full.t90 - full.t10, t90 - t10, 0.01 * (t90 - t10));

  const StepResponse small = SpoolStep(rig, 0.05 * rig.valve.command_limit_V);
  const double linear_10_90 = LinearSpoolTime(rig, 0.9) - LinearSpoolTime(rig, 0.1);
  ASSERT_LT(0.05, e_s) << "a 5% step must stay below the clamp";
  EXPECT_NEAR(small.t90 - small.t10, linear_10_90, 0.01 * linear_10_90);
  EXPECT_LT(small.peak_speed, 0.5 * V);

  // Ideal: no slew limit; the full step is the linear spool scaled, well faster than the rig's.
  const StepResponse ideal_full = SpoolStep(Ideal(), rig.valve.command_limit_V);
  EXPECT_NEAR(ideal_full.t90 - ideal_full.t10, linear_10_90, 0.01 * linear_10_90);
  EXPECT_GT(ideal_full.peak_speed, 1.5 * V);
  const StepResponse ideal_small = SpoolStep(Ideal(), 0.05 * rig.valve.command_limit_V);
  EXPECT_NEAR(ideal_small.t90 - ideal_small.t10, small.t90 - small.t10, 1e-3 * linear_10_90);
}

// ==== 3. Supply =============================================================================

// Stored oil of the supply side (supply.hpp): the accumulator's V0 (1 − (p0/ps)^(1/n)) plus the
// line's V_line ps/β0 (β = β0 within 1e-13 above 6 MPa), up to a constant.
double StoredOil(const SupplyParams& s, double beta0, double ps) {
  const double gas = ps > s.precharge_Pa ? s.accumulator_volume_m3 * (1 - std::pow(s.precharge_Pa / ps, 1 / s.polytropic_index)) : 0.0;
  return gas + s.line_volume_m3 * ps / beta0;
}

// RK4 of Supply::Rate with the valve drawing a constant q_valve.
double IntegrateSupply(const Supply& supply, const Oil& oil, double ps, double q_valve, double duration, double h,
                       std::vector<double>* trace = nullptr) {
  const int n = static_cast<int>(std::lround(duration / h));
  if (trace) trace->push_back(ps);
  for (int i = 0; i < n; ++i) {
    auto f = [&](double p) { return supply.Rate(p, q_valve, oil); };
    const double k1 = f(ps), k2 = f(ps + 0.5 * h * k1), k3 = f(ps + 0.5 * h * k2), k4 = f(ps + h * k3);
    ps += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    if (trace) trace->push_back(ps);
  }
  return ps;
}

// A demand of 8 L/min against the 5 L/min pump, from the set pressure. First the relief
// closes: ps falls through its override, with the outflow Q_d − Q_p (p_set − ps)/Δp_o from the
// stored oil, so the crossing of p_crack = p_set − Δp_o is at t_c = ∫ dW(p) / (Q_d − Q_p (p_set −
// p)/Δp_o) over [p_crack, p_set] (Simpson, W = the stored oil above). Then the accumulator alone
// makes up the difference: W(ps(t)) = W(p_crack) − (Q_d − Q_p)(t − t_c), solved for ps by
// bisection, compared every 10 ms until ps is 5% above the precharge, and the instant it runs
// empty, t_c + (W(p_crack) − W(p0))/(Q_d − Q_p). Tolerance 1% (as asked; measured: t_c 60.598 ms
// both, ps within 4e-10, the RK4 at 0.1 ms; empty at 0.9483 s vs 0.9482 s, the 0.1 ms grid). (This calls Supply::Rate directly,
// which does not look at supply.enabled: the switch is tested through the plant below.)
TEST(Supply, ADemandBeyondThePumpDischargesTheAccumulatorAlongItsGasLaw) {
  const PlantParams p = Rig();
  const Supply supply(p.supply, p.fluid);
  const Oil oil(p.fluid);
  const SupplyParams& s = p.supply;
  const double beta0 = p.fluid.bulk_modulus_Pa, p_set = p.fluid.supply_pressure_Pa;
  const double p_crack = p_set - s.relief_override_Pa, Qp = s.pump_flow_m3_s, Qd = 8.0 / 60000.0;
  ASSERT_GT(Qd, Qp);
  const double h = 1e-4;
  std::vector<double> ps;
  IntegrateSupply(supply, oil, p_set, Qd, 1.0, h, &ps);

  // The relief phase, predicted.
  auto dW = [&](double x) { return (StoredOil(s, beta0, x + 1.0) - StoredOil(s, beta0, x - 1.0)) / 2.0; };  // per Pa
  auto integrand = [&](double x) { return dW(x) / (Qd - Qp * (p_set - x) / s.relief_override_Pa); };
  const int n = 200;
  double t_c = 0;
  for (int i = 0; i <= n; ++i) {
    const double x = p_crack + (p_set - p_crack) * i / n;
    t_c += (i == 0 || i == n ? 1 : i % 2 ? 4 : 2) * integrand(x);
  }
  t_c *= (p_set - p_crack) / n / 3;
  std::size_t i_c = 0;
  while (ps[i_c] > p_crack) ++i_c;
  const double t_c_measured = h * (i_c - 1 + (ps[i_c - 1] - p_crack) / (ps[i_c - 1] - ps[i_c]));
  EXPECT_NEAR(t_c_measured, t_c, 0.01 * t_c) << "relief phase";

  // The accumulator's discharge, predicted.
  int compared = 0;
  for (std::size_t i = 0; i < ps.size(); i += 100) {
    const double t = h * i;
    if (t <= t_c || ps[i] < 1.05 * s.precharge_Pa) continue;
    const double W = StoredOil(s, beta0, p_crack) - (Qd - Qp) * (t - t_c);
    const double predicted = Root([&](double x) { return StoredOil(s, beta0, x) - W; }, s.precharge_Pa, p_crack);
    EXPECT_NEAR(ps[i], predicted, 0.01 * predicted) << "t = " << t;
    ++compared;
  }
  EXPECT_GT(compared, 40);  // most of the 0.9 s discharge
  // The accumulator runs empty (ps reaches the precharge, below which only the line's
  // compliance is left) once the oil W(p_crack) − W(p0) has gone (1%).
  std::size_t i_e = i_c;
  while (i_e < ps.size() && ps[i_e] > s.precharge_Pa) ++i_e;
  ASSERT_LT(i_e, ps.size()) << "the accumulator should run empty within 1 s";
  const double t_empty = t_c + (StoredOil(s, beta0, p_crack) - StoredOil(s, beta0, s.precharge_Pa)) / (Qd - Qp);
  EXPECT_NEAR(h * i_e, t_empty, 0.01 * t_empty);
}

// No demand: all the pump's flow goes over the relief, ps settles at p_set (from 8 MPa, 2 s:
// the relief's time constant C/(Q_p/Δp_o) is 58 ms). A demand Q_d < Q_p: Q_relief = Q_p − Q_d =
// Q_p (ps − p_crack)/Δp_o, so ps = p_set − (Q_d/Q_p) Δp_o. Tolerance 10 Pa (1 ppm: settled).
TEST(Supply, TheGasLawsTableIsPowToRounding) {
  // The accumulator's compliance comes from a Hermite table inside its range and from pow
  // outside; both agree with the formula to 1e-13 relative everywhere, at the nodes exactly.
  PlantParams p;
  for (double n : {1.0, 1.4, 1.7}) {
    p.supply.polytropic_index = n;
    const Supply supply(p.supply, p.fluid);
    const double p0 = p.supply.precharge_Pa;
    double worst = 0;
    for (int i = 1; i <= 100000; ++i) {
      const double ps = p0 * (1.0 + 3.0 * i / 100000.0);  // up to 4 p0, past the table's end
      const double exact = p.supply.accumulator_volume_m3 * std::pow(p0 / ps, 1.0 / n) / (n * ps);
      worst = std::max(worst, std::abs(supply.TabulatedAccumulatorCompliance(ps) / exact - 1.0));
    }
    EXPECT_LT(worst, 1e-13) << "n = " << n;
    EXPECT_EQ(supply.TabulatedAccumulatorCompliance(p0), supply.AccumulatorCompliance(p0));
  }
}

TEST(Oil, SkippingTheSaturatedExponentialChangesNoBit) {
  // Past 38 knees BulkModulus returns β0 without the exp: the same double as the knee law
  // (as Oil computes it, OneMinusExpNegative), at every pressure around that threshold (a
  // lower threshold would differ here).
  PlantParams p;
  const Oil oil(p.fluid);
  const double knee = p.fluid.cavitation_knee_Pa;
  for (int i = 0; i <= 20000; ++i) {
    const double pressure = knee * (30.0 + 12.0 * i / 20000.0);  // 30 to 42 knees
    const double formula = p.fluid.bulk_modulus_Pa * OneMinusExpNegative(pressure * (1.0 / knee));
    ASSERT_EQ(oil.BulkModulus(pressure), formula) << pressure / knee << " knees";
  }
}

TEST(Supply, SettlesAtTheSetPressureOrAlongTheReliefOverride) {
  const PlantParams p = Rig();
  const Supply supply(p.supply, p.fluid);
  const Oil oil(p.fluid);
  const double p_set = p.fluid.supply_pressure_Pa, Qp = p.supply.pump_flow_m3_s, dp_o = p.supply.relief_override_Pa;
  EXPECT_NEAR(IntegrateSupply(supply, oil, 8e6, 0.0, 2.0, 1e-4), p_set, 10.0);
  for (double share : {0.25, 0.5, 0.9})
    EXPECT_NEAR(IntegrateSupply(supply, oil, p_set, share * Qp, 2.0, 1e-4), p_set - share * dp_o, 10.0) << share;
}

// Through the whole plant: 8 V for 60 ms draws up to 12.8 L/min, more than the 5 L/min pump,
// so ps (x[kPs]) sags below the relief's cracking pressure (measured: to 9.14 MPa, 0.86 MPa below
// p_set; asserted: at least 20 kPa below p_crack = 9.4 MPa); after the
// valve closes the pump refills the accumulator and ps settles where the relief passes what
// the null leakage does not draw, p_set − (Q_P/Q_p) Δp_o with Q_P the valve's draw at the end
// (within 1 kPa; measured 7.1 kPa below p_set, 13 Pa from the prediction). The sensors' ps
// follow: every sample within 6σ of noise plus half a step of x[kPs] (worst 16 kPa of 30), and
// their minimum shows the sag.
// Fails with supply.enabled = false: ps stays at p_set.
TEST(Supply, ALargeOpeningMakesThePlantsSupplySagAndRecover) {
  for (const bool rig : {true, false}) {
    SCOPED_TRACE(rig ? "rig" : "ideal");
    PlantParams p = rig ? Rig() : Ideal();
    p.sensors = SensorParams{};  // the default, noisy pressure sensors
    const SampledPlant plant(p, Posture::B);
    Sensors sensors(p.sensors);
    const double p_set = p.fluid.supply_pressure_Pa;
    const double p_crack = p_set - p.supply.relief_override_Pa;
    const double bound = 6 * p.sensors.pressure_noise_Pa + 0.5 * sensors.pressure_step();
    SampledState s;
    s.x = plant.joint().RestState(0.0);
    double ps_min = p_set, sensed_min = 1e9, worst_sensor = 0, ps_max = 0;
    double u = 0;
    for (int k = 0; k < 1500; ++k) {
      u = k < 60 ? 8.0 : 0.0;
      plant.Step(s, u);
      ps_min = std::min(ps_min, s.x[kPs]);
      ps_max = std::max(ps_max, s.x[kPs]);
      const double sensed = sensors.Sample(s.x).ps_Pa;
      sensed_min = std::min(sensed_min, sensed);
      worst_sensor = std::max(worst_sensor, std::abs(sensed - s.x[kPs]));
    }
    EXPECT_LE(worst_sensor, bound);
    if (rig) {
      EXPECT_LT(ps_min, p_crack - 0.02e6) << "the demand exceeded the pump: the relief closed";
      EXPECT_LT(sensed_min, p_crack) << "the sensor sees the sag";
      JointOutputs out;
      plant.joint().Derivative(s.t, s.x, u, &out);
      const double settled = p_set - out.supply_m3_s / p.supply.pump_flow_m3_s * p.supply.relief_override_Pa;
      EXPECT_NEAR(s.x[kPs], settled, 1e3) << "recovered";
      EXPECT_LT(p_set - s.x[kPs], 0.02e6);
    } else {
      EXPECT_EQ(ps_min, p_set);
      EXPECT_EQ(ps_max, p_set);
      EXPECT_GT(sensed_min, p_set - bound);
    }
  }
}

// ==== 4. Friction memory ====================================================================

// The joint on friction alone: a closed, leak-free valve on a 2 mm bore (1 mm rod): the oil
// column's stiffness β0 (A1²/V1 + A2²/V2) x'² is 1.3 N m/rad (a few mN m over the pre-sliding
// travel), so the seals hold the whole external torque. Flexibility and hoses off (their ring and
// spring are tested above and below and would only blur the breakaway).
PlantParams OnFrictionAlone(PlantParams p) {
  p.cylinder.bore_m = 0.002;
  p.cylinder.rod_m = 0.001;
  p.cylinder.leakage_m3_s_Pa = 0;
  p.valve.null_leak_opening = 0;
  p.flexibility.enabled = false;
  p.hoses.enabled = false;
  return p;
}

struct Breakaway {
  double torque = NAN;  ///< external torque when q̇ first exceeds the threshold, N m
  double age = 0;       ///< the plant's contact age then, s
  double my_age = 0;    ///< the ageing law integrated here along the run's sliding speed, s
};
// The contact is new at t = 0 (initial_rest_s = 0) and rests under a preload until t_rest,
// applied while it is fresh so that its pre-sliding travel erodes no age; then the torque
// rises at `rate` (N m/s, one value per period: the plant is rebuilt each period with its
// bias, the state carries over) until the joint breaks away (q̇ > v_s/2).
Breakaway RampToBreakaway(PlantParams p, Posture posture, double t_rest, double preload_Nm, double rate) {
  p.friction_memory.initial_rest_s = 0;
  const double T = p.sampling.period_s, D = p.friction_memory.memory_distance_rad;
  const double threshold = 0.5 * p.friction.stribeck_velocity_rad_s;
  Breakaway b;
  SampledState s;
  s.x = HydraulicJoint(p, posture).RestState(0.0);
  for (int k = 0; k < 20000; ++k) {
    const double t = k * T;
    p.disturbance.bias_Nm = preload_Nm + (t < t_rest ? 0.0 : rate * (t - t_rest));
    const SampledPlant plant(p, posture);
    // θ̇ = 1 − (|v − ż|/D_c) θ over the period (v − ż: the contact's sliding speed, the
    // bristles' elastic rate taken out), its mean of the two ends: exact for a constant rate.
    auto sliding = [&](const JointState& x) { return std::abs(x[kQdot] - plant.joint().Derivative(t, x, 0.0)[kZ]); };
    const double v_before = sliding(s.x);
    plant.Step(s, 0.0);
    const double a = 0.5 * (v_before + sliding(s.x)) / D;
    b.my_age = a * T < 1e-12 ? b.my_age + T : b.my_age * std::exp(-a * T) - std::expm1(-a * T) / a;
    if (t >= t_rest && s.x[kQdot] > threshold) {
      b.torque = p.disturbance.bias_Nm;
      b.age = s.x[kAge];
      return b;
    }
  }
  return b;
}

// Breakaway after 0.1 s and 2 s of rest, both postures: preload 0.9 F_c, then 3 N m/s.
// Predicted: F_s(θ) = F_c + (F_s∞ − F_c) θ/(θ + γ) at the contact age θ of the breakaway,
// θ from the ageing law integrated here along the run (it matches the plant's age to 1e-4;
// asserted 1%). Asserted within 5%: T_b = F_s(θ_b) (measured −0.2…−0.8%) for both rests, and
// T_b = F_s(t_d) for the 2 s rest (measured −3.1% A, −3.0% B); the 2 s rest breaks away clearly
// higher (A: 12.09 vs 11.26 N m), by the predicted difference F_s(θ_b,2s) − F_s(θ_b,0.1s) within
// 25% (measured −9%).
// What the model makes of "the breakaway after t_d": the age at breakaway is not t_d. A ramp slow
// enough to be quasi-static (≤ 3 N m/s: faster, the pre-sliding speed near breakaway nears
// v_s and the Stribeck curve has dropped: T_b below F_s(θ_b) by 2.4% at 5 N m/s, by 20% at
// 30 N m/s, 2 s rest, posture A) adds its own
// duration to the age (0.1 s rest → θ_b well above 0.1 s; no ramp can measure F_s(0.1 s) on this
// plant). The pre-sliding travel before breakaway does not erode the age: the ageing law takes
// the contact's sliding speed v − ż (with |v| it did, 2 s rest: θ_b ≈ 1.45 s instead of 3.5 s).
// So T_b is compared with F_s(θ_b), and with F_s(t_d) for the 2 s rest.
// Fails with friction_memory.enabled = false: the plant's age stays 0 and T_b ≈ 1.3 F_c after
// both rests, 12% below F_s(2 s), with no rise between them.
TEST(FrictionMemory, BreakawayRisesWithTheTimeAtRest) {
  const double rate = 3.0;
  for (Posture posture : {Posture::A, Posture::B}) {
    SCOPED_TRACE(std::string("posture ") + PostureName(posture));
    const PlantParams rig = OnFrictionAlone(Rig());
    const double Fc = LinksOf(rig, posture).Fc;
    const Breakaway short_rest = RampToBreakaway(rig, posture, 0.1, 0.9 * Fc, rate);
    const Breakaway long_rest = RampToBreakaway(rig, posture, 2.0, 0.9 * Fc, rate);
    for (const Breakaway& b : {short_rest, long_rest}) {
      ASSERT_FALSE(std::isnan(b.torque)) << "no breakaway";
      EXPECT_NEAR(b.my_age, b.age, 0.01 * b.age) << "the ageing law";
      const double predicted = BreakawayAt(rig, Fc, b.my_age);
      EXPECT_NEAR(b.torque, predicted, 0.05 * predicted) << "at the age " << b.my_age << " s";
    }
    EXPECT_NEAR(long_rest.torque, BreakawayAt(rig, Fc, 2.0), 0.05 * BreakawayAt(rig, Fc, 2.0));
    const double rise = long_rest.torque - short_rest.torque;
    const double predicted_rise = BreakawayAt(rig, Fc, long_rest.my_age) - BreakawayAt(rig, Fc, short_rest.my_age);
    EXPECT_GT(rise, 0.05 * Fc) << "clearly higher after the longer rest";
    EXPECT_NEAR(rise, predicted_rise, 0.25 * predicted_rise);

    // Ideal: no memory. The breakaway is friction.stiction_ratio F_c whatever the rest
    // (the same 5%: it is the same quasi-static breakaway), and the age stays 0.
    const PlantParams ideal = OnFrictionAlone(Ideal());
    const Breakaway i_short = RampToBreakaway(ideal, posture, 0.1, 0.9 * Fc, rate);
    const Breakaway i_long = RampToBreakaway(ideal, posture, 2.0, 0.9 * Fc, rate);
    const double Fs = ideal.friction.stiction_ratio * Fc;
    EXPECT_NEAR(i_short.torque, Fs, 0.05 * Fs);
    EXPECT_NEAR(i_long.torque, i_short.torque, 0.01 * Fs) << "no memory: the rest does not matter";
    EXPECT_EQ(i_long.age, 0.0);
  }
}

// Sliding erases the memory: θ̇ = 1 − |v|θ/D_c relaxes to D_c/|v| within a few D_c of sliding
// (time constant D_c/|v|). After a 10 s rest (the default initial_rest_s) a torque above
// F_s(10 s) makes the joint slide at v ≈ (T − F_c)/σ2; after 0.3 s (≥ 30 D_c of sliding) the
// age is D_c/|v| within 1% (measured −2e-4, −8e-5). Two torques show the 1/|v| scaling.
// Fails with friction_memory.enabled = false: the age stays 0.
TEST(FrictionMemory, SlidingAFewMemoryDistancesResetsTheAgeToDcOverV) {
  for (const double torque : {16.0, 24.0}) {
    PlantParams p = OnFrictionAlone(Rig());
    p.disturbance.bias_Nm = torque;
    ASSERT_GT(torque, BreakawayAt(p, LinksOf(p, Posture::A).Fc, p.friction_memory.initial_rest_s));
    const SampledPlant plant(p, Posture::A);
    SampledState s;
    s.x = plant.joint().RestState(0.0);
    EXPECT_EQ(s.x[kAge], p.friction_memory.initial_rest_s);
    for (int k = 0; k < 300; ++k) plant.Step(s, 0.0);
    const double D = p.friction_memory.memory_distance_rad;
    ASSERT_GT(std::abs(s.x[kQ]), 10 * D) << "slid many D_c";
    EXPECT_NEAR(s.x[kAge], D / std::abs(s.x[kQdot]), 0.01 * D / std::abs(s.x[kQdot])) << "torque " << torque;

    PlantParams ideal = OnFrictionAlone(Ideal());
    ideal.disturbance.bias_Nm = torque;
    const SampledPlant ideal_plant(ideal, Posture::A);
    SampledState si;
    si.x = ideal_plant.joint().RestState(0.0);
    for (int k = 0; k < 300; ++k) ideal_plant.Step(si, 0.0);
    EXPECT_EQ(si.x[kAge], 0.0);
  }
}

// ==== 5. Hoses ==============================================================================

// At rest with everything else quiet (v = 0, z = 0, links untwisted, p1 A1 = p2 A2, no external
// torque) the only torque on the joint is the hoses': J1 q̈ = −T_hose (J1 = J − J2: the hoses act
// on the joint side of the flexible arm). Expected: the hoses exert −k_h (q − q_h) on the joint,
// pulling it towards their neutral angle q_h (q̈ < 0 above it, > 0 below it). And RestState's
// pressures must hold that pull: x' (p1 A1 − p2 A2) = k_h (q − q_h). Tolerance 1e-6 relative
// (the same sums in another order). Ideal: q̈ = 0 and the rest pressures push nothing.
// Fails with hoses.enabled = false (q̈ = 0, and RestState's pressures push nothing).
TEST(Hoses, PullTheJointTowardsTheirNeutralAngle) {
  for (const bool rig : {true, false}) {
    SCOPED_TRACE(rig ? "rig" : "ideal");
    const PlantParams p = rig ? Rig() : Ideal();
    const HydraulicJoint joint(p, Posture::B);
    const Links L = LinksOf(p, Posture::B);
    const double k_h = p.hoses.stiffness_Nm_rad, q_h = p.hoses.neutral_angle_rad;
    for (double q : {-0.4, 0.0, 0.3, 0.7}) {
      const Cylinder c = CylinderAt(p, q);
      JointState x = JointState::Zero();
      x[kQ] = x[kQLink] = q;
      x[kP2] = 5e6;
      x[kP1] = x[kP2] * c.A2 / c.A1;
      x[kPs] = p.fluid.supply_pressure_Pa;
      const double joint_inertia = joint.flexible() ? L.J1 : L.J;
      const double torque_on_joint = joint_inertia * joint.Derivative(0.0, x, 0.0)[kQdot];
      const double expected = rig ? -k_h * (q - q_h) : 0.0;
      EXPECT_NEAR(torque_on_joint, expected, 1e-6 * k_h * std::abs(q - q_h) + 1e-9) << "q = " << q;
      if (rig && q != q_h) {
        EXPECT_LT(torque_on_joint * (q - q_h), 0.0) << "towards the neutral angle, q = " << q;
      }

      const JointState rest = joint.RestState(q);
      const double held = c.lever * (rest[kP1] * c.A1 - rest[kP2] * c.A2);
      EXPECT_NEAR(held, rig ? k_h * (q - q_h) : 0.0, 1e-6 * k_h * std::abs(q - q_h) + 1e-9) << "rest at q = " << q;
    }
  }
}

}  // namespace
}  // namespace hydroarc

namespace hydroarc {
namespace {

// The rig's friction acts on the turret's J1 alone, its breakaway depends on the contact age,
// and the structure's damper adds c/J1: the damping part of the stiffness bound, the one the
// step may take to λh = 2, must still exceed |∂q̈/∂q̇| (central differences) over speeds
// around zero, every bristle deflection up to the long rest's F_s∞/σ0, and contact ages from
// fresh to long rested, in the lighter posture.
TEST(StiffnessBound, BoundsFrictionsDampingOnTheRig) {
  PlantParams p = Rig();
  const HydraulicJoint j(p, Posture::A);
  const double z_max = p.friction_memory.stiction_ratio * j.load().coulomb_Nm / p.friction.bristle_stiffness_Nm_rad;
  double worst = 0;
  for (double age : {0.0, 1e-3, 0.1, 10.0}) {
    for (double v = -0.1; v <= 0.1; v += 0.0025) {
      for (double zr : {-1.0, -0.5, 0.0, 0.5, 1.0}) {
        JointState x = j.RestState(0.0, 5e6);
        x[kQdot] = x[kQLinkDot] = v;
        x[kZ] = zr * z_max;
        x[kAge] = age;
        JointState a = x, b = x;
        a[kQdot] += 1e-7;
        b[kQdot] -= 1e-7;
        const double rate = std::abs((j.Derivative(0, a, 0.0)[kQdot] - j.Derivative(0, b, 0.0)[kQdot]) / 2e-7);
        const double bound = j.StiffnessParts(x, 0.0).damping;
        worst = std::max(worst, rate / bound);
        EXPECT_GE(bound * (1 + 1e-6), rate) << "v = " << v << ", z = " << zr << ", age = " << age;
      }
    }
  }
  EXPECT_GT(worst, 0.3) << "the bound should not be loose beyond use";
}

}  // namespace
}  // namespace hydroarc

namespace hydroarc {
namespace {

// RestState on a tilted axis with flexible links and hoses: gravity pulls the links at their
// own angle q2, the structure's spring holds them there and the pressures hold the hoses and
// what the spring passes on; nothing accelerates. (Evaluated at q instead of q2, the links
// kept a residual q̈2 of ~1e-3 rad/s² at a 0.3 rad tilt.)
TEST(RestState, BalancesGravityOnTheFlexibleLinksAndTheHoses) {
  PlantParams p = Rig();
  p.links.axis_tilt_rad = 0.3;
  p.links.axis_tilt_direction_rad = 1.0;
  for (Posture posture : {Posture::A, Posture::B}) {
    const HydraulicJoint j(p, posture);
    for (double q : {-0.6, 0.0, 0.5}) {
      const JointState x = j.RestState(q);
      ASSERT_NE(x[kQLink], q) << "gravity twists the links";
      const JointState dx = j.Derivative(0.0, x, 0.0);
      EXPECT_NEAR(dx[kQLinkDot], 0.0, 1e-9) << "q = " << q;
      EXPECT_NEAR(dx[kQdot], 0.0, 1e-6) << "q = " << q;
    }
  }
}

}  // namespace
}  // namespace hydroarc
