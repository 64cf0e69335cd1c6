#include "hydroarc/plant/sampled_plant.hpp"

#include <algorithm>
#include <cmath>

namespace hydroarc {

namespace {
// Classical RK4 is stable on the negative real axis up to λh = 2.785. The step is chosen
// from the stiffness bound at the start of an interval (λh ≤ stiff_step_limit). Its
// pressure part carries its own margin; its bristle part is the change of the bristles'
// relaxation rate within a step, which grows with the change of speed: if the end state
// says that change was beyond this limit, the interval is integrated again with more steps.
constexpr double kRedoLimit = 2.5;  // λh, at most the parameter range of stiff_step_limit
constexpr double kDampingStepFactor = 4.0 / 3.0, kDampingStepMax = 2.5;
// A chamber's compliance near cavitation: |Δ ln β| in a step is its λh. The bound is for
// accuracy, not stability: a cavity's refill (ṗ ∝ p² in the gas branch) turns a relative
// error of p into a shift of the instant it closes, and the joint's swing after it. Redo an
// interval whose worst step is beyond kCavitationRedo with the steps that bring it to
// kCavitationTarget (measured: plant/README.md, Cavitation).
constexpr double kCavitationRedo = 0.5, kCavitationTarget = 0.25;
}  // namespace

SampledPlant::SampledPlant(const PlantParams& params, Posture posture)
    : joint_(params, posture),
      period_(params.sampling.period_s),
      delay_(params.sampling.delay_s),
      accuracy_step_(params.sampling.period_s / params.sampling.substeps),
      stiff_step_limit_(params.sampling.stiff_step_limit),
      max_substeps_(params.sampling.max_substeps),
      dac_step_(2.0 * params.valve.command_limit_V / std::ldexp(1.0, params.valve.dac_bits)) {}

double SampledPlant::DacOutput(double u) const {
  const double limit = joint_.params().valve.command_limit_V;
  if (!(u == u)) u = 0.0;  // NaN: the D/A cannot output it; the runner reports it.
  return std::round(std::clamp(u, -limit, limit) / dac_step_) * dac_step_;
}

int SampledPlant::SubSteps(double length, const JointState& x, double u) const {
  // A real, decaying rate bounded rigorously (friction's damping) may take the step to 4/3 of
  // the limit: λh = 2 at the default 1.5, where RK4's R(−2) = 1/3 still decays without a sign
  // change; never beyond 2.5 (R(−2.5) = 0.65; RK4 is unstable past 2.785). The other rates are
  // estimates and keep the limit's margin.
  const HydraulicJoint::StiffnessSplit r = joint_.StiffnessParts(x, u);
  double h = accuracy_step_;
  if (r.estimated > 0) h = std::min(h, stiff_step_limit_ / r.estimated);
  if (r.damping > 0) h = std::min(h, std::min(kDampingStepFactor * stiff_step_limit_, kDampingStepMax) / r.damping);
  const double n = std::ceil(length / std::max(h, period_ / max_substeps_) - 1e-9);
  return std::max(1, static_cast<int>(n));
}

PhiFunctions Phi(double x) {
  PhiFunctions r;
  if (std::abs(x) < 0.5) {
    // Near 0 the closed forms cancel: φ3 = Σ_j x^j / (j + 3)! by Horner (15 terms: at
    // |x| = 0.5 the first one left out is 5e-21 of the sum), then φ_k = 1/k! + x φ_(k+1).
    constexpr int kTerms = 15;
    constexpr auto kCoefficients = [] {
      std::array<double, kTerms> c{};
      double factorial = 6.0;  // (j + 3)!
      for (int j = 0; j < kTerms; ++j) {
        c[j] = 1.0 / factorial;
        factorial *= j + 4;
      }
      return c;
    }();
    double phi3 = kCoefficients[kTerms - 1];
    for (int j = kTerms - 2; j >= 0; --j) phi3 = kCoefficients[j] + x * phi3;
    r.phi3 = phi3;
    r.phi2 = 0.5 + x * r.phi3;
    r.phi1 = 1.0 + x * r.phi2;
    r.e = 1.0 + x * r.phi1;
  } else {
    // e^x - 1 from expm1 where e^x is near 1, from exp where e^x - 1 is near -1 (or large).
    const double em1 = std::abs(x) < 1.0 ? std::expm1(x) : std::exp(x) - 1.0;
    r.e = std::abs(x) < 1.0 ? em1 + 1.0 : std::exp(x);
    r.phi1 = em1 / x;
    r.phi2 = (r.phi1 - 1.0) / x;
    r.phi3 = (r.phi2 - 0.5) / x;
  }
  return r;
}

void SampledPlant::Rk4(double t, double h, double u, JointState& x, Stages& s) const {
  // ż = v - a(v) z is stiff at speed, but its stiff part is linear. With a0 = a(v) at the
  // start of the step, z takes the exponential-time-differencing RK4 of Cox & Matthews
  // (J. Comput. Phys. 176, 2002): e^(-a0 τ) carries -a0 z exactly, the φ-functions weight
  // g = ż + a0 z, and a steady state z = v/a stays one at every stage (which Lawson's form
  // does not: its stages start far from the quasi-static bristle and spoil the torque).
  // The other states take classical RK4, which is ETDRK4 at a0 = 0; with a0 = 0 (at rest, or
  // the static friction model) the whole step is classical RK4.
  const double a0 = joint_.BristleRelaxation(x);
  const PhiFunctions full = Phi(-a0 * h);
  // The half step's e^(x/2) and φ1(x/2) follow from the full step's without cancellation:
  // φ1(x) = φ1(x/2) (1 + e^(x/2)) / 2.
  const double e_half = std::sqrt(full.e), phi1_half = 2.0 * full.phi1 / (1.0 + e_half);
  const ActuatorModel& model = joint_.geometry();
  const ActuatorModel::Angle start = model.AngleAt(x[kQ]);  // the stages' angles follow from it
  auto g = [&](double ts, const JointState& y) {
    JointState d = joint_.Derivative(ts, y, u, model.AngleNear(y[kQ], start));
    d[kZ] += a0 * y[kZ];
    return d;
  };
  auto& k = s.k;
  const double z0 = x[kZ], c = 0.5 * h * phi1_half;
  k[0] = g(t, x);
  JointState y = x + (0.5 * h) * k[0];
  const double z2 = y[kZ] = e_half * z0 + c * k[0][kZ];
  k[1] = g(t + 0.5 * h, y);
  y = x + (0.5 * h) * k[1];
  y[kZ] = e_half * z0 + c * k[1][kZ];
  k[2] = g(t + 0.5 * h, y);
  y = x + h * k[2];
  y[kZ] = e_half * z2 + c * (2.0 * k[2][kZ] - k[0][kZ]);
  k[3] = g(t + h, y);
  x += (h / 6.0) * (k[0] + 2.0 * k[1] + 2.0 * k[2] + k[3]);
  if (a0 > 0) {  // ETDRK4's weights for z (RK4's 1/6, 1/3, 1/3, 1/6 at a0 = 0)
    const double b1 = full.phi1 - 3.0 * full.phi2 + 4.0 * full.phi3;
    const double b23 = 2.0 * full.phi2 - 4.0 * full.phi3;
    const double b4 = -full.phi2 + 4.0 * full.phi3;
    x[kZ] = full.e * z0 + h * (b1 * k[0][kZ] + b23 * (k[1][kZ] + k[2][kZ]) + b4 * k[3][kZ]);
  }
  s.bristle_relaxation = a0;
}

JointState SampledPlant::Interpolate(const JointState& x0, double h, const Stages& s, double theta) {
  // Weights b_i(θ) of the continuous extension; at θ = 1 they are RK4's 1/6, 1/3, 1/3, 1/6.
  const double t2 = theta * theta, t3 = t2 * theta;
  const double b1 = theta - 1.5 * t2 + (2.0 / 3.0) * t3;
  const double b23 = t2 - (2.0 / 3.0) * t3;
  const double b4 = -0.5 * t2 + (2.0 / 3.0) * t3;
  const auto& k = s.k;
  const double g_dt = b1 * k[0][kZ] + b23 * (k[1][kZ] + k[2][kZ]) + b4 * k[3][kZ];  // ∫g dτ / h
  JointState x = x0 + h * (b1 * k[0] + b23 * (k[1] + k[2]) + b4 * k[3]);
  // z: the same integral of g, carried by the exponential (exact while g is constant).
  if (s.bristle_relaxation > 0) {
    const PhiFunctions p = Phi(-s.bristle_relaxation * theta * h);
    x[kZ] = p.e * x0[kZ] + h * p.phi1 * g_dt;
  }
  return x;
}

namespace {
// A finite step (or the interpolant) that undershoots is cut at the pressure where the gas
// fills the chamber (the exact solution stays above it: see Oil), the supply at 0 Pa.
void ClampPressures(JointState& x, double chamber_floor) {
  x[kP1] = std::max(x[kP1], chamber_floor);
  x[kP2] = std::max(x[kP2], chamber_floor);
  x[kPs] = std::max(x[kPs], 0.0);
}
}  // namespace

double SampledPlant::CavitationRate(double p_start, double p_end) const {
  // A chamber's self-coupling through its compliance is ∂ṗ/∂p ⊃ β'(p) Q_net / V = d(ln β)/dt,
  // so |Δ ln β| over a step is its λh. Above WatchedBelow it is small for any pressure change
  // a step can make, and not computed.
  const Oil& oil = joint_.oil();
  if (std::min(p_start, p_end) >= oil.WatchedBelow()) return 0.0;
  const double b0 = oil.BulkModulus(p_start), b1 = oil.BulkModulus(p_end);
  if (!(b0 > 0) || !(b1 > 0) || p_end <= oil.EmptyChamberPressure()) return kUnresolved;
  return std::abs(std::log(b1 / b0));
}

SampledPlant::Pass SampledPlant::Integrate(double t, double length, int n, double u, JointState& x,
                                           double sample_at, JointState* sample) const {
  const double h = length / n, floor = joint_.oil().EmptyChamberPressure();
  Stages k;
  Pass pass;
  for (int i = 0; i < n; ++i) {
    const double start = i * h, end = i + 1 == n ? length : (i + 1) * h;
    const JointState x0 = x;
    Rk4(t + start, h, u, x, k);
    if (i == 0) pass.first_relaxation = k.bristle_relaxation;
    pass.cavitation = std::max({pass.cavitation, CavitationRate(x0[kP1], x[kP1]), CavitationRate(x0[kP2], x[kP2])});
    ClampPressures(x, floor);
    if (sample && sample_at > start && sample_at <= end) {
      if (sample_at == end) {
        *sample = x;
      } else {
        *sample = Interpolate(x0, h, k, (sample_at - start) / h);
        ClampPressures(*sample, floor);
      }
      sample = nullptr;
    }
  }
  return pass;
}

int SampledPlant::IntegrateChecked(double t, double length, double u, JointState& x, double sample_at,
                                    JointState* sample) const {
  const JointState x0 = x;
  int n = SubSteps(length, x0, u);
  const int n_max = std::max(1, static_cast<int>(std::ceil(max_substeps_ * length / period_ - 1e-9)));
  Pass pass = Integrate(t, length, n, u, x, sample_at, sample);
  int steps = n;
  // Each of n steps sees about 1/n of the interval's change of a, over length/n: λh ≈
  // |Δa| length / n². Beyond the limit, redo once with enough steps to bring it to
  // stiff_step_limit. A chamber's |Δ ln β| in a step is its λh itself: beyond the limit, redo
  // with the steps that bring it to stiff_step_limit, again until it holds (a step that left
  // the pressure unresolved, four times as many).
  const double change = std::abs(joint_.BristleRelaxation(x) - pass.first_relaxation) * length;
  int wanted = 0;
  if (change > kRedoLimit * n * n)
    wanted = std::max(n + 1, static_cast<int>(std::ceil(std::sqrt(change / stiff_step_limit_))));
  for (;;) {
    if (pass.cavitation > kCavitationRedo) {
      const double by_rate = pass.cavitation == kUnresolved ? 4.0 * n : std::ceil(n * pass.cavitation / kCavitationTarget);
      wanted = std::max({wanted, n + 1, static_cast<int>(std::min(by_rate, static_cast<double>(n_max)))});
    }
    if (wanted == 0 || n >= n_max) break;
    n = std::min(wanted, n_max);
    wanted = 0;
    x = x0;
    pass = Integrate(t, length, n, u, x, sample_at, sample);
    steps += n;
  }
  return steps;
}

void SampledPlant::Step(SampledState& s, double u_volts) const {
  const double u_new = DacOutput(u_volts);
  if (!s.switch_ready) {  // first period: bring the integration to the first command change
    s.x_at_switch = s.x;
    s.u_drive = s.u_applied;
    if (delay_ > 0) s.rk4_steps += IntegrateChecked(s.t, delay_, s.u_drive, s.x_at_switch, 0.0, nullptr);
    s.switch_ready = true;
  }
  // From this command's arrival at the valve to the next one's; the sample at t + period is
  // period - delay into it.
  s.u_drive = joint_.valve().Play(s.u_drive, u_new);
  s.rk4_steps += IntegrateChecked(s.t + delay_, period_, s.u_drive, s.x_at_switch, period_ - delay_, &s.x);
  s.u_applied = u_new;
  s.t += period_;
}

}  // namespace hydroarc
