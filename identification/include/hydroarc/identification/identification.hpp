#pragma once
// Identification of the swing joint's J, D_f and f (Section 4.2 of the paper):
//   J q̈ + D_f q̇ + f s(q̇) = x'(q) F_L            (the rigid-body model (1) with D1 = 0)
// 1. An excitation experiment on the emulated plant (Posture B): a sum-of-sines voltage on top
//    of a weak proportional position loop that keeps the joint centred (or follows a slow
//    triangle inside the stroke).
//    Only what the sensors give is recorded (quantised angle, noisy pressures).
// 2. The paper's filtered least squares: every signal through
//    f(s) = ωn^2 / (s^2 + 2 ξ ωn s + ωn^2) (ωn = 50 rad/s, ξ = 0.707) with matched initial
//    conditions, Θ = [J, D_f, f] from ψ^T Θ = η_f by a column-pivoting QR solve.
//    The default regression (Regressor::kRig) adds a constant load, a spring and the seals'
//    pre-sliding (a Dahl state instead of the sign of q̇); the paper's three columns stay a
//    named choice (Regressor::kPaper).
// 3. A Ceres fit of the same filtered equation (equation error, one residual per sample) with
//    a Huber loss, positivity bounds, and standard errors from ceres::Covariance, at the OLS's
//    x_c. Neither x_c nor ε is a Ceres parameter: the Coulomb column is filtered before it
//    enters the equation, so they reach a residual only through the filter's whole history.
// The loop does not bias the fit: it generates the input only; the regression is of the
// joint's own dynamics, which holds whatever produced the force.

#include <array>
#include <string>
#include <vector>

#include "hydroarc/plant/actuator_model.hpp"
#include "hydroarc/plant/params.hpp"
#include "hydroarc/plant/posture.hpp"

namespace hydroarc {

/// The excitation: a sum of sines (0.37-4.3 Hz, Schroeder phases) on top of a weak
/// proportional loop that keeps the joint centred, or, with triangle_amplitude_rad > 0,
/// follows a slow two-speed triangle (so the velocity keeps its sign for seconds at a time).
/// The default is the centring loop: on the LuGre plant it gave the smaller bias (a measured
/// comparison is in identification/README.md).
struct ExcitationParams {
  double duration_s = 20.0;
  double triangle_amplitude_rad = 0.0;
  double speed_out_rad_s = 0.2;
  double speed_back_rad_s = 0.45;
  double loop_gain_V_rad = 2.0;
  std::array<double, 5> frequencies_Hz{0.37, 0.91, 1.9, 2.9, 4.3};
  std::array<double, 5> amplitudes_V{0.9, 0.7, 0.6, 0.8, 0.8};
  double filter_wn_rad_s = 50.0;
  double filter_xi = 0.707;
  double sign_smoothing_rad_s = 0.03;

  template <class V> void visit(V& v) {
    v("duration_s", duration_s, {"s", "length of the excitation record", "chosen: 7 periods of the lowest sine (40 s: J, D_f, f within 0.6 points of 20 s)", 1, 3600});
    v("triangle_amplitude_rad", triangle_amplitude_rad, {"rad", "amplitude of the slow triangle", "chosen: inside +-0.7 rad", 0, 1});
    v("speed_out_rad_s", speed_out_rad_s, {"rad/s", "triangle speed on the way out (q increasing)", "chosen", 0.01, 2});
    v("speed_back_rad_s", speed_back_rad_s, {"rad/s", "triangle speed on the way back", "chosen: differs from the way out, so D_f and f separate", 0.01, 2});
    v("loop_gain_V_rad", loop_gain_V_rad, {"V/rad", "weak P loop u = K (q_triangle - q) + sines",
      "chosen: a 0.7 rad/s centring loop, below the lowest sine", 0, 1000});
    v("frequencies_Hz", frequencies_Hz, {"Hz", "sum-of-sines frequencies (Schroeder phases)",
      "chosen: 0.37-4.3 Hz, non-harmonic, the top line a fifth of the links' first mode (21 Hz)", 1e-3, 100});
    v("amplitudes_V", amplitudes_V, {"V", "sum-of-sines amplitudes", "chosen: |q| < 0.6 rad, |u| < 4 V", 0, 10});
    v("filter_wn_rad_s", filter_wn_rad_s, {"rad/s", "identification filter ωn", "paper: 50", 1, 1e4});
    v("filter_xi", filter_xi, {"-", "identification filter ξ", "paper: 0.707", 0.05, 5});
    v("sign_smoothing_rad_s", sign_smoothing_rad_s, {"rad/s", "s(q̇) = tanh(q̇/ε) in the regressor", "chosen: as the ARC's", 1e-5, 10});
  }
};

/// What a rig's data logger gives: one row per sample.
struct IdentificationRecord {
  double period_s = 1e-3;
  std::vector<double> t, u, q, p1, p2;
};

/// Run the excitation on the emulated plant; throws if the run leaves the stroke.
IdentificationRecord RunExcitation(const PlantParams& plant, const ExcitationParams& ex, Posture posture = Posture::B);

struct Estimate {
  std::string method;
  double J = 0, D = 0, f = 0;          ///< kg m^2, N m s/rad, N m
  double se_J = 0, se_D = 0, se_f = 0; ///< standard errors
  double residual_rms_Nm = 0;
  double condition_number = 0;         ///< of the column-scaled regressor (OLS)
  double offset_Nm = 0, se_offset = 0; ///< D1n at q = 0, N m (not in the paper's 3-column fit)
  double spring_Nm_rad = 0, se_spring = 0; ///< k of a position-dependent load k q (hoses), N m/rad
  double presliding_rad = 0;           ///< x_c of the Dahl column, rad (0: the static tanh(q̇/ε))
  double seconds = 0;                  ///< wall time of the fit
  std::string termination;             ///< Ceres' summary
};

/// The filtered signals of the regression, built once for both estimators.
struct FilteredRegression {
  std::vector<double> qddot_f, qdot_f, sign_f, eta_f, ones_f, q_f;
  // What a pre-sliding column is rebuilt from, for each trial distance: the zero-phase
  // velocity estimate over the whole record, the filter and the samples left out at the start.
  std::vector<double> velocity;
  double period_s = 1e-3, filter_wn_rad_s = 50, filter_xi = 0.707;
  std::size_t skip = 0;
};

/// The filtered Dahl state w, the pre-sliding column: dw/dt = (q̇/x_c)(1 − sgn(q̇) w), so w
/// follows sgn(q̇) once the joint has slid about x_c (rad) past a reversal instead of jumping.
/// x_c = 0: the static s(q̇) = tanh(q̇/ε) of the paper.
std::vector<double> PreslidingColumn(const FilteredRegression& reg, double distance_rad);

/// Which columns the filtered least squares fits:
///   kPaper:  x' F_L = J q̈ + D_f q̇ + f s(q̇)                        (the paper's three, s = tanh(q̇/ε))
///   kRig:    x' F_L = J q̈ + D_f q̇ + f w(q; x_c) − D1n + k q        (the default)
/// kRig adds what a rig's joint carries and the paper's columns do not: a constant load D1n
/// (ARC's θ4 = D1n/J is then seeded too), a position-dependent one k q (the hoses), and the
/// seals' pre-sliding: the Coulomb column is the Dahl state w (PreslidingColumn), which turns
/// over within a sliding distance x_c of each reversal instead of jumping with the sign of
/// q̇. x_c is found by a one-dimensional search of the residual (FitOls), J, D_f, f, D1n, k
/// by least squares at each trial x_c.
enum class Regressor { kPaper, kRig };
FilteredRegression BuildRegression(const IdentificationRecord& r, const ModelParams& model, const ExcitationParams& ex);

/// Throws std::runtime_error("regressor rank-deficient: ...", "record too short: ...",
/// "estimates not physical: ..." or "estimate not resolved: ...").
/// kRig searches x_c over [1e-6, 1e-2] rad (a grid of half decades, then golden section)
/// and keeps the static s(q̇) (x_c = 0) where that fits better.
Estimate FitOls(const FilteredRegression& reg, Regressor columns = Regressor::kRig);
/// The same equation as kRig at the x_c of `start` (an OLS kRig fit), one residual per
/// sample, with a Huber loss and J, D_f, f > 0; starts from `start`.
Estimate FitCeres(const FilteredRegression& reg, const Estimate& start);

/// θ̂(0) = [1/J, D_f/J, f/J, D1n/J, βe, 0, 0]: the paper's recipe (βe stays the nominal) with
/// the constant load where the fit has one (D1n at q = 0; 0 for the paper's three columns).
std::array<double, 7> SeedTheta(const Estimate& e, double nominal_bulk_modulus_Pa);

}  // namespace hydroarc
